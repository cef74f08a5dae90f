#include "tune_command.hpp"

#include <unistd.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <iostream>

#include "cli_options.hpp"
#include "l1andi/app/tuning_closed_loop.hpp"
#include "l1andi/app/tuning_problem.hpp"
#include "l1andi/core/error.hpp"
#include "l1andi/core/output_file.hpp"
#include "l1andi/core/version.hpp"
#include "l1andi/design/design_file.hpp"
#include "l1andi/design/json_input.hpp"
#include "l1andi/design/tuning.hpp"
#include "l1andi/report/json_results.hpp"
#include "l1andi/report/tune_json.hpp"
#include "l1andi/tune/l1_tuning.hpp"
#include "load_design.hpp"

namespace l1andi::cli {
namespace {

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace

CLI::App* add_tune_command(CLI::App& app, TuneOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "tune",
      "Gain synthesis: search K_D, Gamma and diag Q (ranges in /tuning) for the smallest "
      "performance bound gamma1/sqrt(Gamma) of (42) at the worst envelope point (or the "
      "simulated rate-error integral, or a mix) under the L1-norm condition (16) with margin, "
      "the adaptation sample-time limit, the actuator bandwidth, and (when /tuning gives them) "
      "the closed-loop least damping zeta_min and the time-delay margin tau_min_s. Prints a JSON "
      "summary; -o writes the tuned design.");
  cmd->add_option("DESIGN", o.design, "design file (designs/*.json)")->required();
  cmd->add_option("-o,--output", o.output,
                  "write the tuned design here (atomically; not written when infeasible)");
  cmd->add_option("--backend", o.backend,
                  "nlopt (ISRES then COBYLA) or ipopt (overrides "
                  "/tuning/backend)")
      ->check(CLI::IsMember({"nlopt", "ipopt"}));
  cmd->add_option("--objective", o.objective,
                  "bound (default), sim (rate-error integral over /tuning/sim_scenarios) or "
                  "mixed (overrides /tuning/objective)")
      ->check(CLI::IsMember({"bound", "sim", "mixed"}));
  cmd->add_option("--seed", o.seed, "seed of the global stage (overrides /tuning/seed)")
      ->transform(whole_number<unsigned long>());
  cmd->add_option("--max-evaluations", o.max_evaluations,
                  "evaluation budget (overrides /tuning/max_evaluations)")
      ->transform(whole_number<int>());
  cmd->add_option("--history", o.history,
                  "write every evaluation (gains, objective, constraints) to this JSON file");
  cmd->add_option(
      "--set", o.sets,
      "override any design value: /json/pointer=VALUE (VALUE as JSON, else a string); repeatable");
  return cmd;
}

int run_tune(const TuneOptions& o) {
  std::vector<design::Override> overrides = design::parse_overrides(o.sets);
  // The flags are --set overrides, so that the schema checks them like any design value.
  if (!o.backend.empty()) overrides.push_back({"/tuning/backend", o.backend, "--backend"});
  if (!o.objective.empty()) overrides.push_back({"/tuning/objective", o.objective, "--objective"});
  if (o.seed) overrides.push_back({"/tuning/seed", *o.seed, "--seed"});
  if (o.max_evaluations) {
    overrides.push_back({"/tuning/max_evaluations", *o.max_evaluations, "--max-evaluations"});
  }
  const design::Design d = load_design(o.design, overrides);
  // The outputs are checked before the work (minutes of it), and may not be one file.
  if (!o.output.empty()) check_output_file(o.output);
  if (!o.history.empty()) check_output_file(o.history);
  if (!o.output.empty() && !o.history.empty()) {
    std::error_code e1, e2;
    const auto a = std::filesystem::weakly_canonical(o.output, e1);
    const auto b = std::filesystem::weakly_canonical(o.history, e2);
    if (!e1 && !e2 && a == b) {
      throw Error("output", o.history + ": is also the -o file: give --history another name");
    }
  }
  const app::TuningProblem setup = app::tuning_problem(d);

  tune::TuneCallbacks cb;
  const bool terminal = ::isatty(STDERR_FILENO) == 1;
  auto last = std::chrono::steady_clock::now();
  if (terminal) {
    cb.progress = [&](int n, double best) {
      const auto now = std::chrono::steady_clock::now();
      if (now - last < std::chrono::milliseconds(200)) return;
      last = now;
      std::cerr << "\rtune (" << tune::to_string(setup.spec.backend) << "): " << n
                << " evaluations, best " << tune::to_string(setup.spec.objective)
                << " objective = " << best << "    " << std::flush;
    };
  }
  const tune::ClosedLoopModel model = app::tuning_closed_loop(d, setup.spec);
  const tune::TuneResult r = tune::tune(setup.spec, setup.points, setup.start, cb, &model);
  if (terminal) std::cerr << "\r" << std::string(78, ' ') << "\r" << std::flush;

  nlohmann::json summary =
      report::tune_summary_json(setup.spec, r, setup.uncertainty_method, setup.estimate);
  summary["design"] = o.design;
  OutputGroup outputs;
  if (!o.output.empty() && r.status != tune::TuneStatus::infeasible) {
    design::Provenance p;
    p.tool = std::string("l1andi ") + kVersion;
    p.backend = tune::to_string(r.backend);
    p.objective = tune::to_string(setup.spec.objective);
    p.seed = setup.spec.seed;
    p.status = tune::to_string(r.status);
    p.date_utc = utc_now();
    p.input_design = o.design;
    p.input_design_fnv1a64 = design::file_fnv1a64(o.design);
    const nlohmann::json tuned =
        design::tuned_design_document(d, r.after.gains, setup.spec.omega_rad_s.has_value(), p);
    outputs.add(o.output).write(tuned.dump(2) + "\n");
    summary["output"] = o.output;
  }
  if (!o.history.empty()) {
    outputs.add(o.history).write(report::tune_history_json(r).dump(1) + "\n");
  }
  outputs.commit();  // both files or neither
  write_stdout(summary.dump(2) + "\n");
  return 0;
}

}  // namespace l1andi::cli
