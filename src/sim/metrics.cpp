#include "l1andi/sim/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "l1andi/core/error.hpp"

namespace l1andi::sim {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// RBJ high-pass biquad, direct form I.
struct Biquad {
  double b0, b1, b2, a1, a2;
  double x1 = 0, x2 = 0, y1 = 0, y2 = 0;
  Biquad(double f0, double fs, double Q) {
    const double w0 = 2.0 * std::numbers::pi * f0 / fs, c = std::cos(w0);
    const double alpha = std::sin(w0) / (2.0 * Q), a0 = 1.0 + alpha;
    b0 = (1.0 + c) / 2.0 / a0;
    b1 = -(1.0 + c) / a0;
    b2 = b0;
    a1 = -2.0 * c / a0;
    a2 = (1.0 - alpha) / a0;
  }
  double operator()(double x) {
    const double y = b0 * x + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2;
    x2 = x1;
    x1 = x;
    y2 = y1;
    y1 = y;
    return y;
  }
};

// Tracking metrics of one channel, fed sample by sample after the event.
class ChannelTracker {
 public:
  ChannelTracker(double final_cmd, double trim, double band_abs)
      : final_(final_cmd), trim_(trim), band_(std::max(band_abs, 0.05 * std::abs(final_cmd - trim))) {}
  void add(double t, double value, double cmd) {
    const double err = value - cmd;
    m_.peak_abs_error_after_event = std::max(m_.peak_abs_error_after_event, std::abs(err));
    sum_sq_ += err * err;
    ++n_;
    if (final_ != trim_) {
      peak_past_ = std::max(peak_past_, (value - final_) * (final_ > trim_ ? 1.0 : -1.0));
    }
    if (std::abs(err) > band_) last_out_ = t;
  }
  ChannelMetrics finish(double t_e, double t_end, double dt) {
    m_.rms_error_after_event = n_ > 0 ? std::sqrt(sum_sq_ / static_cast<double>(n_)) : 0.0;
    m_.overshoot_pct = final_ != trim_ ? 100.0 * peak_past_ / std::abs(final_ - trim_) : kNaN;
    if (last_out_ < 0.0) {
      m_.settling_time_s = 0.0;
    } else if (last_out_ >= t_end) {
      m_.settling_time_s = kNaN;
    } else {
      m_.settling_time_s = last_out_ + dt - t_e;
    }
    return m_;
  }

 private:
  double final_, trim_, band_;
  double sum_sq_ = 0.0, peak_past_ = 0.0, last_out_ = -1.0;
  long n_ = 0;
  ChannelMetrics m_;
};

}  // namespace

const char* channel_name(int index) {
  static const char* const names[] = {"p", "q", "r", "alpha", "beta", "phi"};
  return index >= 0 && index < 6 ? names[index] : "?";
}

RunMetrics compute_metrics(const SimResult& run, double t_e, double band_abs) {
  const std::vector<LogSample>& log = run.log;
  if (log.size() < 2) throw Error("metrics", "metrics need a log of at least 2 samples");
  if (!(band_abs > 0.0)) throw Error("metrics", "the settling band must be > 0");
  RunMetrics m;
  m.saturation_time_s = run.saturation_time_s;
  const double dt = log[1].t_s - log[0].t_s;
  const Eigen::Vector3d final_rate = log.back().omega_cmd_rad_s * kRadToDeg;
  const Eigen::Vector3d final_att = log.back().x2_cmd_rad * kRadToDeg;
  const Eigen::Vector3d trim_att = run.x2_trim_rad * kRadToDeg;
  std::vector<ChannelTracker> track;
  for (int j = 0; j < 3; ++j) track.emplace_back(final_rate(j), 0.0, band_abs);
  for (int j = 0; j < 3; ++j) track.emplace_back(final_att(j), trim_att(j), band_abs);

  // Surface-rate high-pass filters (4th-order Butterworth at 5 Hz), one chain per surface.
  const double fs = 1.0 / dt;
  std::array<std::array<Biquad, 2>, 3> hp{{{Biquad(5.0, fs, 0.5412), Biquad(5.0, fs, 1.3066)},
                                           {Biquad(5.0, fs, 0.5412), Biquad(5.0, fs, 1.3066)},
                                           {Biquad(5.0, fs, 0.5412), Biquad(5.0, fs, 1.3066)}}};
  if (!run.reference_system) {
    m.max_reference_deviation_x_deg_s = m.max_reference_deviation_u_deg = kNaN;
  }
  for (std::size_t k = 0; k < log.size(); ++k) {
    const LogSample& s = log[k];
    m.max_surface_deg =
        std::max(m.max_surface_deg, s.surfaces_rad.cwiseAbs().maxCoeff() * kRadToDeg);
    if (k > 0) {
      const Eigen::Vector3d rate = (s.surfaces_rad - log[k - 1].surfaces_rad) / dt * kRadToDeg;
      m.peak_surface_rate_deg_s = std::max(m.peak_surface_rate_deg_s, rate.cwiseAbs().maxCoeff());
      for (int j = 0; j < 3; ++j) {
        const double y = hp[j][1](hp[j][0](rate(j)));
        if (s.t_s >= t_e) m.surface_rate_energy_above_5hz += y * y * dt;
      }
    }
    if (run.reference_system) {
      m.max_reference_deviation_x_deg_s =
          std::max(m.max_reference_deviation_x_deg_s,
                   (s.reference_omega_rad_s - s.x.segment<3>(airframe::state_index::p))
                           .lpNorm<Eigen::Infinity>() *
                       kRadToDeg);
      m.max_reference_deviation_u_deg = std::max(
          m.max_reference_deviation_u_deg,
          (s.reference_u_l1_rad - s.signals.u_adaptive).lpNorm<Eigen::Infinity>() * kRadToDeg);
    }
    if (s.t_s < t_e) continue;
    const Eigen::Vector3d x = s.x.segment<3>(airframe::state_index::p) * kRadToDeg;
    const Eigen::Vector3d xc = s.omega_cmd_rad_s * kRadToDeg;
    const Eigen::Vector3d a = s.x2_rad * kRadToDeg, ac = s.x2_cmd_rad * kRadToDeg;
    for (int j = 0; j < 3; ++j) {
      track[static_cast<std::size_t>(j)].add(s.t_s, x(j), xc(j));
      track[static_cast<std::size_t>(3 + j)].add(s.t_s, a(j), ac(j));
    }
    m.max_prediction_error_deg_s =
        std::max(m.max_prediction_error_deg_s, s.signals.prediction_error_inf * kRadToDeg);
    m.max_abs_lambda_hat_deviation = std::max(
        m.max_abs_lambda_hat_deviation, (s.signals.lambda_hat.array() - 1.0).abs().maxCoeff());
    m.max_abs_theta_hat = std::max(m.max_abs_theta_hat, s.signals.theta_hat.cwiseAbs().maxCoeff());
    m.max_abs_sigma_hat = std::max(m.max_abs_sigma_hat, s.signals.sigma_hat.cwiseAbs().maxCoeff());
  }
  for (int j = 0; j < 3; ++j) {
    m.rate[j] = track[static_cast<std::size_t>(j)].finish(t_e, log.back().t_s, dt);
    m.attitude[j] = track[static_cast<std::size_t>(3 + j)].finish(t_e, log.back().t_s, dt);
  }
  return m;
}

}  // namespace l1andi::sim
