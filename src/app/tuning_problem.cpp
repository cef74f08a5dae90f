#include "l1andi/app/tuning_problem.hpp"

#include <algorithm>
#include <limits>
#include <numbers>

#include "l1andi/core/error.hpp"
#include "l1andi/design/json_input.hpp"
#include "l1andi/design/tuning.hpp"

namespace l1andi::app {
namespace {

// RCAM: CL_max of the cubic post-stall lift curve at α = 18.0° (docs/airframes.md §1.5), as `trim`.
constexpr double kStallAlphaRad = 18.0 * std::numbers::pi / 180.0;

}  // namespace

TuningProblem tuning_problem(const design::Design& d) {
  const std::string& file = d.file;
  design::TuningSettings settings = design::tuning_setup(d);
  TuningProblem s;
  s.spec = settings.spec;
  s.start = settings.start;
  s.uncertainty_method = settings.uncertainty_method;
  tune::TuningSpec& spec = s.spec;

  const auto model = design::make_airframe(d);
  const airframe::ActuatorSet actuators = design::actuator_set(d, model->engines());
  spec.actuator_bandwidth_rad_s = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < 3 && k < actuators.channels.size(); ++k) {  // the surfaces
    spec.actuator_bandwidth_rad_s =
        std::min(spec.actuator_bandwidth_rad_s, actuators.channels[k].bandwidth_rad_s);
  }
  const airframe::TrimRequest rq = design::trim_request(d, *model);
  airframe::MassProperties nominal = rq.mass;
  nominal.cg_offset_m.setZero();
  try {
    s.envelope =
        tune::trim_envelope(*model, rq, d.cg.envelope_min_m, d.cg.envelope_max_m,
                            airframe::TrimLimits::from(actuators, kStallAlphaRad), nominal);
  } catch (const Error& e) {
    throw design::InputError(file, "/cg/envelope", e.what());
  }
  s.points = tune::envelope_points(s.envelope);

  if (s.uncertainty_method != "given") {
    s.estimate = tune::estimate_uncertainty(*model, nominal, s.envelope, settings.estimate_options);
    spec.uncertainty = s.estimate->bounds;
  }
  try {
    spec.validate();
  } catch (const Error& e) {
    throw design::InputError(file, "/tuning/" + e.subject(), e.what());
  }
  return s;
}

}  // namespace l1andi::app
