// Rate controllers (docs/method.md §2-3) in closed loop with a synthetic rate plant built here,
//   ẋ = F x + G(λ∘u + θ‖x‖∞ + σ)                                           (paper (6)-(10)),
// u held over each controller sample dt = 1e-3 s (zero-order hold), the plant integrated by RK4
// with ten steps per sample, and the controller told the exact nominal model f1 = F x, G1 = G
// (A_p = F, B_p = G, u_trim = 0 for the linear baseline). Every scenario lasts ≤ 4 s.
//
// Measured values of the scenario metrics are recorded as test properties (see
// --gtest_output=xml) so that a change of behaviour shows in the report, not only a pass/fail.
#include "l1andi/control/rate_controller.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <gtest/gtest.h>

#include "l1andi/core/error.hpp"
#include "support/testing.hpp"

namespace l1andi::control {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using l1andi::testing::expect_error_subject;

constexpr double kEps = std::numeric_limits<double>::epsilon();

// ---------------------------------------------------------------------------------------------
// The synthetic plant and the closed-loop simulation.

// Well-conditioned input matrix (cond₂ ≈ 7.3): roll, pitch and yaw effectiveness of different
// sizes with small cross-couplings.
Matrix3d plant_G() {
  Matrix3d G;
  G << 0.80, 0.05, -0.03,  //
      0.04, 2.40, 0.06,    //
      -0.02, 0.03, 0.33;
  return G;
}

// Stable damping with coupling (eigenvalues near −1.2, −0.8, −0.5).
Matrix3d plant_F() {
  Matrix3d F;
  F << -1.20, 0.10, 0.20,  //
      0.05, -0.80, 0.00,   //
      0.10, -0.05, -0.50;
  return F;
}

double inf_norm(const Matrix3d& M) { return M.cwiseAbs().rowwise().sum().maxCoeff(); }
double inf_norm(const Vector3d& v) { return v.lpNorm<Eigen::Infinity>(); }

struct Plant {
  Matrix3d F = plant_F(), G = plant_G();
  Vector3d lambda = Vector3d::Ones(), theta = Vector3d::Zero(), sigma = Vector3d::Zero();
  Vector3d rate(const Vector3d& x, const Vector3d& u) const {
    return F * x + G * (lambda.cwiseProduct(u) + theta * inf_norm(x) + sigma);
  }
};

enum class Integrator { euler, rk4 };

struct Scenario {
  double dt = 1e-3;   ///< controller sample time, s
  int substeps = 10;  ///< plant steps per sample, u held
  Integrator integrator = Integrator::rk4;
  double duration = 3.0;  ///< s
  std::function<Vector3d(double)> command = [](double) { return Vector3d::Zero(); };
  std::function<Vector3d(double)> sigma;  ///< σ(t); empty: the plant's constant σ
  Vector3d x0 = Vector3d::Zero();
};

struct Log {
  double dt = 0.0;
  std::vector<double> t;
  std::vector<Vector3d> x, x_cmd, u, x_dot;  // at the sample instants (x_dot: right after u_k)
  std::vector<RateSignals> s;
  size_t at(double time) const { return static_cast<size_t>(std::lround(time / dt)); }
};

Log simulate(RateController& c, Plant plant, const Scenario& run) {
  Log log;
  log.dt = run.dt;
  Vector3d x = run.x0;
  const int n = static_cast<int>(std::lround(run.duration / run.dt));
  const double h = run.dt / run.substeps;
  for (int k = 0; k <= n; ++k) {
    const double t = k * run.dt;
    if (run.sigma) plant.sigma = run.sigma(t);
    RateInput in;
    in.omega_rad_s = x;
    in.omega_cmd_rad_s = run.command(t);
    in.f1 = plant.F * x;
    in.G1 = plant.G;
    const Vector3d u = c.update(in, run.dt);
    log.t.push_back(t);
    log.x.push_back(x);
    log.x_cmd.push_back(in.omega_cmd_rad_s);
    log.u.push_back(u);
    log.x_dot.push_back(plant.rate(x, u));
    log.s.push_back(c.signals());
    for (int j = 0; j < run.substeps; ++j) {
      if (run.integrator == Integrator::euler) {
        x += h * plant.rate(x, u);
      } else {
        const Vector3d k1 = plant.rate(x, u);
        const Vector3d k2 = plant.rate(x + 0.5 * h * k1, u);
        const Vector3d k3 = plant.rate(x + 0.5 * h * k2, u);
        const Vector3d k4 = plant.rate(x + h * k3, u);
        x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
      }
    }
  }
  return log;
}

RateControllerParams params(ControllerKind kind) {
  RateControllerParams p;  // paper gains K_D = 20, Γ = 400, Q = diag(2, 5, 10); ω = (5, 5, 3)
  p.kind = kind;
  p.A_p = plant_F();
  p.B_p = plant_G();
  p.u_trim_rad.setZero();
  return p;
}

// Continuous reference model ẋ = A_m(x − x_c), A_m = −diag(ω), for a constant command.
Vector3d reference_model(const Vector3d& omega, const Vector3d& x0, const Vector3d& xc, double t) {
  const Vector3d decay = (-omega * t).array().exp();
  return xc + decay.cwiseProduct(x0 - xc);
}

// Bound of the hold error of a run on the linear plant (θ = 0): within a sample u is constant,
// so ẍ = F ẋ and ‖x(t) − x_k‖∞ ≤ dt e^{‖F‖∞dt} max_k‖ẋ_k‖∞; the error the hold injects into the
// reference model is w = (F − A_m)(x − x_k) (see NdiStepResponse… below), ‖w‖∞ ≤ this value.
double hold_disturbance_bound(const Log& log, const Matrix3d& A_m) {
  const Matrix3d F = plant_F();
  double xdot = 0.0;
  for (const Vector3d& v : log.x_dot) xdot = std::max(xdot, inf_norm(v));
  return inf_norm(Matrix3d(F - A_m)) * log.dt * std::exp(inf_norm(F) * log.dt) * xdot;
}

// max over samples k ∈ [from, end) of ‖a_k − b_k‖∞.
double max_diff(const std::vector<Vector3d>& a, const std::vector<Vector3d>& b, size_t from = 0) {
  double m = 0.0;
  for (size_t k = from; k < std::min(a.size(), b.size()); ++k) {
    m = std::max(m, inf_norm(Vector3d(a[k] - b[k])));
  }
  return m;
}

std::vector<Vector3d> tracking_error(const Log& log) {
  std::vector<Vector3d> e;
  for (size_t k = 0; k < log.x.size(); ++k) e.push_back(log.x[k] - log.x_cmd[k]);
  return e;
}

double max_norm(const std::vector<Vector3d>& e, size_t from = 0) {
  double m = 0.0;
  for (size_t k = from; k < e.size(); ++k) m = std::max(m, inf_norm(e[k]));
  return m;
}

// Root mean square of ‖e_k‖₂ over k ∈ [from, end).
double rms(const std::vector<Vector3d>& e, size_t from = 0) {
  double s = 0.0;
  for (size_t k = from; k < e.size(); ++k) s += e[k].squaredNorm();
  return std::sqrt(s / static_cast<double>(e.size() - from));
}

// Control activity: total variation Σ_k ‖u_k − u_{k−1}‖₁ over k ∈ [from, end).
double total_variation(const std::vector<Vector3d>& u, size_t from = 1) {
  double s = 0.0;
  for (size_t k = std::max<size_t>(from, 1); k < u.size(); ++k) s += (u[k] - u[k - 1]).lpNorm<1>();
  return s;
}

void record(const char* key, double value) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4e", value);
  ::testing::Test::RecordProperty(key, buf);
}

