#include "run_command.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "cli_options.hpp"
#include "exit_codes.hpp"
#include "l1andi/campaign/campaign.hpp"
#include "l1andi/core/folder_lock.hpp"
#include "l1andi/core/inert_text.hpp"
#include "l1andi/core/output_file.hpp"
#include "l1andi/design/json_input.hpp"
#include "l1andi/job/main_job.hpp"
#include "report_error.hpp"

namespace l1andi::cli {

CLI::App* add_run_command(CLI::App& app, RunOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "run",
      "The main job: validate the design, trim the envelope, analyse the L1 design, tune, fly "
      "every scenario with every controller, run the campaign, and write report.json and "
      "report.html (default folder reports/<design name>/). Prints the verdict JSON.");
  cmd->add_option("DESIGN", o.design, "design file (default designs/rcam_cruise.json)");
  cmd->add_option("-o,--output", o.output_dir, "report folder (default reports/<design name>)");
  cmd->add_option("--runs", o.runs, "campaign runs (default: the design's /campaign/runs)")
      ->transform(whole_number<long>());
  cmd->add_flag("--skip-tune", o.skip_tune, "fly the design's own gains; no tuning");
  cmd->add_flag("--force", o.force, "allow --runs above 100000");
  cmd->add_option("--threads", o.threads, "campaign threads (default: all cores)")
      ->transform(whole_number<int>());
  one_value_each(cmd->add_option("--set", o.sets,
                                 "override any design value: /json/pointer=VALUE; repeatable"));
  return cmd;
}

int run_main_job_cli(const RunOptions& o) {
  job::MainJobOptions m;
  m.design_path = o.design;
  m.overrides = design::parse_overrides(o.sets);
  m.out_dir =
      o.output_dir.empty()
          ? (std::filesystem::path("reports") / std::filesystem::path(o.design).stem()).string()
          : o.output_dir;
  const FolderLock lock(m.out_dir);  // the whole job; a second `run` on the folder is refused
  campaign::check_spill_location(m.out_dir);
  if (o.runs) check_run_count(*o.runs, o.force);
  m.runs = o.runs;
  m.skip_tune = o.skip_tune;
  m.threads = o.threads;
  m.command_line = o.command_line;
  const auto start = std::chrono::steady_clock::now();
  m.stage = [&](const std::string& s) {
    const double t =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::fprintf(stderr, "l1andi run: [%6.1f s] %s\n", t, inert_text(s).c_str());
  };
  m.warnings = report_warnings;
  const nlohmann::json r = job::run_main_job(m);
  write_stdout(
      nlohmann::json{{"verdict", r.at("verdict")}, {"requirements", r.at("requirements")}}.dump(2) +
      "\n");
  // report.json and report.html are complete on disk (run_main_job renamed them into place).
  // FAIL is exit 1; INCONCLUSIVE is not a failure (exit 0, the verdict says it).
  const nlohmann::json& v = r.at("verdict");
  if (v.at("overall") != "FAIL") return kExitOk;
  std::string ids;
  for (const nlohmann::json& id : v.at("failing"))
    ids += (ids.empty() ? "" : ", ") + id.get<std::string>();
  std::fprintf(stderr, "l1andi run: verdict FAIL (%s): exit %d\n", inert_text(ids).c_str(),
               kExitVerdictFailed);
  return kExitVerdictFailed;
}

}  // namespace l1andi::cli
