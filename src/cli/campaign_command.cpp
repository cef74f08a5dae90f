#include "campaign_command.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>

#include "campaign_internal.hpp"
#include "cli_options.hpp"
#include "exit_codes.hpp"
#include "l1andi/app/campaign_flyer.hpp"
#include "l1andi/campaign/campaign.hpp"
#include "l1andi/core/inert_text.hpp"
#include "l1andi/core/sha256.hpp"
#include "l1andi/design/campaign_settings.hpp"
#include "l1andi/design/design_file.hpp"
#include "l1andi/design/json_input.hpp"
#include "l1andi/report/campaign_json.hpp"
#include "load_design.hpp"

namespace l1andi::cli {

design::Design load_campaign_design(const std::string& path,
                                    const std::vector<design::Override>& overrides,
                                    bool print_warnings) {
  design::Design d = load_design(path, overrides, print_warnings);
  if (!d.campaign)
    throw design::InputError(path, "/campaign", "the design has no campaign section");
  return d;
}

design::Design load_campaign_design(const std::string& path, const std::vector<std::string>& sets,
                                    bool print_warnings) {
  return load_campaign_design(path, design::parse_overrides(sets), print_warnings);
}

campaign::CampaignSpec campaign_spec_of(const design::Design& d, const CampaignOptionsCli& o) {
  campaign::CampaignSpec c = *d.campaign;
  if (o.runs) {
    check_run_count(*o.runs, o.force);
    c.runs = *o.runs;
  }
  if (o.seed) c.seed = *o.seed;
  if (!o.controllers.empty()) {
    c.controllers.clear();
    for (const std::string& k : o.controllers) {
      if (k == "all") {
        c.controllers.clear();
        break;
      }
      c.controllers.push_back(control::controller_kind(k));
    }
  }
  return c;
}

campaign::CampaignHeader campaign_header_of(const design::Design& d,
                                            const campaign::CampaignSettings& s,
                                            const std::string& gains_source,
                                            const std::vector<design::Override>& overrides) {
  return campaign::campaign_header(s, sha256_hex(d.resolved_json), d.rate_controller,
                                   {gains_source, report::override_texts(overrides)});
}

namespace {

// A SLURM array variable: a decimal integer >= 0, or nothing when it is not set.
std::optional<long> slurm_variable(const char* name) {
  const char* v = std::getenv(name);
  if (v == nullptr) return std::nullopt;
  const std::string text = v;
  if (text.empty() || text.size() > 9 ||
      text.find_first_not_of("0123456789") != std::string::npos) {
    throw design::InputError("--shard", "",
                             std::string("slurm: ") + name + "='" + text +
                                 "' is not an array index (expected an integer >= 0)");
  }
  return std::stol(text);
}

// --shard slurm: this task's K/N in its SLURM job array, whether the array counts from 0 or 1
// (or any first index): K = SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN, N = MAX - MIN + 1; an
// array with a step or gaps is refused. `how` says where K/N came from, for the shard's line.
void shard_from_slurm(int& k, int& n, std::string& how) {
  const std::optional<long> id = slurm_variable("SLURM_ARRAY_TASK_ID");
  if (!id) {
    throw design::InputError("--shard", "",
                             "slurm: SLURM_ARRAY_TASK_ID is not set: not a task of a SLURM job "
                             "array (sbatch --array=0-N-1 or 1-N), use --shard K/N");
  }
  const std::optional<long> min = slurm_variable("SLURM_ARRAY_TASK_MIN"),
                            max = slurm_variable("SLURM_ARRAY_TASK_MAX"),
                            count = slurm_variable("SLURM_ARRAY_TASK_COUNT"),
                            step = slurm_variable("SLURM_ARRAY_TASK_STEP");
  if (!min || !max) {
    throw design::InputError(
        "--shard", "",
        "slurm: SLURM_ARRAY_TASK_MIN and SLURM_ARRAY_TASK_MAX are needed (they "
        "tell a 0-based array from a 1-based one); use --shard K/N");
  }
  const std::string range = std::to_string(*min) + "-" + std::to_string(*max);
  if (*id < *min || *id > *max) {
    throw design::InputError("--shard", "",
                             "slurm: SLURM_ARRAY_TASK_ID=" + std::to_string(*id) +
                                 " is outside the array " + range +
                                 " (SLURM_ARRAY_TASK_MIN-SLURM_ARRAY_TASK_MAX)");
  }
  const long span = *max - *min + 1;
  if ((step && *step != 1) || (count && *count != span)) {
    throw design::InputError(
        "--shard", "",
        "slurm: the array " + range + " is not contiguous (SLURM_ARRAY_TASK_COUNT=" +
            (count ? std::to_string(*count) : std::string("unset")) +
            ", SLURM_ARRAY_TASK_STEP=" + (step ? std::to_string(*step) : std::string("unset")) +
            "): number the tasks 0-N-1 or 1-N without a step, or use --shard K/N");
  }
  k = static_cast<int>(*id - *min);
  n = static_cast<int>(span);
  how = " (SLURM array task " + std::to_string(*id) + " of " + range + ")";
}

// "K/N" with K counted from 0 (0 <= K < N), or "slurm" (shard_from_slurm); empty: one shard.
// SLURM's variables are read only for "slurm", never implicitly.
void parse_shard(const std::string& s, int& k, int& n, std::string& how) {
  if (s.empty()) return;
  if (s == "slurm") {
    shard_from_slurm(k, n, how);
    return;
  }
  const std::size_t slash = s.find('/');
  try {
    std::size_t a = 0, b = 0;
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    k = std::stoi(s.substr(0, slash), &a);
    n = std::stoi(s.substr(slash + 1), &b);
    if (a != slash || b != s.size() - slash - 1) throw std::invalid_argument("trailing");
  } catch (const std::exception&) {
    throw design::InputError(
        "--shard", "", "expected K/N (K counted from 0: 0 <= K < N) or slurm, got '" + s + "'");
  }
  if (n < 1 || k < 0 || k >= n) {
    throw design::InputError("--shard", "",
                             "expected K/N with 0 <= K < N (K counted from 0), got '" + s + "'");
  }
}

std::string describe_overrides(const std::vector<design::Override>& v) {
  if (v.empty()) return "no --set";
  std::string t;
  for (const design::Override& o : v) {
    t += (t.empty() ? "" : " ") + std::string("--set ") + o.pointer + "=" + o.value.dump();
  }
  return t;
}

std::string describe_controllers(const std::vector<control::ControllerKind>& v) {
  std::string t;
  for (control::ControllerKind k : v) t += (t.empty() ? "" : ", ") + std::string(to_string(k));
  return t;
}

}  // namespace

int summary_exit_code(const nlohmann::json& summary, const char* command) {
  std::string failing;
  for (const nlohmann::json& q : summary.at("requirements")) {
    if (q.at("verdict") != "FAIL") continue;
    failing += (failing.empty() ? "" : ", ") + q.at("id").get<std::string>() + " (" +
               q.at("controller").get<std::string>() + ")";
  }
  if (failing.empty()) return kExitOk;
  // Requirement ids come from the design: made inert before they reach a terminal.
  std::fprintf(stderr, "l1andi %s: verdict FAIL: %s: exit %d\n", command,
               inert_text(failing).c_str(), kExitVerdictFailed);
  return kExitVerdictFailed;
}

std::function<void(const campaign::Progress&)> terminal_progress(bool& shown, const char* label) {
  if (isatty(fileno(stderr)) == 0) return {};
  return [&shown, label](const campaign::Progress& p) {
    const double rate = p.seconds > 0 ? p.done / p.seconds : 0.0;
    const double eta = rate > 0 ? (p.total - p.done) / rate : 0.0;
    std::fprintf(stderr, "\r%s: %ld/%ld runs, %.1f runs/s, ETA %.0f s, failures %ld   ", label,
                 p.done, p.total, rate, eta, p.failures);
    std::fflush(stderr);
    shown = true;
  };
}

#ifndef L1ANDI_HAVE_MPI
int run_campaign_mpi(const CampaignOptionsCli&) {
  throw design::InputError("--mpi", "",
                           "this l1andi was built without MPI (no MPI found by CMake); use "
                           "--shard K/N and l1andi merge");
}
#endif

CLI::App* add_campaign_command(CLI::App& app, CampaignOptionsCli& o) {
  CLI::App* cmd = app.add_subcommand(
      "campaign",
      "Monte Carlo campaign of the design's /campaign section: draws each case (Philox, by seed "
      "and run index), trims, flies the scenario with each controller, judges the requirements; "
      "writes DIR/runs.jsonl (one line per run) and DIR/summary.json, prints the summary.");
  cmd->add_option("DESIGN", o.design, "design file with a /campaign section")->required();
  cmd->add_option("-o,--output", o.output_dir, "campaign folder")->required();
  cmd->add_option("--runs", o.runs, "number of cases N (overrides /campaign/runs)")
      ->transform(whole_number<long>());
  cmd->add_option("--seed", o.seed, "campaign seed (overrides /campaign/seed)")
      ->transform(whole_number<unsigned long long>());
  cmd->add_option("--threads", o.threads, "worker threads (default: all cores)")
      ->transform(whole_number<int>());
  cmd->add_option("--shard", o.shard,
                  "K/N: fly slice K of N disjoint slices, the runs i with i mod N = K, K counted "
                  "from 0 (0 <= K < N); or 'slurm': K and N from this task of a SLURM job array "
                  "(K = SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN, N = MAX - MIN + 1: arrays "
                  "numbered from 0 or from 1). Without --shard SLURM variables are ignored. A "
                  "shard's verdicts are provisional (exit 0); `merge` judges the campaign");
  cmd->add_flag("--resume", o.resume, "continue an interrupted campaign in the same folder");
  cmd->add_flag("--mpi", o.mpi,
                "under mpirun -n R: rank r flies shard r/R into DIR/mpi/, rank 0 merges them into "
                "DIR (threads per rank default: the node's cores / its ranks)");
  cmd->add_flag("--force", o.force, "allow --runs above 100000");
  one_value_each(cmd->add_option("--controller", o.controllers,
                                 "controllers to fly (repeatable; default all)"))
      ->check(CLI::IsMember({"l1andi", "ndi", "andi", "l1", "mrac", "all"}));
  one_value_each(cmd->add_option("--set", o.sets,
                                 "override any design value: /json/pointer=VALUE; repeatable"));
  return cmd;
}

CLI::App* add_merge_command(CLI::App& app, CampaignOptionsCli& o) {
  CLI::App* cmd = app.add_subcommand(
      "merge",
      "Combine the shard folders of one campaign into one (runs.jsonl + summary.json), "
      "the same result as an unsharded campaign; prints the summary. The runs, seed, "
      "controllers and --set overrides are read from the shards' headers; every shard must be "
      "there and complete unless --partial.");
  cmd->add_option("DESIGN", o.design, "the campaign's design file")->required();
  cmd->add_option("DIRS", o.merge_dirs, "shard folders")->required();
  cmd->add_option("-o,--output", o.output_dir, "merged folder")->required();
  cmd->add_flag("--partial", o.partial,
                "merge what there is: missing or incomplete shards and corrupt lines are left "
                "out (named on stderr); the summary says \"partial\": true, and its verdicts "
                "are over the runs merged (FAIL: exit 1, else 0)");
  cmd->add_option("--runs", o.runs, "optional cross-check: the shards' number of runs")
      ->transform(whole_number<long>());
  cmd->add_flag("--force", o.force, "accepted for compatibility (the runs come from the shards)");
  cmd->add_option("--seed", o.seed, "optional cross-check: the shards' seed")
      ->transform(whole_number<unsigned long long>());
  one_value_each(cmd->add_option("--controller", o.controllers,
                                 "optional cross-check: the shards' controllers"))
      ->check(CLI::IsMember({"l1andi", "ndi", "andi", "l1", "mrac", "all"}));
  one_value_each(
      cmd->add_option("--set", o.sets, "optional cross-check: the shards' --set overrides"));
  return cmd;
}

int run_campaign_cli(const CampaignOptionsCli& o) {
  if (o.mpi) return run_campaign_mpi(o);
  const design::Design d = load_campaign_design(o.design, o.sets);
  const campaign::CampaignSpec c = campaign_spec_of(d, o);
  const campaign::CampaignSettings settings = design::campaign_settings(d, c);
  report::FolderOptions opt;
  opt.out_dir = o.output_dir;
  opt.threads = o.threads;
  opt.resume = o.resume;
  std::string how;
  parse_shard(o.shard, opt.shard_index, opt.shard_count, how);
  bool shown = false;
  opt.progress = terminal_progress(shown, "campaign");
  const app::DesignCaseFlyer flyer(d, c);
  // The design's gains ("design"), with the command line's overrides.
  const nlohmann::json summary = report::fly_campaign_folder(
      flyer, settings, campaign_header_of(d, settings, "design", design::parse_overrides(o.sets)),
      opt);
  if (shown) std::fprintf(stderr, "\n");
  std::cout << summary.dump(2) << "\n";
  std::cout.flush();  // the summary before the verdict line on stderr
  if (opt.shard_count > 1) {
    // One shard does not judge the campaign: its verdicts are over part of the runs.
    std::fprintf(stderr,
                 "l1andi campaign: shard %d/%d%s: verdicts over its %ld of the campaign's %ld "
                 "runs are provisional (exit 0); `l1andi merge` of all shards judges the "
                 "campaign\n",
                 opt.shard_index, opt.shard_count, how.c_str(), summary.at("runs").get<long>(),
                 summary.at("campaign_runs").get<long>());
    return kExitOk;
  }
  return summary_exit_code(summary, "campaign");
}

int run_merge_cli(const CampaignOptionsCli& o) {
  // The campaign as its shards recorded it; the options, when given, only cross-check it.
  const report::LoggedCampaign logged = report::read_logged_campaign(
      (std::filesystem::path(o.merge_dirs.at(0)) / "runs.jsonl").string());
  const std::vector<design::Override>& overrides = logged.overrides;
  if (!o.sets.empty()) {
    const std::vector<design::Override> given = design::parse_overrides(o.sets);
    bool same = given.size() == overrides.size();
    for (std::size_t i = 0; same && i < given.size(); ++i) {
      same = given[i].pointer == overrides[i].pointer && given[i].value == overrides[i].value;
    }
    if (!same) {
      throw design::InputError("--set", "",
                               "the shards were flown with " + describe_overrides(overrides) +
                                   ", the command gives " + describe_overrides(given));
    }
  }
  const design::Design d = load_campaign_design(o.design, overrides);
  if (o.runs && *o.runs != logged.runs) {
    throw design::InputError("--runs", "",
                             "the shards were flown with " + std::to_string(logged.runs) +
                                 " runs, --runs gives " + std::to_string(*o.runs));
  }
  if (o.seed && *o.seed != logged.seed) {
    throw design::InputError("--seed", "",
                             "the shards were flown with seed " + std::to_string(logged.seed) +
                                 ", --seed gives " + std::to_string(*o.seed));
  }
  if (!o.controllers.empty()) {
    CampaignOptionsCli only_controllers = o;
    only_controllers.runs.reset();
    only_controllers.seed.reset();
    const std::vector<control::ControllerKind> given =
        design::campaign_controllers(d, campaign_spec_of(d, only_controllers));
    if (given != logged.controllers) {
      throw design::InputError("--controller", "",
                               "the shards fly " + describe_controllers(logged.controllers) +
                                   ", --controller gives " + describe_controllers(given));
    }
  }
  campaign::CampaignSpec c = *d.campaign;
  c.runs = logged.runs;
  c.seed = logged.seed;
  c.controllers = logged.controllers;
  const campaign::CampaignSettings settings = design::campaign_settings(d, c);
  report::MergeOptions m;
  m.partial = o.partial;
  std::vector<std::string> notes;
  m.note = [&notes](const std::string& note) { notes.push_back(note); };
  const nlohmann::json summary = report::merge_campaigns(
      o.merge_dirs, o.output_dir, settings,
      campaign_header_of(d, settings, logged.gains_source, logged.overrides), m);
  std::cout << summary.dump(2) << "\n";
  std::cout.flush();
  for (const std::string& note : notes) {
    std::fprintf(stderr, "l1andi merge: partial: %s\n", note.c_str());
  }
  if (summary.at("partial").get<bool>()) {
    // Reported, and a FAIL among these runs is exit 1; PASS or INCONCLUSIVE over part of the
    // runs is exit 0 with this line: the summary says "partial": true.
    std::fprintf(stderr,
                 "l1andi merge: partial: %ld of the campaign's %ld runs merged: the verdicts are "
                 "over these runs only\n",
                 summary.at("runs").get<long>(), summary.at("campaign_runs").get<long>());
  }
  return summary_exit_code(summary, "merge");
}

}  // namespace l1andi::cli