bool inside(const Vector3d& v, const Box& b) {
  return (v.array() >= b.lower.array()).all() && (v.array() <= b.upper.array()).all();
}

const Vector3d kStep(0.2, -0.15, 0.1);  // rad/s: a rate step on all three axes
const Vector3d kSigma(0.3, -0.2, 0.1);  // rad/s²: the step disturbance of (c)

// ---------------------------------------------------------------------------------------------
// (a) NDI with the exact model is the reference model.

TEST(RateControllerNdi, ExactModelGivesTheReferenceModelSampleBySample) {
  // With one Euler plant step of dt per sample the closed loop is exactly
  // x_{k+1} = x_k + dt(F x_k + G G⁻¹(A_m(x_k − x_c) − F x_k)) = x_k + dt A_m(x_k − x_c), the
  // Euler reference model; only rounding separates them. The solve's backward error gives
  // ‖G u − r‖ ≲ c κ(G) ε ‖r‖ (κ ≈ 7.3, ‖r‖ ≲ 2) per sample, contracted by the reference model:
  // accumulated ≲ c κ ε ‖r‖ /ω_min ≈ 1e-15 c. 1e-13 allows c ≈ 100.
  RateController c(params(ControllerKind::ndi));
  Scenario run;
  run.substeps = 1;
  run.integrator = Integrator::euler;
  run.duration = 2.0;
  run.x0 = Vector3d(0.05, 0.1, -0.05);
  run.command = [](double) { return kStep; };
  const Log log = simulate(c, Plant{}, run);
  Vector3d x = run.x0;
  double err = 0.0;
  for (size_t k = 0; k < log.x.size(); ++k) {
    err = std::max(err, inf_norm(Vector3d(log.x[k] - x)));
    x += run.dt * c.A_m() * (x - kStep);
  }
  record("max_error_rad_s", err);
  EXPECT_LT(err, 1e-13);
}

TEST(RateControllerNdi, StepResponseMatchesTheContinuousReferenceModelToTheHoldError) {
  // RK4 plant (h = 1e-4 s: local error ~h⁵‖F‖⁵, negligible) with u held over dt = 1e-3 s.
  // Within a sample ẋ = F x + A_m(x_k − x_c) − F x_k = A_m(x − x_c) + w, w = (F − A_m)(x − x_k):
  // the continuous reference model driven by the hold error. For the diagonal A_m = −diag(ω),
  // E = x − x_ref obeys |E_i| ≤ sup|w_i|/ω_i ≤ ‖w‖∞/ω_min — a rigorous bound, evaluated on the
  // run's own ẋ (see hold_disturbance_bound). With dt = 1e-3 it is 1.4e-3 rad/s; the measured
  // error, 1.4e-4, is ten times smaller: the bound takes the peak ẋ (just after the step) for the
  // whole run and the full sample for x − x_k, whose average over a sample is half of that.
  RateController c(params(ControllerKind::ndi));
  Scenario run;
  run.duration = 2.0;
  run.command = [](double) { return kStep; };
  const Log log = simulate(c, Plant{}, run);
  const Vector3d omega = c.params().omega_rad_s;
  double err = 0.0;
  for (size_t k = 0; k < log.x.size(); ++k) {
    err = std::max(err,
                   inf_norm(Vector3d(log.x[k] - reference_model(omega, run.x0, kStep, log.t[k]))));
  }
  const double bound = hold_disturbance_bound(log, c.A_m()) / omega.minCoeff();
  record("max_error_rad_s", err);
  record("bound_rad_s", bound);
  EXPECT_LE(err, bound);
  EXPECT_GT(err, 0.01 * bound);  // the bound is of the right order, not vacuous
}

TEST(RateControllerNdi, ConstantDisturbanceGivesTheSteadyErrorMinusAmInverseGSigma) {
  // (c) With the exact model NDI cancels f and G: ẋ = A_m(x − x_c) + Gσ, so the steady error is
  // x − x_c = −A_m⁻¹Gσ, and per channel the error is ss_i(1 − e^{−ω_i t}) from x(0) = x_c. After
  // 4 s the transient left is e^{−ω_min·4} = 6e-6 of |ss| and the hold error decays with ẋ, so
  // 1e-4 relative to ‖ss‖∞ is a margin of ~10.
  RateController c(params(ControllerKind::ndi));
  Plant plant;
  plant.sigma = kSigma;
  Scenario run;
  run.duration = 4.0;
  const Log log = simulate(c, plant, run);
  const Vector3d ss = -c.A_m().inverse() * plant_G() * kSigma;  // [0.0454, −0.0924, 0.0070]
  const Vector3d e = log.x.back() - log.x_cmd.back();
  record("steady_error_inf_rad_s", inf_norm(e));
  EXPECT_LT(inf_norm(Vector3d(e - ss)), 1e-4 * inf_norm(ss))
      << e.transpose() << " vs " << ss.transpose();
}

