#include "l1andi/job/bound_assumptions.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "evidence_text.hpp"
#include "l1andi/airframe/linearise.hpp"
#include "l1andi/analysis/l1_design.hpp"
#include "l1andi/lti/l1_norm.hpp"

namespace l1andi::job {
namespace {

using detail::evidence_number;
using detail::kRadToDeg;

Vec3 logged(const sim::LogSample& s, LoggedVector which) {
  switch (which) {
    case LoggedVector::disturbance:
      return s.disturbance;
    case LoggedVector::predictor_disturbance:
      // The predictor (17) sees the commanded u: δ + u_surf − u_cmd (rad).
      return s.disturbance + s.surfaces_rad - s.signals.u;
    case LoggedVector::lambda_hat:
      return s.signals.lambda_hat;
  }
  return Vec3::Zero();
}

double max_abs(const sim::SimResult& r, LoggedVector which, int* where = nullptr) {
  double m = 0.0;
  for (const sim::LogSample& s : r.log) {
    const Vec3 v = logged(s, which).cwiseAbs();
    Eigen::Index i = 0;
    if (v.maxCoeff(&i) > m) {
      m = v(i);
      if (where) *where = static_cast<int>(i);
    }
  }
  return m;
}

// λmax(P)/λmin(Q) of the controller's P (A_mᵀP + PA_m = −Q).
double p_over_q(const control::RateControllerParams& p) {
  const Eigen::Matrix3d P = control::RateController(p).P();
  const double lmaxP = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(P).eigenvalues()(2);
  const double lminQ = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(p.Q).eigenvalues()(0);
  return lmaxP / lminQ;
}

AssumptionCheck check(const char* id, const char* bound, const char* text, bool held,
                      std::string evidence, std::vector<MeasuredValue> values) {
  return {id, bound, text, held, std::move(evidence), std::move(values)};
}

}  // namespace

double max_rate_of_change(const sim::SimResult& r, LoggedVector which, double t_skip_s) {
  // Finite differences per log interval (NaN for the skipped one), then per component the
  // median of three consecutive ones: a jump confined to one interval (a step, which a
  // piecewise-constant parameter may take) is dropped, a rate sustained over two intervals kept.
  const std::size_t n = r.log.size();
  if (n < 2) return 0.0;
  std::vector<Vec3> rate(n - 1, Vec3::Constant(NAN));
  for (std::size_t k = 1; k < n; ++k) {
    const sim::LogSample &a = r.log[k - 1], &b = r.log[k];
    const double dt = b.t_s - a.t_s;
    if (!(dt > 0.0) || (a.t_s < t_skip_s && t_skip_s <= b.t_s)) continue;
    rate[k - 1] = ((logged(b, which) - logged(a, which)) / dt).cwiseAbs();
  }
  double m = 0.0;
  for (std::size_t k = 0; k < rate.size(); ++k) {
    for (int i = 0; i < 3; ++i) {
      double w[3];
      int c = 0;
      for (std::size_t j = (k == 0 ? 0 : k - 1); j <= std::min(k + 1, rate.size() - 1); ++j) {
        if (!std::isnan(rate[j](i))) w[c++] = rate[j](i);
      }
      if (c == 0) continue;
      std::sort(w, w + c);
      m = std::max(m, c == 3 ? w[1] : w[0]);  // median of 3; at the ends, the smaller
    }
  }
  return m;
}

std::vector<AssumptionCheck> bound35_assumptions(const app::ScenarioRun& run,
                                                 const control::RateControllerParams& p,
                                                 double shift_time_s, double shift_ramp_s) {
  std::vector<AssumptionCheck> out;
  if (run.kind == control::ControllerKind::ndi || run.result.log.empty()) return out;
  const sim::SimResult& r = run.result;
  // Inner boxes: |θ* − c| ≤ (1 − ε)h, where (18)'s Lyapunov property holds.
  auto inner = [](const control::Box& b, int i, double v) {
    const double c = 0.5 * (b.lower(i) + b.upper(i)), h = 0.5 * (b.upper(i) - b.lower(i));
    return std::abs(v - c) <= (1.0 - b.boundary_layer) * h;
  };
  bool in = true;
  double worst_margin = 1e300;  // smallest (inner σ half width − |δ_pred,i|) over t, i (rad)
  for (const sim::LogSample& s : r.log) {
    const Vec3 d = logged(s, LoggedVector::predictor_disturbance);
    for (int i = 0; i < 3; ++i) {
      const double c = 0.5 * (p.sigma_box.lower(i) + p.sigma_box.upper(i));
      const double h =
          (1.0 - p.sigma_box.boundary_layer) * 0.5 * (p.sigma_box.upper(i) - p.sigma_box.lower(i));
      worst_margin = std::min(worst_margin, h - std::abs(d(i) - c));
    }
  }
  for (int i = 0; i < 3; ++i) in = in && inner(p.lambda_box, i, 1.0) && inner(p.theta_box, i, 0.0);
  const double dmax = max_abs(r, LoggedVector::predictor_disturbance);
  const double inner_sigma = (1.0 - p.sigma_box.boundary_layer) * p.sigma_box.upper.maxCoeff();
  out.push_back(check(
      "35-true-in-box", "35",
      "The true parameters lie in the projection boxes Theta is built from (witness lambda = 1, "
      "theta = 0, sigma = the predictor's lumped uncertainty, inside the inner boxes of (18))",
      in && worst_margin >= 0.0,
      "max |delta + u_surf - u_cmd| = " + evidence_number(dmax) +
          " rad against the inner sigma box " + evidence_number(inner_sigma) +
          " rad; lambda = 1 and theta = 0 " + (in ? "inside" : "outside") +
          " the inner lambda and theta boxes",
      {{"max_abs_predictor_uncertainty", dmax, "rad"}, {"inner_sigma_box", inner_sigma, "rad"}}));

  // Estimates against their boxes (the Euler steps are clamped, so this is a consistency check).
  double excess = 0.0;
  for (const sim::LogSample& s : r.log) {
    const control::Box* boxes[] = {&p.lambda_box, &p.theta_box, &p.sigma_box};
    const Vec3* est[] = {&s.signals.lambda_hat, &s.signals.theta_hat, &s.signals.sigma_hat};
    for (int b = 0; b < 3; ++b) {
      const Vec3 lo = boxes[b]->lower - *est[b], hi = *est[b] - boxes[b]->upper;
      excess = std::max({excess, lo.maxCoeff(), hi.maxCoeff()});
    }
  }
  const double sigma_max = run.metrics.max_abs_sigma_hat;
  const bool at_box = sigma_max >= p.sigma_box.upper.maxCoeff() * (1.0 - 1e-9);
  out.push_back(check(
      "35-estimates-in-box", "35", "The estimates stayed inside the projection bounds",
      excess <= 1e-12,
      "largest excursion outside a box " + evidence_number(excess) + "; max |sigma-hat| " +
          evidence_number(sigma_max) + " of " + evidence_number(p.sigma_box.upper.maxCoeff()) +
          " rad" + (at_box ? " (at the box)" : ""),
      {{"max_box_excursion", excess, "1"}, {"max_abs_sigma_hat", sigma_max, "rad"}}));

  const sim::LogSample& s0 = r.log.front();
  const double e0 = s0.signals.prediction_error_inf * kRadToDeg;
  out.push_back(check("35-e0", "35",
                      "The predictor starts at the measured state, e(0) = 0 (docs/method.md section 1)", e0 <= 1e-9,
                      "||x-hat(0) - x(0)|| = " + evidence_number(e0) + " deg/s",
                      {{"initial_prediction_error", e0, "deg/s"}}));

  // d = 0: the d term of Θ_m with the measured rate of σ (witness σ = δ_pred), the step skipped.
  const double d_meas = max_rate_of_change(r, LoggedVector::predictor_disturbance, shift_time_s);
  const std::string shift =
      shift_time_s > 1e29 ? std::string("no CG shift")
      : shift_ramp_s > 0.0
          ? "CG shift: ramp over " + evidence_number(shift_ramp_s) + " s from " +
                evidence_number(shift_time_s) + " s"
          : "CG shift: step change only, at " + evidence_number(shift_time_s) + " s";
  const analysis::Bound35 b35 = app::controller_bound35(p, d_meas);
  const double Theta0 = *b35.Theta_projection_boxes;
  const double Theta_d = *b35.Theta_projection_boxes_d_term;
  const double b_d = *b35.from_projection_boxes_rad_s * kRadToDeg;
  out.push_back(
      check("35-d0", "35",
            "Piecewise-constant true parameters (d = 0): steps (the CG shift, command edges) are "
            "allowed; the variation between steps adds at most 10 % to Theta",
            Theta_d <= kDTermFraction * Theta0,
            shift + "; max |d sigma/dt| = " + evidence_number(d_meas) +
                " rad/s between steps; d term " + evidence_number(Theta_d) + " vs Theta " +
                evidence_number(Theta0) + " (" + evidence_number(100.0 * Theta_d / Theta0) +
                " %); (35) with this d: " + evidence_number(b_d) + " deg/s",
            {{"max_sigma_rate", d_meas, "rad/s"},
             {"d_term", Theta_d, "1"},
             {"Theta", Theta0, "1"},
             {"bound35_with_measured_d", b_d, "deg/s"}}));
  return out;
}

std::vector<AssumptionCheck> bound42_assumptions(const app::ScenarioRun& run,
                                                 const control::RateControllerParams& p,
                                                 const app::PreparedDesign& prepared,
                                                 const Bound42Context& ctx, double shift_time_s) {
  std::vector<AssumptionCheck> out;
  const sim::SimResult& r = run.result;
  if (!r.reference_system || r.log.empty()) return out;
  out.push_back(check("42-condition16-envelope", "42",
                      "Condition (16) holds at every envelope point (certified upper bound < 1)",
                      ctx.condition_upper_envelope < 1.0,
                      "worst ||H1|| theta_b = " + evidence_number(ctx.condition_upper_envelope),
                      {{"condition_value_upper", ctx.condition_upper_envelope, "1"}}));

  // (16) along the run: ‖H1‖_L1 θ_b (certified upper) with G at the logged states every 0.5 s.
  const Eigen::Matrix3d A_m = (-p.omega_rad_s).asDiagonal();
  const double a = ctx.lambda_min * p.K_D;
  double worst = 0.0, worst_t = 0.0;
  lti::L1NormOptions opt;
  opt.relative_tolerance = 1e-6;
  double next_t = -1.0;
  const bool linear = run.kind == control::ControllerKind::l1;
  for (const sim::LogSample& s : r.log) {
    if (s.t_s < next_t) continue;
    next_t = s.t_s + 0.5;
    Eigen::Matrix3d G = p.B_p;
    if (!linear) {
      airframe::Controls u;
      u.surfaces_rad = s.surfaces_rad;
      u.throttles = prepared.trim.point.u.throttles;
      u.throttles.setConstant(s.throttle);
      G = airframe::nominal_rate_dynamics(*prepared.model, prepared.nominal, s.x, u).G1;
    }
    const double c = lti::l1_norm(analysis::h1_system(A_m, G, a), opt).upper * ctx.theta_b;
    if (c > worst) {
      worst = c;
      worst_t = s.t_s;
    }
    if (linear) break;  // B_p is constant
  }
  out.push_back(
      check("42-condition16-run", "42",
            linear ? "Condition (16) holds with the controller's G = B_p"
                   : "Condition (16) holds along the run (G = G1 at the logged states every 0.5 s)",
            worst < 1.0,
            "worst ||H1|| theta_b = " + evidence_number(worst) +
                (linear ? "" : " at t = " + evidence_number(worst_t) + " s"),
            {{"condition_value_upper_along_run", worst, "1"}}));

  // Assumption 4 with the design's bounds along the flown trajectory (λ = 1, θ = 0 witness is
  // not enough here: use |δ_i| ≤ θ_b‖x‖∞ + σ_b directly).
  double excess = -1e300, dmax = 0.0;
  for (const sim::LogSample& s : r.log) {
    const double xn = s.x.segment<3>(airframe::state_index::p).lpNorm<Eigen::Infinity>();
    for (int i = 0; i < 3; ++i) {
      excess = std::max(excess, std::abs(s.disturbance(i)) - ctx.theta_b * xn - ctx.sigma_b);
      dmax = std::max(dmax, std::abs(s.disturbance(i)));
    }
  }
  out.push_back(
      check("42-uncertainty", "42",
            "The true uncertainty stays within the design's bounds: |delta_i| <= theta_b ||x|| + "
            "sigma_b along the run (Assumption 4)",
            excess <= 0.0,
            "max |delta| = " + evidence_number(dmax) +
                " rad; largest excess over theta_b ||x|| + sigma_b (sigma_b = " +
                evidence_number(ctx.sigma_b) + ") = " + evidence_number(excess) + " rad",
            {{"max_abs_uncertainty", dmax, "rad"}, {"max_excess_over_bound", excess, "rad"}}));

  const double d_meas = max_rate_of_change(r, LoggedVector::disturbance, shift_time_s);
  const double Theta_d =
      4.0 * 3.0 * p_over_q(p) * ctx.sigma_b * std::max(0.0, d_meas - ctx.d_sigma);
  out.push_back(check(
      "42-d", "42",
      "The uncertainty varies no faster than the design's d_sigma (a CG step allowed), or the "
      "excess adds at most 10 % to Theta_mimo",
      Theta_d <= kDTermFraction * ctx.Theta_mimo,
      "max |d delta/dt| = " + evidence_number(d_meas) +
          " rad/s outside the step (design d_sigma = " + evidence_number(ctx.d_sigma) +
          "); extra d term " + evidence_number(Theta_d) + " vs Theta_mimo " +
          evidence_number(ctx.Theta_mimo),
      {{"max_uncertainty_rate", d_meas, "rad/s"},
       {"extra_d_term", Theta_d, "1"},
       {"Theta_mimo", ctx.Theta_mimo, "1"}}));

  const double lam_rate = max_rate_of_change(r, LoggedVector::lambda_hat, -1.0);
  const double limit = kSlowLambdaFraction * ctx.lambda_min * p.K_D;
  out.push_back(check(
      "42-slow-lambda", "42",
      "Slowly varying lambda-hat (docs/method.md section 5: u_NDI uses lambda-hat): max |d lambda-hat/dt| <= 0.1 "
      "lambda_min K_D",
      lam_rate <= limit,
      "max |d lambda-hat/dt| = " + evidence_number(lam_rate) + " 1/s against " +
          evidence_number(limit) + " 1/s",
      {{"max_lambda_hat_rate", lam_rate, "1/s"}, {"limit", limit, "1/s"}}));
  return out;
}

}  // namespace l1andi::job
