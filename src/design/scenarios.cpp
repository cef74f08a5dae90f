// The `scenarios` section of a design file (schema: #/definitions/scenario) → sim::SimConfig.
// The schema has already checked types, enums and ranges; here the semantic checks that JSON
// Schema cannot express, each naming the JSON pointer: channels that belong to the loop, a plant
// step dividing the controller sample time, a CG shift target when /cg/shift_m is absent, the
// size of a run (plant steps and logged samples).
#include <cmath>
#include <numbers>
#include <sstream>

#include "l1andi/design/design_file.hpp"
#include "l1andi/design/json_input.hpp"

namespace l1andi::design {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

Vec3 vec3_of(const nlohmann::json& j) {
  return Vec3(j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>());
}

int channel_index(const std::string& name, sim::LoopKind loop, const std::string& file,
                  const std::string& pointer) {
  static const char* const rate[] = {"p", "q", "r"};
  static const char* const attitude[] = {"alpha", "beta", "phi"};
  const char* const* names = loop == sim::LoopKind::rate ? rate : attitude;
  for (int k = 0; k < 3; ++k) {
    if (name == names[k]) return k;
  }
  throw InputError(file, pointer,
                   "channel '" + name + "' does not belong to a " +
                       (loop == sim::LoopKind::rate ? std::string("rate loop (expected p, q or r)")
                                                    : std::string("attitude loop (expected "
                                                                  "alpha, beta or phi)")));
}

ScenarioSpec read_scenario(const Design& d, const std::string& name, const nlohmann::json& j,
                           const std::string& file) {
  const std::string ptr = "/scenarios/" + escape_pointer_token(name);
  ScenarioSpec s;
  s.name = name;
  s.description = j.value("description", std::string());
  s.paper_figures = j.value("paper_figures", std::string());
  sim::SimConfig& c = s.config;
  c.loop =
      j.at("loop").get<std::string>() == "attitude" ? sim::LoopKind::attitude : sim::LoopKind::rate;
  c.duration_s = j.at("duration_s").get<double>();
  c.controller_dt_s = d.controller_sample_time_s;
  c.plant_dt_s = j.value("plant_step_s", d.controller_sample_time_s);
  const double ratio = c.controller_dt_s / c.plant_dt_s;
  if (std::abs(ratio - std::round(ratio)) > 1e-9 * ratio || std::round(ratio) < 1.0) {
    throw InputError(file, ptr + "/plant_step_s",
                     "the plant step must divide the controller sample time " +
                         std::to_string(c.controller_dt_s) + " s");
  }
  c.ideal_actuators = j.value("actuators", std::string("limited")) == "ideal";
  c.throttle = j.value("throttle", std::string("hold")) == "airspeed_pi"
                   ? sim::ThrottleMode::airspeed_pi
                   : sim::ThrottleMode::hold;
  c.throttle_pi = d.throttle_pi;
  c.mode = j.value("controller_mode", std::string("sampled")) == "continuous"
               ? sim::ControllerMode::continuous
               : sim::ControllerMode::sampled;
  c.reference_system = j.value("reference_system", false);
  c.log_every = j.value("log_every", 10);
  s.settling_band = j.value("settling_band", 0.1);
  // The size of a run (sim::kMaxPlantSteps, sim::kMaxLoggedSamples; the schema bounds the
  // duration and the steps), refused here, before any work.
  if (!(sim::plant_steps(c) <= static_cast<double>(sim::kMaxPlantSteps))) {
    std::ostringstream os;
    os << "a run of " << c.duration_s << " s at a plant step of " << c.plant_dt_s << " s ("
       << (j.contains("plant_step_s") ? "plant_step_s" : "/controller/rate/sample_time_s")
       << ") is " << sim::plant_steps(c) << " plant steps, more than the limit of "
       << sim::kMaxPlantSteps << " per run: shorten the run or lengthen the step";
    throw InputError(file, ptr + "/duration_s", os.str());
  }
  if (sim::logged_samples(c) > sim::kMaxLoggedSamples) {
    const long steps = std::lround(sim::plant_steps(c));
    const long needed = steps / sim::kMaxLoggedSamples + 1;  // steps / needed + 1 ≤ the limit
    std::ostringstream os;
    os << "logging one sample in " << c.log_every << " of " << steps << " plant steps is "
       << sim::logged_samples(c) << " samples, more than the limit of " << sim::kMaxLoggedSamples
       << " per run (about 200 MB in memory): set log_every to at least " << needed;
    throw InputError(file, ptr + "/log_every", os.str());
  }

  if (j.contains("controllers")) {
    for (const nlohmann::json& k : j.at("controllers")) {
      s.controllers.push_back(control::controller_kind(k.get<std::string>()));
    }
  } else {
    s.controllers = {control::ControllerKind::l1andi, control::ControllerKind::ndi,
                     control::ControllerKind::andi, control::ControllerKind::l1,
                     control::ControllerKind::mrac};
  }

  std::optional<double> event;
  if (j.contains("cg_shift")) {
    const nlohmann::json& cs = j.at("cg_shift");
    c.shift_time_s = cs.at("time_s").get<double>();
    c.shift_ramp_s = cs.value("ramp_s", 0.0);
    if (cs.contains("to_m")) {
      c.cg_after_m = vec3_of(cs.at("to_m"));
      s.own_cg_shift_target = true;
    } else if (d.cg.shift_m) {
      c.cg_after_m = *d.cg.shift_m;
    } else {
      throw InputError(file, ptr + "/cg_shift/to_m",
                       "no target CG: give to_m here or /cg/shift_m in the design");
    }
    event = c.shift_time_s;
  }
  const double unit = kDegToRad;  // deg/s → rad/s for rates, deg → rad for angles
  if (j.contains("commands")) {
    const nlohmann::json& cmds = j.at("commands");
    for (std::size_t i = 0; i < cmds.size(); ++i) {
      const nlohmann::json& cj = cmds.at(i);
      const std::string cptr = ptr + "/commands/" + std::to_string(i);
      sim::CommandSegment seg;
      seg.channel =
          channel_index(cj.at("channel").get<std::string>(), c.loop, file, cptr + "/channel");
      const std::string shape = cj.at("shape").get<std::string>();
      seg.shape = shape == "doublet" ? sim::CommandSegment::Shape::doublet
                  : shape == "ramp"  ? sim::CommandSegment::Shape::ramp
                                     : sim::CommandSegment::Shape::step;
      seg.start_s = cj.at("start_s").get<double>();
      seg.amplitude = cj.at("amplitude").get<double>() * unit;
      seg.duration_s = cj.value("duration_s", 1.0);
      seg.edge_s = cj.value("edge_s", 0.0);
      if (seg.start_s >= c.duration_s) {
        throw InputError(
            file, cptr + "/start_s",
            "the command starts after the end of the run (" + std::to_string(c.duration_s) + " s)");
      }
      if (!event) event = seg.start_s;
      c.commands.push_back(seg);
    }
  }
  s.metrics_event_s = j.value("metrics_event_s", event.value_or(0.0));
  if (s.metrics_event_s >= c.duration_s) {
    throw InputError(file, ptr + (j.contains("metrics_event_s") ? "/metrics_event_s" : ""),
                     "the metrics event time must be before the end of the run");
  }
  return s;
}

}  // namespace

