#include "l1andi/control/rate_controller.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>

#include "l1andi/core/error.hpp"

namespace l1andi::control {
namespace {

// Continuous Lyapunov equation for a diagonal Hurwitz A_m: P_ij = Q_ij/(ω_i + ω_j) solves
// A_mᵀP + PA_m = −Q exactly (control depends on core only, so no general solver here).
Eigen::Matrix3d lyapunov_diagonal(const Eigen::Vector3d& omega, const Eigen::Matrix3d& Q) {
  Eigen::Matrix3d P;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) P(i, j) = Q(i, j) / (omega(i) + omega(j));
  }
  return P;
}

// Solves M u = r, guarded when |det M| ≤ 1e-8 ‖M‖_F³. Since det M = σ₁σ₂σ₃ and ‖M‖_F ≥ σ₁, every
// M with σmin/σmax ≤ 1e-8 is guarded (as with an SVD test), and so is one near-singular in two
// directions (σ₂σ₃/σ₁² ≲ 5e-8). Otherwise the closed-form inverse solves it (the conditioning is
// then bounded, so no pivoting is needed); a guarded M is solved by a truncated SVD, which limits
// the command rather than producing huge or NaN surfaces.
// A non-finite M or r (a blown-up estimate, a model evaluated beyond its range) never reaches the
// factorisation (Eigen's JacobiSVD does not terminate normally on NaN): the solution is then NaN,
// the non-finite marker the simulator ends as `diverged`. So is a finite M whose norm overflows.
Eigen::Vector3d guarded_solve(const Eigen::Matrix3d& M, const Eigen::Vector3d& r, bool& guarded) {
  const double f = M.norm();
  if (!(std::isfinite(f) && r.allFinite())) {
    guarded = true;
    return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  }
  guarded = !(std::abs(M.determinant()) > 1e-8 * f * f * f);
  if (!guarded) return M.inverse() * r;
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  svd.setThreshold(1e-8);
  return svd.solve(r);
}

void require_box(const Box& b, const Eigen::Vector3d& nominal, const char* name) {
  for (int k = 0; k < 3; ++k) {
    if (!(b.lower(k) < nominal(k) && nominal(k) < b.upper(k))) {
      throw Error(name, std::string(name) + " box must contain its nominal value " +
                            std::to_string(nominal(k)) + " strictly (component " +
                            std::to_string(k) + ")");
    }
  }
  if (!(b.boundary_layer > 0.0 && b.boundary_layer < 1.0)) {
    throw Error(name, std::string(name) + " box boundary layer must be in (0, 1)");
  }
}

}  // namespace

const char* to_string(ControllerKind k) {
  switch (k) {
    case ControllerKind::ndi:
      return "ndi";
    case ControllerKind::l1andi:
      return "l1andi";
    case ControllerKind::andi:
      return "andi";
    case ControllerKind::l1:
      return "l1";
    case ControllerKind::mrac:
      return "mrac";
  }
  return "unknown";
}

ControllerKind controller_kind(const std::string& name) {
  for (ControllerKind k : {ControllerKind::ndi, ControllerKind::l1andi, ControllerKind::andi,
                           ControllerKind::l1, ControllerKind::mrac}) {
    if (name == to_string(k)) return k;
  }
  throw Error("controller",
              "unknown controller '" + name + "' (expected ndi, l1andi, andi, l1 or mrac)");
}

void RateControllerParams::validate() const {
  for (int k = 0; k < 3; ++k) {
    if (!(std::isfinite(omega_rad_s(k)) && omega_rad_s(k) > 0.0)) {
      throw Error("omega_rad_s", "reference-model bandwidths must be finite and > 0");
    }
  }
  if (!(std::isfinite(K_D) && K_D > 0.0)) throw Error("K_D", "K_D must be a finite number > 0");
  if (!(std::isfinite(Gamma) && Gamma > 0.0))
    throw Error("Gamma", "Gamma must be a finite number > 0");
  if (!std::isfinite(Q.norm()) || (Q - Q.transpose()).norm() > 1e-12 * Q.norm() ||
      Eigen::LLT<Eigen::Matrix3d>(Q).info() != Eigen::Success) {
    throw Error("Q", "Q must be symmetric positive definite");
  }
  require_box(lambda_box, Eigen::Vector3d::Ones(), "lambda_box");
  if (!(lambda_box.lower.minCoeff() > 0.0)) {
    // docs/method.md §1: λmin > 0, so that G λ̂ stays invertible and u_ad = −λ̂⁻¹(…) finite.
    throw Error("lambda_box", "lambda_box lower bounds must be > 0 (lambda_min > 0)");
  }
  require_box(theta_box, Eigen::Vector3d::Zero(), "theta_box");
  require_box(sigma_box, Eigen::Vector3d::Zero(), "sigma_box");
  if (kind == ControllerKind::l1 || kind == ControllerKind::mrac) {
    // Finite first: the SVD must not see a NaN (see guarded_solve).
    if (!B_p.allFinite() || !A_p.allFinite() || !u_trim_rad.allFinite() ||
        !std::isfinite(B_p.norm())) {
      throw Error("B_p", "the linear baseline's model at trim (A_p, B_p, u_trim) is not finite");
    }
    const Eigen::Vector3d s = Eigen::JacobiSVD<Eigen::Matrix3d>(B_p).singularValues();
    if (!(s(2) > 1e-10 * s(0)))
      throw Error("B_p", "B_p must be invertible for the linear baseline");
  }
}

