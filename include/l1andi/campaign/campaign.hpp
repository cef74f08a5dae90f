#pragma once
// Monte Carlo CG-offset campaigns (docs/campaigns.md): draw each case from the dispersions, have
// the caller fly it with every controller (CaseFlyer), judge the requirements on the typed
// metrics, hand each run's record to the caller (RunSink), and turn the runs into statistics.
// The module knows no file format and no design file: app flies the cases, design fills the
// settings, report writes and reads the records (report/campaign_json.hpp, campaign_folder.hpp).
//
// Data flow: CaseFlyer (app) → run_campaign → RunSink (report: runs.jsonl) ; runs.jsonl → RunSource
// (report: the JSONL reader) → summarise → CampaignSummary → summary.json (report).
//
// Determinism: a run's case and its sensor noise are pure functions of (seed, run index)
// (random.hpp); each run is flown by one thread; the sink gets the records in run-index order
// whatever the thread count; the statistics are computed from the records read back, in
// run-index order. So 1, 2 or T threads, one run or N merged shards, an interrupted and resumed
// campaign: the same summary, byte for byte.
// Memory: no traces are kept; the statistics hold the scalar metrics of the runs (8 bytes per
// metric, run and controller) for exact percentiles, spilled to an anonymous file in
// spill_directory().

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "l1andi/campaign/dispersion.hpp"
#include "l1andi/campaign/results.hpp"
#include "l1andi/control/rate_controller.hpp"
#include "l1andi/sim/metric_table.hpp"

namespace l1andi::campaign {

/// What the runner and the summary need of a design's campaign (design fills it:
/// design/campaign_settings.hpp).
struct CampaignSettings {
  CampaignSpec spec;  ///< with spec.controllers resolved (never empty)
  /// Each parameter's value in the design (NaN when it has none), for the dispersion table.
  std::array<double, kParameters> nominal{};
};

/// One controller's flight of a case, as the flyer reports it.
struct FlownController {
  control::ControllerKind controller = control::ControllerKind::l1andi;
  RunStatus status = RunStatus::ok;  ///< trim_failed when the case did not trim
  std::string reason;
  sim::ScenarioMetrics metrics;  ///< unused for trim_failed
};

/// A case flown with the campaign's controllers.
struct FlownCase {
  std::string trim;  ///< the trim's status ("converged", …), or "failed" (every result trim_failed)
  std::vector<FlownController> results;  ///< in the order of the settings' controllers
};

/// Flies one dispersed case (supplied by the runner's caller: app/campaign_flyer.hpp). A case that
/// does not trim, diverges or saturates is a result, never an exception. Called from several
/// threads at once: fly must be safe to call concurrently.
class CaseFlyer {
 public:
  virtual ~CaseFlyer() = default;
  /// The case `k` (k.run: its index; the sensor noise is a function of seed and k.run) flown with
  /// every controller of the campaign.
  virtual FlownCase fly(const Case& k) const = 0;
};

/// Receives each finished run's record, in run-index order, from one thread.
class RunSink {
 public:
  virtual ~RunSink() = default;
  virtual void write(const RunRecord& r) = 0;
  /// After the last record (e.g. closes the file; failures throw).
  virtual void finish() {}
};

/// A stream of run records (a campaign's log read back).
class RunSource {
 public:
  virtual ~RunSource() = default;
  /// The next record; false at the end.
  virtual bool next(RunRecord& r) = 0;
  /// The log's name, for messages.
  virtual std::string name() const = 0;
};

/// The record of a flown case: the drawn values, and per controller its status, metrics and the
/// requirements judged on them (a trim failure has no metrics and no verdicts).
RunRecord make_record(const Case& k, const FlownCase& flown, const CampaignSettings& s);

/// A run passes a requirement when it stayed in the envelope and out of a sustained oscillation
/// (diverged, unstable and untrimmed runs fail every requirement), the metric is defined and
/// within the limit.
bool passes(const Requirement& r, RunStatus status, double value);
/// Whether requirement `r` applies to controller `k` (its list is empty or names it).
bool applies(const Requirement& r, control::ControllerKind k);
/// The verdicts of a controller's run on the metrics `m`: id → passed, for every requirement that
/// applies to `k`.
std::map<std::string, bool> judge(const std::vector<Requirement>& requirements,
                                  control::ControllerKind k, RunStatus status,
                                  const MetricValues& m);

/// One run, all controllers (no wall times: deterministic): draws run `run`'s case and flies it.
RunRecord fly_run(const CaseFlyer& flyer, const CampaignSettings& s, long run);

struct Progress {
  long done = 0, total = 0, failures = 0;  ///< failures: runs with a non-ok status or no trim
  double seconds = 0.0;
};

struct RunnerOptions {
  int threads = 0;                       ///< 0: all hardware threads
  int shard_index = 0, shard_count = 1;  ///< runs i with i mod count = index
  long completed = 0;  ///< the shard's first runs already flown (resume): flown from the next
  std::function<void(const Progress&)> progress;  ///< called from the writing thread
};

/// The runs of shard_index of shard_count below runs: shard_index, shard_index + count, …
long shard_run_count(long runs, int shard_index, int shard_count);

/// Flies the shard's runs after the first `completed` ones with o.threads workers and hands each
/// record to `sink` in run-index order (at most 64 finished records per thread held), then calls
/// sink.finish(). The first exception (a flyer's, or the sink's: a failed write) ends the
/// campaign and is rethrown after the workers have stopped; the records before it were written.
void run_campaign(const CaseFlyer& flyer, const CampaignSettings& s, const RunnerOptions& o,
                  RunSink& sink);

/// The statistics of a campaign's records (read in run-index order from `runs`): per controller
/// the status counts and, per metric, compute_statistics; per requirement and controller the
/// verdict and worst runs. Its header: "runs" (the records), "campaign_runs", "partial" (true for
/// one shard's log of several and for fewer runs than the campaign), the design's SHA-256 and the
/// flown gains (from `logged`, the log's header), seed and scenario. The values spill to
/// spill_directory(spill_dir). Throws Error("summary", …) naming the log for runs out of order.
CampaignSummary summarise(RunSource& runs, const CampaignSettings& s, const CampaignHeader& logged,
                          const std::string& spill_dir);

/// The header of this campaign without a shard (what resume and merge compare).
/// `design_sha256`: of the resolved design document; `gains`: the flown gains.
CampaignHeader campaign_header(const CampaignSettings& s, const std::string& design_sha256,
                               const control::RateControllerParams& gains,
                               const CampaignIdentity& id = {});

/// SHA-256 of the flown gains: of the text "K_D=a Gamma=b Q=q00,q01,…,q22 omega_rad_s=w0,w1,w2"
/// with every number printed as %.17g (round-trip exact), Q row by row.
std::string gains_sha256(const control::RateControllerParams& p);

/// The dispersion table: parameter, unit, nominal (the design's value), distribution, source.
std::vector<DispersionRow> dispersion_table(const CampaignSettings& s);

/// "K/N" with 0 <= K < N (decimal digits only, at most 9 each) into k and n; false otherwise.
bool parse_shard_text(const std::string& text, int& k, int& n);

/// Where the summary spills its metric values: $TMPDIR when set and not empty, else out_dir
/// (next to the output, whose writability the campaign needs anyway).
std::string spill_directory(const std::string& out_dir);
/// Creates (and drops) a spill file in spill_directory(out_dir), so that an unusable location
/// fails before any run is flown: Error("output", …) naming the folder (and TMPDIR when it came
/// from there) and strerror.
void check_spill_location(const std::string& out_dir);

}  // namespace l1andi::campaign
