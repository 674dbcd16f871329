#include "symbols.hpp"

#include <algorithm>
#include <stdexcept>

namespace rotorgen {

namespace {
struct Row {
  const char* name;
  const char* latex;
  const char* meaning;
  SymbolKind kind;
  const char* order_of;
};

// Table order is the order of the emitted argument struct and of GiNaC's symbol serials.
// The "order_of" column names the orderable symbol whose epsilon power the argument carries.
const Row kRows[] = {
    {"x", "x", "spanwise station from the rotation axis, by R", SymbolKind::station, ""},
    // fields (order of v, w, phi)
    {"v", "v", "lead-lag (inplane) deflection of the elastic axis, positive toward the leading edge, by R",
     SymbolKind::field, "v"},
    {"v_x", "v'", "dv/dx", SymbolKind::field, "v"},
    {"v_xx", "v''", "d2v/dx2, by 1/R", SymbolKind::field, "v"},
    {"w", "w", "flap (out-of-plane) deflection of the elastic axis, positive up, by R", SymbolKind::field, "w"},
    {"w_x", "w'", "dw/dx", SymbolKind::field, "w"},
    {"w_xx", "w''", "d2w/dx2, by 1/R", SymbolKind::field, "w"},
    {"phi", "\\phi", "elastic twist (rotation of the section about the deformed axis), nose up, rad",
     SymbolKind::field, "phi"},
    {"phi_x", "\\phi'", "dphi/dx", SymbolKind::field, "phi"},
    {"v_t", "\\dot v", "dv/dpsi", SymbolKind::rate, "v"},
    {"v_xt", "\\dot v'", "d2v/dx dpsi", SymbolKind::rate, "v"},
    {"v_xxt", "\\dot v''", "d3v/dx2 dpsi (enters only the foreshortening rates)", SymbolKind::rate, "v"},
    {"w_t", "\\dot w", "dw/dpsi", SymbolKind::rate, "w"},
    {"w_xt", "\\dot w'", "d2w/dx dpsi", SymbolKind::rate, "w"},
    {"w_xxt", "\\dot w''", "d3w/dx2 dpsi (enters only the foreshortening rates)", SymbolKind::rate, "w"},
    {"phi_t", "\\dot\\phi", "dphi/dpsi", SymbolKind::rate, "phi"},
    {"phi_xt", "\\dot\\phi'", "d2phi/dx dpsi (enters only the foreshortening rates)", SymbolKind::rate, "phi"},
    {"v_tt", "\\ddot v", "d2v/dpsi2", SymbolKind::accel, "v"},
    {"v_xtt", "\\ddot v'", "d3v/dx dpsi2", SymbolKind::accel, "v"},
    {"v_xxtt", "\\ddot v''", "d4v/dx2 dpsi2 (enters only the foreshortening rates)", SymbolKind::accel, "v"},
    {"w_tt", "\\ddot w", "d2w/dpsi2", SymbolKind::accel, "w"},
    {"w_xtt", "\\ddot w'", "d3w/dx dpsi2", SymbolKind::accel, "w"},
    {"w_xxtt", "\\ddot w''", "d4w/dx2 dpsi2 (enters only the foreshortening rates)", SymbolKind::accel, "w"},
    {"phi_tt", "\\ddot\\phi", "d2phi/dpsi2", SymbolKind::accel, "phi"},
    {"phi_xtt", "\\ddot\\phi'", "d3phi/dx dpsi2 (enters only the foreshortening rates)", SymbolKind::accel, "phi"},
    // nonlocal arguments, filled by the runtime
    {"u_F", "u_F", "axial foreshortening int_e^x u_F' (u_F' = (v'^2 + w'^2)/2 + tension-torsion + tension-offset terms), by R", SymbolKind::nonlocal, "u_F"},
    {"uF_t", "\\dot u_F", "du_F/dpsi", SymbolKind::nonlocal, "u_F"},
    {"uF_tt", "\\ddot u_F", "d2u_F/dpsi2", SymbolKind::nonlocal, "u_F"},
    {"N", "N", "axial force int_x^1 p_u, by m0 Omega^2 R^2", SymbolKind::nonlocal, "N"},
    // station inputs
    {"theta", "\\theta", "geometric pitch of the undeformed section (collective, cyclic, twist, root), rad",
     SymbolKind::input, "theta"},
    {"theta_x", "\\theta'", "pretwist rate dtheta/dx, rad per R", SymbolKind::input, "twist"},
    {"theta_t", "\\dot\\theta", "pitch rate dtheta/dpsi", SymbolKind::input, "theta"},
    {"theta_tt", "\\ddot\\theta", "pitch acceleration", SymbolKind::input, "theta"},
    {"lambda", "\\lambda", "local inflow ratio (free stream plus induced, positive down through the disk), by Omega R",
     SymbolKind::input, "lambda"},
    {"cos_psi", "\\cos\\psi", "cosine of the blade azimuth", SymbolKind::input, ""},
    {"sin_psi", "\\sin\\psi", "sine of the blade azimuth", SymbolKind::input, ""},
    {"rev", "s_r", "sign of U_T (reversed flow: -1), 1 when reversed flow is neglected", SymbolKind::input, ""},
    // section and rotor properties
    {"m", "m", "mass per length, by m0", SymbolKind::property, "mass"},
    {"e_g", "e_g", "center-of-mass offset ahead of the elastic axis, by R", SymbolKind::property, "e_g"},
    {"k_m1", "k_{m1}", "mass radius of gyration about the chord line (flapwise), by R", SymbolKind::property,
     "k_m1"},
    {"k_m2", "k_{m2}", "mass radius of gyration about the normal to the chord (chordwise), by R",
     SymbolKind::property, "k_m2"},
    {"EI_y", "EI_y", "flapwise bending stiffness (about the chord line), by m0 Omega^2 R^4", SymbolKind::property,
     "EI_y"},
    {"EI_z", "EI_z", "chordwise (lag) bending stiffness, by m0 Omega^2 R^4", SymbolKind::property, "EI_z"},
    {"EI_yz", "EI_{yz}", "bending cross stiffness in the section frame (elastic coupling R < 1), by m0 Omega^2 R^4",
     SymbolKind::property, "EI_yz"},
    {"GJ", "GJ", "torsional stiffness, by m0 Omega^2 R^4", SymbolKind::property, "GJ"},
    {"e_A", "e_A", "tension-center offset ahead of the elastic axis, by R", SymbolKind::property, "e_A"},
    {"k_A", "k_A", "polar radius of gyration of the tension-carrying area about the tension center, by R",
     SymbolKind::property, "k_A"},
    {"precone", "\\beta_{pc}", "precone angle, rad", SymbolKind::property, "precone"},
    {"lock", "\\gamma", "Lock number 3 rho a c R / m0 (reference blade)", SymbolKind::property, "lock"},
    {"lift_slope", "a", "lift-curve slope, per rad", SymbolKind::property, ""},
    {"cd0", "C_{d0}", "profile drag coefficient", SymbolKind::property, "cd0"},
    {"chord", "c", "chord, by R", SymbolKind::property, "chord"},
    {"x_A", "x_A", "aerodynamic-center offset ahead of the elastic axis, by R", SymbolKind::property, "x_A"},
    {"mu", "\\mu", "advance ratio (inplane free stream by Omega R)", SymbolKind::property, "mu"},
};

const char* const kOrderable[] = {"v",     "w",    "phi",  "u_F", "N",     "theta",   "twist", "lambda",
                                  "mass",  "e_g",  "k_m1", "k_m2", "EI_y", "EI_z",    "EI_yz", "GJ",
                                  "e_A",   "k_A",  "precone", "lock", "cd0", "chord", "x_A",   "mu"};
}  // namespace

const Symbols& Symbols::get() {
  static const Symbols instance;
  return instance;
}

Symbols::Symbols() {
  for (const Row& r : kRows) {
    table_.push_back(SymbolInfo{GiNaC::symbol(r.name), r.name, r.latex, r.meaning, r.kind, r.order_of});
  }
  for (const char* o : kOrderable) orderable_.emplace_back(o);
}

const SymbolInfo& Symbols::info(const std::string& name) const {
  for (const auto& s : table_)
    if (s.name == name) return s;
  throw std::out_of_range("rotorgen: no symbol named '" + name + "'");
}

bool Symbols::has(const std::string& name) const {
  return std::any_of(table_.begin(), table_.end(), [&](const SymbolInfo& s) { return s.name == name; });
}

std::vector<std::string> Symbols::orderable() const { return orderable_; }

std::vector<std::string> Symbols::argument_names() const {
  std::vector<std::string> out;
  for (const auto& s : table_) out.push_back(s.name);
  return out;
}

std::vector<GiNaC::symbol> Symbols::of_kind(SymbolKind k) const {
  std::vector<GiNaC::symbol> out;
  for (const auto& s : table_)
    if (s.kind == k) out.push_back(s.sym);
  return out;
}

std::map<std::string, std::string> Symbols::latex_names() const {
  std::map<std::string, std::string> out;
  for (const auto& s : table_) out[s.name] = s.latex;
  return out;
}

}  // namespace rotorgen
