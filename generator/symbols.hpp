// The generator's symbol table: every quantity the derivation uses, with its C++ name, LaTeX symbol,
// meaning and the ordering symbol that fixes its order of magnitude. docs/symbols.md is the same table.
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
  std::string meaning;  // one line, with its nondimensionalisation
  SymbolKind kind;
  std::string order_of;  // name of the orderable symbol whose epsilon order it carries ("" = order 0)
};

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
