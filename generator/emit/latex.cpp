// LaTeX printer over the canonical graph of cpp_emitter.hpp, so equations.md and the generated C++ list
// terms in the same order.
#include "emit/latex.hpp"

#include <fmt/format.h>

#include <set>
#include <sstream>
#include <vector>

#include "emit/cpp_emitter.hpp"

namespace rotorgen::emit {

namespace {

using detail::Graph;
using detail::Node;
using detail::Tag;
using GiNaC::numeric;

std::string ginac_latex(const GiNaC::ex& e) {
  std::ostringstream os;
  e.print(GiNaC::print_latex(os));
  return os.str();
}

std::string plain(const GiNaC::ex& e) {
  std::ostringstream os;
  os << e;
  return os.str();
}

std::string escape(const std::string& s) {
  std::string r;
  for (char c : s) {
    if (c == '_' || c == '#' || c == '$' || c == '%' || c == '&') r += '\\';
    r += c;
  }
  return r;
}

class LatexPrinter {
 public:
  LatexPrinter(const Graph& g, const std::map<std::string, std::string>& names) : g_(g), names_(names) {}

  std::string expr(int n) {
    const Node& x = g_[n];
    switch (x.tag) {
      case Tag::Num: return number(x.num);
      case Tag::Const:
      case Tag::Other: return ginac_latex(x.obj);
      case Tag::Sym: {
        auto it = names_.find(x.text);
        return it != names_.end() ? it->second : escape(x.text);
      }
      case Tag::Pow: return power(x);
      case Tag::Mul: return product(numeric(1), x.kids);
      case Tag::Scaled: return product_of(x.num, x.kids[0]);
      case Tag::Add: return sum(x);
      case Tag::Func: return call(x, "");
    }
    return "";
  }

 private:
  static std::string number(const numeric& v) {
    if (!v.is_real()) return ginac_latex(v);
    if (v.is_integer()) return plain(v);
    if (v.is_rational()) {
      std::string s = "\\tfrac{" + plain(GiNaC::abs(v.numer())) + "}{" + plain(v.denom()) + "}";
      return v.is_negative() ? "-" + s : s;
    }
    return fmt::format("{:.17g}", v.to_double());
  }

  static bool negative_text(const std::string& s) { return !s.empty() && s[0] == '-'; }

  std::string factor(int n) {
    const Node& x = g_[n];
    switch (x.tag) {
      case Tag::Num:
      case Tag::Const:
      case Tag::Other: {
        std::string s = expr(n);
        bool wrap = negative_text(s) || (x.tag == Tag::Num && !x.num.is_real()) ||
                    (x.tag == Tag::Other);
        return wrap ? "\\left(" + s + "\\right)" : s;
      }
      case Tag::Sym:
      case Tag::Pow:
      case Tag::Func: return expr(n);
      default: return "\\left(" + expr(n) + "\\right)";
    }
  }

  std::string product(const numeric& c, const std::vector<int>& factors) {
    std::string s;
    for (std::size_t i = 0; i < factors.size(); ++i) s += (i ? "\\," : "") + factor(factors[i]);
    if (c == numeric(1)) return s;
    if (c == numeric(-1)) return "-" + s;
    std::string k = number(c);
    if (!c.is_real()) k = "\\left(" + k + "\\right)";
    return s.empty() ? k : k + "\\," + s;
  }

  std::string product_of(const numeric& c, int core) {
    if (g_[core].tag == Tag::Mul) return product(c, g_[core].kids);
    return product(c, {core});
  }

  std::string sum(const Node& x) {
    std::string s;
    bool first = true;
    for (int t : x.kids) {
      auto [c, core] = g_.split_coefficient(t);
      if (first) {
        s = product_of(c, core);
        first = false;
      } else if (c.is_real() && c.is_negative()) {
        s += " - " + product_of(-c, core);
      } else {
        s += " + " + product_of(c, core);
      }
    }
    if (!x.num.is_zero()) {
      if (x.num.is_real() && x.num.is_negative())
        s += " - " + number(-x.num);
      else
        s += " + " + number(x.num);
    }
    return s;
  }

  std::string exponent(int n) {
    const Node& e = g_[n];
    if (e.tag == Tag::Num && e.num.is_rational() && !e.num.is_integer())
      return plain(e.num.numer()) + "/" + plain(e.num.denom());
    return expr(n);
  }

  std::string power(const Node& x) {
    const Node& b = g_[x.kids[0]];
    const Node& e = g_[x.kids[1]];
    if (e.tag == Tag::Num && e.num == numeric(1, 2)) return "\\sqrt{" + expr(x.kids[0]) + "}";
    static const std::set<std::string> kOperators = {"sin", "cos", "tan", "log"};
    if (b.tag == Tag::Func && kOperators.count(b.text) && e.tag == Tag::Num && e.num.is_pos_integer())
      return call(b, "^{" + plain(e.num) + "}");
    std::string base = expr(x.kids[0]);
    bool bare = b.tag == Tag::Sym || b.tag == Tag::Const || (b.tag == Tag::Func && b.text == "abs") ||
                (b.tag == Tag::Num && b.num.is_integer() && !b.num.is_negative());
    if (!bare) base = "\\left(" + base + "\\right)";
    return base + "^{" + exponent(x.kids[1]) + "}";
  }

  std::string call(const Node& x, const std::string& power) {
    std::string args;
    for (std::size_t i = 0; i < x.kids.size(); ++i) args += (i ? ", " : "") + expr(x.kids[i]);
    if (x.text == "abs") return "\\left|" + args + "\\right|" + power;
    if (x.text == "sqrt") return "\\sqrt{" + args + "}" + power;
    static const std::map<std::string, std::string> kNames = {
        {"sin", "\\sin"}, {"cos", "\\cos"}, {"tan", "\\tan"}, {"exp", "\\exp"}, {"log", "\\ln"}};
    auto it = kNames.find(x.text);
    std::string f = it != kNames.end() ? it->second : "\\operatorname{" + escape(x.text) + "}";
    return f + power + "(" + args + ")";
  }

  const Graph& g_;
  const std::map<std::string, std::string>& names_;
};

}  // namespace

std::string latex(const GiNaC::ex& e, const std::map<std::string, std::string>& symbol_latex) {
  Graph g;
  int root = g.add(e);
  g.finalize();
  LatexPrinter p(g, symbol_latex);
  return p.expr(root);
}

}  // namespace rotorgen::emit
