#include "l1andi/job/main_job.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <Eigen/Eigenvalues>
#include <boost/version.hpp>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>
#include <thread>

#include "l1andi/analysis/l1_design.hpp"
#include "l1andi/app/campaign_flyer.hpp"
#include "l1andi/app/scenario_run.hpp"
#include "l1andi/app/tuning_closed_loop.hpp"
#include "l1andi/app/tuning_problem.hpp"
#include "l1andi/campaign/campaign.hpp"
#include "l1andi/core/error.hpp"
#include "l1andi/core/output_file.hpp"
#include "l1andi/core/version.hpp"
#include "l1andi/design/campaign_settings.hpp"
#include "l1andi/design/json_input.hpp"
#include "l1andi/design/tuning.hpp"
#include "l1andi/job/bound_assumptions.hpp"
#include "l1andi/job/paper_claims.hpp"
#include "l1andi/report/campaign_folder.hpp"
#include "l1andi/report/campaign_json.hpp"
#include "l1andi/report/json_results.hpp"
#include "l1andi/report/simulation_results.hpp"
#include "l1andi/report/tune_json.hpp"
#include "l1andi/tune/l1_tuning.hpp"

#ifndef L1ANDI_GIT_COMMIT
#define L1ANDI_GIT_COMMIT "unknown"
#endif
#ifndef L1ANDI_BUILD_TYPE
#define L1ANDI_BUILD_TYPE "unknown"
#endif
#ifndef L1ANDI_CXX_FLAGS
#define L1ANDI_CXX_FLAGS "unknown"
#endif
#ifndef L1ANDI_NLOPT_VERSION
#define L1ANDI_NLOPT_VERSION ""
#endif
#ifndef L1ANDI_IPOPT_VERSION
#define L1ANDI_IPOPT_VERSION ""
#endif

