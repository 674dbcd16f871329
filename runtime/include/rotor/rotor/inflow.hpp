// Three-state dynamic inflow for the perturbation equations of the whole rotor (docs/multiblade.md §3):
// Pitt & Peters (1981) in the Peters & HaQuang (1988) form of reference/cases.md §7, and the actuator-disk
// model of seed 001 (Reddy & Warmbrodt 1984) eqs. 3-5.
//
// Units: time psi = Omega*t; inflow by Omega*R, positive down through the disk; loads as rotor coefficients,
// C_T = T/(rho pi R^2 (Omega R)^2), disk moments by rho pi R^3 (Omega R)^2.
#pragma once

#include <Eigen/Dense>

#include "rotor/model/model.hpp"

namespace rotor {

/// The linear inflow model M y' + L^-1 y = f about the trim state, with the states
/// y = (lambda_0, lambda_c, lambda_s), lambda(x, psi) = lambda_0 + x (lambda_c cos psi + lambda_s sin psi) (psi
/// from downstream, the blade azimuth of rotor/blade/blade.hpp), and the disk loads
/// f = (C_T, C_c, C_s), C_c = int dC_T x cos psi, C_s = int dC_T x sin psi (the thrust's first moments; C_s is the
/// hub roll moment C_Mx, C_c = -C_My in the hub frame of docs/forward_flight.md §1).
struct InflowDynamics {
  /// Apparent mass M = diag(128/(75 pi), 16/(45 pi), 16/(45 pi)).
  Eigen::Matrix3d mass;
  /// L^-1 of the model (its static gain inverted).
  Eigen::Matrix3d gain_inverse;
  /// Total flow V_T = sqrt(mu^2 + lambda^2), mass-flow parameter V = (mu^2 + lambda (lambda + lambda_i))/V_T
  /// (lambda_i = lambda - mu tan alpha_s the induced part), wake skew chi = atan(mu/lambda), rad.
  double total_flow = 0, mass_flow = 0, skew = 0;
};

/// The model `kind` (pitt_peters, dynamic, actuator_disk) at advance ratio mu, total inflow lambda and shaft angle
/// alpha_s (rad) of the trim. pitt_peters: L^-1 = diag(V_T, V, V) Lt^-1; actuator_disk: L^-1 = V Lt^-1; with
///   Lt = [[1/2, -(15 pi/64) X, 0], [(15 pi/64) X, 4 cos chi/(1 + cos chi), 0], [0, 0, 4/(1 + cos chi)]],
/// X = tan(chi/2), in the (lambda_0, lambda_c, lambda_s) order: Peters' symmetric L for (C_T, C_L, C_M) with the
/// moment columns turned to the first moments C_s = -C_L, C_c = -C_M (docs/multiblade.md §3).
InflowDynamics inflow_dynamics(Inflow kind, double mu, double lambda, double shaft_angle);

}  // namespace rotor