// ---------------------------------------------------------------------------------------------
// (b) L1-ANDI without uncertainty.

TEST(RateControllerL1andi, EstimatesStayExactlyNominalWhenThePlantMatchesThePredictor) {
  // With one Euler plant step per sample the plant is x_{k+1} = x_k + dt A_m(x_k − x_c) (NDI part
  // exact while λ̂ = 1, u_L1 = 0) and so is the predictor: e = x̂ − x stays at rounding level,
  // y = GᵀPe ~ 1e-16, and the estimates move by Γ dt y ~ 1e-16 per sample. 1e-12 is generous.
  RateController c(params(ControllerKind::l1andi));
  Scenario run;
  run.substeps = 1;
  run.integrator = Integrator::euler;
  run.command = [](double) { return kStep; };
  const Log log = simulate(c, Plant{}, run);
  for (const RateSignals& s : log.s) {
    ASSERT_LT(inf_norm(Vector3d(s.lambda_hat - Vector3d::Ones())), 1e-12);
    ASSERT_LT(inf_norm(s.theta_hat), 1e-12);
    ASSERT_LT(inf_norm(s.sigma_hat), 1e-12);
    ASSERT_LT(s.prediction_error_inf, 1e-12);
  }
}

TEST(RateControllerL1andi, WithoutUncertaintyEstimatesStayNearNominal) {
  // With the RK4 plant and the hold, the only thing the estimator sees is the hold error w
  // (‖w‖∞ ≤ 4.3e-3 rad/s² here, hold_disturbance_bound), mostly at the command step. Read as an
  // input disturbance it is at most ‖G⁻¹‖∞‖w‖∞ ≈ 1.3e-2 rad/s², which bounds what σ̂ and θ̂‖x‖
  // need to absorb. Measured: |λ̂ − 1| 6.5e-8, |θ̂| 5.3e-5, |σ̂| 4.4e-4, ‖e‖∞ 3.5e-5 rad/s. The
  // thresholds are ten times the measured values (and |σ̂| stays under the disturbance scale).
  RateController c(params(ControllerKind::l1andi));
  Scenario run;
  run.command = [](double) { return kStep; };
  const Log log = simulate(c, Plant{}, run);
  double dl = 0, dth = 0, ds = 0, pe = 0;
  for (const RateSignals& s : log.s) {
    dl = std::max(dl, inf_norm(Vector3d(s.lambda_hat - Vector3d::Ones())));
    dth = std::max(dth, inf_norm(s.theta_hat));
    ds = std::max(ds, inf_norm(s.sigma_hat));
    pe = std::max(pe, s.prediction_error_inf);
  }
  const double scale =
      inf_norm(Matrix3d(plant_G().inverse())) * hold_disturbance_bound(log, c.A_m());
  record("max_lambda_dev", dl);
  record("max_theta_hat", dth);
  record("max_sigma_hat", ds);
  record("max_prediction_error", pe);
  record("disturbance_scale", scale);
  EXPECT_LT(dl, 1e-6);
  EXPECT_LT(dth, 5e-4);
  EXPECT_LT(ds, 5e-3);
  EXPECT_LT(ds, scale);
  EXPECT_LT(pe, 5e-4);
}

TEST(RateControllerL1andi, WithoutUncertaintyTracksLikeNdi) {
  // Both loops see the same hold error; L1-ANDI's adaptive part reacts only to it, so the two
  // trajectories differ by less than the hold-error bound of NDI itself (1.4e-3 rad/s).
  // Measured: 4.9e-5 rad/s.
  Scenario run;
  run.command = [](double) { return kStep; };
  RateController ndi(params(ControllerKind::ndi)), l1(params(ControllerKind::l1andi));
  const Log a = simulate(ndi, Plant{}, run), b = simulate(l1, Plant{}, run);
  const double diff = max_diff(a.x, b.x);
  const double bound = hold_disturbance_bound(a, ndi.A_m()) / ndi.params().omega_rad_s.minCoeff();
  record("max_difference_rad_s", diff);
  record("bound_rad_s", bound);
  EXPECT_LT(diff, bound);
}

// ---------------------------------------------------------------------------------------------
// (c) Step disturbance σ = [0.3, −0.2, 0.1] rad/s² from t = 0, x_cmd = 0, 4 s.

struct DisturbanceRuns {
  Log ndi, l1andi;
  Vector3d ndi_steady;
};

DisturbanceRuns disturbance_runs() {
  Plant plant;
  plant.sigma = kSigma;
  Scenario run;
  run.duration = 4.0;
  RateController ndi(params(ControllerKind::ndi)), l1(params(ControllerKind::l1andi));
  DisturbanceRuns r{simulate(ndi, plant, run), simulate(l1, plant, run), Vector3d::Zero()};
  r.ndi_steady = -ndi.A_m().inverse() * plant_G() * kSigma;
  return r;
}

TEST(RateControllerL1andi, RemovesMostOfTheSteadyErrorOfAStepDisturbance) {
  // NDI's steady error is −A_m⁻¹Gσ (‖·‖∞ = 0.0924 rad/s, checked above). L1-ANDI's error falls
  // below 5 % of it for good at t* = 0.79 s (measured) and is 3e-4 rad/s (0.3 %) from 2 s on,
  // 3.5e-6 rad/s at 4 s. Asserted: below 5 % for all t ≥ 1.5 s (margin for t*), below 1 % at 4 s.
  const DisturbanceRuns r = disturbance_runs();
  const double ndi_ss = inf_norm(r.ndi_steady);
  const auto e = tracking_error(r.l1andi);
  size_t last_above = 0;
  for (size_t k = 0; k < e.size(); ++k) {
    if (inf_norm(e[k]) >= 0.05 * ndi_ss) last_above = k;
  }
  record("time_below_5pct_s", r.l1andi.t[last_above]);
  record("max_error_after_1.5s_rad_s", max_norm(e, r.l1andi.at(1.5)));
  record("max_error_after_2s_rad_s", max_norm(e, r.l1andi.at(2.0)));
  record("final_error_rad_s", inf_norm(e.back()));
  EXPECT_LT(max_norm(e, r.l1andi.at(1.5)), 0.05 * ndi_ss);
  EXPECT_LT(inf_norm(e.back()), 0.01 * ndi_ss);
}

