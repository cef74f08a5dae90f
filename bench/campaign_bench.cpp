// Campaign throughput (docs/performance.md): shipped campaign (scenario (a), 20 s, dispersions of
// designs/rcam_cruise.json) flown by L1-ANDI only, with 1 and 2 threads, against one closed-loop
// run of the same scenario measured in the same binary. Counters: runs per second per core, the
// thread-scaling efficiency (rate with T threads / (T × rate with 1)), and the ratio of a
// campaign run's cost to a single closed-loop run's (trim, case drawing, JSON line, statistics).
//
//   build/bench/l1andi_campaign_bench [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <new>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "l1andi/app/campaign_flyer.hpp"
#include "l1andi/app/scenario_run.hpp"
#include "l1andi/campaign/campaign.hpp"
#include "l1andi/core/sha256.hpp"
#include "l1andi/design/campaign_settings.hpp"
#include "l1andi/report/campaign_folder.hpp"
#include "l1andi/report/campaign_json.hpp"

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

// The campaign c of the shipped design flown into `dir` as `l1andi campaign` flies it.
nlohmann::json fly_campaign(const campaign::CampaignSpec& c, const std::string& dir, int threads) {
  const campaign::CampaignSettings s = design::campaign_settings(shipped(), c);
  const app::DesignCaseFlyer flyer(shipped(), c);
  report::FolderOptions o;
  o.out_dir = dir;
  o.threads = threads;
  return report::fly_campaign_folder(
      flyer, s,
      campaign::campaign_header(s, sha256_hex(shipped().resolved_json),
                                shipped().rate_controller),
      o);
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
    benchmark::DoNotOptimize(fly_campaign(l1andi_only(runs), dir.string(), threads));
  }
  fs::remove_all(dir);
  state.counters["runs_per_s_per_core"] = benchmark::Counter(
      static_cast<double>(runs * state.iterations()) / threads, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Campaign)->Args({1, 40})->Args({2, 40})->Unit(benchmark::kMillisecond)->UseRealTime();

// ── Peak heap of the summary against the number of runs (goal: memory flat in N) ─────────────
// Every operator new of this binary is counted (size stored in front of the block), so the peak
// of live heap bytes during summarise() is measured exactly, not sampled.
std::atomic<long long> g_live_bytes{0}, g_peak_bytes{0};

// A log of N runs: the header and 3 real run lines of the shipped campaign (all 5 controllers),
// repeated with increasing run indices.
std::string synthetic_log(long runs) {
  static const std::vector<std::string> base = [] {
    const fs::path dir = fs::temp_directory_path() / "l1andi_summary_bench_seed";
    fs::remove_all(dir);
    campaign::CampaignSpec c = *shipped().campaign;
    c.runs = 3;
    (void)fly_campaign(c, dir.string(), 2);
    std::ifstream in(dir / "runs.jsonl");
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    fs::remove_all(dir);
    return lines;
  }();
  const fs::path path = fs::temp_directory_path() / ("l1andi_summary_bench_" +
                                                     std::to_string(runs) + ".jsonl");
  std::ofstream out(path);
  out << base.at(0) << '\n';
  for (long r = 0; r < runs; ++r) {
    nlohmann::json j = nlohmann::json::parse(base.at(1 + static_cast<std::size_t>(r % 3)));
    j["run"] = r;
    out << j.dump() << '\n';
  }
  return path.string();
}

void BM_SummaryPeakHeap(benchmark::State& state) {
  const long runs = state.range(0);
  const std::string path = synthetic_log(runs);
  campaign::CampaignSpec c = *shipped().campaign;
  c.runs = runs;
  const campaign::CampaignSettings s = design::campaign_settings(shipped(), c);
  long long peak = 0;
  for (auto _ : state) {
    const long long before = g_live_bytes.load();
    g_peak_bytes.store(before);
    report::JsonlRunReader log(path);
    benchmark::DoNotOptimize(
        campaign::summarise(log, s, {}, fs::path(path).parent_path().string()).runs);
    peak = g_peak_bytes.load() - before;
  }
  fs::remove(path);
  state.counters["peak_heap_MiB"] = static_cast<double>(peak) / (1024.0 * 1024.0);
  state.counters["runs"] = static_cast<double>(runs);
}
BENCHMARK(BM_SummaryPeakHeap)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

void* operator new(std::size_t n) {
  void* p = std::malloc(n + 16);
  if (p == nullptr) throw std::bad_alloc();
  *static_cast<std::size_t*>(p) = n;
  const long long live = g_live_bytes += static_cast<long long>(n);
  long long peak = g_peak_bytes.load();
  while (live > peak && !g_peak_bytes.compare_exchange_weak(peak, live)) {
  }
  return static_cast<char*>(p) + 16;
}
void operator delete(void* p) noexcept {
  if (p == nullptr) return;
  char* base = static_cast<char*>(p) - 16;
  g_live_bytes -= static_cast<long long>(*reinterpret_cast<std::size_t*>(base));
  std::free(base);
}
void operator delete(void* p, std::size_t) noexcept { operator delete(p); }

BENCHMARK_MAIN();
