#pragma once
// The `tuning` section of a design file (gain synthesis, l1andi tune) and the tuned design.
//
// tuning_setup() reads /tuning (Design::tuning; every key has a default, see
// docs/design-file.md) into typed settings, with the checks against the rest of the design; the
// airframe work (the envelope trims, the uncertainty estimate of method `estimate`) is
// app::tuning_problem's (app/tuning_problem.hpp). tuned_design_document() is the input document
// with /controller/rate gains replaced and a /provenance block; with_rate_gains() and
// with_campaign_runs() are the design flown with other gains or run count.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "l1andi/design/design_file.hpp"
#include "l1andi/tune/l1_tuning.hpp"
#include "l1andi/tune/uncertainty.hpp"

namespace l1andi::design {

struct TuningSettings {
  /// /tuning with its defaults and the design's sample time; the uncertainty bounds when they
  /// are given. Not yet set: actuator_bandwidth_rad_s and estimated bounds (app::tuning_problem,
  /// which also validates the spec).
  tune::TuningSpec spec;
  tune::Gains start;               ///< the design's /controller/rate gains
  std::string uncertainty_method;  ///< "given" or "estimate"
  /// The options of method estimate.
  tune::UncertaintyEstimateOptions estimate_options;
};

/// Every error is an InputError naming the design file and the pointer (/tuning/…, or
/// /controller/rate/lambda_box/0 for a lambda_min default out of range).
TuningSettings tuning_setup(const Design& d);

/// The design with /controller/rate K_D, Γ, diag Q and ω replaced by `g`: the typed fields and
/// resolved_json, so that the design written out (flown_design.json) and every hash of it carry
/// the gains that are flown (doubles round-trip exactly through nlohmann's output).
Design with_rate_gains(const Design& d, const tune::Gains& g);
/// The design with /campaign/runs = runs (typed and resolved_json); unchanged without a campaign.
Design with_campaign_runs(const Design& d, long runs);

struct Provenance {
  std::string tool, backend, objective, status, date_utc, input_design, input_design_fnv1a64;
  unsigned long seed = 0;
};

/// FNV-1a 64-bit hash of a byte string as 16 hex digits.
std::string fnv1a64(const std::string& bytes);
/// The same of a file's bytes (InputError if unreadable).
std::string file_fnv1a64(const std::string& path);

/// The design document with /controller/rate K_D, Gamma, Q_diag (and omega_rad_s when searched)
/// replaced by `gains` and /provenance set; validated against the schema before it is returned.
nlohmann::json tuned_design_document(const Design& d, const tune::Gains& gains, bool omega_searched,
                                     const Provenance& p);

}  // namespace l1andi::design
