// Campaign throughput (issue 6 §6): the shipped campaign (scenario (a), 20 s, dispersions of
// designs/rcam_cruise.json) flown by L1-ANDI only, with 1 and 2 threads, against one closed-loop
// run of the same scenario measured in the same binary. Counters: runs per second per core, the
// thread-scaling efficiency (rate with T threads / (T × rate with 1)), and the ratio of a
// campaign run's cost to a single closed-loop run's (trim, case drawing, JSON line, statistics).
//
//   build/bench/l1andi_campaign_bench [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <filesystem>

#include "l1andi/app/scenario_run.hpp"
#include "l1andi/campaign/campaign.hpp"

namespace {

using namespace l1andi;
namespace fs = std::filesystem;

const design::Design& shipped() {
  static const design::Design d = design::read_design(
      (fs::path(L1ANDI_SOURCE_DIR) / "designs" / "rcam_cruise.json").string());
  return d;
}

campaign::CampaignSpec l1andi_only(long runs) {
  campaign::CampaignSpec c = *shipped().campaign;
  c.controllers = {control::ControllerKind::l1andi};
  c.runs = runs;
  return c;
}

void BM_SingleClosedLoopRun(benchmark::State& state) {
  const app::PreparedDesign p = app::prepare(shipped());
  // As a campaign flies it: without the reference system (/campaign/reference_system false).
  design::ScenarioSpec s = design::find_scenario(shipped(), "cg_shift_wings_level");
  s.config.reference_system = false;
  for (auto _ : state) {
    const app::ScenarioRun r =
        app::run_scenario(shipped(), p, s, control::ControllerKind::l1andi, {}, false);
    benchmark::DoNotOptimize(r.metrics.max_surface_deg);
  }
}
BENCHMARK(BM_SingleClosedLoopRun)->Unit(benchmark::kMillisecond);

void BM_Campaign(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const long runs = state.range(1);
  const fs::path dir = fs::temp_directory_path() / ("l1andi_campaign_bench_" +
                                                    std::to_string(threads));
  for (auto _ : state) {
    fs::remove_all(dir);
    campaign::CampaignOptions o;
    o.out_dir = dir.string();
    o.threads = threads;
    benchmark::DoNotOptimize(campaign::run_campaign(shipped(), l1andi_only(runs), o));
  }
  fs::remove_all(dir);
  state.counters["runs_per_s_per_core"] = benchmark::Counter(
      static_cast<double>(runs * state.iterations()) / threads, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Campaign)->Args({1, 40})->Args({2, 40})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