TEST(RateControllerL1andi, SigmaHatConvergesToLambdaHatTimesSigma) {
  // At the equilibrium of the L1-ANDI loop (x = x_c = 0, so θ̂‖x‖ = 0 and u_NDI = 0): the filter
  // gives λ̂ u_L1 + σ̂ = 0 and the plant 0 = G(u_L1 + σ), so σ̂ = λ̂∘σ. λ̂ itself is only weakly
  // excited (its regressor is u_L1) and freezes where the transient left it, so σ̂ → σ up to
  // |λ̂ − 1||σ|: measured ‖σ̂ − λ̂∘σ‖∞ = 3.9e-6, ‖σ̂ − σ‖∞ = 7.9e-3 with ‖λ̂ − 1‖∞ = 0.039 at
  // 4 s. Asserted: the equilibrium relation to 1e-4 (the remaining transient is ~1e-5) and
  // σ̂ − σ within ‖λ̂ − 1‖∞‖σ‖∞ + 1e-4, with every estimate inside its box.
  const DisturbanceRuns r = disturbance_runs();
  const RateSignals& s = r.l1andi.s.back();
  const RateControllerParams p = params(ControllerKind::l1andi);
  const double lam_dev = inf_norm(Vector3d(s.lambda_hat - Vector3d::Ones()));
  record("sigma_hat_minus_lambda_sigma",
         inf_norm(Vector3d(s.sigma_hat - s.lambda_hat.cwiseProduct(kSigma))));
  record("sigma_hat_minus_sigma", inf_norm(Vector3d(s.sigma_hat - kSigma)));
  record("lambda_hat_dev", lam_dev);
  EXPECT_LT(inf_norm(Vector3d(s.sigma_hat - s.lambda_hat.cwiseProduct(kSigma))), 1e-4);
  EXPECT_LT(inf_norm(Vector3d(s.sigma_hat - kSigma)), lam_dev * inf_norm(kSigma) + 1e-4);
  EXPECT_LT(lam_dev, 0.1);  // λ̂ stays near 1: it is not where the disturbance went
  for (const RateSignals& q : r.l1andi.s) {
    ASSERT_TRUE(inside(q.sigma_hat, p.sigma_box));
    ASSERT_TRUE(inside(q.theta_hat, p.theta_box));
    ASSERT_TRUE(inside(q.lambda_hat, p.lambda_box));
  }
}

// ---------------------------------------------------------------------------------------------
// (d) Loss of control effectiveness λ = [0.6, 0.7, 0.8], rate step, 3 s.

TEST(RateControllerL1andi, TracksBetterThanNdiUnderEffectivenessLoss) {
  // NDI with λ < 1 leaves part of f uncancelled: per channel (diagonal approximation) the steady
  // response is λω/((1 − λ)|F_ii| + λω) of the command, a steady error of a few percent.
  // Measured: RMS ‖e‖₂ over [0.5, 3] s NDI 3.5e-2, L1-ANDI 6.8e-3 rad/s; max ‖e‖∞ over [2, 3] s
  // NDI 2.7e-2, L1-ANDI 1.2e-3 rad/s; L1-ANDI's largest error is the initial one (0.2 rad/s).
  // Asserted: L1-ANDI's RMS below NDI's, its late error below a fifth of NDI's, and bounded:
  // never more than 10 % above the initial error.
  Plant plant;
  plant.lambda = Vector3d(0.6, 0.7, 0.8);
  Scenario run;
  run.command = [](double) { return kStep; };
  RateController ndi(params(ControllerKind::ndi)), l1(params(ControllerKind::l1andi));
  const Log a = simulate(ndi, plant, run), b = simulate(l1, plant, run);
  const auto ea = tracking_error(a), eb = tracking_error(b);
  const size_t t05 = a.at(0.5), t2 = a.at(2.0);
  record("ndi_rms_after_0.5s", rms(ea, t05));
  record("l1andi_rms_after_0.5s", rms(eb, t05));
  record("ndi_max_after_2s", max_norm(ea, t2));
  record("l1andi_max_after_2s", max_norm(eb, t2));
  record("l1andi_max", max_norm(eb));
  EXPECT_LT(rms(eb, t05), rms(ea, t05));
  EXPECT_LT(max_norm(eb, t2), 0.2 * max_norm(ea, t2));
  EXPECT_LT(max_norm(eb), 1.1 * inf_norm(kStep));
  for (const Vector3d& u : b.u) ASSERT_TRUE(u.allFinite());
}

// ---------------------------------------------------------------------------------------------
// (e) The linear baseline (L1, MRAC) and control activity.

TEST(RateControllerLinearBaseline, TracksTheReferenceModelWithoutUncertainty) {
  // On this linear plant u_bl = B_p⁻¹((A_m − A_p)x − A_m x_c) with A_p = F, B_p = G is NDI, so
  //   ẋ = A_m(x − x_c) + (F − A_m)(x − x_k) + G u_a,k    (hold error plus adaptive command),
  // and |x_i − x_ref,i| ≤ (‖w‖∞ + max‖G u_a‖∞)/ω_i: the bound of (a) plus the filter output
  // (L1) or the unfiltered u_ad (MRAC) seen through the reference model, both from the run.
  // Measured: ‖x − x_ref‖∞ 1.6e-4 rad/s for both (bounds 1.5e-3, 1.6e-3); max|u_L1| 4.3e-4 rad.
  // Like NDI in (a): the adaptive part only answers the hold error.
  for (ControllerKind kind : {ControllerKind::l1, ControllerKind::mrac}) {
    SCOPED_TRACE(to_string(kind));
    RateController c(params(kind));
    Scenario run;
    run.command = [](double) { return kStep; };
    const Log log = simulate(c, Plant{}, run);
    const Vector3d omega = c.params().omega_rad_s;
    double err = 0.0, gu = 0.0;
    for (size_t k = 0; k < log.x.size(); ++k) {
      err = std::max(
          err, inf_norm(Vector3d(log.x[k] - reference_model(omega, run.x0, kStep, log.t[k]))));
      gu = std::max(gu, inf_norm(Vector3d(plant_G() * log.s[k].u_adaptive)));
    }
    const double bound = (hold_disturbance_bound(log, c.A_m()) + gu) / omega.minCoeff();
    record((std::string(to_string(kind)) + "_max_error_rad_s").c_str(), err);
    record((std::string(to_string(kind)) + "_bound_rad_s").c_str(), bound);
    EXPECT_LE(err, bound);
  }
}

