#pragma once
// Sustained-oscillation test of a flown run: does the loop sit in a limit cycle at the end?
//
// A linearised loop can be stable at trim while the nonlinear loop, with its rate limits, delay
// and adaptation, rings or falls into a limit cycle; and a loop can be unstable yet stay inside
// the envelope because the surfaces' limits bound it. Neither is an `ok` run. This test reads the
// logged time histories of the final `window_s` seconds of a run, but never earlier than
// `settle_s` after the last scheduled event (the end of the CG shift, of the last command edge):
// a run whose quiet part is shorter than `min_window_s` is not judged (no status from this test;
// its linearised loop still is judged where it is computed):
//   signals: the rate errors ω − ω_cmd of p, q, r (deg/s) and the surface positions (deg);
//   for each, split the window into two halves; A₁, A₂ are the half peak-to-peak amplitudes
//   (max − min)/2 of the first and second half;
//   the signal oscillates when, in the window,
//     A₂ ≥ the amplitude floor of its kind (rates 1 deg/s, surfaces 1 deg),
//     A₂ ≥ ½ A₁ (it is not decaying: a stable mode that still rings at the window's start decays
//        by more than half over 2 s unless ζω < ln 2 / 2 ≈ 0.35 1/s, which is a sustained
//        oscillation for a rate loop of several rad/s), and
//     it crosses its window mean at least 6 times (3 cycles), each crossing leaving a hysteresis
//        band of ±A₂/4 around the mean (so sensor noise far below the floor does not count).
// The floors sit a factor of 7 above the campaign's largest sensor-noise peaks (0.05 deg/s σ on
// the gyros: peaks near 0.15 deg/s) and below the smallest oscillation a pilot would call one.
// Ringing with growing amplitude (A₂ > A₁) is caught by the same test.
//
// Command chatter (CommandChatter, fed by the simulator at every controller sample: the log
// keeps one sample in `log_every` plant steps, and an alternation at half the sample rate is
// aliased there to a constant, while the rate-limited surfaces it drives move by only
// rate_limit × T per sample, below the surface floor): over the same window, for each surface
// command u (deg) at the controller samples k, with Δ_k = u_k − u_{k−1},
//   a reversal is a sample where Δ_k and Δ_{k−1} have opposite signs and both |Δ| ≥
//     chatter_step_deg (1 deg per sample: 1000 deg/s at 1 kHz, over ten times what the
//     surfaces can follow);
//   the command chatters when the reversals are at least chatter_fraction (1/2) of the window's
//     samples; amplitude = mean |Δ|/2 over the reversals, frequency = reversals / (2 × window).
// The campaign's sensor noise reverses a command by 1 deg at no more than 16 % of the samples
// (ANDI's unfiltered rudder; L1-ANDI 3 %); an adaptation Euler-unstable at high Γ alternates at
// 75-100 % of them. It is judged when the log-based test finds nothing.

#include <optional>
#include <string>
#include <vector>

#include "l1andi/sim/closed_loop.hpp"
#include "l1andi/sim/commands.hpp"

namespace l1andi::sim {

struct OscillationCriteria {
  double window_s = 4.0;            ///< final part of the run examined, at most
  double quiet_from_s = 0.0;        ///< the last scheduled event ends here
  double settle_s = 1.0;            ///< the window starts at least this long after it
  double min_window_s = 2.0;        ///< shorter quiet parts are not judged
  double rate_floor_deg_s = 1.0;    ///< smallest rate-error amplitude that counts
  double surface_floor_deg = 1.0;   ///< smallest surface amplitude that counts
  double decay_ratio = 0.5;         ///< A₂/A₁ at or above which it is not decaying
  int min_crossings = 6;            ///< mean crossings in the window (3 cycles)
  double chatter_step_deg = 1.0;    ///< smallest surface-command step that counts in a reversal
  double chatter_fraction = 0.5;    ///< reversals per window sample at or above which it chatters
};

struct Oscillation {
  /// "p", "q", "r" (rate errors), "aileron", "elevator", "rudder" (surfaces) or "aileron
  /// command", "elevator command", "rudder command" (command chatter)
  std::string signal;
  double amplitude = 0.0;      ///< A₂, deg/s or deg
  std::string unit;            ///< "deg/s" or "deg"
  double frequency_hz = 0.0;   ///< crossings / (2 × window)
  double window_s = 0.0;       ///< the window used
};

/// The largest sustained oscillation in the run's final window (by amplitude over floor), or
/// nothing. Needs at least 8 logged samples in the window (else nothing).
std::optional<Oscillation> sustained_oscillation(const std::vector<LogSample>& log,
                                                 const OscillationCriteria& c = {});

/// Where the final window of a run ending at t_end_s starts: max(t_end − window, quiet_from +
/// settle, 0) (the window is judged when t_end minus this is at least min_window_s).
double oscillation_window_start(double t_end_s, const OscillationCriteria& c);

/// The command-chatter test above, fed with the surface commands at every controller sample.
class CommandChatter {
 public:
  /// Counts the samples at t ≥ window_start_s (oscillation_window_start of the run's end).
  CommandChatter(double window_start_s, const OscillationCriteria& c)
      : criteria_(c), start_s_(window_start_s) {}
  /// The surface commands sent at controller sample time t_s (increasing), rad.
  void add(double t_s, const Vec3& command_rad);
  /// The chattering command with the largest reversal fraction, or nothing (also when the
  /// judged part, from the window start to the last sample, is shorter than min_window_s).
  std::optional<Oscillation> result() const;

 private:
  OscillationCriteria criteria_;
  double start_s_, last_t_s_ = 0.0;
  int seen_ = 0;  // samples so far, counted up to 2 (a reversal needs Δ_{k−1})
  Vec3 previous_deg_ = Vec3::Zero(), previous_step_deg_ = Vec3::Zero();
  long samples_ = 0;  // in the window
  Eigen::Array3d reversals_ = Eigen::Array3d::Zero(), reversal_steps_deg_ = Eigen::Array3d::Zero();
};

/// When the scheduled events of a run end: the CG shift (with its ramp) and the last edge of
/// any command segment (a step's edge, a doublet's last edge, a ramp's end); 0 without events.
double events_end_s(const std::vector<CommandSegment>& commands, double shift_time_s,
                    double shift_ramp_s);

/// "sustained oscillation in q: amplitude 14.2 deg/s at 2.9 Hz over the last 4 s".
std::string describe(const Oscillation& o);

}  // namespace l1andi::sim
