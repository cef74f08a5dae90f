#pragma once
// The tuning problem of a design (l1andi tune, l1andi run): the settings of /tuning
// (design::tuning_setup), the envelope trims (the flight condition at the design's CG offset and
// at the corners of the CG envelope, tune/envelope.hpp) and the uncertainty bounds, from the file
// (method `given`) or estimated from the airframe over those trims (method `estimate`,
// tune/uncertainty.hpp).

#include <optional>
#include <string>
#include <vector>

#include "l1andi/design/design_file.hpp"
#include "l1andi/tune/envelope.hpp"
#include "l1andi/tune/l1_tuning.hpp"
#include "l1andi/tune/uncertainty.hpp"

namespace l1andi::app {

struct TuningProblem {
  tune::TuningSpec spec;  ///< complete and validated: the bounds and the actuator bandwidth set
  tune::Gains start;      ///< the design's /controller/rate gains
  std::vector<tune::EnvelopeTrim> envelope;
  std::vector<tune::EnvelopePoint> points;
  std::string uncertainty_method;  ///< "given" or "estimate"
  std::optional<tune::UncertaintyEstimate> estimate;
};

/// Every error is a design::InputError naming the design file and the pointer (/tuning/…, or
/// /cg/envelope when the airframe cannot be trimmed at a point of the envelope).
TuningProblem tuning_problem(const design::Design& d);

}  // namespace l1andi::app
