#include "simulate_command.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "campaign_internal.hpp"
#include "cli_options.hpp"
#include "l1andi/app/campaign_flyer.hpp"
#include "l1andi/app/scenario_run.hpp"
#include "l1andi/campaign/campaign.hpp"
#include "l1andi/design/campaign_settings.hpp"
#include "l1andi/report/campaign_json.hpp"
#include "l1andi/core/error.hpp"
#include "l1andi/core/inert_text.hpp"
#include "l1andi/core/output_file.hpp"
#include "l1andi/design/json_input.hpp"
#include "l1andi/report/json_results.hpp"
#include "l1andi/report/simulation_results.hpp"
#include "load_design.hpp"

namespace l1andi::cli {
namespace {

// A progress line on stderr, only on a terminal and only for runs longer than a second.
class Progress {
 public:
  Progress(const std::string& label, double duration_s)
      : label_(inert_text(label)),  // scenario names come from the design
        duration_(duration_s),
        tty_(isatty(fileno(stderr)) != 0),
        start_(std::chrono::steady_clock::now()) {}
  void operator()(double t) {
    if (!tty_) return;
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (wall < 1.0) return;
    shown_ = true;
    std::fprintf(stderr, "\r%s: t = %5.1f / %.1f s (%3.0f %%), %.1f s elapsed", label_.c_str(), t,
                 duration_, 100.0 * t / duration_, wall);
    std::fflush(stderr);
  }
  ~Progress() {
    if (shown_) std::fprintf(stderr, "\n");
  }

 private:
  std::string label_;
  double duration_;
  bool tty_, shown_ = false;
  std::chrono::steady_clock::time_point start_;
};

// `--campaign-run K`: run K of the design's /campaign, as the campaign flew it. --controller
// restricts it to one controller (that controller's result object is the log line's), -o writes
// each controller's time histories; --scenario may only name the campaign's scenario and --list
// does not combine: no option is ever ignored.
int replay_campaign_run(const SimulateOptions& o) {
  if (o.list) throw design::InputError("--list", "", "cannot be combined with --campaign-run");
  const design::Design d = load_campaign_design(o.design, o.sets);
  campaign::CampaignSpec c = *d.campaign;
  if (!o.scenario.empty() && o.scenario != c.scenario) {
    throw design::InputError("--scenario", "",
                             "the campaign flies scenario '" + c.scenario + "', not '" +
                                 o.scenario + "': a campaign run replays its own scenario");
  }
  const long run = *o.campaign_run;
  if (run < 0 || run >= c.runs) {
    throw design::InputError(
        o.design, "/campaign/runs",
        "run " + std::to_string(run) + " is outside 0 ... " + std::to_string(c.runs - 1));
  }
  if (o.controller != "all") c.controllers = {control::controller_kind(o.controller)};
  // Every destination is checked before the flight; the CSVs are published together (all or
  // none) once the whole line is known.
  auto csv_path = [&](control::ControllerKind k) {
    return (std::filesystem::path(o.output_dir) /
            ("campaign_run_" + std::to_string(run) + "_" + control::to_string(k) + ".csv"))
        .string();
  };
  if (!o.output_dir.empty()) {
    check_output_folder(o.output_dir);
    if (std::filesystem::is_directory(o.output_dir)) {
      for (control::ControllerKind k : design::campaign_controllers(d, c)) {
        check_output_file(csv_path(k));
      }
    }
  }
  std::vector<std::pair<std::string, std::string>> csvs;
  const app::DesignCaseFlyer flyer(d, c, [&](control::ControllerKind k, const sim::SimResult& r) {
    if (!o.output_dir.empty()) csvs.emplace_back(csv_path(k), report::run_csv(r));
  });
  const nlohmann::json line =
      report::run_record_json(campaign::fly_run(flyer, design::campaign_settings(d, c), run));
  if (!o.output_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(o.output_dir, ec);
    if (ec) {
      throw Error("output", o.output_dir + ": cannot create the folder: " + ec.message());
    }
    OutputGroup group;
    for (const auto& [path, text] : csvs) group.add(path).write(text);
    group.commit();
  }
  std::cout << line.dump() << "\n";
  return 0;
}

}  // namespace

CLI::App* add_simulate_command(CLI::App& app, SimulateOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "simulate",
      "Fly one of the design's scenarios (/scenarios) in closed loop for one controller or all of "
      "the scenario's: prints {\"scenario\", \"runs\": [{\"controller\", \"status\", "
      "\"metrics\", \"closed_loop_min_damping\", …}]}; with -o writes "
      "DIR/<scenario>_<controller>.csv (time, states, commands, surfaces, estimates; units in "
      "the column names).");
  cmd->add_option("DESIGN", o.design, "design file (designs/*.json)")->required();
  cmd->add_option("--scenario", o.scenario, "scenario name (a key of /scenarios)");
  cmd->add_option("--controller", o.controller,
                  "l1andi, ndi, andi, l1, mrac, or all (the scenario's list; default)")
      ->check(CLI::IsMember({"l1andi", "ndi", "andi", "l1", "mrac", "all"}));
  cmd->add_option("-o,--output", o.output_dir, "folder for the CSV logs (created if missing)");
  cmd->add_option(
      "--set", o.sets,
      "override any design value: /json/pointer=VALUE (VALUE as JSON, else a string); repeatable");
  cmd->add_flag("--list", o.list, "list the design's scenarios and exit");
  cmd->add_option("--campaign-run", o.campaign_run,
                  "replay run K (0-based) of the design's /campaign exactly: prints its runs.jsonl "
                  "line; with --controller only that controller's result, with -o its time "
                  "histories as DIR/campaign_run_K_<controller>.csv")
      ->transform(whole_number<long>());
  return cmd;
}

