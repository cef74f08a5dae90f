// Fuzz target: the design-file loader (JSON parse with duplicate-key, depth and size limits →
// JSON Schema validation → typed read with the semantic checks), then what every subcommand
// does next with a loaded design: the airframe, mass properties, actuators and the trim.
//
// Contract checked: a design is either refused with design::InputError, or loads and trims to a
// result with a status (never an exception); a converged trim has a tiny finite residual.
// Any other exception escapes to libFuzzer and is reported as a crash.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.hpp"
#include "l1andi/airframe/trim.hpp"
#include "l1andi/design/design_file.hpp"
#include "l1andi/design/json_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace l1andi;
  const std::string text(reinterpret_cast<const char*>(data), size);
  design::Design d;
  try {
    d = design::read_design_text(text, "fuzz.json");
  } catch (const design::InputError&) {
    return 0;  // refused with a reason: the expected outcome for most inputs
  }
  const auto model = design::make_airframe(d);
  const airframe::ActuatorSet actuators = design::actuator_set(d, model->engines());
  const airframe::TrimRequest rq = design::trim_request(d, *model);
  const airframe::TrimLimits limits =
      airframe::TrimLimits::from(actuators, 18.0 * 3.14159265358979323846 / 180.0);
  const airframe::TrimResult r = airframe::trim(*model, rq, limits);
  if (r.status == airframe::TrimStatus::converged) {
    fuzz::check(std::isfinite(r.residual_norm) && r.residual_norm <= airframe::kTrimTolerance,
                "a converged trim has a residual <= kTrimTolerance");
  }
  return 0;
}
