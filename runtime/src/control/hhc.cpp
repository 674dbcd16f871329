// Harmonic control by the T-matrix (issue #14 item 4); see rotor/control/hhc.hpp and docs/loads.md §9.
#include "rotor/control/hhc.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <nlopt.hpp>

namespace rotor {

Eigen::Vector2d harmonic_load_inputs(const HarmonicLoad& load) {
  return {load.amplitude * std::cos(load.phase), -load.amplitude * std::sin(load.phase)};
}

Model with_control_inputs(const Model& model, const std::vector<std::size_t>& controls, const Eigen::VectorXd& u) {
  Model m = model;
  for (std::size_t j = 0; j < controls.size(); ++j) {
    HarmonicLoad& h = m.actuation.harmonic_loads.at(controls[j]);
    const double uc = u[2 * j], us = u[2 * j + 1];
    h.amplitude = std::hypot(uc, us);
    h.phase = h.amplitude > 0 ? std::atan2(-us, uc) : 0.0;
  }
  return m;
}

Eigen::VectorXd vibration_vector(const LoadsResult& loads, const std::array<double, 6>& weights) {
  const int b = loads.blades;
  if (b > loads.harmonics)
    throw std::invalid_argument("vibration_vector: the b/rev harmonic is not resolved (b > H)");
  Eigen::VectorXd y(12);
  for (int c = 0; c < 6; ++c) {
    const double w = std::sqrt(weights[c]);
    y[2 * c] = w * loads.hub.cos[c][b];
    y[2 * c + 1] = w * loads.hub.sin[c][b];
  }
  return y;
}

namespace {

// The least-squares problem |y0 + T (u - u0)|^2 with u_c^2 + u_s^2 <= A^2 per control, for NLopt.
struct HhcProblem {
  Eigen::VectorXd y0, u0;
  Eigen::MatrixXd T;
};
double hhc_objective(const std::vector<double>& x, std::vector<double>& grad, void* data) {
  const auto& p = *static_cast<const HhcProblem*>(data);
  const Eigen::VectorXd u = Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(x.size()));
  const Eigen::VectorXd y = p.y0 + p.T * (u - p.u0);
  if (!grad.empty()) Eigen::Map<Eigen::VectorXd>(grad.data(), static_cast<Eigen::Index>(grad.size())) = 2.0 * p.T.transpose() * y;
  return y.squaredNorm();
}
struct HhcBound {
  int j;
  double a2;
};
double hhc_bound(const std::vector<double>& x, std::vector<double>& grad, void* data) {
  const auto& b = *static_cast<const HhcBound*>(data);
  if (!grad.empty()) {
    std::fill(grad.begin(), grad.end(), 0.0);
    grad[2 * b.j] = 2 * x[2 * b.j], grad[2 * b.j + 1] = 2 * x[2 * b.j + 1];
  }
  return x[2 * b.j] * x[2 * b.j] + x[2 * b.j + 1] * x[2 * b.j + 1] - b.a2;
}

// The response of the model m the way rotor loads solves it.
ForwardSolution hhc_solve(const BladeSystem& blade, const ForwardOptions& options) { return solve_trimmed(blade, options); }

}  // namespace

