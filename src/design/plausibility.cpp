// Plausibility warnings of a design (design_file.hpp, plausibility_warnings): values the schema
// and the semantic checks accept but that are far from anything the airframe can have, the
// signature of a unit slip (cm for m, t for kg), and campaign dispersions that never fly the
// design's own value. They do not change any result; the CLI prints them on stderr.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "l1andi/design/design_file.hpp"
#include "l1andi/design/json_input.hpp"

namespace l1andi::design {
namespace {

// Beyond the CG envelope by more than this many of its half-widths: far outside.
constexpr double kEnvelopeHalfWidths = 3.0;
// The least margin, for an envelope axis of (almost) zero width, m.
constexpr double kMinEnvelopeMargin_m = 0.1;
// A mass this many times above or below the airframe's nominal (a kg/t slip is 1000).
constexpr double kMassFactor = 10.0;
// An untruncated normal's range for these checks: mean ± this many sd (99.7 % of the draws).
constexpr double kNormalRangeSd = 3.0;

const char* const kAxis[] = {"x", "y", "z"};

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// The values a dispersion draws from: [lo, hi].
std::pair<double, double> range_of(const campaign::Distribution& d) {
  using Kind = campaign::Distribution::Kind;
  switch (d.kind) {
    case Kind::constant:
      return {d.value, d.value};
    case Kind::uniform:
      return {d.min, d.max};
    case Kind::normal:
      if (d.truncated) return {d.min, d.max};
      return {d.mean - kNormalRangeSd * d.sd, d.mean + kNormalRangeSd * d.sd};
    case Kind::choice:
      return {*std::min_element(d.choices.begin(), d.choices.end()),
              *std::max_element(d.choices.begin(), d.choices.end())};
  }
  return {d.value, d.value};
}

// "the value 0.2 m" (a constant) or "the range [0.1, 0.3] m".
std::string range_text(const campaign::Distribution& d, const std::string& unit) {
  const auto [lo, hi] = range_of(d);
  return (lo == hi ? "the value " + num(lo) : "the range [" + num(lo) + ", " + num(hi) + "]") +
         unit;
}

// " m", or nothing for a factor ("1").
std::string unit_suffix(const char* unit) {
  return std::string(unit) == "1" ? std::string() : std::string(" ") + unit;
}

class Checks {
 public:
  Checks(const Design& d, double nominal_mass_kg, double bandwidth_rad_s)
      : d_(d), nominal_mass_kg_(nominal_mass_kg), bandwidth_rad_s_(bandwidth_rad_s) {}

  // Component k of a CG position (m) far outside the envelope.
  bool cg_far_outside(int k, double v) const {
    const double lo = d_.cg.envelope_min_m(k), hi = d_.cg.envelope_max_m(k);
    const double margin = std::max(kEnvelopeHalfWidths * 0.5 * (hi - lo), kMinEnvelopeMargin_m);
    return v < lo - margin || v > hi + margin;
  }
  std::string envelope_text(int k) const {
    return "[" + num(d_.cg.envelope_min_m(k)) + ", " + num(d_.cg.envelope_max_m(k)) + "] m";
  }
  void cg_position(const std::string& pointer, const std::string& what, const Vec3& v) {
    for (int k = 0; k < 3; ++k) {
      if (!cg_far_outside(k, v(k))) continue;
      add(pointer + "/" + std::to_string(k),
          what + " " + kAxis[k] + " = " + num(v(k)) + " m lies far outside the CG envelope " +
              envelope_text(k) + " (more than " + num(kEnvelopeHalfWidths) +
              " half-widths beyond it): valid, but check the unit (metres)");
    }
  }

  bool mass_far_off(double m) const {
    return m >= kMassFactor * nominal_mass_kg_ || m <= nominal_mass_kg_ / kMassFactor;
  }
  std::string nominal_mass_text() const {
    return "nominal " + num(nominal_mass_kg_) + " kg of the airframe model " + d_.airframe_model;
  }
  std::string mass_factor_text(double m) const {
    const double f = m / nominal_mass_kg_;
    return f >= 1.0 ? num(f) + " times the " : num(1.0 / f) + " times below the ";
  }

  void mass() {
    if (!mass_far_off(d_.mass_kg)) return;
    add("/mass/mass_kg", "mass " + num(d_.mass_kg) + " kg is " + mass_factor_text(d_.mass_kg) +
                             nominal_mass_text() + ": valid, but check the unit (kg, not t)");
  }

