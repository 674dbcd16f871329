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
  const char* scale;
  const char* order_of;
  double default_value;
};

// Table order is the order of the emitted argument struct (rotor::gen::StationArgs, emitted by interface.cpp) and
// of GiNaC's symbol serials. The "order_of" column names the orderable symbol whose epsilon power the argument
// carries. This table is the one source of the interface header runtime/include/rotor/generated_interface.hpp
// and of docs/symbols_table.md (both printed by `rotorgen --interface`).
//
// Defaults (the StationArgs member initialisers): 0, except the values that keep an unset StationArgs physical:
// unit mass, azimuth 0 (cos_psi = 1), no reversed flow (rev = 1), and lift_slope = 5.7 per rad, a typical
// lift-curve slope below 2 pi (it appears only as 1/a, so 0 would divide by zero).
const Row kRows[] = {
    {"x", "x", "spanwise station, measured from the rotation axis",
     SymbolKind::station, "by R", "", 0},
    // fields: local values and spatial derivatives of the deflections (stiffness columns)
    {"v", "v", "lead-lag (inplane) deflection of the elastic axis, positive toward the leading edge",
     SymbolKind::field, "by R", "v", 0},
    {"v_x", "v'", "lag slope dv/dx",
     SymbolKind::field, "", "v", 0},
    {"v_xx", "v''", "lag curvature d²v/dx²",
     SymbolKind::field, "by 1/R", "v", 0},
    {"w", "w", "flap (out-of-plane) deflection of the elastic axis, positive up",
     SymbolKind::field, "by R", "w", 0},
    {"w_x", "w'", "flap slope dw/dx",
     SymbolKind::field, "", "w", 0},
    {"w_xx", "w''", "flap curvature d²w/dx²",
     SymbolKind::field, "by 1/R", "w", 0},
    {"phi", "\\phi", "elastic twist: rotation of the section about the deformed axis, nose up",
     SymbolKind::field, "rad", "phi", 0},
    {"phi_x", "\\phi'", "twist rate dφ/dx",
     SymbolKind::field, "rad per R", "phi", 0},
    // rates: first psi-derivatives (damping columns)
    {"v_t", "\\dot v", "dv/dψ",
     SymbolKind::rate, "by ΩR", "v", 0},
    {"v_xt", "\\dot v'", "d²v/dx dψ",
     SymbolKind::rate, "by Ω", "v", 0},
    {"v_xxt", "\\dot v''", "d³v/dx² dψ (only in the foreshortening rates)",
     SymbolKind::rate, "by Ω/R", "v", 0},
    {"w_t", "\\dot w", "dw/dψ",
     SymbolKind::rate, "by ΩR", "w", 0},
    {"w_xt", "\\dot w'", "d²w/dx dψ",
     SymbolKind::rate, "by Ω", "w", 0},
    {"w_xxt", "\\dot w''", "d³w/dx² dψ (only in the foreshortening rates)",
     SymbolKind::rate, "by Ω/R", "w", 0},
    {"phi_t", "\\dot\\phi", "dφ/dψ",
     SymbolKind::rate, "rad per unit ψ", "phi", 0},
    {"phi_xt", "\\dot\\phi'", "d²φ/dx dψ (only in the foreshortening rates)",
     SymbolKind::rate, "rad per R per unit ψ", "phi", 0},
    // accelerations: second psi-derivatives (mass columns)
    {"v_tt", "\\ddot v", "d²v/dψ²",
     SymbolKind::accel, "by Ω²R", "v", 0},
    {"v_xtt", "\\ddot v'", "d³v/dx dψ²",
     SymbolKind::accel, "by Ω²", "v", 0},
    {"v_xxtt", "\\ddot v''", "d⁴v/dx² dψ² (only in the foreshortening rates)",
     SymbolKind::accel, "by Ω²/R", "v", 0},
    {"w_tt", "\\ddot w", "d²w/dψ²",
     SymbolKind::accel, "by Ω²R", "w", 0},
    {"w_xtt", "\\ddot w'", "d³w/dx dψ²",
     SymbolKind::accel, "by Ω²", "w", 0},
    {"w_xxtt", "\\ddot w''", "d⁴w/dx² dψ² (only in the foreshortening rates)",
     SymbolKind::accel, "by Ω²/R", "w", 0},
    {"phi_tt", "\\ddot\\phi", "d²φ/dψ²",
     SymbolKind::accel, "rad per unit ψ²", "phi", 0},
    {"phi_xtt", "\\ddot\\phi'", "d³φ/dx dψ² (only in the foreshortening rates)",
     SymbolKind::accel, "rad per R per unit ψ²", "phi", 0},
    // nonlocal arguments, filled by the runtime by cumulative quadrature
    {"u_F", "u_F", "axial foreshortening $\\int_e^x G\\,d\\xi$, $G = \\tfrac12(v'^2+w'^2)$ + tension-torsion + tension-offset terms (derivation.md D.2a): the elastic axis moves inboard by $u_F$",
     SymbolKind::nonlocal, "by R", "u_F", 0},
    {"uF_t", "\\dot u_F", "du_F/dψ",
     SymbolKind::nonlocal, "by ΩR", "u_F", 0},
    {"uF_tt", "\\ddot u_F", "d²u_F/dψ²",
     SymbolKind::nonlocal, "by Ω²R", "u_F", 0},
    {"N", "N", "axial force $\\int_x^1 p_u\\,d\\xi$ (tension positive)",
     SymbolKind::nonlocal, "by m0 Ω² R²", "N", 0},
    // station inputs
    {"theta", "\\theta", "geometric pitch of the undeformed section: collective, cyclic, pretwist and root pitch together",
     SymbolKind::input, "rad", "theta", 0},
    {"theta_x", "\\theta'", "pretwist rate dθ/dx",
     SymbolKind::input, "rad per R", "twist", 0},
    {"theta_t", "\\dot\\theta", "pitch rate dθ/dψ",
     SymbolKind::input, "rad per unit ψ", "theta", 0},
    {"theta_tt", "\\ddot\\theta", "pitch acceleration d²θ/dψ²",
     SymbolKind::input, "rad per unit ψ²", "theta", 0},
    {"lambda", "\\lambda", "local inflow ratio: free stream plus induced, positive down through the disk",
     SymbolKind::input, "by ΩR", "lambda", 0},
    {"cos_psi", "\\cos\\psi", "cosine of the blade azimuth",
     SymbolKind::input, "", "", 1},
    {"sin_psi", "\\sin\\psi", "sine of the blade azimuth",
     SymbolKind::input, "", "", 0},
    {"rev", "s_r", "sign of U_T: −1 in reversed flow, 1 when reversed flow is neglected",
     SymbolKind::input, "", "", 1},
    // section and rotor properties
    {"m", "m", "mass per unit length",
     SymbolKind::property, "by m0", "mass", 1},
    {"e_g", "e_g", "center-of-mass offset ahead of the elastic axis (along the chord)",
     SymbolKind::property, "by R", "e_g", 0},
    {"k_m1", "k_{m1}", "mass radius of gyration about the chord line (flapwise): $\\int\\rho\\zeta^2\\,dA = m k_{m1}^2$",
     SymbolKind::property, "by R", "k_m1", 0},
    {"k_m2", "k_{m2}", "mass radius of gyration about the normal to the chord (chordwise): $\\int\\rho\\eta^2\\,dA = m k_{m2}^2$",
     SymbolKind::property, "by R", "k_m2", 0},
    {"EI_y", "EI_y", "flapwise bending stiffness (about the chord line)",
     SymbolKind::property, "by m0 Ω² R⁴", "EI_y", 0},
    {"EI_z", "EI_z", "chordwise (lag) bending stiffness",
     SymbolKind::property, "by m0 Ω² R⁴", "EI_z", 0},
    {"EI_yz", "EI_{yz}", "bending cross stiffness in the section frame (elastic coupling)",
     SymbolKind::property, "by m0 Ω² R⁴", "EI_yz", 0},
    {"GJ", "GJ", "torsional stiffness",
     SymbolKind::property, "by m0 Ω² R⁴", "GJ", 0},
    {"e_A", "e_A", "tension-center offset ahead of the elastic axis",
     SymbolKind::property, "by R", "e_A", 0},
    {"k_A", "k_A", "polar radius of gyration of the tension-carrying area about the tension center",
     SymbolKind::property, "by R", "k_A", 0},
    {"precone", "\\beta_{pc}", "precone angle",
     SymbolKind::property, "rad", "precone", 0},
    {"lock", "\\gamma", "Lock number $3\\rho a c R/m_0$ (reference blade)",
     SymbolKind::property, "", "lock", 0},
    {"lift_slope", "a", "lift-curve slope",
     SymbolKind::property, "per rad", "", 5.7},
    {"cd0", "C_{d0}", "profile drag coefficient",
     SymbolKind::property, "", "cd0", 0},
    {"chord", "c", "chord",
     SymbolKind::property, "by R", "chord", 0},
    {"x_A", "x_A", "aerodynamic-center offset ahead of the elastic axis",
     SymbolKind::property, "by R", "x_A", 0},
    {"mu", "\\mu", "advance ratio: the inplane free stream",
     SymbolKind::property, "by ΩR", "mu", 0},
};

const char* const kOrderable[] = {"v",     "w",    "phi",  "u_F", "N",     "theta",   "twist", "lambda",
                                  "mass",  "e_g",  "k_m1", "k_m2", "EI_y", "EI_z",    "EI_yz", "GJ",
                                  "e_A",   "k_A",  "precone", "lock", "cd0", "chord", "x_A",   "mu"};
}  // namespace

const char* to_string(SymbolKind k) {
  switch (k) {
    case SymbolKind::field: return "field";
    case SymbolKind::rate: return "rate";
    case SymbolKind::accel: return "accel";
    case SymbolKind::nonlocal: return "nonlocal";
    case SymbolKind::input: return "input";
    case SymbolKind::property: return "property";
    case SymbolKind::station: return "station";
  }
  return "?";
}

const Symbols& Symbols::get() {
  static const Symbols instance;
  return instance;
}

Symbols::Symbols() {
  for (const Row& r : kRows) {
    table_.push_back(
        SymbolInfo{GiNaC::symbol(r.name), r.name, r.latex, r.meaning, r.kind, r.scale, r.order_of, r.default_value});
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