RateController::RateController(RateControllerParams params) : p_(std::move(params)) {
  p_.validate();
  A_m_ = (-p_.omega_rad_s).asDiagonal();
  P_ = lyapunov_diagonal(p_.omega_rad_s, p_.Q);
  reset();
}

void RateController::reset() {
  signals_ = RateSignals{};
  u_l1_.setZero();
  started_ = false;
}

Eigen::Vector3d RateController::adaptive_command(const Eigen::Vector3d& lambda_hat,
                                                 const Eigen::Vector3d& eta_rest,
                                                 const Eigen::Vector3d& u_l1) const {
  if (!adaptive()) return Eigen::Vector3d::Zero();
  if (filtered()) return u_l1;
  return -eta_rest.cwiseQuotient(lambda_hat);  // ANDI, MRAC; λ̂ ≥ box lower > 0
}

Eigen::Vector3d RateController::baseline(const RateInput& in, const Eigen::Vector3d& lambda_hat,
                                         bool& guarded) const {
  const Eigen::Vector3d& x = in.omega_rad_s;
  const Eigen::Vector3d& xc = in.omega_cmd_rad_s;
  if (linear_baseline()) {
    return p_.u_trim_rad + guarded_solve(p_.B_p, (A_m_ - p_.A_p) * x - A_m_ * xc, guarded);
  }
  const Eigen::Vector3d v_des = A_m_.diagonal().cwiseProduct(x - xc);  // (14), A_m diagonal
  // NDI inverts G (λ̂ = I); the adaptive inversions invert G λ̂.
  const Eigen::Matrix3d GL =
      adaptive() ? Eigen::Matrix3d(in.G1 * lambda_hat.asDiagonal()) : in.G1;
  return guarded_solve(GL, v_des - in.f1, guarded);  // (12), (8) for NDI
}

Eigen::Vector3d RateController::update(const RateInput& in, double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) throw Error("dt", "controller sample time must be > 0");
  const Eigen::Vector3d& x = in.omega_rad_s;
  const Eigen::Matrix3d& G = input_matrix(in);
  RateSignals& s = signals_;
  if (!started_) {
    s.predictor = x;  // x̂(0) = x(0): the bound (25) assumes e(0) = 0 (docs/method.md §1)
    started_ = true;
  }
  const double nx = x.lpNorm<Eigen::Infinity>();

  if (adaptive()) {
    // Adaptive laws (19) from the prediction error at the start of the sample.
    const Eigen::Vector3d e = s.predictor - x;
    const Eigen::Vector3d y = G.transpose() * Eigen::Vector3d(P_ * e);  // Gᵀ(P e): 18 products
    s.prediction_error_inf = e.lpNorm<Eigen::Infinity>();
    const Eigen::Vector3d u_prev = s.u_adaptive;
    s.lambda_hat = project_step(s.lambda_hat, -y.cwiseProduct(u_prev), p_.Gamma, dt, p_.lambda_box);
    s.theta_hat = project_step(s.theta_hat, -y * nx, p_.Gamma, dt, p_.theta_box);
    s.sigma_hat = project_step(s.sigma_hat, -y, p_.Gamma, dt, p_.sigma_box);
    const Eigen::Vector3d eta_rest = s.theta_hat * nx + s.sigma_hat;
    if (filtered()) {
      // Low-pass filter (15) with D(s) = 1/s: u̇_L1 = −K_D(λ̂ u_L1 + θ̂‖x‖ + σ̂).
      u_l1_ += dt * (-p_.K_D * (s.lambda_hat.cwiseProduct(u_l1_) + eta_rest));
    }
    s.u_adaptive = adaptive_command(s.lambda_hat, eta_rest, u_l1_);
    // Predictor (17); A_m is diagonal, A_m x̂ − A_m x_cmd = A_m (x̂ − x_cmd).
    s.predictor += dt * (A_m_.diagonal().cwiseProduct(s.predictor - in.omega_cmd_rad_s) +
                         G * (s.lambda_hat.cwiseProduct(s.u_adaptive) + eta_rest));
  }

  bool guarded = false;
  s.u_baseline = baseline(in, s.lambda_hat, guarded);
  s.inversion_guarded = guarded;
  s.u = s.u_baseline + s.u_adaptive;
  return s.u;
}

