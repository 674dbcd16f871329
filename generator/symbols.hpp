// The generator's symbol table: every quantity the derivation uses, with its C++ name, LaTeX symbol,
// meaning, nondimensionalisation, ordering symbol and StationArgs default. rotorgen --interface prints the
// runtime's interface header and docs/symbols_table.md from it (interface.hpp).
//
// Nondimensionalisation (docs/symbols.md): lengths by R, time by 1/Omega (psi = Omega t), mass per length by
// the reference m0, forces by m0 Omega^2 R, moments and energies per length by m0 Omega^2 R^2, stiffnesses EI,
// GJ by m0 Omega^2 R^4, the axial force N by m0 Omega^2 R^2.
#pragma once

#include <ginac/ginac.h>

#include <string>
#include <vector>

namespace rotorgen {

/// What a symbol is, for the emitted argument struct and for rules.
enum class SymbolKind {
  field,     // local field value or spatial derivative: v, v_x, v_xx, w, ..., phi_x
  rate,      // first time derivative: v_t, v_xt, ...
  accel,     // second time derivative: v_tt, ...
  nonlocal,  // filled by cumulative quadrature in the runtime: u_F, uF_t, uF_tt, N
  input,     // station inputs that vary in time: theta, theta_x, theta_t, theta_tt, lambda, cos_psi, sin_psi
  property,  // section and rotor properties: m, EI_y, ..., lock, cd0, ...
  station,   // the spanwise coordinate x
};

struct SymbolInfo {
  GiNaC::symbol sym;
  std::string name;     // C++ / scheme name
  std::string latex;    // LaTeX form for equations.md
  std::string meaning;  // one line (docs/symbols_table.md, the comment of its StationArgs member)
  SymbolKind kind;
  std::string scale;     // nondimensionalisation: "by R", "rad", ... ("" = a pure number)
  std::string order_of;  // name of the orderable symbol whose epsilon order it carries ("" = order 0)
  double default_value;  // StationArgs member initialiser

  /// The meaning with its nondimensionalisation, "mass per unit length (by m0)": an emitted argument's comment.
  std::string described() const { return scale.empty() ? meaning : meaning + " (" + scale + ")"; }
};

/// The name of a kind as docs/symbols.md writes it ("field", "rate", ...).
const char* to_string(SymbolKind k);

/// The global, immutable symbol table. Symbols are created once, in a fixed order, so that GiNaC's serial
/// numbers (and with them its internal term order) are the same in every run.
class Symbols {
 public:
  static const Symbols& get();

  const std::vector<SymbolInfo>& all() const { return table_; }
  const SymbolInfo& info(const std::string& name) const;
  const GiNaC::symbol& operator()(const std::string& name) const { return info(name).sym; }
  bool has(const std::string& name) const;

  /// Names that an ordering scheme must give an order to.
  std::vector<std::string> orderable() const;
  /// Names of all argument symbols (anything a rule may mention besides orderable names).
  std::vector<std::string> argument_names() const;
  /// Symbols of one kind, in table order.
  std::vector<GiNaC::symbol> of_kind(SymbolKind k) const;
  /// LaTeX names keyed by symbol name (for the LaTeX printer).
  std::map<std::string, std::string> latex_names() const;

  const GiNaC::symbol eps{"eps"};  // bookkeeping parameter; never emitted

 private:
  Symbols();
  std::vector<SymbolInfo> table_;
  std::vector<std::string> orderable_;
};

}  // namespace rotorgen
