#include "l1andi/tune/envelope.hpp"

#include <cstdio>

#include "l1andi/airframe/linearise.hpp"
#include "l1andi/core/error.hpp"

namespace l1andi::tune {
namespace {

std::string cg_name(const Vec3& c) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "cg[%+.3f,%+.3f,%+.3f]", c(0), c(1), c(2));
  return buf;
}

}  // namespace

std::vector<EnvelopeTrim> trim_envelope(const airframe::AirframeModel& model,
                                        const airframe::TrimRequest& base, const Vec3& cg_min,
                                        const Vec3& cg_max, const airframe::TrimLimits& limits,
                                        const airframe::MassProperties& nominal) {
  std::vector<std::pair<std::string, Vec3>> cgs{{"nominal", base.mass.cg_offset_m}};
  for (int corner = 0; corner < 8; ++corner) {
    Vec3 c;
    for (int k = 0; k < 3; ++k) c(k) = (corner >> k) & 1 ? cg_max(k) : cg_min(k);
    bool seen = false;
    for (const auto& [name, other] : cgs) seen = seen || other == c;
    if (!seen) cgs.emplace_back(cg_name(c), c);
  }
  airframe::MassProperties controller_model = nominal;
  controller_model.cg_offset_m.setZero();  // (67): the controller's model has Δr = 0
  std::vector<EnvelopeTrim> out;
  for (const auto& [name, cg] : cgs) {
    EnvelopeTrim e;
    e.name = name;
    airframe::TrimRequest rq = base;
    rq.mass.cg_offset_m = cg;
    e.mass = rq.mass;
    e.trim = airframe::trim(model, rq, limits);
    if (e.trim.status != airframe::TrimStatus::converged &&
        e.trim.status != airframe::TrimStatus::converged_inaccurate) {
      throw Error("envelope",
                  "trim at " + cg_name(cg) + " (" + name +
                      ") did not converge: " + airframe::to_string(e.trim.status) +
                      (e.trim.binding_limit.empty() ? "" : ", " + e.trim.binding_limit));
    }
    e.G1 =
        airframe::nominal_rate_dynamics(model, controller_model, e.trim.point.x, e.trim.point.u).G1;
    out.push_back(std::move(e));
  }
  return out;
}

std::vector<EnvelopePoint> envelope_points(const std::vector<EnvelopeTrim>& trims) {
  std::vector<EnvelopePoint> out;
  for (const EnvelopeTrim& t : trims) out.push_back({t.name, t.mass.cg_offset_m, t.G1});
  return out;
}

}  // namespace l1andi::tune