TEST(RateControllerLinearBaseline, MracHasMoreControlActivityThanL1andiUnderAStepDisturbance) {
  // The paper's claim (docs/method.md §7): MRAC oscillates at Γ = 400, L1-ANDI does not. Measure of
  // activity: Σ_k ‖u_k − u_{k−1}‖₁ after the σ step at 0.5 s (x_cmd = 0, 3 s), and the excess
  // over the net change Σ_i |u_i(3 s) − u_i(0.5 s)| that any controller must make.
  // Measured on this plant: MRAC 2.75 rad vs L1-ANDI 1.83 rad (excess 2.15 vs 1.23): the claim
  // holds, by a factor ≈ 1.5 only — both adaptation loops ring (ζ ≈ a/(2√(Γg²pφ²)) ≈ 0.07 in
  // pitch), L1-ANDI's output passes the K_D = 20 filter first.
  Scenario run;
  run.sigma = [](double t) { return t >= 0.5 ? kSigma : Vector3d::Zero(); };
  RateController mrac(params(ControllerKind::mrac)), l1(params(ControllerKind::l1andi));
  const Log a = simulate(mrac, Plant{}, run), b = simulate(l1, Plant{}, run);
  const size_t k0 = a.at(0.5);
  const double tv_mrac = total_variation(a.u, k0), tv_l1 = total_variation(b.u, k0);
  const double net_mrac = (a.u.back() - a.u[k0]).lpNorm<1>(),
               net_l1 = (b.u.back() - b.u[k0]).lpNorm<1>();
  record("mrac_total_variation_rad", tv_mrac);
  record("l1andi_total_variation_rad", tv_l1);
  record("mrac_excess_rad", tv_mrac - net_mrac);
  record("l1andi_excess_rad", tv_l1 - net_l1);
  EXPECT_GE(tv_mrac, tv_l1);
  EXPECT_GE(tv_mrac - net_mrac, tv_l1 - net_l1);
}

// ---------------------------------------------------------------------------------------------
// (f) The prediction error bound (35).

// The scenario of (f): constant θ and σ inside tight boxes (λ = 1), a varying command.
Plant bounds_plant() {
  Plant plant;
  plant.theta = Vector3d(0.2, -0.3, 0.25);
  plant.sigma = kSigma;
  return plant;
}

Scenario bounds_scenario() {
  Scenario run;
  run.command = [](double t) {
    return Vector3d(0.3 * std::sin(2.0 * t), 0.2 * std::cos(1.5 * t), t > 1.0 ? 0.1 : 0.0);
  };
  return run;
}

RateControllerParams bounds_params(ControllerKind kind) {
  RateControllerParams p = params(kind);
  p.lambda_box = Box{Vector3d::Constant(0.5), Vector3d::Constant(1.1), 0.1};
  p.theta_box = Box{Vector3d::Constant(-0.5), Vector3d::Constant(0.5), 0.1};
  p.sigma_box = Box{Vector3d::Constant(-0.5), Vector3d::Constant(0.5), 0.1};
  return p;
}

TEST(RateControllerBounds, LyapunovFunctionDoesNotIncrease) {
  // The proof of (35): for a plant in the predictor's parameterisation with constant parameters
  // (exact for L1 with λ = 1, see below), V = eᵀPe + Γ⁻¹(|λ̂ − 1|² + |θ̂ − θ|² + |σ̂ − σ|²) has
  // V̇ ≤ −eᵀQe ≤ 0 thanks to the projection's inequality. Sampled: V_k pairs e_k = x̂_k − x_k
  // with the estimates that produced x̂_k. Forward Euler adds O(dt²) per sample (the estimates
  // answer e one sample late): measured, the positive increments sum to 6.6e-7 against
  // V_0 = 8.3e-4 (0.08 %), and V(3 s) = 0.54 V_0. Asserted: V never exceeds 1.01 V_0, the
  // positive increments stay below 1 % of V_0, and V(3 s) < 0.8 V_0. A wrong sign in any law
  // makes V grow by O(V_0).
  const Plant plant = bounds_plant();
  const RateControllerParams p = bounds_params(ControllerKind::l1);
  RateController c(p);
  const Log log = simulate(c, plant, bounds_scenario());
  std::vector<double> V;
  for (size_t k = 1; k < log.s.size(); ++k) {
    const RateSignals& s = log.s[k - 1];
    const Vector3d e = s.predictor - log.x[k];
    V.push_back(e.dot(c.P() * e) + ((s.lambda_hat - Vector3d::Ones()).squaredNorm() +
                                    (s.theta_hat - plant.theta).squaredNorm() +
                                    (s.sigma_hat - plant.sigma).squaredNorm()) /
                                       p.Gamma);
  }
  double increase = 0.0;
  for (size_t k = 1; k < V.size(); ++k) increase += std::max(0.0, V[k] - V[k - 1]);
  record("V0", V.front());
  record("V_end", V.back());
  record("positive_increments", increase);
  EXPECT_LE(*std::max_element(V.begin(), V.end()), 1.01 * V.front());
  EXPECT_LT(increase, 0.01 * V.front());
  EXPECT_LT(V.back(), 0.8 * V.front());
}

