// Rate controllers (NOTES §2-3) in closed loop with a synthetic rate plant integrated here:
//   ẋ = F x + G(λ∘u + θ‖x‖∞ + σ),
// u held over each controller sample (zero-order hold), the controller told the exact nominal
// model f1 = F x, G1 = G (and A_p = F, B_p = G for the linear baseline).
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
#include <gtest/gtest.h>

#include "l1andi/core/error.hpp"
#include "support/testing.hpp"

namespace l1andi::control {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using l1andi::testing::expect_error_subject;

constexpr double kInf = std::numeric_limits<double>::infinity();

// Well-conditioned input matrix (cond ≈ 7.3): roll, pitch, yaw effectiveness of the order of a
// transport aircraft's, with small cross-couplings.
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

struct Plant {
  Matrix3d F = plant_F(), G = plant_G();
  Vector3d lambda = Vector3d::Ones(), theta = Vector3d::Zero(), sigma = Vector3d::Zero();
  Vector3d rate(const Vector3d& x, const Vector3d& u) const {
    return F * x + G * (lambda.cwiseProduct(u) + theta * x.lpNorm<Eigen::Infinity>() + sigma);
  }
};

enum class Integrator { euler, rk4 };

struct Scenario {
  double dt = 1e-3;   ///< controller sample time, s
  int substeps = 10;  ///< plant steps per sample (u held)
  Integrator integrator = Integrator::rk4;
  double duration = 3.0;
  std::function<Vector3d(double)> command = [](double) { return Vector3d::Zero(); };
  /// σ(t); empty: the plant's constant σ.
  std::function<Vector3d(double)> sigma;
  Vector3d x0 = Vector3d::Zero();
  /// Nominal input matrix told to the controller; empty: the plant's G.
  std::function<Matrix3d()> G1;
};

struct Log {
  std::vector<double> t;
  std::vector<Vector3d> x, x_cmd, u, x_dot;  // at the sample instants, before the hold
  std::vector<RateSignals> s;
  size_t index(double time) const { return static_cast<size_t>(std::lround(time / (t[1] - t[0]))); }
};

Log simulate(RateController& c, Plant plant, const Scenario& run) {
  Log log;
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
    in.G1 = run.G1 ? run.G1() : plant.G;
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
  RateControllerParams p;  // paper gains: K_D = 20, Γ = 400, Q = diag(2, 5, 10); ω = (5, 5, 3)
  p.kind = kind;
  p.A_p = plant_F();
  p.B_p = plant_G();
  p.u_trim_rad.setZero();
  return p;
}

// max over samples in [from, to] of ‖a_k − b_k‖∞.
double max_diff(const std::vector<Vector3d>& a, const std::vector<Vector3d>& b, size_t from = 0,
                size_t to = std::numeric_limits<size_t>::max()) {
  double m = 0.0;
  for (size_t k = from; k < std::min(a.size(), b.size()) && k <= to; ++k) {
    m = std::max(m, (a[k] - b[k]).lpNorm<Eigen::Infinity>());
  }
  return m;
}

// Tracking error x − x_cmd.
std::vector<Vector3d> tracking_error(const Log& log) {
  std::vector<Vector3d> e;
  for (size_t k = 0; k < log.x.size(); ++k) e.push_back(log.x[k] - log.x_cmd[k]);
  return e;
}

// Root mean square of ‖e‖₂ over samples [from, end).
double rms(const std::vector<Vector3d>& e, size_t from = 0) {
  double s = 0.0;
  for (size_t k = from; k < e.size(); ++k) s += e[k].squaredNorm();
  return std::sqrt(s / static_cast<double>(e.size() - from));
}

// Total variation Σ_k ‖u_k − u_{k−1}‖₁ over samples [from, end): control activity.
double total_variation(const std::vector<Vector3d>& u, size_t from = 1) {
  double s = 0.0;
  for (size_t k = std::max<size_t>(from, 1); k < u.size(); ++k) s += (u[k] - u[k - 1]).lpNorm<1>();
  return s;
}

const Vector3d kStep(0.2, -0.15, 0.1);  // rad/s, a rate step on all three axes
const Vector3d kSigma(0.3, -0.2, 0.1);  // rad/s², the step disturbance of (c)

// ---------------------------------------------------------------------------------------------
// (a) NDI with the exact model is the reference model.

TEST(RateControllerNdi, ExactModelGivesTheReferenceModelSampleBySample) {
  // With the plant integrated by one Euler step of dt per sample, the closed loop is exactly
  // x_{k+1} = x_k + dt (F x_k + G G⁻¹(A_m(x_k − x_cmd) − F x_k)) = x_k + dt A_m(x_k − x_cmd),
  // the Euler reference model: the two agree to rounding. The rounding is that of the solve,
  // ‖G u − r‖ ≲ c κ(G) ε ‖r‖ (κ ≈ 7.3, ‖r‖ ≲ 2) per sample, contracted by the reference model:
  // the accumulated error is ≲ c κ ε ‖r‖/ω_min ≈ 1e-15 c. 1e-13 is c ≈ 100.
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
    err = std::max(err, (log.x[k] - x).lpNorm<Eigen::Infinity>());
    x += run.dt * c.A_m() * (x - kStep);
  }
  EXPECT_LT(err, 1e-13);
}

