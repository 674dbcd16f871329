// The one narrow interface between the runtime and the generated equations (generated/<scheme>/).
//
// Every generated scheme defines, in namespace rotor::gen::<scheme>, the same set of noexcept functions over
// a StationArgs (the field values, rates, nonlocal quantities, inputs and section properties at one spanwise
// station) and exposes them through a SchemeEquations table. The field list mirrors the generator's symbol
// table (generator/symbols.cpp); docs/symbols.md states every quantity's meaning and nondimensionalisation.
// Generated code static_asserts kInterfaceVersion, so a stale generated/ folder fails to build.
#pragma once

#include <array>
#include <cstddef>

namespace rotor::gen {

inline constexpr int kInterfaceVersion = 2;

/// Everything the densities depend on at one station (nondimensional, docs/symbols.md).
struct StationArgs {
  double x = 0;
  double v = 0, v_x = 0, v_xx = 0, w = 0, w_x = 0, w_xx = 0, phi = 0, phi_x = 0;
  double v_t = 0, v_xt = 0, v_xxt = 0, w_t = 0, w_xt = 0, w_xxt = 0, phi_t = 0, phi_xt = 0;
  double v_tt = 0, v_xtt = 0, v_xxtt = 0, w_tt = 0, w_xtt = 0, w_xxtt = 0, phi_tt = 0, phi_xtt = 0;
  double u_F = 0, uF_t = 0, uF_tt = 0, N = 0;
  double theta = 0, theta_x = 0, theta_t = 0, theta_tt = 0, lambda = 0, cos_psi = 1, sin_psi = 0, rev = 1;
  double m = 1, e_g = 0, k_m1 = 0, k_m2 = 0, EI_y = 0, EI_z = 0, EI_yz = 0, GJ = 0, e_A = 0, k_A = 0;
  double precone = 0, lock = 0, lift_slope = 5.7, cd0 = 0, chord = 0, x_A = 0, mu = 0;
};

/// Name -> member, in the generator's symbol-table order (tests check the two agree).
inline constexpr std::array<std::pair<const char*, double StationArgs::*>, 54> kStationFields{{
    {"x", &StationArgs::x}, {"v", &StationArgs::v}, {"v_x", &StationArgs::v_x},
    {"v_xx", &StationArgs::v_xx}, {"w", &StationArgs::w}, {"w_x", &StationArgs::w_x},
    {"w_xx", &StationArgs::w_xx}, {"phi", &StationArgs::phi}, {"phi_x", &StationArgs::phi_x},
    {"v_t", &StationArgs::v_t}, {"v_xt", &StationArgs::v_xt}, {"v_xxt", &StationArgs::v_xxt},
    {"w_t", &StationArgs::w_t}, {"w_xt", &StationArgs::w_xt}, {"w_xxt", &StationArgs::w_xxt},
    {"phi_t", &StationArgs::phi_t}, {"phi_xt", &StationArgs::phi_xt}, {"v_tt", &StationArgs::v_tt},
    {"v_xtt", &StationArgs::v_xtt}, {"v_xxtt", &StationArgs::v_xxtt}, {"w_tt", &StationArgs::w_tt},
    {"w_xtt", &StationArgs::w_xtt}, {"w_xxtt", &StationArgs::w_xxtt}, {"phi_tt", &StationArgs::phi_tt},
    {"phi_xtt", &StationArgs::phi_xtt}, {"u_F", &StationArgs::u_F}, {"uF_t", &StationArgs::uF_t},
    {"uF_tt", &StationArgs::uF_tt}, {"N", &StationArgs::N}, {"theta", &StationArgs::theta},
    {"theta_x", &StationArgs::theta_x}, {"theta_t", &StationArgs::theta_t}, {"theta_tt", &StationArgs::theta_tt},
    {"lambda", &StationArgs::lambda}, {"cos_psi", &StationArgs::cos_psi}, {"sin_psi", &StationArgs::sin_psi},
    {"rev", &StationArgs::rev}, {"m", &StationArgs::m}, {"e_g", &StationArgs::e_g},
    {"k_m1", &StationArgs::k_m1}, {"k_m2", &StationArgs::k_m2}, {"EI_y", &StationArgs::EI_y},
    {"EI_z", &StationArgs::EI_z}, {"EI_yz", &StationArgs::EI_yz}, {"GJ", &StationArgs::GJ},
    {"e_A", &StationArgs::e_A}, {"k_A", &StationArgs::k_A}, {"precone", &StationArgs::precone},
    {"lock", &StationArgs::lock}, {"lift_slope", &StationArgs::lift_slope}, {"cd0", &StationArgs::cd0},
    {"chord", &StationArgs::chord}, {"x_A", &StationArgs::x_A}, {"mu", &StationArgs::mu},
}};

/// Sizes of the density blocks.
inline constexpr std::size_t kResidualCount = 8;  // coefficients of dv, dv', dv'', dw, dw', dw'', dphi, dphi'
inline constexpr std::size_t kAxialCount = 1;     // p_u
inline constexpr std::size_t kHubCount = 6;       // Fx, Fy, Fz, Mx, My, Mz (rotating frame, on the hub)
inline constexpr std::size_t kForeshorteningCount = 3;  // u_F', its first and second time derivatives
/// Tangent column groups (row-major blocks, rows = density components):
inline constexpr std::size_t kMassCols = 8;       // v_tt, v_xtt, v_xxtt, w_tt, w_xtt, w_xxtt, phi_tt, phi_xtt
inline constexpr std::size_t kDampingCols = 8;    // v_t, v_xt, v_xxt, w_t, w_xt, w_xxt, phi_t, phi_xt
inline constexpr std::size_t kStiffnessCols = 8;  // v, v_x, v_xx, w, w_x, w_xx, phi, phi_x
inline constexpr std::size_t kNonlocalCols = 4;   // u_F, uF_t, uF_tt, N
inline constexpr std::size_t kInputCols = 4;      // theta, theta_t, theta_tt, lambda

using DensityFn = void (*)(const StationArgs&, double*) noexcept;

/// One block (residual, axial or hub): value and its five tangent groups.
struct DensityBlock {
  DensityFn value, mass, damping, stiffness, nonlocal, inputs;
  std::size_t rows;
};

/// Everything one scheme provides (blocks in the order the generator writes them).
struct SchemeEquations {
  const char* name;
  DensityBlock residual, axial, foreshortening, hub;
};

}  // namespace rotor::gen
