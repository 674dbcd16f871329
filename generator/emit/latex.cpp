// LaTeX printer over the canonical graph of cpp_emitter.hpp, so equations.md and the generated C++ list
// terms in the same order.
#include "emit/latex.hpp"

#include <fmt/format.h>

#include <cctype>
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

// Split LaTeX at its top-level binary " + " / " - " (outside braces, brackets, parentheses and
// \left...\right pairs; the printer writes binary signs with a space on each side).
std::vector<std::string> latex_terms(const std::string& s) {
  std::vector<std::string> terms;
  int depth = 0;
  std::size_t start = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (c == '\\' && s.compare(i, 5, "\\left") == 0) {
      ++depth;
      i += 4;
      if (i + 1 < s.size()) ++i;  // the delimiter itself, e.g. '(' or '|'
      continue;
    }
    if (c == '\\' && s.compare(i, 6, "\\right") == 0) {
      --depth;
      i += 5;
      if (i + 1 < s.size()) ++i;
      continue;
    }
    if (c == '\\' && i + 1 < s.size()) {  // \{ \} \, \\ and friends are not grouping
      ++i;
      continue;
    }
    if (c == '{' || c == '(' || c == '[') ++depth;
    if (c == '}' || c == ')' || c == ']') --depth;
    if (depth == 0 && c == ' ' && i + 2 < s.size() && (s[i + 1] == '+' || s[i + 1] == '-') && s[i + 2] == ' ') {
      terms.push_back(s.substr(start, i - start));
      start = i + 1;
      i += 2;
    }
  }
  terms.push_back(s.substr(start));
  return terms;
}

// Does the \left( at `open` close with the \right) that ends `t`?
bool closes_at_end(const std::string& t, std::size_t open) {
  if (t.size() < open + 13 || t.compare(t.size() - 7, 7, "\\right)") != 0) return false;
  int depth = 0;
  for (std::size_t i = open; i < t.size(); ++i) {
    if (t.compare(i, 5, "\\left") == 0) ++depth;
    if (t.compare(i, 6, "\\right") == 0 && --depth == 0) return i == t.size() - 7;
  }
  return false;
}

// Pack `terms` greedily into lines of at most kMarkdownColumns starting with `lead`. A term longer than that
// of the form PREFIX\left(INNER\right)SUFFIX continues over several lines: \left...\right cannot span the
// lines of an aligned environment, so its parentheses become \bigl( ... \bigr) around the packed terms of
// INNER (one level deep; a longer term is indivisible).
void pack(const std::vector<std::string>& terms, const std::string& lead, std::vector<std::string>& lines,
          bool nested) {
  bool fresh = true;
  for (const std::string& t : terms) {
    if (!fresh && lines.back().size() + 1 + t.size() <= kMarkdownColumns) {
      lines.back() += " " + t;
      continue;
    }
    fresh = false;
    const std::size_t open = t.find("\\left(");
    if (t.size() + lead.size() > kMarkdownColumns && !nested && open != std::string::npos &&
        closes_at_end(t, open)) {
      const std::vector<std::string> inner = latex_terms(t.substr(open + 6, t.size() - open - 13));
      if (inner.size() > 1 && latex_terms(t.substr(0, open)).size() == 1) {
        lines.push_back(lead + t.substr(0, open) + "\\bigl(");
        pack(inner, "&\\quad ", lines, true);
        lines.back() += "\\bigr)";
        fresh = true;  // the next term starts a line of its own
        continue;
      }
    }
    lines.push_back(lead + t);
  }
}

}  // namespace

std::string display_body(const std::string& s) {
  if (s.size() <= kMarkdownColumns) return s;
  const std::vector<std::string> terms = latex_terms(s);
  if (terms.size() == 1 && s.find("\\left(") == std::string::npos) return s;  // indivisible
  std::vector<std::string> lines;
  pack(terms, "&", lines, false);
  std::string b = "\\begin{aligned}\n";
  for (std::size_t i = 0; i < lines.size(); ++i) b += lines[i] + (i + 1 < lines.size() ? " \\\\\n" : "\n");
  return b + "\\end{aligned}";
}

std::string display_equation(const std::string& s, const std::string& lhs) {
  return "$$\n" + display_body(lhs + s) + "\n$$\n";
}

std::string latex_table(const std::string& key_header, const std::string& value_header,
                        const std::vector<std::pair<std::string, std::string>>& rows) {
  constexpr std::size_t kRowLimit = 200;
  // fmt::format rather than "literal" + std::string: gcc 12 warns falsely (-Wrestrict) on the latter here.
  std::string table = fmt::format("| {} | {} |\n|---|---|\n", key_header, value_header);
  std::string below;
  for (const auto& [key, value] : rows) {
    const std::string row = fmt::format("| ${}$ | ${}$ |\n", key, value);
    if (row.size() <= kRowLimit + 1) {
      table += row;
    } else {
      table += fmt::format("| ${}$ | below |\n", key);
      below += fmt::format("\n{}", display_equation(value, key + ":\\quad "));
    }
  }
  return table + below;
}

std::string wrap_prose(const std::string& md) {
  std::string out;
  std::istringstream in(md);
  bool display = false;
  for (std::string line; std::getline(in, line);) {
    const bool fence = line.rfind("$$", 0) == 0;
    if (display || fence || line.size() <= kMarkdownColumns || line[0] == '|' || line[0] == '#' ||
        line.rfind("<!--", 0) == 0) {
      if (fence && line == "$$") display = !display;
      out += line + "\n";
      continue;
    }
    // Break at the last space outside $...$ (or $$...$$) and `...` within the limit, else at the first one
    // after it; never where the continuation would start a list item.
    auto starts_item = [](const std::string& t) {
      if (t.rfind("- ", 0) == 0 || t.rfind("+ ", 0) == 0 || t.rfind("* ", 0) == 0) return true;
      std::size_t k = 0;
      while (k < t.size() && std::isdigit(static_cast<unsigned char>(t[k]))) ++k;
      return k > 0 && k + 1 < t.size() && (t[k] == '.' || t[k] == ')') && t[k + 1] == ' ';
    };
    std::string rest = line;
    while (rest.size() > kMarkdownColumns) {
      bool math = false, code = false;
      std::size_t cut = std::string::npos;
      for (std::size_t i = 0; i < rest.size(); ++i) {
        const char c = rest[i];
        if (c == '$' && !code) {
          math = !math;
          if (i + 1 < rest.size() && rest[i + 1] == '$') ++i;
        }
        if (c == '`' && !math) code = !code;
        if (c != ' ' || math || code || i == 0 || starts_item(rest.substr(i + 1))) continue;
        if (i <= kMarkdownColumns || cut == std::string::npos) cut = i;
        if (i > kMarkdownColumns) break;
      }
      if (cut == std::string::npos) break;
      out += rest.substr(0, cut) + "\n";
      rest = rest.substr(cut + 1);
    }
    out += rest + "\n";
  }
  return out;
}

std::string latex(const GiNaC::ex& e, const std::map<std::string, std::string>& symbol_latex) {
  Graph g;
  int root = g.add(e);
  g.finalize();
  LatexPrinter p(g, symbol_latex);
  return p.expr(root);
}

}  // namespace rotorgen::emit