TEST(RateControllerNdi, StepResponseMatchesTheContinuousReferenceModelToTheHoldError) {
  // RK4 plant (h = 1e-4 s, local error ~h⁵ negligible) with u held over dt = 1e-3 s. Over a
  // sample, ẋ = F x + A_m(x_k − x_c) − F x_k = A_m(x − x_c) + w with w = (F − A_m)(x − x_k):
  // the reference model driven by the hold error. ẍ = F ẋ within a sample gives
  // ‖x − x_k‖∞ ≤ dt e^{‖F‖∞ dt} max_k ‖ẋ_k‖∞, and for the diagonal A_m = −diag(ω)
  // |E_i| ≤ sup|w_i|/ω_i, so ‖x − x_ref‖∞ ≤ ‖F − A_m‖∞ dt e^{‖F‖∞dt} max‖ẋ_k‖∞/ω_min.
  RateController c(params(ControllerKind::ndi));
  Scenario run;
  run.duration = 2.0;
  run.command = [](double) { return kStep; };
  const Log log = simulate(c, Plant{}, run);
  const Vector3d omega = c.params().omega_rad_s;
  double err = 0.0, xdot_max = 0.0;
  for (size_t k = 0; k < log.x.size(); ++k) {
    const Vector3d decay = (-omega * log.t[k]).array().exp();
    const Vector3d x_ref = kStep + decay.cwiseProduct(run.x0 - kStep);
    err = std::max(err, (log.x[k] - x_ref).lpNorm<Eigen::Infinity>());
    xdot_max = std::max(xdot_max, log.x_dot[k].lpNorm<Eigen::Infinity>());
  }
  const Matrix3d F = plant_F();
  const double bound = (F - c.A_m()).cwiseAbs().rowwise().sum().maxCoeff() * run.dt *
                       std::exp(F.cwiseAbs().rowwise().sum().maxCoeff() * run.dt) * xdot_max /
                       omega.minCoeff();
  std::printf("[measured] NDI vs reference model: %.3e (bound %.3e)\n", err, bound);
  EXPECT_LE(err, bound);
}

// ---------------------------------------------------------------------------------------------
// (b) L1-ANDI without uncertainty.

TEST(RateControllerL1andi, WithoutUncertaintyEstimatesStayNearNominal) {
  RateController c(params(ControllerKind::l1andi));
  Scenario run;
  run.command = [](double) { return kStep; };
  const Log log = simulate(c, Plant{}, run);
  double dl = 0, dth = 0, ds = 0, e = 0;
  for (const RateSignals& s : log.s) {
    dl = std::max(dl, (s.lambda_hat - Vector3d::Ones()).lpNorm<Eigen::Infinity>());
    dth = std::max(dth, s.theta_hat.lpNorm<Eigen::Infinity>());
    ds = std::max(ds, s.sigma_hat.lpNorm<Eigen::Infinity>());
    e = std::max(e, s.prediction_error_inf);
  }
  std::printf("[measured] nominal estimates: dl %.3e th %.3e s %.3e e %.3e\n", dl, dth, ds, e);
}

TEST(RateControllerL1andi, WithoutUncertaintyTracksLikeNdi) {
  Scenario run;
  run.command = [](double) { return kStep; };
  RateController ndi(params(ControllerKind::ndi)), l1(params(ControllerKind::l1andi));
  const Log a = simulate(ndi, Plant{}, run), b = simulate(l1, Plant{}, run);
  std::printf("[measured] L1-ANDI vs NDI nominal: %.3e\n", max_diff(a.x, b.x));
}

