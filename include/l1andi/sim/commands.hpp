#pragma once
// Command profiles for rate (p, q, r) or attitude (α, β, φ) channels: steps, doublets and ramps,
// each with a start time, an amplitude and smoothed (linearly ramped) edges, summed per channel.
// Units: rad/s for rate channels and rad for attitude channels (the scenario file speaks deg).

#include <Eigen/Core>
#include <vector>

namespace l1andi::sim {

struct CommandSegment {
  enum class Shape { step, doublet, ramp };
  Shape shape = Shape::step;
  int channel = 0;  ///< 0, 1, 2
  double start_s = 0.0;
  double amplitude = 0.0;   ///< rad/s or rad; a doublet goes +amplitude then −amplitude
  double duration_s = 1.0;  ///< doublet: length of each half; ramp: time to reach the amplitude
  double edge_s = 0.0;      ///< step/doublet edges ramped over this time (0: sharp)
};

/// Sum of the segments at time t, per channel. Throws l1andi::Error("commands", …) for a channel
/// outside 0…2 or negative durations.
Eigen::Vector3d command_at(const std::vector<CommandSegment>& segments, double t_s);

/// Time derivative of command_at (per second); 0 across the jump of a sharp edge. The attitude
/// loop's feed-forward ẋ2,cmd of (68).
Eigen::Vector3d command_rate_at(const std::vector<CommandSegment>& segments, double t_s);

}  // namespace l1andi::sim