TEST(RateControllerBounds, PredictionErrorStaysBelowBound35) {
  // (35): ‖e‖∞ ≤ √(Θ/(λmin(P)Γ)), with Θ from docs/method.md §5 for d_θ = d_σ = 0 (constant θ, σ):
  // Θ_m = Σ (box width)² over the nine estimated components. The brief's form
  // m[(1 − λmin)² + 4θ_b² + 4σ_b²] is the same sum for a λ box [λmin, 1]; our λ box must contain
  // 1 strictly, so its actual width is used. Boxes λ ∈ [0.5, 1.1], θ, σ ∈ [−0.5, 0.5]:
  // Θ_m = 3(0.36 + 1 + 1) = 7.08 (brief's form 6.75), λmin(P) = 0.2, bound 0.2975 rad/s.
  // (35) is proved for a plant in the predictor's parameterisation with constant parameters:
  // that is exact for L1 (linear baseline, no λ̂ in it) with λ = 1; L1-ANDI's u_NDI uses λ̂(t)
  // (the caveat of docs/method.md §5), so it is checked as well but is covered only approximately.
  // Measured max ‖e‖∞: 2.3e-2 rad/s for both, a margin of 13 (the bound is worst-case over the
  // initial estimate errors; the Euler discretisation adds O(dt), far inside that margin).
  const Plant plant = bounds_plant();
  for (ControllerKind kind : {ControllerKind::l1, ControllerKind::l1andi}) {
    SCOPED_TRACE(to_string(kind));
    const RateControllerParams p = bounds_params(kind);
    RateController c(p);
    // P from the controller, checked as a Lyapunov solution before it is used in the bound.
    const Matrix3d& P = c.P();
    EXPECT_LT((c.A_m().transpose() * P + P * c.A_m() + p.Q).norm(), 16 * kEps * p.Q.norm());
    const double lambda_min_P = Eigen::SelfAdjointEigenSolver<Matrix3d>(P).eigenvalues().minCoeff();
    double Theta = 0.0;
    for (const Box* b : {&p.lambda_box, &p.theta_box, &p.sigma_box}) {
      Theta += (b->upper - b->lower).squaredNorm();
    }
    const double bound = std::sqrt(Theta / (lambda_min_P * p.Gamma));
    const Log log = simulate(c, plant, bounds_scenario());
    double pe = 0.0;
    for (const RateSignals& s : log.s) pe = std::max(pe, s.prediction_error_inf);
    record((std::string(to_string(kind)) + "_max_prediction_error").c_str(), pe);
    record("bound35", bound);
    EXPECT_NEAR(Theta, 7.08, 1e-12);
    EXPECT_NEAR(lambda_min_P, 0.2, 1e-15);
    EXPECT_LT(pe, bound);
  }
}

// ---------------------------------------------------------------------------------------------
// (g) Signals and robustness.

TEST(RateControllerSignals, PredictorStartsAtTheFirstMeasurement) {
  // x̂(0) = x(0) (docs/method.md §1): the first error is exactly zero, the estimates do not move and
  // u_L1 stays 0, so after the first sample x̂ = x0 + dt A_m(x0 − x_c), the predictor (17).
  RateController c(params(ControllerKind::l1andi));
  RateInput in;
  in.omega_rad_s = Vector3d(0.3, -0.2, 0.1);
  in.omega_cmd_rad_s = kStep;
  in.f1 = plant_F() * in.omega_rad_s;
  in.G1 = plant_G();
  const double dt = 1e-3;
  c.update(in, dt);
  const RateSignals& s = c.signals();
  EXPECT_EQ(s.prediction_error_inf, 0.0);
  EXPECT_EQ(s.lambda_hat, Vector3d::Ones());
  EXPECT_EQ(s.theta_hat, Vector3d::Zero());
  EXPECT_EQ(s.sigma_hat, Vector3d::Zero());
  EXPECT_EQ(s.u_adaptive, Vector3d::Zero());
  const Vector3d expected =
      in.omega_rad_s + dt * (c.A_m() * in.omega_rad_s - c.A_m() * in.omega_cmd_rad_s);
  EXPECT_LT(inf_norm(Vector3d(s.predictor - expected)), 4 * kEps);
  // reset() restarts the predictor at the next measurement.
  c.update(in, dt);
  c.reset();
  in.omega_rad_s = Vector3d(-1.0, 0.5, 0.25);
  c.update(in, dt);
  EXPECT_EQ(c.signals().prediction_error_inf, 0.0);
}

TEST(RateControllerSignals, EstimatesStayInTheirBoxesUnderAHugeDisturbance) {
  // σ = ±500 rad/s², a hundred times the σ box (±5): the estimates hit their faces, the θ law's
  // regressor ‖x‖∞ grows to ~30 rad/s, far beyond its forward-Euler limit (adaptation_step_limit
  // ∝ 1/φ²), and the clamp of project_step is what holds the estimates. Every estimate must stay
  // in its box at every sample and every signal must stay finite, for all four adaptive kinds.
  Plant plant;
  plant.sigma = Vector3d(500.0, -500.0, 500.0);
  Scenario run;
  run.duration = 2.0;
  run.command = [](double) { return kStep; };
  for (ControllerKind kind :
       {ControllerKind::l1andi, ControllerKind::andi, ControllerKind::l1, ControllerKind::mrac}) {
    SCOPED_TRACE(to_string(kind));
    const RateControllerParams p = params(kind);
    RateController c(p);
    const Log log = simulate(c, plant, run);
    for (size_t k = 0; k < log.s.size(); ++k) {
      const RateSignals& s = log.s[k];
      ASSERT_TRUE(inside(s.lambda_hat, p.lambda_box)) << k << ": " << s.lambda_hat.transpose();
      ASSERT_TRUE(inside(s.theta_hat, p.theta_box)) << k << ": " << s.theta_hat.transpose();
      ASSERT_TRUE(inside(s.sigma_hat, p.sigma_box)) << k << ": " << s.sigma_hat.transpose();
      ASSERT_TRUE(log.u[k].allFinite() && log.x[k].allFinite() && s.predictor.allFinite()) << k;
    }
    // The disturbance is beyond what the box can absorb: σ̂ is pinned at the faces.
    EXPECT_NEAR(inf_norm(log.s.back().sigma_hat), 5.0, 1e-9);
  }
}