// ---------------------------------------------------------------------------------------------
// (c) constant disturbance σ.

void report(const char* name, const Log& log, size_t from) {
  const auto e = tracking_error(log);
  double emax_late = 0;
  for (size_t k = from; k < e.size(); ++k) emax_late = std::max(emax_late, e[k].lpNorm<Eigen::Infinity>());
  double emax = 0;
  for (const auto& v : e) emax = std::max(emax, v.lpNorm<Eigen::Infinity>());
  double pe = 0;
  for (const auto& s : log.s) pe = std::max(pe, s.prediction_error_inf);
  const auto& s = log.s.back();
  std::printf("%-10s rms %.4e emax %.4e late %.4e final e [%.3e %.3e %.3e] TV %.4e TVlate %.4e pe %.3e\n"
              "           lam [%.4f %.4f %.4f] th [%.4f %.4f %.4f] sg [%.4f %.4f %.4f]\n",
              name, rms(e), emax, emax_late, e.back()(0), e.back()(1), e.back()(2),
              total_variation(log.u), total_variation(log.u, from), pe, s.lambda_hat(0),
              s.lambda_hat(1), s.lambda_hat(2), s.theta_hat(0), s.theta_hat(1), s.theta_hat(2),
              s.sigma_hat(0), s.sigma_hat(1), s.sigma_hat(2));
}

TEST(Explore, More) {
  {
    Scenario run; run.duration = 4.0; Plant plant; plant.sigma = kSigma;
    RateController ndi(params(ControllerKind::ndi)), l1(params(ControllerKind::l1andi));
    const Log a = simulate(ndi, plant, run), b = simulate(l1, plant, run);
    const double thr = 0.05 * tracking_error(a).back().lpNorm<Eigen::Infinity>();
    const auto e = tracking_error(b);
    size_t last = 0;
    for (size_t k = 0; k < e.size(); ++k) if (e[k].lpNorm<Eigen::Infinity>() >= thr) last = k;
    std::printf("t* = %.4f, err at 1,2,3 s: %.3e %.3e %.3e\n", b.t[last], e[1000].lpNorm<Eigen::Infinity>(),
                e[2000].lpNorm<Eigen::Infinity>(), e[3000].lpNorm<Eigen::Infinity>());
    const auto& s = b.s.back();
    std::printf("sigma_hat - lam*sigma: %.3e  sigma_hat - sigma %.3e\n",
                (s.sigma_hat - s.lambda_hat.cwiseProduct(kSigma)).lpNorm<Eigen::Infinity>(),
                (s.sigma_hat - kSigma).lpNorm<Eigen::Infinity>());
    for (double T : {0.5, 1.0, 2.0, 3.0, 4.0}) {
      const auto& ss = b.s[b.index(T)];
      std::printf("  t=%.1f sig-hat-err %.3e lam-dev %.3e\n", T, (ss.sigma_hat - kSigma).lpNorm<Eigen::Infinity>(), (ss.lambda_hat - Vector3d::Ones()).lpNorm<Eigen::Infinity>());
    }
  }
  {
    Scenario run; run.command = [](double) { return kStep; };
    RateController ndi(params(ControllerKind::ndi)), l1(params(ControllerKind::l1andi)),
        lin(params(ControllerKind::l1)), mr(params(ControllerKind::mrac));
    const Log a = simulate(ndi, Plant{}, run), b = simulate(l1, Plant{}, run),
              c = simulate(lin, Plant{}, run), d = simulate(mr, Plant{}, run);
    std::printf("nominal: l1andi-ndi %.3e l1-ndi %.3e mrac-ndi %.3e l1-l1andi %.3e\n", max_diff(a.x, b.x),
                max_diff(a.x, c.x), max_diff(a.x, d.x), max_diff(b.x, c.x));
    double ua = 0; for (auto& s : c.s) ua = std::max(ua, s.u_adaptive.lpNorm<Eigen::Infinity>());
    std::printf("l1 max |u_L1| %.3e\n", ua);
  }
  for (double mag : {5.0, 50.0, 500.0}) {
    Scenario run; run.duration = 2.0; run.command = [](double) { return kStep; };
    Plant plant; plant.sigma = Vector3d(mag, -mag, mag);
    for (auto k : {ControllerKind::l1andi, ControllerKind::andi, ControllerKind::l1, ControllerKind::mrac}) {
      RateController c(params(k));
      const Log b = simulate(c, plant, run);
      double xm = 0, um = 0; bool fin = true;
      for (size_t j = 0; j < b.x.size(); ++j) { xm = std::max(xm, b.x[j].lpNorm<Eigen::Infinity>()); um = std::max(um, b.u[j].lpNorm<Eigen::Infinity>()); fin = fin && b.u[j].allFinite() && b.x[j].allFinite(); }
      bool inb = true; for (auto& s : b.s) { inb = inb && (s.sigma_hat.array() >= -5).all() && (s.sigma_hat.array() <= 5).all() && (s.theta_hat.array().abs() <= 5).all() && (s.lambda_hat.array() >= 0.2).all() && (s.lambda_hat.array() <= 1.2).all(); }
      std::printf("inbox %d sig %.3f %.3f %.3f th %.3f lam %.3f pe %.3e\n", inb, b.s.back().sigma_hat(0), b.s.back().sigma_hat(1), b.s.back().sigma_hat(2), b.s.back().theta_hat(0), b.s.back().lambda_hat(0), b.s.back().prediction_error_inf);
      std::printf("huge %g %s: xmax %.3e umax %.3e finite %d\n", mag, to_string(k), xm, um, fin);
    }
  }
}

