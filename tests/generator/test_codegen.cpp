// codegen.*: the committed generated/ folders are exactly what the generator prints, and the compiled
// densities and tangents equal GiNaC's values of the derived expressions and finite differences.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "consistency.hpp"
#include "derive.hpp"
#include "rotor/scheme_registry.hpp"
#include "scheme.hpp"
#include "series.hpp"
#include "symbols.hpp"
#include "writer.hpp"

namespace fs = std::filesystem;
using namespace rotorgen;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Scheme load_named(const std::string& name) {
  const Symbols& S = Symbols::get();
  return load_scheme(std::string(ROTOR_SOURCE_DIR) + "/models/orderings/" + name + ".yaml", S.orderable(),
                     S.argument_names());
}

std::vector<std::string> shipped_schemes() {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(fs::path(ROTOR_SOURCE_DIR) / "models" / "orderings"))
    if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

// A random station: fields and rates small, pitch up to 0.5 rad, properties in their physical ranges.
rotor::gen::StationArgs random_station(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), p(0.2, 1.0);
  rotor::gen::StationArgs a;
  a.x = 0.2 + 0.8 * p(rng);
  a.v = 0.1 * u(rng); a.v_x = 0.1 * u(rng); a.v_xx = 0.3 * u(rng);
  a.w = 0.1 * u(rng); a.w_x = 0.1 * u(rng); a.w_xx = 0.3 * u(rng);
  a.phi = 0.1 * u(rng); a.phi_x = 0.2 * u(rng);
  a.v_t = 0.1 * u(rng); a.v_xt = 0.1 * u(rng); a.v_xxt = 0.3 * u(rng); a.w_t = 0.1 * u(rng);
  a.w_xt = 0.1 * u(rng); a.w_xxt = 0.3 * u(rng); a.phi_t = 0.1 * u(rng); a.phi_xt = 0.2 * u(rng);
  a.v_tt = 0.1 * u(rng); a.v_xtt = 0.1 * u(rng); a.v_xxtt = 0.3 * u(rng); a.w_tt = 0.1 * u(rng);
  a.w_xtt = 0.1 * u(rng); a.w_xxtt = 0.3 * u(rng); a.phi_tt = 0.1 * u(rng); a.phi_xtt = 0.2 * u(rng);
  a.u_F = 0.01 * u(rng); a.uF_t = 0.01 * u(rng); a.uF_tt = 0.01 * u(rng); a.N = 0.5 * p(rng);
  a.theta = 0.5 * u(rng); a.theta_x = 0.2 * u(rng); a.theta_t = 0.1 * u(rng); a.theta_tt = 0.1 * u(rng);
  a.lambda = 0.05 * p(rng);
  const double psi = 6.283185307179586 * p(rng);
  a.cos_psi = std::cos(psi); a.sin_psi = std::sin(psi);
  a.rev = 1.0;
  a.m = p(rng); a.e_g = 0.03 * u(rng); a.k_m1 = 0.01 * p(rng); a.k_m2 = 0.03 * p(rng);
  a.EI_y = 0.01 * p(rng); a.EI_z = 0.05 * p(rng); a.EI_yz = 0.005 * u(rng); a.GJ = 0.005 * p(rng);
  a.e_A = 0.02 * u(rng); a.k_A = 0.03 * p(rng); a.precone = 0.05 * u(rng); a.lock = 5.0 * p(rng);
  a.lift_slope = 5.7; a.cd0 = 0.01; a.chord = 0.08 * p(rng); a.x_A = 0.02 * u(rng); a.mu = 0.4 * p(rng);
  return a;
}

GiNaC::exmap subs_map(const rotor::gen::StationArgs& a) {
  const Symbols& S = Symbols::get();
  GiNaC::exmap m;
  for (const auto& [name, member] : rotor::gen::kStationFields) m[S(name)] = GiNaC::numeric(a.*member);
  return m;
}

double eval(const GiNaC::ex& e, const GiNaC::exmap& m) {
  const GiNaC::ex v = GiNaC::evalf(e.subs(m));
  return GiNaC::ex_to<GiNaC::numeric>(v).to_double();
}

struct BlockRef {
  const rotor::gen::DensityBlock* block;
  const std::vector<Density>* rows;
};

// An expression as the list of its expanded terms (one term if it is not a sum).
using Terms = std::vector<GiNaC::ex>;
Terms expanded_terms(const GiNaC::ex& e) {
  const GiNaC::ex x = GiNaC::expand(e);
  Terms t;
  if (GiNaC::is_a<GiNaC::add>(x)) {
    for (std::size_t i = 0; i < x.nops(); ++i) t.push_back(x.op(i));
  } else {
    t.push_back(x);
  }
  return t;
}

// Value of a sum of terms at a point (GiNaC evalf), with the sum of the absolute values of its terms (for a
// relative tolerance that is meaningful where terms cancel).
struct Reference {
  double value = 0, scale = 0;
};
Reference evaluate(const Terms& terms, const GiNaC::exmap& m) {
  Reference r;
  for (const GiNaC::ex& t : terms) {
    const double v = eval(t, m);
    r.value += v;
    r.scale += std::abs(v);
  }
  return r;
}

}  // namespace

TEST(codegen, station_fields_match_symbol_table) {
  const auto& table = Symbols::get().all();
  ASSERT_EQ(table.size(), rotor::gen::kStationFields.size());
  for (std::size_t i = 0; i < table.size(); ++i) EXPECT_EQ(table[i].name, rotor::gen::kStationFields[i].first);
}

