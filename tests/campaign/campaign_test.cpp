// Monte Carlo campaigns: the dispersion sampler against the declared distributions, and the
// runner's determinism contract (threads, shards + merge, resume, replay), on a short version of
// the shipped campaign (scenario (a) cut to 3 s with the shift at 1 … 2 s, two controllers).
#include "l1andi/campaign/campaign.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numeric>

#include "l1andi/app/campaign_flyer.hpp"
#include "l1andi/campaign/random.hpp"
#include "l1andi/core/error.hpp"
#include "l1andi/core/sha256.hpp"
#include "l1andi/design/campaign_settings.hpp"
#include "l1andi/design/json_input.hpp"
#include "l1andi/report/campaign_folder.hpp"
#include "l1andi/report/campaign_json.hpp"
#include "support/cli.hpp"

namespace l1andi::campaign {
namespace {

namespace fs = std::filesystem;

using l1andi::testing::slurp;

// The InputError that f throws (a failure when it throws none).
template <class F>
design::InputError input_error(F&& f) {
  try {
    f();
  } catch (const design::InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError";
  return design::InputError("", "", "");
}

// ---- the sampler ------------------------------------------------------------------------------

// N draws of a distribution through the campaign's streams (run index = draw).
std::vector<double> draws(const Distribution& d, int n, std::uint64_t seed = 7) {
  Dispersions ds;
  ds.of[static_cast<std::size_t>(Parameter::mass_kg)] = d;
  std::vector<double> v;
  for (int i = 0; i < n; ++i) v.push_back(*draw_case(ds, seed, i).value[8]);
  return v;
}
double mean_of(const std::vector<double>& v) {
  return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}
double sd_of(const std::vector<double>& v) {
  const double m = mean_of(v);
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

constexpr int kN = 20000;
// Moments within 4 standard errors (a false alarm once in ~16 000 per check): the mean's standard
// error is σ/√N; the standard deviation's is ≈ σ/√(2N) for near-normal data, ≈ σ·√(0.8/(4N))
// ... we use the conservative σ·√(1/N) for it as well.
TEST(Dispersion, UniformHasTheDeclaredMeanAndVariance) {
  Distribution d;
  d.kind = Distribution::Kind::uniform;
  d.min = 2.0;
  d.max = 5.0;
  const std::vector<double> v = draws(d, kN);
  const double sd = 3.0 / std::sqrt(12.0);
  EXPECT_NEAR(mean_of(v), 3.5, 4.0 * sd / std::sqrt(kN));
  EXPECT_NEAR(sd_of(v), sd, 4.0 * sd / std::sqrt(kN));
  for (double x : v) ASSERT_TRUE(x >= 2.0 && x < 5.0) << x;
}

TEST(Dispersion, NormalHasTheDeclaredMeanAndSd) {
  Distribution d;
  d.kind = Distribution::Kind::normal;
  d.mean = -1.0;
  d.sd = 0.5;
  const std::vector<double> v = draws(d, kN);
  EXPECT_NEAR(mean_of(v), -1.0, 4.0 * 0.5 / std::sqrt(kN));
  EXPECT_NEAR(sd_of(v), 0.5, 4.0 * 0.5 / std::sqrt(kN));
  // Tail mass beyond 2σ: 4.55 % (binomial standard error √(p(1−p)/N)).
  const double tail =
      std::count_if(v.begin(), v.end(), [](double x) { return std::abs(x + 1.0) > 1.0; }) /
      static_cast<double>(kN);
  EXPECT_NEAR(tail, 0.0455003, 4.0 * std::sqrt(0.0455 * 0.9545 / kN));
}

// Truncated symmetric about the mean to ±1σ: mean unchanged, variance σ²(1 − 2φ(1)/(2Φ(1) − 1))
// = 0.2912 σ² (standard truncated-normal formula), all draws inside.
TEST(Dispersion, TruncatedNormalStaysInsideWithTheTruncatedMoments) {
  Distribution d;
  d.kind = Distribution::Kind::normal;
  d.mean = 10.0;
  d.sd = 2.0;
  d.truncated = true;
  d.min = 8.0;
  d.max = 12.0;
  const std::vector<double> v = draws(d, kN);
  for (double x : v) ASSERT_TRUE(x >= 8.0 && x <= 12.0) << x;
  const double phi1 = std::exp(-0.5) / std::sqrt(2.0 * 3.14159265358979323846);
  const double Phi1 = 0.5 * std::erfc(-1.0 / std::sqrt(2.0));
  const double sd = 2.0 * std::sqrt(1.0 - 2.0 * phi1 / (2.0 * Phi1 - 1.0));
  EXPECT_NEAR(mean_of(v), 10.0, 4.0 * sd / std::sqrt(kN));
  EXPECT_NEAR(sd_of(v), sd, 4.0 * sd / std::sqrt(kN));
}

TEST(Dispersion, ChoiceDrawsEachValueWithEqualFrequency) {
  Distribution d;
  d.kind = Distribution::Kind::choice;
  d.choices = {0.0, 0.5, 2.0};
  const std::vector<double> v = draws(d, kN);
  for (double c : d.choices) {
    const double f = std::count(v.begin(), v.end(), c) / static_cast<double>(kN);
    EXPECT_NEAR(f, 1.0 / 3.0, 4.0 * std::sqrt((1.0 / 3.0) * (2.0 / 3.0) / kN)) << c;
  }
}

// Streams are pure functions of (seed, run, parameter): declaring another parameter does not
// change a parameter's draws, and another seed does.
TEST(Random, BoxMullerPairsAreTwoIndependentStandardNormals) {
  // Both branches of normal_pair_at over kN counters: mean 0 and sd 1 within 4 standard errors
  // (as above), the sample correlation within 4/√N of 0 (its standard error for independent
  // normals is 1/√N), the tail mass beyond 2 within 4 binomial standard errors of 4.55 %, and
  // the first branch is normal_at's value exactly (the same formula on the same counter).
  std::vector<double> a, b;
  for (int i = 0; i < kN; ++i) {
    const auto z = normal_pair_at(99, 3, 2, static_cast<std::uint32_t>(i));
    ASSERT_EQ(z[0], normal_at(99, 3, 2, static_cast<std::uint32_t>(i)));
    a.push_back(z[0]);
    b.push_back(z[1]);
  }
  for (const std::vector<double>* v : {&a, &b}) {
    EXPECT_NEAR(mean_of(*v), 0.0, 4.0 / std::sqrt(kN));
    EXPECT_NEAR(sd_of(*v), 1.0, 4.0 / std::sqrt(kN));
    const double tail =
        std::count_if(v->begin(), v->end(), [](double x) { return std::abs(x) > 2.0; }) /
        static_cast<double>(kN);
    EXPECT_NEAR(tail, 0.0455003, 4.0 * std::sqrt(0.0455 * 0.9545 / kN));
  }
  double cov = 0.0;
  const double ma = mean_of(a), mb = mean_of(b);
  for (int i = 0; i < kN; ++i) cov += (a[i] - ma) * (b[i] - mb);
  const double corr = cov / ((kN - 1) * sd_of(a) * sd_of(b));
  EXPECT_NEAR(corr, 0.0, 4.0 / std::sqrt(kN));
}

TEST(Dispersion, DrawsDependOnlyOnSeedRunAndParameter) {
  Distribution u;
  u.kind = Distribution::Kind::uniform;
  u.min = 0.0;
  u.max = 1.0;
  Dispersions one, two;
  one.of[0] = u;
  two.of[0] = u;
  two.of[5] = u;
  for (long run = 0; run < 50; ++run) {
    EXPECT_EQ(*draw_case(one, 3, run).value[0], *draw_case(two, 3, run).value[0]);
    EXPECT_NE(*draw_case(one, 3, run).value[0], *draw_case(one, 4, run).value[0]);
  }
}

// ---- the runner ---------------------------------------------------------------------------------

// The runner wired as the command line wires it: the design's flyer (app), the JSONL writer and
// reader of the campaign folder (report).
struct CampaignOptions {
  std::string out_dir;
  int threads = 0;
  int shard_index = 0, shard_count = 1;
  bool resume = false;
  CampaignIdentity identity;
};
CampaignHeader header_of(const design::Design& d, const CampaignSettings& s,
                         const CampaignIdentity& id) {
  return campaign_header(s, sha256_hex(d.resolved_json), d.rate_controller, id);
}
nlohmann::json fly_folder(const design::Design& d, const CampaignSpec& c,
                          const CampaignOptions& o) {
  const CampaignSettings s = design::campaign_settings(d, c);
  const app::DesignCaseFlyer flyer(d, c);
  report::FolderOptions f;
  f.out_dir = o.out_dir;
  f.threads = o.threads;
  f.shard_index = o.shard_index;
  f.shard_count = o.shard_count;
  f.resume = o.resume;
  return report::fly_campaign_folder(flyer, s, header_of(d, s, o.identity), f);
}
nlohmann::json merge_folders(const std::vector<std::string>& dirs, const std::string& out,
                             const design::Design& d, const CampaignSpec& c,
                             const CampaignIdentity& id = {}) {
  const CampaignSettings s = design::campaign_settings(d, c);
  return report::merge_campaigns(dirs, out, s, header_of(d, s, id));
}
// Run `run` of the campaign flown again, as its line of runs.jsonl.
std::string replayed_line(const design::Design& d, const CampaignSpec& c, long run) {
  const app::DesignCaseFlyer flyer(d, c);
  return report::run_record_json(fly_run(flyer, design::campaign_settings(d, c), run)).dump();
}

class CampaignRunner : public l1andi::testing::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    nlohmann::json doc = design::read_json_file(
        (fs::path(L1ANDI_SOURCE_DIR) / "designs" / "rcam_cruise.json").string());
    doc["scenarios"]["cg_shift_wings_level"]["duration_s"] = 3.0;
    doc["scenarios"]["cg_shift_wings_level"]["reference_system"] = false;
    doc["scenarios"]["cg_shift_wings_level"]["cg_shift"]["time_s"] = 1.5;
    nlohmann::json& c = doc["campaign"];
    c["runs"] = 8;
    c["controllers"] = {"l1andi", "ndi"};
    c["dispersions"]["shift_time_s"] = {{"uniform", {{"min", 1.0}, {"max", 2.0}}}};
    c["worst_runs"] = 3;
    path_ = write("design.json", doc.dump(2));
    design_ = design::read_design(path_);
  }
  nlohmann::json run(const std::string& dir, int threads, int shard = 0, int shards = 1,
                     bool resume = false) {
    CampaignOptions o;
    o.out_dir = (dir_ / dir).string();
    o.threads = threads;
    o.shard_index = shard;
    o.shard_count = shards;
    o.resume = resume;
    return fly_folder(design_, *design_.campaign, o);
  }
  std::string file(const std::string& dir, const std::string& name) {
    return slurp(dir_ / dir / name);
  }
  std::string path_;
  design::Design design_;
};

TEST_F(CampaignRunner, OneTwoAndFourThreadsGiveIdenticalBytes) {
  run("t1", 1);
  run("t2", 2);
  run("t4", 4);
  EXPECT_EQ(file("t1", "summary.json"), file("t2", "summary.json"));
  EXPECT_EQ(file("t1", "summary.json"), file("t4", "summary.json"));
  EXPECT_EQ(file("t1", "runs.jsonl"), file("t4", "runs.jsonl"));
}

TEST_F(CampaignRunner, FourMergedShardsEqualOneCampaign) {
  const nlohmann::json whole = run("whole", 2);
  std::vector<std::string> dirs;
  for (int k = 0; k < 4; ++k) {
    run("shard" + std::to_string(k), 1, k, 4);
    dirs.push_back((dir_ / ("shard" + std::to_string(k))).string());
  }
  merge_folders(dirs, (dir_ / "merged").string(), design_, *design_.campaign);
  EXPECT_EQ(file("whole", "summary.json"), file("merged", "summary.json"));
  EXPECT_EQ(whole.at("runs"), 8);
}

// Killed mid-way: the log keeps the header, three complete runs and a torn fourth line; the
// resumed campaign equals the uninterrupted one byte for byte (log and summary).
TEST_F(CampaignRunner, ResumedCampaignEqualsAnUninterruptedOne) {
  run("full", 2);
  const std::string log = file("full", "runs.jsonl");
  std::size_t cut = 0;
  for (int lines = 0; lines < 4; ++lines) cut = log.find('\n', cut) + 1;
  fs::create_directories(dir_ / "part");
  std::ofstream(dir_ / "part" / "runs.jsonl", std::ios::binary)
      << log.substr(0, cut) << log.substr(cut, 40);  // + a torn line
  run("part", 2, 0, 1, true);
  EXPECT_EQ(file("part", "runs.jsonl"), log);
  EXPECT_EQ(file("part", "summary.json"), file("full", "summary.json"));
}

TEST_F(CampaignRunner, ExistingLogWithoutResumeOrWithAnotherHeaderIsBadInput) {
  run("a", 1);
  EXPECT_THROW(run("a", 1), design::InputError);
  design_.campaign->seed += 1;
  const design::InputError e = input_error([&] { run("a", 1, 0, 1, true); });
  EXPECT_EQ(e.file(), (dir_ / "a" / "runs.jsonl").string());
  EXPECT_EQ(e.pointer(), "/header/seed");
  EXPECT_EQ(e.message(),
            "the log is of another campaign: seed: the log has 20261212, this "
            "campaign has 20261213");
}

// The header identifies the campaign by everything that changes its runs; the summary states
// the design and the flown gains with the same SHA-256 hashes, and that it is complete.
TEST_F(CampaignRunner, HeaderAndSummaryStateTheDesignAndTheFlownGains) {
  const nlohmann::json s = run("h", 2);
  std::istringstream in(file("h", "runs.jsonl"));
  std::string line;
  std::getline(in, line);
  const nlohmann::json h = nlohmann::json::parse(line).at("header");
  EXPECT_EQ(h.at("log_format"), kLogFormat);
  EXPECT_EQ(h.at("design_sha256"), sha256_hex(design_.resolved_json));
  EXPECT_EQ(h.at("gains"), (nlohmann::json{{"source", "design"},
                                           {"hash", gains_sha256(design_.rate_controller)}}));
  EXPECT_EQ(h.at("overrides"), nlohmann::json::array());
  EXPECT_EQ(h.at("shard"), "0/1");
  EXPECT_EQ(s.at("design_sha256"), h.at("design_sha256"));
  EXPECT_EQ(s.at("gains"), h.at("gains"));
  EXPECT_EQ(s.at("runs"), 8);
  EXPECT_EQ(s.at("campaign_runs"), 8);
  EXPECT_EQ(s.at("partial"), false);
  EXPECT_FALSE(s.contains("shard"));
  // The gains' hash is that of their documented text.
  control::RateControllerParams p;
  p.K_D = 20;
  p.Gamma = 400;
  p.Q = Eigen::Vector3d(2.0, 5.0, 10.0).asDiagonal();
  p.omega_rad_s = Eigen::Vector3d(5.0, 5.0, 3.0);
  EXPECT_EQ(gains_sha256(p), sha256_hex("K_D=20 Gamma=400 Q=2,0,0,0,5,0,0,0,10 omega_rad_s=5,5,3"));
  p.K_D = 0.1;
  EXPECT_EQ(gains_sha256(p), sha256_hex("K_D=0.10000000000000001 Gamma=400 Q=2,0,0,0,5,0,0,0,10 "
                                        "omega_rad_s=5,5,3"));
}

// A killed campaign flown with other gains than the design's (as `run` flies its tuned gains
// with the design's document unchanged) is not continued with the design's gains: its header's
// gains differ. Before, the header hashed the document alone and the resumed log mixed the two.
TEST_F(CampaignRunner, ALogFlownWithOtherGainsIsNotResumed) {
  design::Design tuned = design_;
  tuned.rate_controller.K_D *= 2.0;
  CampaignOptions o;
  o.out_dir = (dir_ / "g").string();
  o.threads = 2;
  o.identity.gains_source = "tuned";
  fly_folder(tuned, *tuned.campaign, o);
  const fs::path log = dir_ / "g" / "runs.jsonl";
  const std::string text = file("g", "runs.jsonl");
  std::size_t cut = 0;
  for (int lines = 0; lines < 4; ++lines) cut = text.find('\n', cut) + 1;
  std::ofstream(log, std::ios::binary | std::ios::trunc) << text.substr(0, cut);
  o.resume = true;
  o.identity.gains_source = "design";
  const design::InputError e = input_error([&] { fly_folder(design_, *design_.campaign, o); });
  EXPECT_EQ(e.pointer(), "/header/gains");
  EXPECT_NE(e.message().find("\"source\":\"tuned\""), std::string::npos) << e.message();
  EXPECT_NE(e.message().find("`run` flies the tuned gains"), std::string::npos) << e.message();
  // The label alone does not make them equal: the hashes differ.
  o.identity.gains_source = "tuned";
  EXPECT_EQ(input_error([&] { fly_folder(design_, *design_.campaign, o); }).pointer(),
            "/header/gains");
  EXPECT_EQ(file("g", "runs.jsonl"), text.substr(0, cut)) << "the log was left as it was";
  // With its own gains it continues to the uninterrupted bytes.
  fly_folder(tuned, *tuned.campaign, o);
  EXPECT_EQ(file("g", "runs.jsonl"), text);
}

// A log of the previous format (its header hashed the design with FNV-1a and had no gains) is
// refused by --resume, saying what differs.
TEST_F(CampaignRunner, ALogOfTheOlderFormatIsRefusedSayingSo) {
  fs::create_directories(dir_ / "old");
  std::ofstream(dir_ / "old" / "runs.jsonl", std::ios::binary)
      << "{\"header\":{\"controllers\":[\"l1andi\",\"ndi\"],\"design_fnv1a64\":"
         "\"72695ab806c9b152\",\"reference_system\":false,\"runs\":8,\"scenario\":"
         "\"cg_shift_wings_level\",\"seed\":20261212,\"shard\":\"0/1\",\"tool\":"
         "\"l1andi 0.1.0\"}}\n";
  const design::InputError e = input_error([&] { run("old", 1, 0, 1, true); });
  EXPECT_EQ(e.pointer(), "/header/log_format");
  EXPECT_NE(e.message().find("written by \"l1andi 0.1.0\" in another format (a header without "
                             "log_format; this program writes log_format 2"),
            std::string::npos)
      << e.message();
  EXPECT_NE(e.message().find("fly the campaign into a new folder"), std::string::npos);
}

// A shard's summary says it is one shard of the campaign, partial, with its share of the runs.
TEST_F(CampaignRunner, AShardsSummaryMarksItselfPartial) {
  const nlohmann::json s = run("s1", 1, 1, 3);
  EXPECT_EQ(s.at("shard"), "1/3");
  EXPECT_EQ(s.at("partial"), true);
  EXPECT_EQ(s.at("runs"), 3);  // runs 1, 4, 7 of 8
  EXPECT_EQ(s.at("campaign_runs"), 8);
}

// Merge compares every shard's header with the campaign's and names the field; it refuses an
// older log format, a merged log and a run that is not the shard's.
TEST_F(CampaignRunner, MergeNamesTheShardAndTheFieldThatDiffer) {
  run("m0", 1, 0, 2);
  run("m1", 1, 1, 2);
  const std::vector<std::string> dirs = {(dir_ / "m0").string(), (dir_ / "m1").string()};
  CampaignSpec other = *design_.campaign;
  other.seed += 1;
  design::InputError e =
      input_error([&] { merge_folders(dirs, (dir_ / "x").string(), design_, other); });
  EXPECT_EQ(e.file(), (dir_ / "m0" / "runs.jsonl").string());
  EXPECT_EQ(e.pointer(), "/header/seed");
  EXPECT_NE(e.message().find("the campaign merged has 20261213"), std::string::npos) << e.message();
  CampaignIdentity tuned;
  tuned.gains_source = "tuned";
  e = input_error(
      [&] { merge_folders(dirs, (dir_ / "x").string(), design_, *design_.campaign, tuned); });
  EXPECT_EQ(e.pointer(), "/header/gains");
  // Shard 1's run 3 renumbered 2 (shard 0's): not one of its runs.
  std::string text = file("m1", "runs.jsonl");
  const std::size_t at = text.find("{\"case\"", text.find('\n', text.find('\n') + 1));
  ASSERT_NE(at, std::string::npos);
  const std::size_t run_at = text.find("\"run\":3", at);
  ASSERT_NE(run_at, std::string::npos);
  text.replace(run_at, 7, "\"run\":2");
  std::ofstream(dir_ / "m1" / "runs.jsonl", std::ios::binary | std::ios::trunc) << text;
  e = input_error(
      [&] { merge_folders(dirs, (dir_ / "x").string(), design_, *design_.campaign); });
  EXPECT_EQ(e.file(), (dir_ / "m1" / "runs.jsonl").string());
  EXPECT_EQ(e.pointer(), "/run");
  EXPECT_EQ(e.message(), "line 3: run 2 is not one of shard 1/2's runs (i mod 2 = 1, i < 8)");
  EXPECT_FALSE(fs::exists(dir_ / "x")) << "a refused merge leaves no output";
}

// The spill file of the statistics goes to TMPDIR when it is set, else next to the output; an
// unusable location fails before any run is flown.
TEST_F(CampaignRunner, TheSpillLocationIsTmpdirOrTheOutputFolderCheckedFirst) {
  const char* saved = std::getenv("TMPDIR");
  const std::string previous = saved ? saved : "";
  unsetenv("TMPDIR");
  EXPECT_EQ(spill_directory("out/c"), "out/c");
  setenv("TMPDIR", (dir_ / "missing").c_str(), 1);
  EXPECT_EQ(spill_directory("out/c"), (dir_ / "missing").string());
  try {
    run("t", 1);
    ADD_FAILURE() << "a campaign with a missing TMPDIR was flown";
  } catch (const Error& e) {
    EXPECT_EQ(e.subject(), "output");
    EXPECT_EQ(std::string(e.what()), (dir_ / "missing").string() +
                                         " (TMPDIR): cannot create the summary's spill file: No "
                                         "such file or directory");
  }
  if (saved) {
    setenv("TMPDIR", previous.c_str(), 1);
  } else {
    unsetenv("TMPDIR");
  }
  EXPECT_FALSE(fs::exists(dir_ / "t" / "runs.jsonl")) << "no run was flown";
}

// A log written by a program with another sensor-noise generator (an older header had no
// "sensor_noise") is not continued: its runs' noise would differ from the new ones'.
TEST_F(CampaignRunner, LogOfAnotherNoiseGeneratorIsNotResumed) {
  run("n", 1);
  const fs::path log = dir_ / "n" / "runs.jsonl";
  std::string text = file("n", "runs.jsonl");
  const std::string field = ",\"sensor_noise\":\"" + std::string(kSensorNoiseGenerator) + "\"";
  const std::size_t at = text.find(field);
  ASSERT_NE(at, std::string::npos) << text.substr(0, 300);
  text.erase(at, field.size());
  std::ofstream(log, std::ios::binary | std::ios::trunc) << text;
  EXPECT_THROW(run("n", 1, 0, 1, true), design::InputError);
}

// A replayed run reproduces its line of runs.jsonl exactly.
TEST_F(CampaignRunner, ReplayedRunReproducesItsLine) {
  run("r", 2);
  const std::string log = file("r", "runs.jsonl");
  std::istringstream in(log);
  std::string line;
  std::getline(in, line);  // header
  for (long k = 0; k < 3; ++k) {
    std::getline(in, line);
    EXPECT_EQ(replayed_line(design_, *design_.campaign, k), line) << k;
  }
}

// Requirement counts in the summary are the counts of the log's verdicts; verdict strings and the
// success-run number are present; the dispersion table lists every parameter.
TEST_F(CampaignRunner, SummaryCountsTheLogsVerdicts) {
  const nlohmann::json s = run("s", 2);
  std::istringstream in(file("s", "runs.jsonl"));
  std::string line;
  std::getline(in, line);
  long passes = 0, runs = 0;
  while (std::getline(in, line)) {
    const nlohmann::json j = nlohmann::json::parse(line);  // named: the loop borrows from it
    for (const nlohmann::json& r : j.at("results")) {
      if (r.at("controller") != "ndi") continue;
      ++runs;
      passes += r.at("requirements").at("REQ-RATE-1").get<bool>() ? 1 : 0;
    }
  }
  bool found = false;
  for (const nlohmann::json& q : s.at("requirements")) {
    if (q.at("id") != "REQ-RATE-1" || q.at("controller") != "ndi") continue;
    found = true;
    EXPECT_EQ(q.at("runs"), runs);
    EXPECT_EQ(q.at("pass_count"), passes);
    EXPECT_EQ(q.at("success_run_n"), 299);
    EXPECT_EQ(q.at("verdict"), "INCONCLUSIVE");  // 8 runs cannot show 99 % at 95 %
  }
  EXPECT_TRUE(found);
  EXPECT_EQ(s.at("dispersions").size(), static_cast<std::size_t>(kParameters));
  EXPECT_EQ(s.at("per_controller").at("l1andi").at("status_counts").at("ok").get<long>() +
                s.at("per_controller").at("l1andi").at("status_counts").at("saturated").get<long>(),
            8);
}

// A case that cannot be flown is counted, not fatal: a mass no trim at 80 m/s can carry.
TEST_F(CampaignRunner, UntrimmableCaseIsCountedAndFailsTheRequirements) {
  Distribution heavy;
  heavy.value = 600000.0;  // kind constant
  design_.campaign->dispersions.of[static_cast<std::size_t>(Parameter::mass_kg)] = heavy;
  const nlohmann::json s = run("heavy", 2);
  EXPECT_EQ(s.at("per_controller").at("ndi").at("status_counts").at("trim_failed"), 8);
  for (const nlohmann::json& q : s.at("requirements")) EXPECT_EQ(q.at("pass_count"), 0);
}

}  // namespace
}  // namespace l1andi::campaign