TEST(Explore, All) {
  const ControllerKind kinds[] = {ControllerKind::ndi, ControllerKind::l1andi, ControllerKind::andi,
                                  ControllerKind::l1, ControllerKind::mrac};
  {
    std::printf("== sigma from t=0, x_cmd = 0, 4 s\n");
    Scenario run;
    run.duration = 4.0;
    Plant plant;
    plant.sigma = kSigma;
    for (auto k : kinds) {
      RateController c(params(k));
      report(to_string(k), simulate(c, plant, run), 2000);
    }
    RateController c(params(ControllerKind::ndi));
    const Vector3d ss = -c.A_m().inverse() * plant_G() * kSigma;
    std::printf("ndi ss predicted [%.4e %.4e %.4e]\n", ss(0), ss(1), ss(2));
  }
  {
    std::printf("== sigma step at t=0.5, step cmd, 3 s\n");
    Scenario run;
    run.command = [](double) { return kStep; };
    run.sigma = [](double t) { return t >= 0.5 ? kSigma : Vector3d::Zero(); };
    for (auto k : kinds) {
      RateController c(params(k));
      report(to_string(k), simulate(c, Plant{}, run), 500);
    }
  }
  {
    std::printf("== lambda loss, step cmd, 3 s\n");
    Scenario run;
    run.command = [](double) { return kStep; };
    Plant plant;
    plant.lambda = Vector3d(0.6, 0.7, 0.8);
    for (auto k : kinds) {
      RateController c(params(k));
      report(to_string(k), simulate(c, plant, run), 2000);
    }
  }
  {
    std::printf("== nominal, step cmd, 3 s\n");
    Scenario run;
    run.command = [](double) { return kStep; };
    for (auto k : kinds) {
      RateController c(params(k));
      report(to_string(k), simulate(c, Plant{}, run), 2000);
    }
  }
  {
    std::printf("== theta+sigma const, tight boxes, varying cmd, 3 s\n");
    Scenario run;
    run.command = [](double t) { return Vector3d(0.3 * std::sin(2 * t), 0.2 * std::cos(1.5 * t), t > 1 ? 0.1 : 0.0); };
    Plant plant;
    plant.theta = Vector3d(0.2, -0.3, 0.25);
    plant.sigma = kSigma;
    for (auto k : kinds) {
      auto p = params(k);
      p.lambda_box = Box{Vector3d::Constant(0.5), Vector3d::Constant(1.1), 0.1};
      p.theta_box = Box{Vector3d::Constant(-0.5), Vector3d::Constant(0.5), 0.1};
      p.sigma_box = Box{Vector3d::Constant(-0.5), Vector3d::Constant(0.5), 0.1};
      RateController c(p);
      report(to_string(k), simulate(c, plant, run), 2000);
    }
  }
}

}  // namespace
}  // namespace l1andi::control
