#pragma once
// Dispersions of a Monte Carlo campaign (design-file section /campaign/dispersions) and the
// requirements its runs are judged by. Types only; the runner is campaign.hpp.
//
// Each uncertain parameter is a constant or a distribution: uniform(min, max), normal(mean, σ)
// optionally truncated to [min, max] (by rejection: redrawn until inside, at most 10 000 tries),
// or uniform over a list. Parameter k draws from its own counter range (purpose `dispersion`,
// indices from k·4096), so declaring another parameter never changes the others' values.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "l1andi/campaign/random.hpp"
#include "l1andi/control/rate_controller.hpp"

namespace l1andi::campaign {

struct Distribution {
  enum class Kind { constant, uniform, normal, choice };
  Kind kind = Kind::constant;
  double value = 0.0;           ///< constant
  double min = 0.0, max = 0.0;  ///< uniform bounds; normal truncation when `truncated`
  double mean = 0.0, sd = 0.0;  ///< normal
  bool truncated = false;
  std::vector<double> choices;  ///< choice
  std::string source;           ///< where the numbers come from (reported)

  /// One draw (throws l1andi::Error("dispersion", …) if truncation rejects 10 000 times).
  double draw(Stream& s) const;
  /// "constant 0.2", "uniform [0.1, 0.3]", "normal(0, 0.1) in [-0.2, 0.2]", "choice {…}".
  std::string describe() const;
};

/// The dispersible parameters, with fixed identities (their counter ranges) and units.
enum class Parameter : int {
  cg_shift_x_m,
  cg_shift_y_m,
  cg_shift_z_m,  ///< CG after the shift (body axes)
  cg_offset_x_m,
  cg_offset_y_m,
  cg_offset_z_m,  ///< CG at trim (before the shift)
  shift_time_s,
  shift_ramp_s,  ///< when, and over how long, the CG moves
  mass_kg,
  inertia_scale,             ///< true mass; J_cg scale (controller keeps nominal)
  actuator_bandwidth_rad_s,  ///< all three surfaces
  input_delay_s,             ///< pure delay at the plant input
  rate_noise_sd_deg_s,
  angle_noise_sd_deg,  ///< sensor noise (σ)
  command_scale,       ///< factor on every command amplitude
  count
};
inline constexpr int kParameters = static_cast<int>(Parameter::count);
const char* parameter_name(Parameter p);  ///< the design-file key, e.g. "cg_shift_x_m"
const char* parameter_unit(Parameter p);  ///< "m", "s", "kg", "1", "rad/s", "deg/s", "deg"

struct Dispersions {
  std::array<std::optional<Distribution>, kParameters> of;  ///< absent: the design's value
};

/// The drawn value of every declared parameter of run `run`.
struct Case {
  long run = 0;
  std::array<std::optional<double>, kParameters> value;
};
Case draw_case(const Dispersions& d, std::uint64_t seed, long run);

/// A requirement: metric (a JSON pointer into a run's metrics, e.g.
/// "/p/peak_abs_error_after_event", or "/prediction_error_over_bound35") compared with a limit, to
/// be shown with probability p at confidence c, for the listed controllers (all when empty).
struct Requirement {
  std::string id, text, metric;
  double limit = 0.0;
  bool at_most = true;  ///< metric ≤ limit (else ≥)
  double probability = 0.99, confidence = 0.95;
  std::vector<control::ControllerKind> controllers;
};

struct CampaignSpec {
  std::string scenario;
  std::vector<control::ControllerKind> controllers;  ///< empty: the scenario's
  long runs = 100;
  std::uint64_t seed = 1;
  Dispersions dispersions;
  std::vector<Requirement> requirements;
  int worst_runs = 5;  ///< kept per requirement and controller, for replay
  bool reference_system = false;  ///< fly the scenario's reference system in every run
};

}  // namespace l1andi::campaign