HhcResult harmonic_control(const BladeSystem& blade, const ForwardSolution& baseline, const HhcOptions& options) {
  const Model& model = blade.model();
  const std::vector<HarmonicLoad>& loads = model.actuation.harmonic_loads;
  if (options.controls.empty())
    throw model_error(model, "actuation.harmonic_loads", "harmonic control needs at least one control load");
  for (std::size_t c : options.controls)
    if (c >= loads.size())
      throw model_error(model, "actuation.harmonic_loads",
                        "expected a control index below the number of harmonic loads (" + std::to_string(loads.size()) +
                            "), got " + std::to_string(c));
  if (!baseline.ok()) throw std::invalid_argument("harmonic_control: the baseline response did not converge");
  const int m = static_cast<int>(options.controls.size()), nu = 2 * m;
  HhcResult out;
  out.blades = options.loads.blades > 0 ? options.loads.blades : model.rotor.blades;
  if (out.blades > baseline.harmonics)
    throw model_error(model, "analysis.harmonics",
                      "the fixed-frame index needs the b/rev hub harmonic: analysis.harmonics >= rotor.blades = " +
                          std::to_string(out.blades) + ", got " + std::to_string(baseline.harmonics));
  const Flight& fl = model.flight;
  out.trimmed = (fl.trim != Trim::none || fl.thrust_coefficient.has_value()) && fl.trim_fields == TrimFields::all;
  out.u0 = Eigen::VectorXd(nu);
  for (int j = 0; j < m; ++j) out.u0.segment<2>(2 * j) = harmonic_load_inputs(loads[options.controls[j]]);

  // dF/du: load j's residual and hub derivatives, times cos n psi (u_c) and sin n psi (u_s).
  const InputDerivative input = [&](double psi, const Eigen::VectorXd& q, Eigen::MatrixXd& dQ, Eigen::MatrixXd& dH) {
    for (int j = 0; j < m; ++j) {
      Eigen::VectorXd r;
      Eigen::Matrix<double, 6, 1> h;
      blade.unit_harmonic_load(options.controls[j], q, r, h);
      const double n = loads[options.controls[j]].harmonic, c = std::cos(n * psi), s = std::sin(n * psi);
      dQ.col(2 * j) = c * r, dQ.col(2 * j + 1) = s * r;
      dH.col(2 * j) = c * h, dH.col(2 * j + 1) = s * h;
    }
  };
  const ForwardSensitivity sens = forward_sensitivity(blade, baseline, nu, input, out.trimmed, options.forward);

  // The loads at (solution + t dz, u0 + t e_k): a load evaluation only (no solve).
  const auto loads_along = [&](int k, double t) {
    ForwardSolution s = baseline;
    s.coefficients = baseline.coefficients + t * sens.coefficients[k];
    const TrimState& d = sens.trim[k];
    s.trim.theta_0 += t * d.theta_0, s.trim.theta_1c += t * d.theta_1c, s.trim.theta_1s += t * d.theta_1s;
    s.trim.shaft_angle += t * d.shaft_angle, s.trim.inflow += t * d.inflow;
    s.operating_point.collective = s.trim.theta_0, s.operating_point.theta_1c = s.trim.theta_1c;
    s.operating_point.theta_1s = s.trim.theta_1s, s.operating_point.shaft_angle = s.trim.shaft_angle;
    s.operating_point.inflow = s.trim.inflow;
    Eigen::VectorXd u = out.u0;
    u[k] += t;
    const BladeSystem at(blade, with_control_inputs(model, options.controls, u));
    return vibration_vector(compute_loads(at, s, options.loads), options.loads.fixed_weights);
  };
  out.baseline = compute_loads(blade, baseline, options.loads);
  out.y0 = vibration_vector(out.baseline, options.loads.fixed_weights);
  out.index0 = out.y0.norm();
  out.T = Eigen::MatrixXd(12, nu);
  for (int k = 0; k < nu; ++k) out.T.col(k) = (loads_along(k, options.step) - loads_along(k, -options.step)) / (2 * options.step);

  // The bounded least squares: the normal equations' solution (complete orthogonal decomposition: a rank-deficient
  // T gives the least-norm step) if it is within the bounds, else SLSQP from it projected onto them.
  const Eigen::VectorXd free_opt = out.u0 + out.T.completeOrthogonalDecomposition().solve(-out.y0);
  const double A = options.max_amplitude;
  bool inside = true;
  for (int j = 0; j < m; ++j) inside = inside && free_opt.segment<2>(2 * j).norm() <= A;
  if (inside) {
    out.u_opt = free_opt;
    out.solver = "unconstrained";
  } else {
    out.bounded = true;
    HhcProblem p{out.y0, out.u0, out.T};
    nlopt::opt opt(nlopt::LD_SLSQP, static_cast<unsigned>(nu));
    opt.set_min_objective(hhc_objective, &p);
    std::vector<HhcBound> bounds;
    for (int j = 0; j < m; ++j) bounds.push_back({j, A * A});
    for (HhcBound& b : bounds) opt.add_inequality_constraint(hhc_bound, &b, 1e-14 * A * A);
    opt.set_lower_bounds(std::vector<double>(nu, -A));
    opt.set_upper_bounds(std::vector<double>(nu, A));
    opt.set_xtol_rel(1e-12);
    opt.set_ftol_rel(1e-15);
    opt.set_maxeval(1000);
    std::vector<double> x(nu);
    for (int j = 0; j < m; ++j) {
      Eigen::Vector2d v = free_opt.segment<2>(2 * j);
      if (v.norm() > A) v *= A / v.norm();
      x[2 * j] = v[0], x[2 * j + 1] = v[1];
    }
    double f = 0;
    try {
      const nlopt::result code = opt.optimize(x, f);
      out.solver = "SLSQP (NLopt code " + std::to_string(static_cast<int>(code)) + ")";
    } catch (const std::exception& e) {
      out.solver = std::string("SLSQP failed: ") + e.what();
    }
    out.u_opt = Eigen::Map<const Eigen::VectorXd>(x.data(), nu);
  }
  out.predicted = (out.y0 + out.T * (out.u_opt - out.u0)).norm();

  // Verification: the nonlinear response at u*.
  const BladeSystem at(blade, with_control_inputs(model, options.controls, out.u_opt));
  out.optimum_solution = hhc_solve(at, options.forward);
  if (!out.optimum_solution.ok()) {
    out.message = out.optimum_solution.message + " (residual " + std::to_string(out.optimum_solution.residual) + ")";
    return out;
  }
  out.verified = true;
  out.optimum = compute_loads(at, out.optimum_solution, options.loads);
  out.achieved = vibration_vector(out.optimum, options.loads.fixed_weights).norm();
  return out;
}

}  // namespace rotor
