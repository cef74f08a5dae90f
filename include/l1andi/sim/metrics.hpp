#pragma once
// Metrics of one closed-loop run, in the units of the reports (deg, deg/s, s).
//
// Per channel — rates p, q, r against the rate command (the scenario's, or the attitude loop's
// ω_cmd), attitudes α, β, φ against the attitude command (in a rate-loop run: against the trim
// value, so the metric is the deviation) — after the event time t_e (a CG shift or a command
// start):
//   peak |x − x_cmd| and its RMS over [t_e, end];
//   overshoot_pct: for a channel whose command at the end differs from its trim value (rates:
//     from 0), the largest excursion past the final command in its direction, in % of the
//     commanded change (NaN when the final command is the trim value);
//   settling_time_s: time from t_e after which |x − x_cmd| stays within the band
//     max(band_abs, 5 % of |final command|) (NaN if it never settles; 0 if always inside).
// Surfaces: largest |δ| (deg), largest |δ̇| (deg/s, backward differences of the log), total time
// on a position limit, and the energy ∫ (HP₅(δ̇))² dt summed over the surfaces after t_e, where HP₅
// is a 4th-order Butterworth high-pass at 5 Hz (two bilinear biquads, Q = 0.5412 and 1.3066):
// the ringing measure of the paper's MRAC claim, (deg/s)²·s. Also the largest prediction error
// ‖x̂ − x‖∞ after t_e (deg/s) and the largest |estimates|. With the reference system: the largest
// ‖x_ref − x‖∞ (deg/s, rates) and ‖u_L1,ref − u_L1‖∞ (deg) over the whole run, the quantities
// that (42) bounds by γ1/√Γ and γ2/√Γ.

#include <array>

#include "l1andi/airframe/actuators.hpp"
#include "l1andi/sim/closed_loop.hpp"

namespace l1andi::sim {

struct ChannelMetrics {
  double peak_abs_error_after_event = 0.0;  ///< deg/s
  double rms_error_after_event = 0.0;       ///< deg/s
  double overshoot_pct = 0.0;               ///< NaN when not defined
  double settling_time_s = 0.0;             ///< NaN when it never settles
};

struct RunMetrics {
  std::array<ChannelMetrics, 3> rate;      ///< p, q, r (deg/s)
  std::array<ChannelMetrics, 3> attitude;  ///< α, β, φ (deg)
  double max_surface_deg = 0.0;
  double peak_surface_rate_deg_s = 0.0;
  double saturation_time_s = 0.0;
  double surface_rate_energy_above_5hz = 0.0;  ///< (deg/s)² s
  double max_prediction_error_deg_s = 0.0;
  double max_abs_lambda_hat_deviation = 0.0;  ///< max |λ̂ − 1|
  double max_abs_theta_hat = 0.0, max_abs_sigma_hat = 0.0;
  double max_reference_deviation_x_deg_s = 0.0;  ///< NaN without the reference system
  double max_reference_deviation_u_deg = 0.0;    ///< NaN without the reference system
};

/// Channel names in metric order: "p", "q", "r", "alpha", "beta", "phi".
const char* channel_name(int index);

/// Needs a log with at least 2 samples; band_abs_deg_s > 0.
RunMetrics compute_metrics(const SimResult& run, double event_time_s, double band_abs_deg_s = 0.1);

}  // namespace l1andi::sim