TEST(RateControllerSignals, SingularNominalInputMatrixGivesAFiniteGuardedCommand) {
  // G1 singular (a dead yaw axis) or near-singular (σ_min/σ_max = 1e-12 < 1e-8): the inversion
  // is guarded, the command finite, and — the truncated SVD solving in the range of the kept
  // singular values — of the size ‖v_des − f‖₂/σ₂(G1), not 1/σ_min.
  Matrix3d dead = plant_G();
  dead.row(2).setZero();
  Matrix3d near = dead;
  near(2, 2) = 1e-12;
  for (ControllerKind kind : {ControllerKind::ndi, ControllerKind::l1andi, ControllerKind::andi}) {
    for (const Matrix3d& G1 : {dead, near}) {
      SCOPED_TRACE(to_string(kind));
      RateController c(params(kind));
      RateInput in;
      in.omega_rad_s = Vector3d(0.3, -0.2, 0.1);
      in.omega_cmd_rad_s = kStep;
      in.f1 = plant_F() * in.omega_rad_s;
      in.G1 = G1;
      for (int k = 0; k < 50; ++k) {
        const Vector3d u = c.update(in, 1e-3);
        ASSERT_TRUE(u.allFinite()) << k;
        ASSERT_TRUE(c.signals().inversion_guarded) << k;
      }
      const Vector3d r = c.A_m() * (in.omega_rad_s - kStep) - in.f1;
      const double s2 = Eigen::JacobiSVD<Matrix3d>(G1).singularValues()(1);
      // λ̂ ∈ [0.2, 1.2] scales the kept singular values by at most 1/0.2; u_a is tiny here.
      EXPECT_LT(c.signals().u_baseline.norm(), 5.0 * r.norm() / s2 * (1 + 1e-9));
    }
  }
}

TEST(RateControllerSignals, NonFiniteInputsGiveANonFiniteCommandWithoutFactorising) {
  // A blown-up model or measurement (NaN, ±∞, or entries whose norm overflows) never reaches the
  // inversion's SVD, which does not end normally on NaN (a bus error in the simulator): the
  // command is NaN, the marker the simulator ends as `diverged`. Every kind, sampled and
  // continuous mode, the linear baselines through a non-finite measurement.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (ControllerKind kind : {ControllerKind::ndi, ControllerKind::l1andi, ControllerKind::andi,
                              ControllerKind::l1, ControllerKind::mrac}) {
    for (double bad : {nan, inf, 1e300}) {
      SCOPED_TRACE(std::string(to_string(kind)) + " " + std::to_string(bad));
      RateController c(params(kind));
      RateInput in;
      in.omega_rad_s = Vector3d(0.3, -0.2, 0.1);
      in.f1 = plant_F() * in.omega_rad_s;
      in.G1 = plant_G();
      if (kind == ControllerKind::l1 || kind == ControllerKind::mrac) {
        if (bad == 1e300) continue;  // B_p is the parameter's: a finite measurement is finite
        in.omega_rad_s(1) = bad;
      } else {
        in.G1(1, 1) = bad;
        in.G1(0, 2) = bad;
      }
      EXPECT_FALSE(c.update(in, 1e-3).allFinite());
      EXPECT_TRUE(c.signals().inversion_guarded);
      EXPECT_FALSE(c.output(in, c.initial_state(Vector3d::Zero())).allFinite());
    }
  }
}

TEST(RateControllerParams, ANonFiniteLinearBaselineIsRefusedBeforeItsSvd) {
  for (ControllerKind kind : {ControllerKind::l1, ControllerKind::mrac}) {
    RateControllerParams p = params(kind);
    p.B_p(1, 2) = std::numeric_limits<double>::quiet_NaN();
    expect_error_subject([&] { p.validate(); }, "B_p");
    p = params(kind);
    p.A_p(0, 0) = std::numeric_limits<double>::infinity();
    expect_error_subject([&] { p.validate(); }, "B_p");
  }
}

TEST(RateControllerSignals, AndiAdaptiveCommandCancelsTheEstimate) {
  // ANDI / MRAC (docs/method.md §3): u_ad = −λ̂⁻¹(θ̂‖x‖∞ + σ̂), no filter; checked sample by sample.
  Plant plant;
  plant.sigma = kSigma;
  plant.theta = Vector3d(0.2, -0.1, 0.1);
  Scenario run;
  run.duration = 1.0;
  run.command = [](double) { return kStep; };
  RateController c(params(ControllerKind::andi));
  const Log log = simulate(c, plant, run);
  for (size_t k = 0; k < log.s.size(); ++k) {
    const RateSignals& s = log.s[k];
    const Vector3d eta = s.theta_hat * inf_norm(log.x[k]) + s.sigma_hat;
    ASSERT_LT(inf_norm(Vector3d(s.lambda_hat.cwiseProduct(s.u_adaptive) + eta)),
              8 * kEps * (1 + inf_norm(eta)));
    ASSERT_LT(inf_norm(Vector3d(s.u - s.u_baseline - s.u_adaptive)),
              8 * kEps * (1 + inf_norm(s.u)));
  }
}

// ---------------------------------------------------------------------------------------------
// (h) Names, validation and misuse.

TEST(RateControllerKind, ParsesTheFiveNamesAndRoundTrips) {
  EXPECT_EQ(controller_kind("ndi"), ControllerKind::ndi);
  EXPECT_EQ(controller_kind("l1andi"), ControllerKind::l1andi);
  EXPECT_EQ(controller_kind("andi"), ControllerKind::andi);
  EXPECT_EQ(controller_kind("l1"), ControllerKind::l1);
  EXPECT_EQ(controller_kind("mrac"), ControllerKind::mrac);
  for (ControllerKind k : {ControllerKind::ndi, ControllerKind::l1andi, ControllerKind::andi,
                           ControllerKind::l1, ControllerKind::mrac}) {
    EXPECT_EQ(controller_kind(to_string(k)), k);
  }
}

TEST(RateControllerKind, RejectsOtherNames) {
  for (const char* name : {"", "NDI", "L1ANDI", "l1-andi", "l1_andi", "pid", " ndi", "mrac "}) {
    SCOPED_TRACE(name);
    expect_error_subject([&] { controller_kind(name); }, "controller");
  }
}

TEST(RateControllerParams, DefaultsAreValid) {
  for (ControllerKind k : {ControllerKind::ndi, ControllerKind::l1andi, ControllerKind::andi,
                           ControllerKind::l1, ControllerKind::mrac}) {
    EXPECT_NO_THROW(params(k).validate()) << to_string(k);
  }
}

