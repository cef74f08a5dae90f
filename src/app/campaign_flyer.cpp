#include "l1andi/app/campaign_flyer.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <numbers>

#include "l1andi/app/scenario_run.hpp"
#include "l1andi/campaign/random.hpp"
#include "l1andi/design/campaign_settings.hpp"
#include "l1andi/design/json_input.hpp"

namespace l1andi::app {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

std::optional<double> value_of(const campaign::Case& k, campaign::Parameter p) {
  return k.value[static_cast<std::size_t>(p)];
}

}  // namespace

CaseSetup apply_case(const design::Design& d, const campaign::CampaignSpec& c,
                     const campaign::Case& k) {
  using campaign::Parameter;
  CaseSetup cs{d, design::find_scenario(d, c.scenario)};
  design::Design& dd = cs.design;
  sim::SimConfig& sc = cs.scenario.config;
  sc.reference_system = sc.reference_system && c.reference_system;
  if (auto v = value_of(k, Parameter::mass_kg)) dd.mass_kg = *v;
  if (auto v = value_of(k, Parameter::inertia_scale)) {
    const auto model = design::make_airframe(dd);
    dd.inertia_cg_kg_m2 = Mat3(*v * design::mass_properties(dd, *model).J_cg);
  }
  const Parameter offsets[] = {Parameter::cg_offset_x_m, Parameter::cg_offset_y_m,
                               Parameter::cg_offset_z_m};
  const Parameter shifts[] = {Parameter::cg_shift_x_m, Parameter::cg_shift_y_m,
                              Parameter::cg_shift_z_m};
  for (int a = 0; a < 3; ++a) {
    if (auto v = value_of(k, offsets[a])) dd.cg.offset_m(a) = *v;
    if (auto v = value_of(k, shifts[a])) sc.cg_after_m(a) = *v;
  }
  if (auto v = value_of(k, Parameter::shift_time_s)) {
    // Metrics taken after the shift follow it (when the scenario took them from its shift time).
    if (cs.scenario.metrics_event_s == sc.shift_time_s) cs.scenario.metrics_event_s = *v;
    sc.shift_time_s = *v;
  }
  if (auto v = value_of(k, Parameter::shift_ramp_s)) sc.shift_ramp_s = std::max(0.0, *v);
  if (auto v = value_of(k, Parameter::actuator_bandwidth_rad_s)) {
    for (const char* name : {"aileron", "elevator", "rudder"}) {
      dd.actuator_channels[name].bandwidth_rad_s = *v;
    }
  }
  if (auto v = value_of(k, Parameter::input_delay_s)) sc.input_delay_s = std::max(0.0, *v);
  if (auto v = value_of(k, Parameter::rate_noise_sd_deg_s)) {
    sc.rate_noise_sd_rad_s = std::max(0.0, *v) * kDegToRad;
  }
  if (auto v = value_of(k, Parameter::angle_noise_sd_deg)) {
    sc.angle_noise_sd_rad = std::max(0.0, *v) * kDegToRad;
  }
  if (auto v = value_of(k, Parameter::command_scale)) {
    for (sim::CommandSegment& seg : sc.commands) seg.amplitude *= *v;
  }
  return cs;
}

DesignCaseFlyer::DesignCaseFlyer(const design::Design& d, const campaign::CampaignSpec& c,
                                 RunObserver observe)
    : d_(d), c_(c), kinds_(design::campaign_controllers(d, c)), observe_(std::move(observe)) {}

campaign::FlownCase DesignCaseFlyer::fly(const campaign::Case& k) const {
  CaseSetup cs = apply_case(d_, c_, k);
  const std::uint64_t seed = c_.seed;
  const long run = k.run;
  // Noise channel c (0 … 7) of controller sample k is value c mod 4 of the ziggurat quad at
  // counter 2k + c/4, a pure function of (seed, run, k, c). The lambda keeps the last quad, so
  // the simulator's channel-by-channel calls compute each quad once (the rate loop's three rate
  // channels take one quad per sample).
  struct QuadCache {
    std::uint32_t index = 0;
    bool valid = false;
    std::array<double, 4> z{};
  };
  cs.scenario.config.standard_normal = [seed, run, cache = QuadCache{}](long sample,
                                                                        int channel) mutable {
    const auto index = static_cast<std::uint32_t>(sample * 2 + channel / 4);
    if (!cache.valid || cache.index != index) {
      cache.z = campaign::normal_quad_at(
          seed, static_cast<std::uint64_t>(run),
          static_cast<std::uint32_t>(campaign::Purpose::sensor_noise), index);
      cache.index = index;
      cache.valid = true;
    }
    return cache.z[static_cast<std::size_t>(channel % 4)];
  };
  campaign::FlownCase out;
  PreparedDesign p;
  try {
    p = prepare(cs.design);
  } catch (const design::InputError& e) {
    out.trim = "failed";
    for (control::ControllerKind kind : kinds_) {
      campaign::FlownController f;
      f.controller = kind;
      f.status = campaign::RunStatus::trim_failed;
      f.reason = e.message();
      out.results.push_back(std::move(f));
    }
    return out;
  }
  out.trim = airframe::to_string(p.trim.status);
  // The controller keeps the design's nominal mass and inertia (Δr = 0), not the case's.
  p.nominal = design::mass_properties(d_, *p.model);
  p.nominal.cg_offset_m.setZero();
  for (control::ControllerKind kind : kinds_) {
    const ScenarioRun r = run_scenario(cs.design, p, cs.scenario, kind, {}, false);
    if (observe_) observe_(kind, r.result);
    campaign::FlownController f;
    f.controller = kind;
    f.status = campaign::run_status(r.result.status);
    f.reason = r.result.reason;
    f.metrics = sim::ScenarioMetrics{r.metrics, r.bound35_deg_s};
    out.results.push_back(std::move(f));
  }
  return out;
}

}  // namespace l1andi::app
