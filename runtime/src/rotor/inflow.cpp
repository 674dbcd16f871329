// Three-state dynamic inflow (rotor/rotor/inflow.hpp, docs/multiblade.md §3).
#include "rotor/rotor/inflow.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace rotor {

InflowDynamics inflow_dynamics(Inflow kind, double mu, double lambda, double shaft_angle) {
  constexpr double pi = std::numbers::pi;
  InflowDynamics d;
  d.mass = Eigen::Vector3d(128.0 / (75 * pi), 16.0 / (45 * pi), 16.0 / (45 * pi)).asDiagonal();
  const double vt = std::sqrt(mu * mu + lambda * lambda);
  const double induced = lambda - mu * std::tan(shaft_angle);
  d.total_flow = vt;
  d.mass_flow = vt > 0 ? (mu * mu + lambda * (lambda + induced)) / vt : 0.0;
  // Wake skew from the resultant flow through the disk: cos chi = lambda/V_T (sin of the disk angle alpha_R of seed
  // 001 eq. 4), tan(chi/2) = sqrt((1 - cos chi)/(1 + cos chi)).
  const double cos_chi = vt > 0 ? lambda / vt : 1.0;
  d.skew = std::acos(std::clamp(cos_chi, -1.0, 1.0));
  const double X = std::sqrt(std::max(0.0, (1 - cos_chi) / (1 + cos_chi)));
  // Peters' L is symmetric for the loads (C_T, C_L, C_M) with C_L right roll and C_M nose up, which are -C_s and
  // -C_c here; in the first-moment loads the moment columns change sign, so the skew coupling is +a from C_T to
  // lambda_c (more inflow downstream) and -a from C_c to lambda_0, and the diagonal stays positive.
  Eigen::Matrix3d Lt = Eigen::Matrix3d::Zero();
  Lt(0, 0) = 0.5;
  Lt(1, 0) = 15 * pi / 64 * X;
  Lt(0, 1) = -Lt(1, 0);
  Lt(1, 1) = 4 * cos_chi / (1 + cos_chi);
  Lt(2, 2) = 4 / (1 + cos_chi);
  const Eigen::Matrix3d Lt_inv = Lt.inverse();
  const double v = d.mass_flow;
  if (kind == Inflow::actuator_disk) {
    d.gain_inverse = v * Lt_inv;
  } else {
    d.gain_inverse = Eigen::Vector3d(vt, v, v).asDiagonal() * Lt_inv;
  }
  return d;
}

}  // namespace rotor
