#pragma once
// The design file (designs/*.json). One source of truth for its structure: the JSON Schema
// designs/schema/design.schema.json (draft 7), compiled into the program, checked with valijson;
// docs/design-file.md is generated from it (`l1andi schema --markdown`, tested to be current).
// Loading: parse (strict: duplicate keys are errors) → apply `--set` overrides → validate against
// the schema (errors carry the JSON pointer) → typed read with the remaining semantic checks →
// plausibility warnings (valid values that are probably a unit slip; Design::warnings).
// An error or warning at or below the pointer of an override names the override, not the design
// file: the value is the override's ("--set /mass/mass_kg: …", file() "--set"; or the option it
// stands for: "--mass: /mass/mass_kg: …"). pointer() stays the value's JSON pointer.

#include <array>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "l1andi/airframe/actuators.hpp"
#include "l1andi/airframe/rcam.hpp"
#include "l1andi/airframe/trim.hpp"
#include "l1andi/campaign/dispersion.hpp"
#include "l1andi/control/outer_loop.hpp"
#include "l1andi/control/rate_controller.hpp"
#include "l1andi/core/types.hpp"
#include "l1andi/design/json_input.hpp"
#include "l1andi/sim/closed_loop.hpp"

namespace l1andi::design {

inline constexpr int kSchemaVersion = 1;

struct FlightCondition {
  double airspeed_m_s = 0.0;
  double altitude_m = 0.0;
  double flight_path_rad = 0.0;
  airframe::TrimClosing closing = airframe::TrimClosing::wings_level;
};

struct CgConfig {
  Vec3 offset_m = Vec3::Zero();
  std::optional<Vec3> shift_m;
  Vec3 envelope_min_m = Vec3::Zero(), envelope_max_m = Vec3::Zero();
};

/// One entry of /scenarios: the simulation settings with commands in rad/s or rad.
struct ScenarioSpec {
  std::string name, description, paper_figures;
  sim::SimConfig config;  ///< sample time from /controller/rate/sample_time_s
  std::vector<control::ControllerKind> controllers;  ///< those flown by `--controller all`
  double metrics_event_s = 0.0;  ///< error metrics are taken after this time
  double settling_band = 0.1;    ///< deg/s or deg
  /// /scenarios/NAME/cg_shift/to_m given (the target CG is the scenario's, not /cg/shift_m).
  bool own_cg_shift_target = false;
};

/// One entry of /actuators/channels: the values it replaces in the set, in the file's units (deg
/// and deg/s for the surfaces, the throttle's unit for throttles); absent keys keep the set's.
struct ActuatorChannelOverride {
  std::optional<double> bandwidth_rad_s, min, max, rate_limit;
  std::optional<bool> confirmed;
};

/// The /tuning section as written, absent keys empty (docs/design-file.md gives the defaults).
/// design::tuning_setup (design/tuning.hpp) applies the defaults and the checks that involve the
/// rest of the design, so that a design whose /tuning does not fit it still trims and flies.
struct TuningSection {
  struct Ranges3 {
    Vec3 min = Vec3::Zero(), max = Vec3::Zero();
  };
  struct Uncertainty {
    std::string method = "estimate";
    std::optional<double> theta_b, sigma_b, d_theta, d_sigma;    ///< method given
    std::optional<double> rate_max_rad_s, margin, cg_transit_s;  ///< method estimate
    std::optional<int> rate_levels;                              ///< method estimate
  };
  std::optional<std::array<double, 2>> K_D, Gamma;  ///< [min, max]
  std::optional<Ranges3> Q_diag, omega_rad_s;
  std::optional<double> lambda_min, condition_margin, filter_bandwidth_fraction,
      adaptation_step_fraction, adaptation_regressor, zeta_min, zeta_min_frequency_rad_s, tau_min_s,
      mixed_weight;
  std::optional<unsigned long> seed;
  std::optional<int> max_evaluations, sim_max_evaluations;
  std::optional<std::vector<std::string>> sim_scenarios;
  std::optional<std::string> objective, backend;
  Uncertainty uncertainty;
};

struct Design {
  std::string file;
  int schema_version = kSchemaVersion;
  std::string description;
  std::string airframe_model = "rcam";
  airframe::RcamOptions rcam;
  double mass_kg = 0.0;
  std::optional<Mat3> inertia_cg_kg_m2;
  FlightCondition flight;
  CgConfig cg;
  std::string actuator_set = "paper";
  std::map<std::string, ActuatorChannelOverride> actuator_channels;  ///< by channel name
  control::RateControllerParams rate_controller;  ///< kind l1andi; the defaults if absent
  double controller_sample_time_s = 1e-3;
  control::OuterLoopParams outer_loop;
  std::string controller_rationale;
  sim::ThrottlePi throttle_pi;
  std::vector<ScenarioSpec> scenarios;  ///< in the (sorted) order of the file's keys
  std::optional<campaign::CampaignSpec> campaign;
  TuningSection tuning;
  /// The validated document, overrides applied, as compact JSON text (nlohmann's dump()): the
  /// canonical resolved design, hashed by the campaign log's design_sha256. Every function that
  /// derives a design from this one (design/tuning.hpp) keeps it in step with the typed fields.
  std::string resolved_json;
  /// Plausibility warnings (plausibility_warnings), for the CLI to print once.
  std::vector<Warning> warnings;
};

/// `--set /json/pointer=VALUE`: VALUE is parsed as JSON, falling back to a string.
struct Override {
  std::string pointer;
  nlohmann::json value;
  /// The command-line option the override stands for, when it is not `--set` (e.g. "--mass"):
  /// messages about its value name that option instead of "--set POINTER".
  std::string option = std::string();
};
/// Throws InputError(file "--set", …) for a text without "=" or a malformed pointer.
Override parse_override(const std::string& text);
/// parse_override of each text, in order.
std::vector<Override> parse_overrides(const std::vector<std::string>& texts);

/// Reads, overrides, validates and types a design file; every error is an InputError naming the
/// file and the JSON pointer.
Design read_design(const std::string& path, const std::vector<Override>& overrides = {});
/// The same from the text of a design file; `name` stands for the file in messages (the fuzz
/// targets and property tests load designs from memory).
Design read_design_text(const std::string& text, const std::string& name,
                        const std::vector<Override>& overrides = {});

/// The same from a parsed document.
Design read_design_document(nlohmann::json doc, const std::string& name,
                            const std::vector<Override>& overrides = {});

/// Applies one override to a document. In an existing array only an existing entry or the one
/// past the end (index = size, or "-") may be set, so that `--set /x/99999999=1` cannot
/// allocate a huge array of nulls; InputError("--set", o.pointer, …, o.pointer) (or the
/// override's option) otherwise.
void apply_override(nlohmann::json& doc, const Override& o);

/// The /scenarios section and /controller/throttle (called by read_design after the controller).
void read_scenarios(const nlohmann::json& doc, const std::string& file, Design& d);
/// The /campaign section (called by read_design after the scenarios).
void read_campaign(const nlohmann::json& doc, const std::string& file, Design& d);
/// The /tuning section as written (called by read_design; its checks are tuning_setup's).
void read_tuning(const nlohmann::json& doc, Design& d);
/// The resolved document (Design::resolved_json parsed), for a report that embeds it.
nlohmann::json resolved_document(const Design& d);
/// The resolved document as a design file: indented by 2, with a final newline.
std::string design_file_text(const Design& d);
/// Throws InputError(file, "/scenarios", …) listing the known names when there is none such.
const ScenarioSpec& find_scenario(const Design& d, const std::string& name);

/// Validates a document against the design schema; throws InputError with the pointer of the
/// first violation and what was expected and found there ("expected a number > 0, found -5").
void validate_design_document(const nlohmann::json& doc, const std::string& file);
/// The same against any JSON Schema (draft 7) given as JSON (local "$ref"s only).
void validate_against_schema(const nlohmann::json& doc, const nlohmann::json& schema,
                             const std::string& file);

/// The plausibility warnings of a typed design (read_design fills Design::warnings with them):
///  - a CG (/cg/offset_m, /cg/shift_m, a scenario's /cg_shift/to_m, the range of a campaign
///    CG dispersion) more than 3 half-widths of the CG envelope (at least 0.1 m) beyond it;
///  - a mass (/mass/mass_kg, the range of the mass dispersion) 10 times or more off the
///    airframe's nominal mass (a kg/t slip is a factor 1000);
///  - a campaign dispersion whose range (constant; uniform or truncated-normal bounds;
///    mean ± 3 sd; the choices' span) excludes the design's value of a parameter that has one
///    (CG offset and shift, shift time, mass, inertia scale, actuator bandwidth, command scale;
///    not the ramp, delay and noise, whose nominal 0 a campaign typically adds to).
std::vector<Warning> plausibility_warnings(const Design& d);

/// The schema text compiled into the program, and its reference documentation (Markdown).
const std::string& design_schema_text();
std::string design_schema_markdown();

/// The airframe, mass properties (with the design's CG offset), actuators and trim request of a
/// design.
std::unique_ptr<airframe::AirframeModel> make_airframe(const Design& d);
airframe::MassProperties mass_properties(const Design& d, const airframe::AirframeModel& model);
airframe::ActuatorSet actuator_set(const Design& d, int engines);
airframe::TrimRequest trim_request(const Design& d, const airframe::AirframeModel& model);

}  // namespace l1andi::design