TEST(RateControllerParams, RejectsBadGainsWithTheirSubjects) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (double v : {0.0, -20.0, nan, inf}) {
    RateControllerParams p = params(ControllerKind::l1andi);
    p.K_D = v;
    expect_error_subject([&] { p.validate(); }, "K_D");
    p = params(ControllerKind::l1andi);
    p.Gamma = v;
    expect_error_subject([&] { p.validate(); }, "Gamma");
    p = params(ControllerKind::l1andi);
    p.omega_rad_s(1) = v;
    expect_error_subject([&] { p.validate(); }, "omega_rad_s");
  }
  // The constructor validates.
  RateControllerParams p = params(ControllerKind::l1andi);
  p.K_D = 0.0;
  expect_error_subject([&] { RateController c(p); }, "K_D");
}

TEST(RateControllerParams, RejectsQNotSymmetricPositiveDefinite) {
  Matrix3d indefinite = Vector3d(2.0, -5.0, 10.0).asDiagonal();
  Matrix3d singular = Vector3d(2.0, 0.0, 10.0).asDiagonal();
  Matrix3d unsymmetric = Vector3d(2.0, 5.0, 10.0).asDiagonal();
  unsymmetric(0, 1) = 0.5;
  for (const Matrix3d& Q : {indefinite, singular, unsymmetric}) {
    RateControllerParams p = params(ControllerKind::l1andi);
    p.Q = Q;
    expect_error_subject([&] { p.validate(); }, "Q");
  }
}

TEST(RateControllerParams, RejectsBoxesNotContainingTheNominalValues) {
  RateControllerParams p = params(ControllerKind::l1andi);
  p.lambda_box.upper = Vector3d(1.2, 0.9, 1.2);  // λ = 1 outside in pitch
  expect_error_subject([&] { p.validate(); }, "lambda_box");
  p = params(ControllerKind::l1andi);
  p.lambda_box.upper = Vector3d::Ones();  // on the face: 1 must be strictly inside
  expect_error_subject([&] { p.validate(); }, "lambda_box");
  p = params(ControllerKind::l1andi);
  p.lambda_box.boundary_layer = 1.0;
  expect_error_subject([&] { p.validate(); }, "lambda_box");
  p = params(ControllerKind::l1andi);
  p.theta_box.lower(2) = 0.1;
  expect_error_subject([&] { p.validate(); }, "theta_box");
  p = params(ControllerKind::l1andi);
  p.sigma_box.upper(0) = -0.1;
  expect_error_subject([&] { p.validate(); }, "sigma_box");
}

TEST(RateControllerParams, RejectsLambdaBoxReachingZero) {
  for (double lower : {0.0, -0.5}) {
    RateControllerParams p = params(ControllerKind::andi);
    p.lambda_box.lower = Vector3d(0.2, lower, 0.2);
    expect_error_subject([&] { p.validate(); }, "lambda_box");
  }
}

TEST(RateControllerParams, RejectsSingularBpForTheLinearBaselineOnly) {
  Matrix3d singular = plant_G();
  singular.col(1) = singular.col(0);
  for (ControllerKind k : {ControllerKind::l1, ControllerKind::mrac}) {
    RateControllerParams p = params(k);
    p.B_p = singular;
    expect_error_subject([&] { p.validate(); }, "B_p");
    p.B_p = Matrix3d::Zero();
    expect_error_subject([&] { p.validate(); }, "B_p");
  }
  // B_p is not used by the NDI-based kinds.
  RateControllerParams p = params(ControllerKind::l1andi);
  p.B_p = singular;
  EXPECT_NO_THROW(p.validate());
}

TEST(RateController, UpdateRejectsNonPositiveOrNonFiniteDt) {
  RateController c(params(ControllerKind::l1andi));
  RateInput in;
  for (double dt : {0.0, -1e-3, std::numeric_limits<double>::quiet_NaN(),
                    std::numeric_limits<double>::infinity()}) {
    expect_error_subject([&] { c.update(in, dt); }, "dt");
  }
  EXPECT_NO_THROW(c.update(in, 1e-3));
}

// ---------------------------------------------------------------------------------------------
// (i) The forward-Euler limit of the adaptation.

TEST(RateController, AdaptationStepLimitMatchesTheHandComputedValue) {
  // docs/method.md §2: per channel Ts < a/(Γ g² p φ²), a = ω_i, g = G_ii, p = P_ii = Q_ii/(2ω_i).
  // ω = (5, 5, 3), Q = diag(2, 5, 10), Γ = 400, G = diag(0.8, 2.4, 0.33), φ = 2:
  //   roll  5/(400·0.64·0.2·4)        = 5/204.8  = 0.0244140625
  //   pitch 5/(400·5.76·0.5·4)        = 5/4608   = 1.0850694…e-3   ← the minimum
  //   yaw   3/(400·0.1089·(10/6)·4)   = 3/290.4  = 1.0330578…e-2
  // A regressor below 1 gives the φ = 1 value: the σ law's regressor is 1, so the limit over the
  // laws uses max(‖x‖∞, 1) (rate_controller.hpp: "φ the regressor size (‖x‖∞ or 1)").
  RateControllerParams p = params(ControllerKind::l1andi);
  const Matrix3d G = Vector3d(0.8, 2.4, 0.33).asDiagonal();
  EXPECT_NEAR(adaptation_step_limit(p, G, 2.0), 5.0 / 4608.0, 8 * kEps * 5.0 / 4608.0);
  EXPECT_NEAR(adaptation_step_limit(p, G, 1.0), 5.0 / 1152.0, 8 * kEps * 5.0 / 1152.0);
  EXPECT_NEAR(adaptation_step_limit(p, G, 0.5), 5.0 / 1152.0, 8 * kEps * 5.0 / 1152.0);
  // Without the pitch channel the yaw channel binds.
  const Matrix3d G2 = Vector3d(0.8, 0.0, 0.33).asDiagonal();
  EXPECT_NEAR(adaptation_step_limit(p, G2, 2.0), 3.0 / 290.4, 8 * kEps * 3.0 / 290.4);
  // The controller sample of these tests (1e-3 s) is inside the limit for ‖x‖∞ ≤ 2 rad/s.
  EXPECT_GT(adaptation_step_limit(p, plant_G(), 2.0), 1e-3);
}

}  // namespace
}  // namespace l1andi::control