  void dispersions(const campaign::CampaignSpec& c, const ScenarioSpec& s) {
    using campaign::Parameter;
    for (int p = 0; p < campaign::kParameters; ++p) {
      const auto& dist = c.dispersions.of[static_cast<std::size_t>(p)];
      if (!dist) continue;
      const auto param = static_cast<Parameter>(p);
      const std::string pointer =
          std::string("/campaign/dispersions/") + campaign::parameter_name(param);
      const char* unit = campaign::parameter_unit(param);
      const auto [lo, hi] = range_of(*dist);
      // A CG far outside the envelope, a mass far off the airframe's: the unit first.
      const int cg_axis = p <= static_cast<int>(Parameter::cg_shift_z_m)
                              ? p - static_cast<int>(Parameter::cg_shift_x_m)
                          : p <= static_cast<int>(Parameter::cg_offset_z_m)
                              ? p - static_cast<int>(Parameter::cg_offset_x_m)
                              : -1;
      if (cg_axis >= 0 && (cg_far_outside(cg_axis, lo) || cg_far_outside(cg_axis, hi))) {
        add(pointer, range_text(*dist, " m") + (lo == hi ? " lies" : " reaches") +
                         " far outside the CG envelope " + envelope_text(cg_axis) + " in " +
                         kAxis[cg_axis] + " (more than " + num(kEnvelopeHalfWidths) +
                         " half-widths beyond it): valid, but check the unit (metres)");
        continue;
      }
      if (param == Parameter::mass_kg && (mass_far_off(lo) || mass_far_off(hi))) {
        const double m = mass_far_off(lo) ? lo : hi;
        add(pointer, range_text(*dist, " kg") +
                         (lo == hi ? " is " : " reaches " + num(m) + " kg, ") +
                         mass_factor_text(m) + nominal_mass_text() +
                         ": valid, but check the unit (kg, not t)");
        continue;
      }
      const std::optional<std::pair<double, std::string>> nominal = nominal_of(param, s);
      if (!nominal) continue;
      const double v = nominal->first;
      const double tol = 1e-12 * std::max({1.0, std::abs(lo), std::abs(hi), std::abs(v)});
      if (v >= lo - tol && v <= hi + tol) continue;
      add(pointer, range_text(*dist, unit_suffix(unit)) + " excludes the design's value " + num(v) +
                       unit_suffix(unit) + " (" + nominal->second +
                       "), so no run flies it: valid, but check the numbers and their unit");
    }
  }

  std::vector<Warning> take() { return std::move(out_); }

 private:
  // The design's value of a parameter and where it comes from; none for the ramp, delay and
  // noise (their nominal 0 is what a campaign adds to) and for a scenario without a CG shift.
  std::optional<std::pair<double, std::string>> nominal_of(campaign::Parameter p,
                                                           const ScenarioSpec& s) const {
    using campaign::Parameter;
    const bool shift = s.config.shift_time_s < 1e29;
    const std::string scenario = "/scenarios/" + escape_pointer_token(s.name);
    switch (p) {
      case Parameter::cg_shift_x_m:
      case Parameter::cg_shift_y_m:
      case Parameter::cg_shift_z_m: {
        if (!shift) return std::nullopt;
        const int k = static_cast<int>(p) - static_cast<int>(Parameter::cg_shift_x_m);
        const bool own = s.own_cg_shift_target;
        return std::make_pair(
            s.config.cg_after_m(k),
            (own ? scenario + "/cg_shift/to_m/" : std::string("/cg/shift_m/")) + std::to_string(k));
      }
      case Parameter::cg_offset_x_m:
      case Parameter::cg_offset_y_m:
      case Parameter::cg_offset_z_m: {
        const int k = static_cast<int>(p) - static_cast<int>(Parameter::cg_offset_x_m);
        return std::make_pair(d_.cg.offset_m(k), "/cg/offset_m/" + std::to_string(k));
      }
      case Parameter::shift_time_s:
        if (!shift) return std::nullopt;
        return std::make_pair(s.config.shift_time_s, scenario + "/cg_shift/time_s");
      case Parameter::mass_kg:
        return std::make_pair(d_.mass_kg, std::string("/mass/mass_kg"));
      case Parameter::inertia_scale:
        return std::make_pair(1.0, std::string("the design's inertia"));
      case Parameter::actuator_bandwidth_rad_s:
        return std::make_pair(bandwidth_rad_s_, std::string("the aileron's bandwidth"));
      case Parameter::command_scale:
        return std::make_pair(1.0, std::string("the scenario's commands"));
      default:
        return std::nullopt;
    }
  }

  void add(const std::string& pointer, const std::string& message) {
    out_.push_back({d_.file, pointer, message});
  }

  const Design& d_;
  double nominal_mass_kg_, bandwidth_rad_s_;  ///< the airframe's; the aileron's
  std::vector<Warning> out_;
};

}  // namespace

std::vector<Warning> plausibility_warnings(const Design& d) {
  const auto model = make_airframe(d);
  Checks checks(d, model->nominal_mass_properties().mass_kg,
                actuator_set(d, model->engines()).channels.at(0).bandwidth_rad_s);
  checks.cg_position("/cg/offset_m", "the CG offset", d.cg.offset_m);
  if (d.cg.shift_m) checks.cg_position("/cg/shift_m", "the CG shift target", *d.cg.shift_m);
  for (const ScenarioSpec& s : d.scenarios) {
    const std::string to = "/scenarios/" + escape_pointer_token(s.name) + "/cg_shift/to_m";
    if (s.own_cg_shift_target) {
      checks.cg_position(to, "the CG shift target", s.config.cg_after_m);
    }
  }
  checks.mass();
  if (d.campaign) checks.dispersions(*d.campaign, find_scenario(d, d.campaign->scenario));
  return checks.take();
}

}  // namespace l1andi::design
