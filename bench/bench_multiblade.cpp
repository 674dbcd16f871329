// Multiblade benchmark (docs/multiblade.md §6): one stability point of the seed-001 soft-inplane rotor (3 blades, 2
// modes per field, propulsive trim at mu = 0.3) in the fixed frame with Pitt-Peters inflow (39 states, period
// 2 pi/3), against the single-blade point (12 states, period 2 pi). Each point is blade + trim + stability, as
// `rotor floquet` runs it; the *_stability benchmarks time the stability phase alone about a fixed trim.
// Target: the multiblade point under 4x the single-blade point. The BM_rigid_* benchmarks (issue 16 item 3) time the
// generated multiblade equations against the numeric Coleman path on the rigid blade.
#include <benchmark/benchmark.h>

#include <string>

#include "rotor/blade/blade.hpp"
#include "rotor/analysis/forward.hpp"
#include "rotor/model/model.hpp"
#include "rotor/rotor/multiblade.hpp"

namespace {

const std::string kModel = std::string(ROTOR_SOURCE_DIR) + "/models/blades/seed001_soft_inplane.yaml";
const std::vector<std::string> kMultiblade = {"analysis.frame=multiblade", "aero.inflow=pitt_peters"};

double single_point() {
  rotor::BladeSystem blade(rotor::load_model(kModel));
  const rotor::ForwardSolution s = rotor::solve_forward(blade);
  return rotor::forward_floquet(blade, s).modes.front().exponent.real();
}

double multiblade_point(rotor::FloquetMethod method) {
  rotor::BladeSystem blade(rotor::load_model(kModel, kMultiblade));
  const rotor::ForwardSolution s = rotor::solve_forward(blade);
  const rotor::MultibladeSystem sys(blade, s);
  return rotor::multiblade_stability(sys, rotor::layout_of(blade), method).modes.front().exponent.real();
}

void BM_single_blade_point(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(single_point());
}
BENCHMARK(BM_single_blade_point)->Unit(benchmark::kMillisecond);

void BM_multiblade_point_39_states(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(multiblade_point(rotor::FloquetMethod::floquet));
}
BENCHMARK(BM_multiblade_point_39_states)->Unit(benchmark::kMillisecond);

void BM_multiblade_point_constant_coefficient(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(multiblade_point(rotor::FloquetMethod::constant_coefficient));
}
BENCHMARK(BM_multiblade_point_constant_coefficient)->Unit(benchmark::kMillisecond);

void BM_single_blade_stability(benchmark::State& state) {
  rotor::BladeSystem blade(rotor::load_model(kModel));
  const rotor::ForwardSolution s = rotor::solve_forward(blade);
  for (auto _ : state) benchmark::DoNotOptimize(rotor::forward_floquet(blade, s).modes.size());
}
BENCHMARK(BM_single_blade_stability)->Unit(benchmark::kMillisecond);

// Sampling the tangents, hub-load tangents and inflow derivatives about the orbit, then Floquet over 2 pi/3.
void BM_multiblade_stability_39_states(benchmark::State& state) {
  rotor::BladeSystem blade(rotor::load_model(kModel, kMultiblade));
  const rotor::ForwardSolution s = rotor::solve_forward(blade);
  for (auto _ : state) {
    const rotor::MultibladeSystem sys(blade, s);
    benchmark::DoNotOptimize(
        rotor::multiblade_stability(sys, rotor::layout_of(blade), rotor::FloquetMethod::floquet).modes.size());
  }
}
BENCHMARK(BM_multiblade_stability_39_states)->Unit(benchmark::kMillisecond);

// The Floquet integration alone (the sampled system given).
void BM_multiblade_floquet_only_39_states(benchmark::State& state) {
  rotor::BladeSystem blade(rotor::load_model(kModel, kMultiblade));
  const rotor::ForwardSolution s = rotor::solve_forward(blade);
  const rotor::MultibladeSystem sys(blade, s);
  for (auto _ : state)
    benchmark::DoNotOptimize(
        rotor::multiblade_stability(sys, rotor::layout_of(blade), rotor::FloquetMethod::floquet).modes.size());
}
BENCHMARK(BM_multiblade_floquet_only_39_states)->Unit(benchmark::kMillisecond);

// Issue 16 item 3: the generated fixed-frame M, C, K (generated/<scheme>/multiblade_equations.*) against the numeric
// Coleman transformation, on the rigid flap-lag-torsion blade they cover (b = 3, mu = 0.3, fixed controls, one
// harmonic of the response: the two paths agree to 1e-14 there, multiblade.generated_equals_numeric_*). Arg: the
// scheme (0 linear, 1 hodges_dowell, 2 reddy_warmbrodt); the path by analysis.multiblade_equations.
const char* const kRigidSchemes[] = {"linear", "hodges_dowell", "reddy_warmbrodt"};

std::string rigid_text(const char* scheme) {
  return std::string("rotor: {blades: 3, lock_number: 6.0, solidity: 0.08, lift_slope: 5.9, profile_drag: 0.01, "
                     "precone: 0.03}\n"
                     "blade: {structure: rigid, hinge_offset: 0.05, flap_frequency: 1.12, lag_frequency: 0.7, "
                     "torsion: 4.0, coupling: 0.0, mass_radius_of_gyration: 0.025, inertia_ratio: 0.3, "
                     "cg_offset: 0.004, aerodynamic_center_offset: 0.003, chord: 0.07, twist: 0.0}\n"
                     "flight: {collective: 0.15, advance_ratio: 0.3, shaft_angle: 0.05}\n"
                     "aero: {inflow: uniform}\n"
                     "analysis: {scheme: ") +
         scheme + ", harmonics: 1, frame: multiblade}\n";
}

struct RigidPoint {
  rotor::BladeSystem blade;
  rotor::ForwardSolution s;
  RigidPoint(const char* scheme, const char* path)
      : blade(rotor::parse_model(rigid_text(scheme), "rigid.yaml", {std::string("analysis.multiblade_equations=") + path})),
        s(rotor::solve_forward(blade)) {}
};

// The fixed-frame system alone: the generated functions evaluated once, or the 64 samples of the blade tangents.
void rigid_system(benchmark::State& state, const char* path) {
  const RigidPoint p(kRigidSchemes[state.range(0)], path);
  for (auto _ : state) {
    const rotor::MultibladeSystem sys(p.blade, p.s);
    Eigen::MatrixXd M, C, K;
    sys.second_order(0.3, M, C, K);
    benchmark::DoNotOptimize(K(0, 0));
  }
  state.SetLabel(kRigidSchemes[state.range(0)]);
}
void BM_rigid_system_generated(benchmark::State& state) { rigid_system(state, "generated"); }
void BM_rigid_system_numeric(benchmark::State& state) { rigid_system(state, "numeric"); }
BENCHMARK(BM_rigid_system_generated)->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_rigid_system_numeric)->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);