RateState RateController::initial_state(const Eigen::Vector3d& x0) const {
  RateState z;
  z << x0, Eigen::Vector3d::Ones(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
      Eigen::Vector3d::Zero();
  return z;
}

RateState RateController::state() const {
  RateState z;
  z << signals_.predictor, signals_.lambda_hat, signals_.theta_hat, signals_.sigma_hat, u_l1_;
  return z;
}

void RateController::set_state(const RateState& z) {
  signals_.predictor = z.head<3>();
  signals_.lambda_hat = z.segment<3>(3);
  signals_.theta_hat = z.segment<3>(6);
  signals_.sigma_hat = z.segment<3>(9);
  u_l1_ = z.segment<3>(12);
  if (filtered()) signals_.u_adaptive = u_l1_;
  started_ = true;
}

Eigen::Vector3d RateController::nominal_baseline(const RateInput& in) const {
  bool guarded = false;
  return baseline(in, Eigen::Vector3d::Ones(), guarded);
}

Eigen::Vector3d RateController::output(const RateInput& in, const RateState& z,
                                       RateSignals* signals) const {
  const Eigen::Vector3d lambda_hat = z.segment<3>(3);
  const double nx = in.omega_rad_s.lpNorm<Eigen::Infinity>();
  const Eigen::Vector3d eta_rest = z.segment<3>(6) * nx + z.segment<3>(9);
  const Eigen::Vector3d u_a = adaptive_command(lambda_hat, eta_rest, z.segment<3>(12));
  bool guarded = false;
  const Eigen::Vector3d u_b = baseline(in, adaptive() ? lambda_hat : Eigen::Vector3d::Ones(),
                                       guarded);
  if (signals != nullptr) {
    signals->predictor = z.head<3>();
    signals->lambda_hat = lambda_hat;
    signals->theta_hat = z.segment<3>(6);
    signals->sigma_hat = z.segment<3>(9);
    signals->u_baseline = u_b;
    signals->u_adaptive = u_a;
    signals->u = u_b + u_a;
    signals->prediction_error_inf =
        adaptive() ? (z.head<3>() - in.omega_rad_s).lpNorm<Eigen::Infinity>() : 0.0;
    signals->inversion_guarded = guarded;
  }
  return u_b + u_a;
}

RateState RateController::state_derivative(const RateInput& in, const RateState& z) const {
  RateState dz = RateState::Zero();
  if (!adaptive()) return dz;
  const Eigen::Matrix3d& G = input_matrix(in);
  const Eigen::Vector3d& x = in.omega_rad_s;
  const double nx = x.lpNorm<Eigen::Infinity>();
  const Eigen::Vector3d x_hat = z.head<3>(), lambda_hat = z.segment<3>(3),
                        theta_hat = z.segment<3>(6), sigma_hat = z.segment<3>(9),
                        u_l1 = z.segment<3>(12);
  const Eigen::Vector3d eta_rest = theta_hat * nx + sigma_hat;
  const Eigen::Vector3d u_a = adaptive_command(lambda_hat, eta_rest, u_l1);
  const Eigen::Vector3d y = G.transpose() * Eigen::Vector3d(P_ * (x_hat - x));  // as update()
  dz.head<3>() = A_m_.diagonal().cwiseProduct(x_hat - in.omega_cmd_rad_s) +
                 G * (lambda_hat.cwiseProduct(u_a) + eta_rest);                 // (17)
  dz.segment<3>(3) = p_.Gamma * project(lambda_hat, -y.cwiseProduct(u_a), p_.lambda_box);  // (19)
  dz.segment<3>(6) = p_.Gamma * project(theta_hat, -y * nx, p_.theta_box);
  dz.segment<3>(9) = p_.Gamma * project(sigma_hat, -y, p_.sigma_box);
  if (filtered()) dz.segment<3>(12) = -p_.K_D * (lambda_hat.cwiseProduct(u_l1) + eta_rest);  // (15)
  return dz;
}

double adaptation_step_limit(const RateControllerParams& p, const Eigen::Matrix3d& G,
                             double regressor) {
  const Eigen::Matrix3d P = lyapunov_diagonal(p.omega_rad_s, p.Q);
  const double phi = std::max(regressor, 1.0);
  double limit = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    const double g = std::abs(G(i, i));
    if (g > 0.0)
      limit = std::min(limit, p.omega_rad_s(i) / (p.Gamma * g * g * P(i, i) * phi * phi));
  }
  return limit;
}

}  // namespace l1andi::control
