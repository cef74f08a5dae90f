// Full tune of the shipped design designs/rcam_cruise.json with objective (i), γ1/√Γ of (42) at
// the worst envelope point (goal: ≤ 30 s on one core): nlopt with the design's closed-loop
// damping constraint ζ ≥ ζ_min (one linearisation of the sampled closed loop per evaluation), and
// both back ends on the bound-only problem (ζ_min dropped; Ipopt stalls under the damping
// constraint from the paper gains, docs/cli.md). The setup (9 envelope trims and the uncertainty
// estimate) and one damping evaluation are timed separately.
//
//   build/bench/l1andi_tune_bench
#include <benchmark/benchmark.h>

#include "l1andi/app/tuning_closed_loop.hpp"
#include "l1andi/app/tuning_problem.hpp"
#include "l1andi/design/design_file.hpp"
#include "l1andi/design/tuning.hpp"
#include "l1andi/tune/l1_tuning.hpp"

namespace {

const std::string kDesign = std::string(L1ANDI_SOURCE_DIR) + "/designs/rcam_cruise.json";

void BM_TuneSetup(benchmark::State& state) {
  const l1andi::design::Design d = l1andi::design::read_design(kDesign);
  for (auto _ : state) {
    benchmark::DoNotOptimize(l1andi::app::tuning_problem(d));
  }
}

void BM_Damping(benchmark::State& state) {
  const l1andi::design::Design d = l1andi::design::read_design(kDesign);
  const l1andi::app::TuningProblem s = l1andi::app::tuning_problem(d);
  const l1andi::tune::ClosedLoopModel model = l1andi::app::tuning_closed_loop(d, s.spec);
  for (auto _ : state) {
    benchmark::DoNotOptimize(model.damping(s.start));
  }
}

void BM_Tune(benchmark::State& state, l1andi::tune::Backend backend, bool damping) {
  const l1andi::design::Design d = l1andi::design::read_design(kDesign);
  const l1andi::app::TuningProblem s = l1andi::app::tuning_problem(d);
  const l1andi::tune::ClosedLoopModel model = l1andi::app::tuning_closed_loop(d, s.spec);
  l1andi::tune::TuningSpec spec = s.spec;
  spec.backend = backend;
  if (!damping) spec.zeta_min.reset();
  l1andi::tune::TuneResult r;
  for (auto _ : state) {
    r = l1andi::tune::tune(spec, s.points, s.start, {}, damping ? &model : nullptr);
    benchmark::DoNotOptimize(r);
  }
  state.counters["evaluations"] = r.evaluations;
  state.counters["seconds_per_tune"] = r.seconds;
  state.counters["objective_before"] = r.before.objective;
  state.counters["objective_after"] = r.after.objective;
  state.counters["converged"] = r.status == l1andi::tune::TuneStatus::converged ? 1 : 0;
}

BENCHMARK(BM_TuneSetup)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Damping)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Tune, nlopt_damping, l1andi::tune::Backend::nlopt, true)
    ->Unit(benchmark::kSecond)
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_Tune, nlopt_bound_only, l1andi::tune::Backend::nlopt, false)
    ->Unit(benchmark::kSecond)
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_Tune, ipopt_bound_only, l1andi::tune::Backend::ipopt, false)
    ->Unit(benchmark::kSecond)
    ->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
