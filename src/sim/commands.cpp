#include "l1andi/sim/commands.hpp"

#include <algorithm>

#include "l1andi/core/error.hpp"

namespace l1andi::sim {
namespace {

// 0 before t0, 1 after t0 + edge, linear in between (a sharp step for edge = 0); or its time
// derivative (1/edge on the edge, 0 elsewhere: the jump of a sharp step has no finite rate).
double smooth_step(double t, double t0, double edge, bool rate) {
  if (edge <= 0.0) return rate ? 0.0 : (t >= t0 ? 1.0 : 0.0);
  if (rate) return t >= t0 && t < t0 + edge ? 1.0 / edge : 0.0;
  return std::clamp((t - t0) / edge, 0.0, 1.0);
}

Eigen::Vector3d evaluate(const std::vector<CommandSegment>& segments, double t, bool rate) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const CommandSegment& s : segments) {
    if (s.channel < 0 || s.channel > 2) {
      throw Error("commands",
                  "command channel must be 0, 1 or 2, got " + std::to_string(s.channel));
    }
    if (!(s.duration_s >= 0.0) || !(s.edge_s >= 0.0)) {
      throw Error("commands", "command durations must be >= 0");
    }
    double v = 0.0;
    switch (s.shape) {
      case CommandSegment::Shape::step:
        v = smooth_step(t, s.start_s, s.edge_s, rate);
        break;
      case CommandSegment::Shape::doublet: {
        const double t1 = s.start_s + s.duration_s, t2 = t1 + s.duration_s;
        // +1 on [start, t1], −1 on [t1, t2], 0 after; every edge is centred on its switching
        // time (the first begins edge/2 early): the net area is 0 and each half's is
        // A·(duration − edge/4), the middle edge taking A·edge/4 from each.
        const double e = s.edge_s, h = 0.5 * s.edge_s;
        v = smooth_step(t, s.start_s - h, e, rate) - 2.0 * smooth_step(t, t1 - h, e, rate) +
            smooth_step(t, t2 - h, e, rate);
        break;
      }
      case CommandSegment::Shape::ramp:
        v = smooth_step(t, s.start_s, s.duration_s, rate);
        break;
    }
    c(s.channel) += s.amplitude * v;
  }
  return c;
}

}  // namespace

Eigen::Vector3d command_at(const std::vector<CommandSegment>& segments, double t) {
  return evaluate(segments, t, false);
}

Eigen::Vector3d command_rate_at(const std::vector<CommandSegment>& segments, double t) {
  return evaluate(segments, t, true);
}

}  // namespace l1andi::sim