// The stability phase as `rotor floquet` runs it: the system, then Floquet over 2 pi/3 (86 steps, with the
// refinement check) or the constant-coefficient eigenvalues.
void rigid_stability(benchmark::State& state, const char* path, rotor::FloquetMethod method) {
  const RigidPoint p(kRigidSchemes[state.range(0)], path);
  for (auto _ : state) {
    const rotor::MultibladeSystem sys(p.blade, p.s);
    benchmark::DoNotOptimize(rotor::multiblade_stability(sys, rotor::layout_of(p.blade), method).modes.size());
  }
  state.SetLabel(kRigidSchemes[state.range(0)]);
}
void BM_rigid_floquet_generated(benchmark::State& state) {
  rigid_stability(state, "generated", rotor::FloquetMethod::floquet);
}
void BM_rigid_floquet_numeric(benchmark::State& state) { rigid_stability(state, "numeric", rotor::FloquetMethod::floquet); }
void BM_rigid_constant_coefficient_generated(benchmark::State& state) {
  rigid_stability(state, "generated", rotor::FloquetMethod::constant_coefficient);
}
void BM_rigid_constant_coefficient_numeric(benchmark::State& state) {
  rigid_stability(state, "numeric", rotor::FloquetMethod::constant_coefficient);
}
BENCHMARK(BM_rigid_floquet_generated)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_rigid_floquet_numeric)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_rigid_constant_coefficient_generated)->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_rigid_constant_coefficient_numeric)->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