TEST(codegen, up_to_date) {
  const auto names = shipped_schemes();
  ASSERT_FALSE(names.empty());
  for (const auto& name : names) {
    const Scheme s = load_named(name);
    const Derivation d = derive(s);
    const GeneratedFiles files = generate_files(s, d, check_consistency(d));
    const fs::path dir = fs::path(ROTOR_SOURCE_DIR) / "generated" / name;
    for (const auto& [file, text] : files.files) {
      EXPECT_EQ(slurp(dir / file), text)
          << "generated/" << name << "/" << file << " is stale. Fix: build/generator/rotorgen --scheme models/orderings/"
          << name << ".yaml --out generated/" << name << "   (or: cmake --build build --target regenerate)";
    }
    std::size_t on_disk = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++on_disk;
    EXPECT_EQ(on_disk, files.files.size()) << "generated/" << name << " holds files the generator does not print";
  }
}

TEST(codegen, deterministic) {
  const Scheme s = load_named("hodges_dowell");
  const Derivation d1 = derive(s), d2 = derive(s);
  EXPECT_EQ(generate_files(s, d1, check_consistency(d1)).files, generate_files(s, d2, check_consistency(d2)).files);
}

// The symbolic side of codegen.numeric is prepared once per scheme (the expanded terms of every value and of
// every tangent), so that the three random stations only evaluate terms: the reference value is the sum of the
// terms and the tolerance scale the sum of their absolute values, both from the same GiNaC evaluation.
TEST(codegen, numeric) {
  const Symbols& S = Symbols::get();
  std::mt19937_64 rng(20261213);
  const auto names = shipped_schemes();
  const auto& groups = tangent_group_names();
  for (const auto& name : names) {
    const rotor::gen::SchemeEquations* eq = rotor::gen::find_scheme(name.c_str());
    ASSERT_NE(eq, nullptr) << "scheme " << name << " is not compiled in (reconfigure cmake)";
    const Scheme s = load_named(name);
    const Derivation d = derive(s);
    const std::vector<Density> axial{d.axial};
    const BlockRef blocks[4] = {
        {&eq->residual, &d.residual}, {&eq->axial, &axial}, {&eq->foreshortening, &d.foreshortening}, {&eq->hub, &d.hub}};
    // terms[b][r]: the value of row r of block b; dterms[b][g][c][r]: its derivative by column c of group g.
    std::vector<std::vector<Terms>> terms(4);
    std::vector<std::vector<std::vector<std::vector<Terms>>>> dterms(4);
    for (std::size_t b = 0; b < 4; ++b) {
      const std::size_t rows = blocks[b].rows->size();
      ASSERT_EQ(rows, blocks[b].block->rows);
      for (std::size_t r = 0; r < rows; ++r) terms[b].push_back(expanded_terms((*blocks[b].rows)[r].value));
      dterms[b].resize(5);
      for (std::size_t g = 0; g < 5; ++g) {
        for (const std::string& col : tangent_group(groups[g])) {
          std::vector<Terms> per_row;
          for (std::size_t r = 0; r < rows; ++r)
            per_row.push_back(expanded_terms(trig_normal((*blocks[b].rows)[r].value.diff(S(col)))));
          dterms[b][g].push_back(std::move(per_row));
        }
      }
    }
    for (int point = 0; point < 3; ++point) {
      const rotor::gen::StationArgs a = random_station(rng);
      const GiNaC::exmap m = subs_map(a);
      for (std::size_t b = 0; b < 4; ++b) {
        const BlockRef& blk = blocks[b];
        const std::size_t rows = blk.rows->size();
        std::vector<double> out(rows);
        blk.block->value(a, out.data());
        std::vector<Reference> value_ref(rows);
        for (std::size_t r = 0; r < rows; ++r) {
          value_ref[r] = evaluate(terms[b][r], m);
          EXPECT_NEAR(out[r], value_ref[r].value, 1e-12 * std::max(value_ref[r].scale, 1e-300))
              << name << " " << (*blk.rows)[r].name << " at point " << point;
        }
        // Tangents: against GiNaC's derivative, and against central differences of the compiled values.
        const rotor::gen::DensityFn fns[5] = {blk.block->mass, blk.block->damping, blk.block->stiffness,
                                              blk.block->nonlocal, blk.block->inputs};
        for (std::size_t g = 0; g < 5; ++g) {
          const auto& cols = tangent_group(groups[g]);
          std::vector<double> t(rows * cols.size());
          fns[g](a, t.data());
          for (std::size_t c = 0; c < cols.size(); ++c) {
            double rotor::gen::StationArgs::*member = nullptr;
            for (const auto& [fname, mem] : rotor::gen::kStationFields)
              if (cols[c] == fname) member = mem;
            ASSERT_NE(member, nullptr);
            const double h = 1e-6 * std::max(1.0, std::abs(a.*member));
            rotor::gen::StationArgs ap = a, am = a;
            ap.*member += h;
            am.*member -= h;
            std::vector<double> fp(rows), fm(rows);
            blk.block->value(ap, fp.data());
            blk.block->value(am, fm.data());
            for (std::size_t r = 0; r < rows; ++r) {
              const Reference ref = evaluate(dterms[b][g][c][r], m);
              const double got = t[r * cols.size() + c];
              EXPECT_NEAR(got, ref.value, 1e-12 * std::max(ref.scale, 1e-300))
                  << name << " d" << (*blk.rows)[r].name << "/d" << cols[c];
              const double fd = (fp[r] - fm[r]) / (2 * h);
              const double scale = value_ref[r].scale + std::abs(ref.value);
              EXPECT_NEAR(got, fd, 1e-7 * std::max(scale, 1e-12))
                  << name << " finite difference of " << (*blk.rows)[r].name << " by " << cols[c];
            }
          }
        }
      }
    }
  }
}
