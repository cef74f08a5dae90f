#include "l1andi/design/campaign_settings.hpp"

#include <limits>
#include <numbers>

namespace l1andi::design {

std::vector<control::ControllerKind> campaign_controllers(const Design& d,
                                                          const campaign::CampaignSpec& c) {
  if (!c.controllers.empty()) return c.controllers;
  return find_scenario(d, c.scenario).controllers;
}

campaign::CampaignSettings campaign_settings(const Design& d, const campaign::CampaignSpec& c) {
  constexpr double kDegToRad = std::numbers::pi / 180.0;
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  campaign::CampaignSettings s;
  s.spec = c;
  s.spec.controllers = campaign_controllers(d, c);
  const ScenarioSpec& sc = find_scenario(d, c.scenario);
  const auto model = make_airframe(d);
  const airframe::ActuatorSet act = actuator_set(d, model->engines());
  s.nominal = {sc.config.cg_after_m(0),
               sc.config.cg_after_m(1),
               sc.config.cg_after_m(2),
               d.cg.offset_m(0),
               d.cg.offset_m(1),
               d.cg.offset_m(2),
               sc.config.shift_time_s < 1e29 ? sc.config.shift_time_s : kNaN,
               sc.config.shift_ramp_s,
               d.mass_kg,
               1.0,
               act.channels.at(0).bandwidth_rad_s,
               sc.config.input_delay_s,
               sc.config.rate_noise_sd_rad_s / kDegToRad,
               sc.config.angle_noise_sd_rad / kDegToRad,
               1.0};
  return s;
}

}  // namespace l1andi::design