namespace l1andi::job {
namespace {

namespace fs = std::filesystem;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

nlohmann::json traceability(const MainJobOptions& o, const design::Design& d, int threads) {
  char host[256] = "unknown";
  gethostname(host, sizeof host - 1);
  return {
    {"tool", "l1andi"}, {"version", kVersion}, {"git_commit", L1ANDI_GIT_COMMIT},
        {"build_type", L1ANDI_BUILD_TYPE}, {"cxx_flags", L1ANDI_CXX_FLAGS},
#if defined(__clang__)
        {"compiler", std::string("clang ") + __clang_version__},
#elif defined(__GNUC__)
        {"compiler", std::string("gcc ") + __VERSION__},
#endif
        {"libraries",
         {{"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." +
                        std::to_string(EIGEN_MAJOR_VERSION) + "." +
                        std::to_string(EIGEN_MINOR_VERSION)},
          {"nlohmann_json", std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." +
                                std::to_string(NLOHMANN_JSON_VERSION_MINOR) + "." +
                                std::to_string(NLOHMANN_JSON_VERSION_PATCH)},
          {"boost", BOOST_LIB_VERSION},
          // Build-time versions (CMake: NLopt's package, Ipopt's pkg-config); null if unknown.
          {"nlopt", std::string(L1ANDI_NLOPT_VERSION).empty()
                        ? nlohmann::json()
                        : nlohmann::json(L1ANDI_NLOPT_VERSION)},
          {"ipopt", std::string(L1ANDI_IPOPT_VERSION).empty()
                        ? nlohmann::json()
                        : nlohmann::json(L1ANDI_IPOPT_VERSION)}}},
        {"command_line", o.command_line}, {"design_file", o.design_path},
        {"design_sha256", sha256_hex(slurp(o.design_path))}, {"design_resolved", design::resolved_document(d)},
        {"rng", "Philox4x32-10 (Random123), key = campaign seed, counter = (index, purpose, run)"},
        {"campaign_seed", d.campaign ? nlohmann::json(d.campaign->seed) : nlohmann::json()},
        {"host", host}, {
      "threads", threads
    }
  };
}

nlohmann::json gains_json(const tune::Gains& g) {
  return {{"K_D", g.K_D},
          {"Gamma", g.Gamma},
          {"Q_diag", {g.q(0), g.q(1), g.q(2)}},
          {"omega_rad_s", {g.omega_rad_s(0), g.omega_rad_s(1), g.omega_rad_s(2)}}};
}

// L1 design of `gains` at every envelope point (docs/method.md §4-5): the certified ‖H1‖_L1, (16)
// per point at λmin, and the bounds at the worst point.
nlohmann::json l1_design_json(const app::TuningProblem& s, const tune::Gains& g,
                              const tune::TuningFigures& fig) {
  nlohmann::json points = nlohmann::json::array();
  std::optional<analysis::L1DesignAnalysis> worst;
  double worst_h1 = -1.0;
  for (const tune::EnvelopePoint& p : s.points) {
    analysis::L1DesignInputs in;
    in.A_m = Eigen::Matrix3d((-g.omega_rad_s).asDiagonal());
    in.G = p.G;
    in.K_D = g.K_D;
    in.lambda_min = s.spec.lambda_min;
    in.Gamma = g.Gamma;
    in.Q = Eigen::Matrix3d(g.q.asDiagonal());
    in.theta_b = s.spec.uncertainty.theta_b;
    in.sigma_b = s.spec.uncertainty.sigma_b;
    in.d_theta = s.spec.uncertainty.d_theta;
    in.d_sigma = s.spec.uncertainty.d_sigma;
    const analysis::L1DesignAnalysis a = analysis::analyse_l1_design(in, 1e-9);
    points.push_back({{"point", p.name},
                      {"cg_offset_m", {p.cg_offset_m(0), p.cg_offset_m(1), p.cg_offset_m(2)}},
                      {"h1_l1_norm", a.h1.value},
                      {"h1_lower", a.h1.lower},
                      {"h1_upper", a.h1.upper},
                      {"condition_value", a.condition_value},
                      {"condition_value_upper", a.condition_value_upper},
                      {"condition_met", a.condition_met}});
    if (a.h1.upper > worst_h1) {
      worst_h1 = a.h1.upper;
      worst = a;
    }
  }
  nlohmann::json j = {{"gains", gains_json(g)},
                      {"lambda_min", s.spec.lambda_min},
                      {"uncertainty",
                       {{"method", s.uncertainty_method},
                        {"theta_b", s.spec.uncertainty.theta_b},
                        {"sigma_b", s.spec.uncertainty.sigma_b},
                        {"d_theta", s.spec.uncertainty.d_theta},
                        {"d_sigma", s.spec.uncertainty.d_sigma}}},
                      {"condition_margin", s.spec.condition_margin},
                      {"per_point", points},
                      {"worst_point", fig.worst_point},
                      {"time_delay_margin_s", fig.time_delay_margin_s}};
  if (fig.damping) {
    j["closed_loop_min_damping"] = fig.damping->damping;
    j["closed_loop_min_damping_frequency_rad_s"] = fig.damping->frequency_rad_s;
  }
  if (worst) j["worst_point_analysis"] = report::l1_design_json(*worst, 1e-9);
  j["assumptions"] = {
      "Assumption 4 of the paper: |theta| <= theta_b and |sigma| <= sigma_b over the envelope "
      "(here: " +
          s.uncertainty_method + ")",
      "d_theta, d_sigma bound the rates of the true parameters; an instantaneous CG shift is a "
      "step "
      "(infinite rate at one instant): (35) with d = 0 still holds for piecewise-constant "
      "parameters inside the projection boxes, (42) assumes slowly varying lambda-hat (docs/method.md section 5)",
      "the actuators and the zero-order hold are not in the analysis; the closed-loop damping "
      "(linearised simulation) covers them"};
  return j;
}

// Series of a run for the plots, decimated to at most ~400 points.
nlohmann::json trace_json(const sim::SimResult& r) {
  const std::size_t step = std::max<std::size_t>(1, r.log.size() / 400);
  nlohmann::json t = {{"t", nlohmann::json::array()}};
  const char* names[] = {"p",           "q",           "r",           "alpha",
                         "beta",        "phi",         "p_cmd",       "q_cmd",
                         "r_cmd",       "aileron",     "elevator",    "rudder",
                         "sigma_hat_p", "sigma_hat_q", "sigma_hat_r", "prediction_error"};
  for (const char* n : names) t[n] = nlohmann::json::array();
  for (std::size_t k = 0; k < r.log.size(); k += step) {
    const sim::LogSample& s = r.log[k];
    t["t"].push_back(s.t_s);
    for (int j = 0; j < 3; ++j) {
      t[names[j]].push_back(s.x(3 + j) * kRadToDeg);
      t[names[3 + j]].push_back(s.x2_rad(j) * kRadToDeg);
      t[names[6 + j]].push_back(s.omega_cmd_rad_s(j) * kRadToDeg);
      t[names[9 + j]].push_back(s.surfaces_rad(j) * kRadToDeg);
      t[names[12 + j]].push_back(s.signals.sigma_hat(j) * kRadToDeg);
    }
    t["prediction_error"].push_back(s.signals.prediction_error_inf * kRadToDeg);
  }
  return t;
}

// ---- The run folder (README "Files") ----------------------------------------------------------
// `run` writes DIR/campaign/ (the campaign, intermediate output), DIR/report.json, DIR/report.html
// and DIR/manifest.json, which lists every file the program wrote there and, once both report
// files are in place, their sizes and SHA-256: a report.json and a report.html are one report
// only when the manifest's "report" entry says so. A later run removes only the files the manifest
// lists (and their temporaries) and refuses a folder holding anything else where it must write.
constexpr const char* kManifestName = "manifest.json";
constexpr const char* kFlownDesignName = "flown_design.json";
constexpr const char* kManifestKind = "l1andi run folder";

struct RunFolder {
  fs::path dir;
  bool had_manifest = false;
  std::set<std::string> files;  // relative paths the program wrote ("files")
  nlohmann::json report;        // the published pair's entry, or null
  std::vector<fs::path> stale;  // an earlier run's campaign files, removed before ours
};

// ".NAME.tmp.PID" or ".NAME.tmp.PID.K", the temporary of an OutputFile for NAME.
bool is_temporary_of(const std::string& entry, const std::string& name) {
  const std::string head = "." + name + ".tmp.";
  if (entry.rfind(head, 0) != 0 || entry.size() == head.size()) return false;
  int dots = 0;
  for (std::size_t i = head.size(); i < entry.size(); ++i) {
    const char c = entry[i];
    if (c == '.' && i > head.size() && entry[i - 1] != '.' && ++dots <= 1) continue;
    if (c < '0' || c > '9') return false;
  }
  return entry.back() != '.';
}

// A file name the manifest may list: a report file or a file directly in campaign/ (a hostile
// manifest must not make the program remove anything else).
bool manifest_name_ok(const std::string& rel) {
  if (rel == "report.json" || rel == "report.html" || rel == kFlownDesignName) return true;
  const std::string head = "campaign/";
  if (rel.rfind(head, 0) != 0) return false;
  const std::string name = rel.substr(head.size());
  return !name.empty() && name != "." && name != ".." && name.find('/') == std::string::npos &&
         name.find('\0') == std::string::npos;
}

nlohmann::json manifest_json(const RunFolder& f) {
  nlohmann::json j = {
      {"manifest", kManifestKind},
      {"version", 1},
      {"about",
       "the files l1andi run wrote in this folder; \"report\": report.json, report.html and "
       "flown_design.json of one run (their bytes and SHA-256), present only while all three "
       "are in place"},
      {"files", f.files}};
  if (!f.report.is_null()) j["report"] = f.report;
  return j;
}

// Checks the run folder before any work: every output a file that may be replaced, an existing
// manifest one of ours, and (when `campaign`) DIR/campaign absent, empty, or holding only files
// an earlier run listed (and their temporaries), which are then the `stale` files.
RunFolder inspect_run_folder(const std::string& out_dir, bool campaign) {
  RunFolder f;
  f.dir = out_dir;
  check_output_folder(out_dir);
  std::error_code ec;
  if (!fs::is_directory(f.dir, ec)) return f;
  for (const char* name : {"report.json", "report.html", kFlownDesignName, kManifestName}) {
    check_output_file((f.dir / name).string());
  }
  const std::string manifest = (f.dir / kManifestName).string();
  if (fs::exists(fs::symlink_status(manifest, ec))) {
    std::ifstream in(manifest, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const nlohmann::json m = nlohmann::json::parse(text, nullptr, false);
    bool ok = m.is_object() && m.value("manifest", nlohmann::json()) == kManifestKind &&
              m.contains("files") && m.at("files").is_array();
    if (ok) {
      for (const nlohmann::json& e : m.at("files")) {
        ok = ok && e.is_string() && manifest_name_ok(e.get<std::string>());
        if (ok) f.files.insert(e.get<std::string>());
      }
    }
    if (!ok) {
      throw Error("output", manifest +
                                ": is not the manifest of an l1andi run folder: refusing to "
                                "replace it (choose another -o)");
    }
    f.had_manifest = true;
    if (m.contains("report") && m.at("report").is_object()) f.report = m.at("report");
  }
  if (!campaign) return f;
  const fs::path folder = f.dir / "campaign";
  struct stat st {};
  if (::lstat(folder.c_str(), &st) != 0) {
    const int err = errno;
    if (err == ENOENT) return f;
    throw Error("output", system_error_text(folder.string(), "cannot inspect the folder", err));
  }
  if (S_ISLNK(st.st_mode)) {
    throw Error("output", folder.string() +
                              ": is a symbolic link: refusing to write or remove through it "
                              "(choose another -o)");
  }
  if (!S_ISDIR(st.st_mode)) {
    throw Error("output", folder.string() +
                              ": is not a folder (the run writes its campaign "
                              "there): refusing to replace it");
  }
  for (const fs::directory_entry& e : fs::directory_iterator(folder)) {
    const std::string name = e.path().filename().string();
    // The campaign's folder lock (FolderLock: a killed holder leaves it; the next taker takes
    // it over) is the program's own.
    bool ours = name == ".lock" && e.is_regular_file(ec) && !e.is_symlink(ec);
    if (e.is_regular_file(ec) && !e.is_symlink(ec)) {
      for (const std::string& rel : f.files) {
        if (rel.rfind("campaign/", 0) != 0) continue;
        const std::string own = rel.substr(9);
        ours = ours || name == own || is_temporary_of(name, own);
      }
    }
    if (!ours) {
      throw Error(
          "output",
          e.path().string() + ": " +
              (f.had_manifest ? "not written by an earlier run (not listed in " + manifest + ")"
                              : "in a folder that l1andi run did not write (no " + manifest + ")") +
              ": refusing to remove it (move it, or choose another -o)");
    }
    f.stale.push_back(e.path());
  }
  return f;
}

// The first write of the job: the folder, then the manifest with the files about to be written
// (the earlier report's entry kept: that pair is still in place), then the earlier run's
// campaign files removed.
void begin_run_folder(RunFolder& f, bool campaign) {
  std::error_code ec;
  fs::create_directories(f.dir, ec);
  if (ec) throw Error("output", f.dir.string() + ": cannot create the folder: " + ec.message());
  f.files.insert({"report.json", "report.html", kFlownDesignName});
  if (campaign) f.files.insert({"campaign/runs.jsonl", "campaign/summary.json"});
  write_output_file((f.dir / kManifestName).string(), manifest_json(f).dump(2) + "\n");
  for (const fs::path& p : f.stale) {
    if (!fs::remove(p, ec) && ec) {
      throw Error("output", p.string() + ": cannot remove an earlier run's file: " + ec.message());
    }
  }
  if (!f.stale.empty()) fs::remove(f.dir / "campaign", ec);  // empty now
}

// Adds what the campaign left in its folder (its log, its summary, anything else it keeps there)
// to the files of the manifest.
void record_campaign_files(RunFolder& f) {
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(f.dir / "campaign", ec)) {
    const std::string rel = "campaign/" + e.path().filename().string();
    if (e.is_regular_file(ec) && manifest_name_ok(rel)) f.files.insert(rel);
  }
}

// Publishes report.json, report.html and flown_design.json as one report, in one OutputGroup
// whose renames run while interruptions wait: first the manifest without a report entry, then the
// three files, then the manifest with their entry. A SIGKILL between two renames leaves a
// manifest without a "report" entry (no complete pair is claimed) or one describing the files in
// place; SIGINT, SIGTERM or SIGHUP before the renames leave the earlier report and its manifest
// as they were, and after them the new ones. (A separate write of the entry-less manifest before
// the group let an interruption between the two leave the earlier pair unclaimed.)
void publish_report(RunFolder& f, const std::string& json_text, const std::string& html_text,
                    const std::string& flown_design_text) {
  OutputGroup group;
  f.report = nullptr;
  group.add((f.dir / kManifestName).string()).write(manifest_json(f).dump(2) + "\n");
  group.add((f.dir / "report.json").string()).write(json_text);
  group.add((f.dir / "report.html").string()).write(html_text);
  group.add((f.dir / kFlownDesignName).string()).write(flown_design_text);
  auto entry = [](const std::string& text) {
    return nlohmann::json{{"bytes", text.size()}, {"sha256", sha256_hex(text)}};
  };
  f.report = {{"report.json", entry(json_text)},
              {"report.html", entry(html_text)},
              {kFlownDesignName, entry(flown_design_text)}};
  group.add((f.dir / kManifestName).string()).write(manifest_json(f).dump(2) + "\n");
  group.commit();
}

void add_requirement(nlohmann::json& reqs, const std::string& id, const std::string& text,
                     const std::string& verdict, const nlohmann::json& evidence) {
  reqs.push_back({{"id", id}, {"text", text}, {"verdict", verdict}, {"evidence", evidence}});
}

}  // namespace

nlohmann::json run_main_job(const MainJobOptions& o) {
  auto stage = [&](const std::string& s) {
    if (o.stage) o.stage(s);
  };
  const std::string started = utc_now();
  const design::Design d = design::read_design(o.design_path, o.overrides);
  if (o.warnings) o.warnings(d.warnings);
  stage("design " + o.design_path + " validated");
  const std::string out_dir = o.out_dir.empty()
                                  ? (fs::path("reports") / fs::path(o.design_path).stem()).string()
                                  : o.out_dir;
  // Every destination is checked before the work; the first write comes after the scenarios.
  RunFolder folder = inspect_run_folder(out_dir, d.campaign.has_value());
  const int threads = o.threads > 0
                          ? o.threads
                          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));

  nlohmann::json report = {{"report_schema_version", 3}};
  report["traceability"] = traceability(o, d, threads);
  report["traceability"]["started_utc"] = started;

  // The flight condition, stated once at the top of the report (the trims below are per CG).
  report["flight_condition"] = {
      {"airframe", d.airframe_model},
      {"airspeed_m_s", d.flight.airspeed_m_s},
      {"altitude_m", d.flight.altitude_m},
      {"flight_path_deg", d.flight.flight_path_rad * kRadToDeg},
      {"mass_kg", d.mass_kg},
      {"cg_offset_m", {d.cg.offset_m(0), d.cg.offset_m(1), d.cg.offset_m(2)}},
      {"trim_closing", airframe::to_string(d.flight.closing)},
      {"actuator_set", d.actuator_set}};

  stage("trim envelope");
  const app::TuningProblem setup = app::tuning_problem(d);
  nlohmann::json trims = nlohmann::json::array();
  for (const tune::EnvelopeTrim& t : setup.envelope) {
    const airframe::OperatingPoint& op = t.trim.point;
    trims.push_back(
        {{"point", t.name},
         {"cg_offset_m", {t.mass.cg_offset_m(0), t.mass.cg_offset_m(1), t.mass.cg_offset_m(2)}},
         {"status", airframe::to_string(t.trim.status)},
         {"residual_norm", t.trim.residual_norm},
         {"alpha_deg", std::atan2(op.x(2), op.x(0)) * kRadToDeg},
         {"surfaces_deg",
          {op.u.surfaces_rad(0) * kRadToDeg, op.u.surfaces_rad(1) * kRadToDeg,
           op.u.surfaces_rad(2) * kRadToDeg}},
         {"throttle", op.u.throttles.size() > 0 ? op.u.throttles(0) : 0.0}});
  }
  report["airframe"] = {{"model", d.airframe_model}, {"mass_kg", d.mass_kg}, {"trims", trims}};

  stage("L1 design analysis");
  const tune::ClosedLoopModel model = app::tuning_closed_loop(d, setup.spec);
  const tune::TuningFigures before =
      tune::evaluate_gains(setup.spec, setup.points, setup.start, 1e-9, &model);
  report["l1_design"] = l1_design_json(setup, setup.start, before);

  design::Design flown = d;
  std::string flown_gains = "design";
  // The figures of the gains that are flown: the tuned ones when the tuner converged (or used
  // its budget on a feasible point), else the design's. The requirements judge these.
  tune::TuningFigures flown_fig = before;
  if (o.skip_tune) {
    report["tuning"] = {{"skipped", "--skip-tune"}};
  } else {
    stage("tuning");
    const tune::TuneResult r = tune::tune(setup.spec, setup.points, setup.start, {}, &model);
    report["tuning"] =
        report::tune_summary_json(setup.spec, r, setup.uncertainty_method, setup.estimate);
    if (r.status == tune::TuneStatus::converged || r.status == tune::TuneStatus::max_evaluations) {
      flown = app::with_gains(d, r.after.gains);
      flown_gains = "tuned";
      flown_fig = r.after;
      report["l1_design_tuned"] = l1_design_json(setup, r.after.gains, r.after);
    }
  }
  report["flown_gains"] = flown_gains;

  nlohmann::json scenarios = nlohmann::json::object(), traces = nlohmann::json::object();
  const nlohmann::json& flown_l1 =
      report.contains("l1_design_tuned") ? report["l1_design_tuned"] : report["l1_design"];
  std::optional<double> bound42_x_deg_s;
  Bound42Context ctx42;
  ctx42.theta_b = setup.spec.uncertainty.theta_b;
  ctx42.sigma_b = setup.spec.uncertainty.sigma_b;
  ctx42.d_theta = setup.spec.uncertainty.d_theta;
  ctx42.d_sigma = setup.spec.uncertainty.d_sigma;
  ctx42.lambda_min = setup.spec.lambda_min;
  ctx42.condition_upper_envelope = flown_fig.condition_value_upper;
  if (flown_l1.contains("worst_point_analysis")) {
    const nlohmann::json& w = flown_l1["worst_point_analysis"];
    if (w.value("bound42_x", nlohmann::json()).is_number()) {
      bound42_x_deg_s = w["bound42_x"].get<double>() * kRadToDeg;
    }
    ctx42.Theta_mimo = w.value("Theta_mimo", 0.0);
  }
  const app::PreparedDesign prepared = app::prepare(flown);
  // Verdict of a bound against its simulated quantity: not_applicable when an assumption failed.
  auto bound_verdict = [](const nlohmann::json& assumptions, const std::string& bound,
                          double ratio) {
    for (const nlohmann::json& a : assumptions) {
      if (a.at("bound") == bound && !a.at("held").get<bool>()) return "not_applicable";
    }
    return ratio < 1.0 ? "holds" : "exceeded";
  };
  // The controller under review's status in every scenario, for the stability requirement.
  nlohmann::json l1andi_statuses = nlohmann::json::object();
  for (const design::ScenarioSpec& flown_s : flown.scenarios) {
    stage("scenario " + flown_s.name);
    design::ScenarioSpec s = flown_s;
    s.config.log_disturbance = true;  // δ for the bound-assumption checks
    nlohmann::json runs = nlohmann::json::array(), tr = nlohmann::json::object();
    std::vector<app::ScenarioRun> flown_runs;
    flown_runs.reserve(s.controllers.size());
    for (control::ControllerKind k : s.controllers) {
      flown_runs.push_back(app::run_scenario(flown, prepared, s, k));
      const app::ScenarioRun& run = flown_runs.back();
      nlohmann::json j = report::scenario_run_json(run);
      const nlohmann::json& m = j.at("metrics");
      const control::RateControllerParams rate = app::closed_loop_setup(flown, prepared, k).rate;
      std::vector<AssumptionCheck> checks =
          bound35_assumptions(run, rate, s.config.shift_time_s, s.config.shift_ramp_s);
      for (AssumptionCheck& c :
           bound42_assumptions(run, rate, prepared, ctx42, s.config.shift_time_s)) {
        checks.push_back(std::move(c));
      }
      nlohmann::json aj = nlohmann::json::array();
      for (const AssumptionCheck& c : checks) {
        nlohmann::json values = nlohmann::json::object();
        for (const MeasuredValue& v : c.values) {
          values[v.name] = {{"value", v.value}, {"unit", v.unit}};
        }
        aj.push_back({{"id", c.id},
                      {"bound", c.bound},
                      {"text", c.text},
                      {"held", c.held},
                      {"evidence", c.evidence},
                      {"values", values}});
      }
      j["assumptions"] = aj;
      if (m.at("bound35").is_number() && m.at("max_prediction_error").is_number()) {
        j["bound35_ratio"] =
            m.at("max_prediction_error").get<double>() / m.at("bound35").get<double>();
        j["bound35_verdict"] = bound_verdict(aj, "35", j["bound35_ratio"].get<double>());
      }
      // (42): ‖x_ref − x‖∞ ≤ γ1/√Γ at the worst envelope point of the flown gains (deg/s here).
      if (bound42_x_deg_s && m.at("max_reference_deviation_x").is_number()) {
        j["bound42_x_deg_s"] = *bound42_x_deg_s;
        j["bound42_ratio"] = m.at("max_reference_deviation_x").get<double>() / *bound42_x_deg_s;
        j["bound42_verdict"] = bound_verdict(aj, "42", j["bound42_ratio"].get<double>());
      }
      if (k == control::ControllerKind::l1andi) {
        l1andi_statuses[s.name] = {{"status", sim::to_string(run.result.status)},
                                   {"reason", run.result.reason.empty()
                                                  ? nlohmann::json()
                                                  : nlohmann::json(run.result.reason)}};
      }
      runs.push_back(j);
      tr[control::to_string(k)] = trace_json(run.result);
    }
    std::vector<const app::ScenarioRun*> ptrs;
    for (const app::ScenarioRun& r : flown_runs) ptrs.push_back(&r);
    nlohmann::json claims = nlohmann::json::array();
    for (const ClaimJudgement& c : judge_paper_claims(s, ptrs)) {
      nlohmann::json measured = nlohmann::json::array();
      for (const MeasuredValue& v : c.measured) {
        measured.push_back({{"name", v.name}, {"value", v.value}, {"unit", v.unit}});
      }
      claims.push_back({{"id", c.id},
                        {"claim", c.claim},
                        {"status", to_string(c.status)},
                        {"measured", measured},
                        {"threshold", c.threshold},
                        {"threshold_value", c.threshold_value},
                        {"explanation", c.explanation}});
    }
    scenarios[s.name] = {{"settings", report::scenario_json(s, prepared.actuators)},
                         {"runs", runs},
                         {"claims", claims}};
    traces[s.name] = tr;
  }
  report["scenarios"] = scenarios;
  report["paper_claims"] = {"NDI degrades strongly after the CG shift",
                            "MRAC oscillates at Gamma = 400", "L1-ANDI and L1 do not oscillate",
                            "L1-ANDI overshoots less than L1 and ANDI",
                            "L1 and MRAC estimates are much larger than L1-ANDI's"};

  // REQ-L1-16 and REQ-L1-DAMPING judge the flown gains; the design's own gains, when they are
  // not the flown ones, are an advisory finding (so a reviewer sees what the paper gains give).
  nlohmann::json requirements = nlohmann::json::array(), advisories = nlohmann::json::array();
  const double condition_limit = 1.0 - setup.spec.condition_margin;
  const std::string gains_words =
      flown_gains == "tuned" ? "tuned gains (flown)" : "design gains (flown)";
  add_requirement(requirements, "REQ-L1-16",
                  "The L1-norm condition (16) holds with the design margin at every envelope point "
                  "for the " +
                      gains_words + " (certified upper bound of ||H1||_L1 theta_b <= 1 - margin)",
                  flown_fig.condition_value_upper <= condition_limit ? "PASS" : "FAIL",
                  {{"gains", flown_gains},
                   {"condition_value_upper", flown_fig.condition_value_upper},
                   {"limit", condition_limit},
                   {"worst_point", flown_fig.worst_point}});
  // Built in, whatever the design file asks: the flown loop must be stable. Its linearisation
  // at the nominal trim (every non-neutral mode with Re s < 0, judged on the least damping over
  // all modes) and every scenario flown by L1-ANDI (none ends `unstable` or `diverged`).
  {
    bool stable = !flown_fig.damping || flown_fig.damping->stable;
    for (const auto& [name, st] : l1andi_statuses.items()) {
      const std::string v = st.at("status").get<std::string>();
      if (v == "unstable" || v == "diverged") stable = false;
    }
    nlohmann::json evidence = {{"gains", flown_gains}, {"scenario_status", l1andi_statuses}};
    if (flown_fig.damping) {
      evidence["linearised_stable"] = flown_fig.damping->stable;
      evidence["damping"] = flown_fig.damping->damping;
      evidence["frequency_rad_s"] = flown_fig.damping->frequency_rad_s;
    }
    add_requirement(requirements, "REQ-STABLE",
                    "The closed loop is stable for the " + gains_words +
                        " (built in): the linearised L1-ANDI loop at the nominal trim has no mode "
                        "with Re s >= 0, and no scenario flown by L1-ANDI ends unstable or diverged",
                    stable ? "PASS" : "FAIL", evidence);
  }
  if (setup.spec.zeta_min && flown_fig.damping) {
    add_requirement(
        requirements, "REQ-L1-DAMPING",
        "The linearised closed loop (L1-ANDI, " + gains_words + ") has least damping >= zeta_min",
        flown_fig.damping->damping >= *setup.spec.zeta_min ? "PASS" : "FAIL",
        {{"gains", flown_gains},
         {"damping", flown_fig.damping->damping},
         {"frequency_rad_s", flown_fig.damping->frequency_rad_s},
         {"limit", *setup.spec.zeta_min}});
  }
  if (flown_gains == "tuned") {
    const bool c_ok = before.condition_value_upper <= condition_limit;
    advisories.push_back(
        {{"id", "ADV-DESIGN-GAINS-16"},
         {"text", "The design file's own gains (not flown) against condition (16) with the margin"},
         {"finding", c_ok ? "would pass" : "would fail"},
         {"evidence",
          {{"condition_value_upper", before.condition_value_upper}, {"limit", condition_limit}}}});
    if (setup.spec.zeta_min && before.damping) {
      const bool z_ok = before.damping->damping >= *setup.spec.zeta_min;
      advisories.push_back(
          {{"id", "ADV-DESIGN-GAINS-DAMPING"},
           {"text",
            "The design file's own gains (not flown) against the closed-loop damping "
            "zeta_min of the linearised L1-ANDI loop"},
           {"finding", z_ok ? "would pass" : "would fail"},
           {"evidence",
            {{"damping", before.damping->damping},
             {"frequency_rad_s", before.damping->frequency_rad_s},
             {"limit", *setup.spec.zeta_min}}}});
    }
  }
  report["advisories"] = advisories;
  // The design as flown: the resolved document (overrides applied) with the flown gains and the
  // campaign's run count, so that `l1andi simulate flown_design.json --campaign-run K` replays
  // run K of this report's campaign exactly.
  const std::string flown_design_text = design::design_file_text(
      flown.campaign && o.runs ? design::with_campaign_runs(flown, *o.runs) : flown);
  const std::string flown_design_path = (fs::path(out_dir) / "flown_design.json").string();
  report["flown_design"] = {{"file", flown_design_path},
                            {"gains", flown_gains},
                            {"gains_sha256", campaign::gains_sha256(flown.rate_controller)},
                            {"replay", "l1andi simulate " + flown_design_path +
                                           " --campaign-run K [--controller KIND] [-o DIR]"}};
  begin_run_folder(folder, flown.campaign.has_value());
  if (flown.campaign) {
    stage("campaign");
    campaign::CampaignSpec c = *flown.campaign;
    if (o.runs) c.runs = *o.runs;
    report::FolderOptions co;
    co.out_dir = (fs::path(out_dir) / "campaign").string();
    co.threads = threads;
    const campaign::CampaignSettings settings = design::campaign_settings(flown, c);
    // The campaign's header states the flown gains.
    const campaign::CampaignHeader header = campaign::campaign_header(
        settings, sha256_hex(flown.resolved_json), flown.rate_controller,
        {flown_gains, report::override_texts(o.overrides)});
    const app::DesignCaseFlyer flyer(flown, c);
    const nlohmann::json summary = report::fly_campaign_folder(flyer, settings, header, co);
    record_campaign_files(folder);
    report["campaign"] = summary;
    // Every worst run is replayable from the flown design written beside the report.
    for (nlohmann::json& q : report["campaign"]["requirements"]) {
      for (nlohmann::json& w : q["worst_runs"]) {
        w["replay_command"] = "l1andi simulate " + flown_design_path + " --campaign-run " +
                              std::to_string(w.at("run").get<long>()) + " --controller " +
                              q.at("controller").get<std::string>();
      }
    }
    // Per-run values of the requirement metrics and the CG shift size, for the report's plots.
    nlohmann::json plots = {{"cg_shift_norm_m", nlohmann::json::array()},
                            {"metrics", nlohmann::json::object()}};
    const std::string log_path = (fs::path(co.out_dir) / "runs.jsonl").string();
    std::ifstream log(log_path, std::ios::binary);
    if (!log) {
      const int err = errno;
      throw Error("output", system_error_text(log_path, "cannot open the campaign log", err));
    }
    std::string line;
    std::getline(log, line);  // header
    const Vec3 nominal_shift = design::find_scenario(flown, c.scenario).config.cg_after_m;
    while (std::getline(log, line)) {
      const nlohmann::json run = nlohmann::json::parse(line);
      const nlohmann::json& k = run.at("case");
      Vec3 dr = nominal_shift;
      const char* axes[] = {"cg_shift_x_m", "cg_shift_y_m", "cg_shift_z_m"};
      for (int a = 0; a < 3; ++a) {
        if (k.contains(axes[a])) dr(a) = k.at(axes[a]).get<double>();
      }
      plots["cg_shift_norm_m"].push_back(dr.norm());
      for (const nlohmann::json& res : run.at("results")) {
        for (const campaign::Requirement& q : c.requirements) {
          const nlohmann::json::json_pointer ptr(q.metric);
          const bool has = res.contains("metrics") && res.at("metrics").contains(ptr);
          plots["metrics"][q.id][res.at("controller").get<std::string>()].push_back(
              has ? res.at("metrics").at(ptr) : nlohmann::json());
        }
      }
    }
    traces["__campaign"] = plots;
    for (const nlohmann::json& q : summary.at("requirements")) {
      if (q.at("controller") != "l1andi") continue;  // the controller under review
      add_requirement(requirements, q.at("id").get<std::string>(), q.at("text").get<std::string>(),
                      q.at("verdict").get<std::string>(),
                      {{"pass_count", q.at("pass_count")},
                       {"runs", q.at("runs")},
                       {"lower_bound", q.at("lower_bound")},
                       {"confidence", q.at("confidence")},
                       {"probability", q.at("probability")}});
    }
  }
  long pass = 0, fail = 0, inconclusive = 0;
  nlohmann::json failing = nlohmann::json::array();
  for (const nlohmann::json& q : requirements) {
    const std::string v = q.at("verdict").get<std::string>();
    if (v == "PASS") ++pass;
    if (v == "FAIL") {
      ++fail;
      failing.push_back(q.at("id"));
    }
    if (v == "INCONCLUSIVE") ++inconclusive;
  }
  report["verdict"] = {{"overall", fail > 0           ? "FAIL"
                                   : inconclusive > 0 ? "INCONCLUSIVE"
                                                      : "PASS"},
                       {"pass", pass},
                       {"fail", fail},
                       {"inconclusive", inconclusive},
                       {"failing", failing}};
  report["requirements"] = requirements;
  report["limitations"] = {
      "The airframe is the public GARTEUR RCAM, not the paper's aircraft (CATIA/Xflow data are not "
      "public): figures are comparable in kind, not in value.",
      "Table 1 of the paper (omega_p, omega_q, omega_r and the outer-loop omega, xi) is missing; "
      "the "
      "design file's choices and rationale are used.",
      "RCAM data marked unconfirmed in airframes.md (e.g. the throttle rate limit) are flagged "
      "`confirmed: false` in the actuator table.",
      "The bounds (35) and (42) do not model actuators, sampling or delay; the campaign and the "
      "linearised damping do.",
      "Requirements REQ-L1-16 and REQ-L1-DAMPING judge the gains that are flown: the tuned gains "
      "when the tuner converged, else the design file's. The design file's own gains are then "
      "shown as advisory findings (ADV-DESIGN-GAINS-*), not as requirements, so a reviewer sees "
      "whether the paper's gains would pass.",
      "The paper's claims are judged per scenario with fixed thresholds (reproduced, "
      "not_reproduced, not_applicable); a claim is not_applicable where the scenario does not "
      "fly the controllers it compares or the controller the paper says is better leaves the "
      "envelope.",
      "A bound whose assumptions did not hold in a run (see each run's assumptions; the true "
      "uncertainty is witnessed with lambda = 1, theta = 0, sigma = delta, a sufficient test) is "
      "reported as not applicable for that run, not as holding."};
  report["traceability"]["finished_utc"] = utc_now();

  stage("report");
  publish_report(folder, report.dump(2) + "\n", render_html(report, traces),
                 flown_design_text);
  return report;
}

}  // namespace l1andi::job