int run_simulate(const SimulateOptions& o) {
  if (o.campaign_run) return replay_campaign_run(o);
  const design::Design d = load_design(o.design, design::parse_overrides(o.sets));
  if (o.list) {
    nlohmann::json j = nlohmann::json::array();
    for (const design::ScenarioSpec& s : d.scenarios) {
      j.push_back(
          {{"name", s.name}, {"description", s.description}, {"paper_figures", s.paper_figures}});
    }
    write_stdout(j.dump(2) + "\n");
    return 0;
  }
  if (o.scenario.empty()) {
    throw design::InputError(o.design, "/scenarios", "choose a scenario with --scenario NAME");
  }
  const design::ScenarioSpec& spec = design::find_scenario(d, o.scenario);
  std::vector<control::ControllerKind> kinds =
      o.controller == "all"
          ? spec.controllers
          : std::vector<control::ControllerKind>{control::controller_kind(o.controller)};
  const auto csv_path = [&](control::ControllerKind k) {
    return (std::filesystem::path(o.output_dir) /
            (spec.name + "_" + control::to_string(k) + ".csv"))
        .string();
  };
  // Every destination is checked before the work; the CSVs are published together at the end
  // (an error or an interruption before then leaves none of them).
  if (!o.output_dir.empty()) {
    check_output_folder(o.output_dir);
    if (std::filesystem::is_directory(o.output_dir)) {
      for (control::ControllerKind k : kinds) check_output_file(csv_path(k));
    }
    std::error_code ec;
    std::filesystem::create_directories(o.output_dir, ec);
    if (ec) {
      throw Error("output", o.output_dir + ": cannot create the folder: " + ec.message());
    }
  }
  const app::PreparedDesign prepared = app::prepare(d);
  nlohmann::json runs = nlohmann::json::array();
  OutputGroup csvs;
  for (control::ControllerKind k : kinds) {
    Progress progress(spec.name + " / " + control::to_string(k), spec.config.duration_s);
    const app::ScenarioRun run =
        app::run_scenario(d, prepared, spec, k, [&](double t) { progress(t); });
    nlohmann::json j = report::scenario_run_json(run);
    if (!o.output_dir.empty()) {
      const std::string path = csv_path(k);
      csvs.add(path).write(report::run_csv(run.result));
      j["csv"] = path;
    }
    runs.push_back(j);
  }
  csvs.commit();
  // simulate flies the design file's gains (with any --set): said aloud, with the hash the
  // campaign header and the report use.
  const nlohmann::json out = {{"design", o.design},
                              {"gains",
                               {{"source", "design"},
                                {"hash", campaign::gains_sha256(d.rate_controller)}}},
                              {"scenario", spec.name},
                              {"settings", report::scenario_json(spec, prepared.actuators)},
                              {"runs", runs}};
  write_stdout(out.dump(2) + "\n");
  return 0;
}

}  // namespace l1andi::cli
