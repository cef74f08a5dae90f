#pragma once
// JSON and CSV forms of closed-loop runs (`l1andi simulate`). Units are in the key and column
// names: deg, deg/s, s, m, m/s; non-finite values (an undefined overshoot, a channel that never
// settles) are JSON null.

#include <nlohmann/json.hpp>
#include <string>

#include "l1andi/app/scenario_run.hpp"

namespace l1andi::report {

/// {"controller", "status", "reason", "end_time_s", "metrics": {…}, "closed_loop_min_damping",
///  "closed_loop_min_damping_frequency_rad_s", "closed_loop_stable", "closed_loop_eigenvalues"}.
nlohmann::json scenario_run_json(const app::ScenarioRun& run);

/// The scenario's own description: name, loop, duration, CG event, commands (deg), settings.
nlohmann::json scenario_json(const design::ScenarioSpec& s, const airframe::ActuatorSet& set);

/// The run's log as CSV: one header line of unit-carrying names, then one line per sample.
std::string run_csv(const sim::SimResult& run);

}  // namespace l1andi::report