void read_scenarios(const nlohmann::json& doc, const std::string& file, Design& d) {
  if (doc.contains("controller") && doc.at("controller").contains("throttle")) {
    const nlohmann::json& t = doc.at("controller").at("throttle");
    d.throttle_pi.kp_rad_per_m_s = t.value("kp_rad_per_m_s", d.throttle_pi.kp_rad_per_m_s);
    d.throttle_pi.ki_rad_per_m = t.value("ki_rad_per_m", d.throttle_pi.ki_rad_per_m);
  }
  if (!doc.contains("scenarios")) return;
  for (const auto& [name, j] : doc.at("scenarios").items()) {
    // Names become file names (DIR/<scenario>_<controller>.csv): lower case, digits, '_'.
    const bool ok =
        !name.empty() && name[0] >= 'a' && name[0] <= 'z' &&
        name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") == std::string::npos;
    if (!ok) {
      throw InputError(file, "/scenarios/" + escape_pointer_token(name),
                       "scenario names must start with a lower-case letter and contain only "
                       "a-z, 0-9 and '_', got '" +
                           name + "'");
    }
    d.scenarios.push_back(read_scenario(d, name, j, file));
  }
}

const ScenarioSpec& find_scenario(const Design& d, const std::string& name) {
  std::string known;
  for (const ScenarioSpec& s : d.scenarios) {
    if (s.name == name) return s;
    known += (known.empty() ? "" : ", ") + s.name;
  }
  throw InputError(d.file, "/scenarios",
                   "no scenario '" + name +
                       "' (the design has: " + (known.empty() ? std::string("none") : known) + ")");
}

}  // namespace l1andi::design
