#include "l1andi/sim/oscillation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>

namespace l1andi::sim {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

struct Window {
  std::size_t begin = 0, mid = 0, end = 0;  // [begin, mid) first half, [mid, end) second half
  double length_s = 0.0;
};

double half_amplitude(const std::vector<double>& y, std::size_t b, std::size_t e) {
  const auto [lo, hi] = std::minmax_element(y.begin() + static_cast<std::ptrdiff_t>(b),
                                            y.begin() + static_cast<std::ptrdiff_t>(e));
  return 0.5 * (*hi - *lo);
}

// Crossings of the mean that leave the band ±band around it (a Schmitt trigger).
int mean_crossings(const std::vector<double>& y, std::size_t b, std::size_t e, double band) {
  double mean = 0.0;
  for (std::size_t k = b; k < e; ++k) mean += y[k];
  mean /= static_cast<double>(e - b);
  int side = 0, crossings = 0;
  for (std::size_t k = b; k < e; ++k) {
    const double d = y[k] - mean;
    const int s = d > band ? 1 : d < -band ? -1 : 0;
    if (s != 0 && side != 0 && s != side) ++crossings;
    if (s != 0) side = s;
  }
  return crossings;
}

}  // namespace

double oscillation_window_start(double t_end_s, const OscillationCriteria& c) {
  return std::max({t_end_s - c.window_s, c.quiet_from_s + c.settle_s, 0.0});
}

void CommandChatter::add(double t_s, const Vec3& command_rad) {
  const Vec3 u = command_rad * kDeg;
  const Vec3 step = u - previous_deg_;
  if (seen_ >= 2 && t_s >= start_s_) {
    ++samples_;
    last_t_s_ = t_s;
    for (int j = 0; j < 3; ++j) {
      const double a = step(j), b = previous_step_deg_(j);
      if (a * b < 0.0 && std::min(std::abs(a), std::abs(b)) >= criteria_.chatter_step_deg) {
        reversals_(j) += 1.0;
        reversal_steps_deg_(j) += std::abs(a);
      }
    }
  }
  if (seen_ >= 1) previous_step_deg_ = step;
  previous_deg_ = u;
  seen_ = std::min(seen_ + 1, 2);
}

std::optional<Oscillation> CommandChatter::result() const {
  // The window runs from its start to the last sample, as sustained_oscillation's.
  const double length = last_t_s_ - start_s_;
  if (samples_ < 2 || !(length >= criteria_.min_window_s)) return std::nullopt;
  static const char* const kNames[] = {"aileron command", "elevator command", "rudder command"};
  std::optional<Oscillation> worst;
  double worst_fraction = 0.0;
  for (int j = 0; j < 3; ++j) {
    const double fraction = reversals_(j) / static_cast<double>(samples_);
    if (!(fraction >= criteria_.chatter_fraction) || !(fraction > worst_fraction)) continue;
    worst_fraction = fraction;
    worst = Oscillation{kNames[j], 0.5 * reversal_steps_deg_(j) / reversals_(j), "deg",
                        reversals_(j) / (2.0 * length), length};
  }
  return worst;
}

std::optional<Oscillation> sustained_oscillation(const std::vector<LogSample>& log,
                                                 const OscillationCriteria& c) {
  if (log.size() < 8) return std::nullopt;
  const double t_end = log.back().t_s;
  const double start = std::max(oscillation_window_start(t_end, c), log.front().t_s);
  const double length = t_end - start;
  if (!(length >= c.min_window_s)) return std::nullopt;
  Window w;
  w.length_s = length;
  w.end = log.size();
  while (w.begin < w.end && log[w.begin].t_s < t_end - length) ++w.begin;
  w.mid = w.begin;
  while (w.mid < w.end && log[w.mid].t_s < t_end - 0.5 * length) ++w.mid;
  if (w.mid - w.begin < 4 || w.end - w.mid < 4) return std::nullopt;

  static const char* const kNames[] = {"p", "q", "r", "aileron", "elevator", "rudder"};
  std::optional<Oscillation> worst;
  double worst_ratio = 0.0;
  std::vector<double> y(log.size());
  for (int s = 0; s < 6; ++s) {
    const bool rate = s < 3;
    for (std::size_t k = w.begin; k < w.end; ++k) {
      const LogSample& ls = log[k];
      y[k] = rate ? (ls.x(3 + s) - ls.omega_cmd_rad_s(s)) * kDeg : ls.surfaces_rad(s - 3) * kDeg;
    }
    const double a1 = half_amplitude(y, w.begin, w.mid), a2 = half_amplitude(y, w.mid, w.end);
    const double floor = rate ? c.rate_floor_deg_s : c.surface_floor_deg;
    if (!(a2 >= floor) || !(a2 >= c.decay_ratio * a1)) continue;
    const int crossings = mean_crossings(y, w.begin, w.end, 0.25 * a2);
    if (crossings < c.min_crossings) continue;
    if (a2 / floor > worst_ratio) {
      worst_ratio = a2 / floor;
      worst = Oscillation{kNames[s], a2, rate ? "deg/s" : "deg",
                          static_cast<double>(crossings) / (2.0 * length), length};
    }
  }
  return worst;
}

double events_end_s(const std::vector<CommandSegment>& commands, double shift_time_s,
                    double shift_ramp_s) {
  double end = shift_time_s < 1e29 ? shift_time_s + shift_ramp_s : 0.0;
  for (const CommandSegment& s : commands) {
    using Shape = CommandSegment::Shape;
    const double last = s.shape == Shape::step      ? s.start_s + s.edge_s
                        : s.shape == Shape::doublet ? s.start_s + 2.0 * s.duration_s + s.edge_s
                                                    : s.start_s + s.duration_s;
    end = std::max(end, last);
  }
  return end;
}

std::string describe(const Oscillation& o) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "sustained oscillation in %s: amplitude %.3g %s at %.3g Hz over the last %.3g s",
                o.signal.c_str(), o.amplitude, o.unit.c_str(), o.frequency_hz, o.window_s);
  return buf;
}

}  // namespace l1andi::sim
