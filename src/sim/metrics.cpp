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

}  // namespace

RunMetrics compute_metrics(const SimResult& run, double t_e, double band_abs) {
  const std::vector<LogSample>& log = run.log;
  if (log.size() < 2) throw Error("metrics", "metrics need a log of at least 2 samples");
  if (!(band_abs > 0.0)) throw Error("metrics", "the settling band must be > 0");
  RunMetrics m;
  m.saturation_time_s = run.saturation_time_s;
  const double dt = log[1].t_s - log[0].t_s;
  const Eigen::Vector3d final_cmd = log.back().omega_cmd_rad_s * kRadToDeg;

  // Surface-rate high-pass filters (4th-order Butterworth at 5 Hz), one chain per surface.
  const double fs = 1.0 / dt;
  std::array<std::array<Biquad, 2>, 3> hp{{{Biquad(5.0, fs, 0.5412), Biquad(5.0, fs, 1.3066)},
                                           {Biquad(5.0, fs, 0.5412), Biquad(5.0, fs, 1.3066)},
                                           {Biquad(5.0, fs, 0.5412), Biquad(5.0, fs, 1.3066)}}};
  Eigen::Vector3d sum_sq = Eigen::Vector3d::Zero();
  Eigen::Vector3d peak_past = Eigen::Vector3d::Zero();
  std::array<double, 3> last_out{-1.0, -1.0, -1.0};  // last time outside the band
  long n_after = 0;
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
    if (s.t_s < t_e) continue;
    ++n_after;
    const Eigen::Vector3d x = s.x.segment<3>(airframe::state_index::p) * kRadToDeg;
    const Eigen::Vector3d err = x - s.omega_cmd_rad_s * kRadToDeg;
    for (int j = 0; j < 3; ++j) {
      ChannelMetrics& c = m.rate[j];
      c.peak_abs_error_after_event = std::max(c.peak_abs_error_after_event, std::abs(err(j)));
      sum_sq(j) += err(j) * err(j);
      if (final_cmd(j) != 0.0) {
        peak_past(j) =
            std::max(peak_past(j), (x(j) - final_cmd(j)) * (final_cmd(j) > 0 ? 1.0 : -1.0));
      }
      const double band = std::max(band_abs, 0.05 * std::abs(final_cmd(j)));
      if (std::abs(err(j)) > band) last_out[j] = s.t_s;
    }
    m.max_prediction_error_deg_s =
        std::max(m.max_prediction_error_deg_s, s.signals.prediction_error_inf * kRadToDeg);
    m.max_abs_lambda_hat_deviation = std::max(
        m.max_abs_lambda_hat_deviation, (s.signals.lambda_hat.array() - 1.0).abs().maxCoeff());
    m.max_abs_theta_hat = std::max(m.max_abs_theta_hat, s.signals.theta_hat.cwiseAbs().maxCoeff());
    m.max_abs_sigma_hat = std::max(m.max_abs_sigma_hat, s.signals.sigma_hat.cwiseAbs().maxCoeff());
  }
  for (int j = 0; j < 3; ++j) {
    ChannelMetrics& c = m.rate[j];
    c.rms_error_after_event =
        n_after > 0 ? std::sqrt(sum_sq(j) / static_cast<double>(n_after)) : 0.0;
    c.overshoot_pct = final_cmd(j) != 0.0 ? 100.0 * peak_past(j) / std::abs(final_cmd(j)) : kNaN;
    if (last_out[j] < 0.0) {
      c.settling_time_s = 0.0;
    } else if (last_out[j] >= log.back().t_s) {
      c.settling_time_s = kNaN;
    } else {
      c.settling_time_s = last_out[j] + dt - t_e;
    }
  }
  return m;
}

}  // namespace l1andi::sim
