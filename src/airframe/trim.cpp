#include "l1andi/airframe/trim.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <sstream>

#include "l1andi/core/error.hpp"
#include "trim_internal.hpp"

namespace l1andi::airframe {

const char* to_string(TrimClosing c) {
  return c == TrimClosing::wings_level ? "wings_level" : "zero_sideslip";
}
const char* to_string(TrimStatus s) {
  switch (s) {
    case TrimStatus::converged:
      return "converged";
    case TrimStatus::converged_inaccurate:
      return "converged_inaccurate";
    case TrimStatus::infeasible:
      return "infeasible";
    case TrimStatus::max_iterations:
      return "max_iterations";
  }
  return "unknown";
}
const char* to_string(TrimSolver s) { return s == TrimSolver::newton ? "newton" : "ipopt"; }

TrimLimits TrimLimits::from(const ActuatorSet& actuators, double alpha_stall_rad) {
  TrimLimits l;
  for (int k = 0; k < 3; ++k) {
    l.surface_min_rad(k) = actuators.channels.at(static_cast<std::size_t>(k)).min;
    l.surface_max_rad(k) = actuators.channels.at(static_cast<std::size_t>(k)).max;
  }
  if (actuators.channels.size() > 3) {
    l.throttle_min = actuators.channels[3].min;
    l.throttle_max = actuators.channels[3].max;
  }
  l.alpha_max_rad = alpha_stall_rad;
  return l;
}

StateVector plant_derivative(const AirframeModel& model, const MassProperties& mass,
                             const StateVector& x, const Controls& u) {
  const AirData air = isa_troposphere(x(state_index::altitude));
  const ForcesMoments fm = model.forces_moments(x, u, air, Eigen::VectorXd(0));
  return rigid_body_derivative(x, mass, fm, model.gravity_m_s2());
}

OperatingPoint trim_point(const AirframeModel& model, const TrimRequest& rq, const AirData& air,
                          const Vec8& z) {
  OperatingPoint op;
  const double V = rq.airspeed_m_s, alpha = z(0), beta = z(1);
  op.x(state_index::u) = V * std::cos(alpha) * std::cos(beta);
  op.x(state_index::v) = V * std::sin(beta);
  op.x(state_index::w) = V * std::sin(alpha) * std::cos(beta);
  op.x(state_index::phi) = z(2);
  op.x(state_index::theta) = z(3);
  op.x(state_index::altitude) = rq.altitude_m;
  op.u.surfaces_rad = z.segment<3>(4);
  op.u.throttles = Eigen::VectorXd::Constant(model.engines(), z(7));
  op.air = air;
  return op;
}

Vec8 trim_residual(const AirframeModel& model, const TrimRequest& rq, const AirData& air,
                   const Vec8& z) {
  const OperatingPoint op = trim_point(model, rq, air, z);
  const ForcesMoments fm = model.forces_moments(op.x, op.u, air, Eigen::VectorXd(0));
  const StateVector xd = rigid_body_derivative(op.x, rq.mass, fm, model.gravity_m_s2());
  Vec8 r;
  r.head<6>() = xd.head<6>();
  r(6) = xd(state_index::altitude) - rq.airspeed_m_s * std::sin(rq.flight_path_rad);
  r(7) = rq.closing == TrimClosing::wings_level ? z(2) : z(1);
  return r;
}

// Central differences with per-variable steps: h = 1e-6 (unknowns are angles and a throttle of
// order 0.01 … 1): truncation O(h²)·r''' ~ 1e-12, rounding O(ε r / h) ~ 1e-9 relative — ample
// for Newton steps (the converged residual is limited by r itself, not by J).
Mat8 trim_jacobian(const AirframeModel& model, const TrimRequest& rq, const AirData& air,
                   const Vec8& z) {
  Mat8 J;
  for (int k = 0; k < 8; ++k) {
    const double h = 1e-6 * std::max(1.0, std::abs(z(k)));
    Vec8 zp = z, zm = z;
    zp(k) += h;
    zm(k) -= h;
    J.col(k) = (trim_residual(model, rq, air, zp) - trim_residual(model, rq, air, zm)) / (2 * h);
  }
  return J;
}

namespace {

Vec8 default_guess(const TrimRequest& rq, const TrimLimits& lim) {
  Vec8 z = Vec8::Zero();
  z(0) = 3.0 * std::numbers::pi / 180.0;
  z(3) = z(0) + rq.flight_path_rad;
  z(7) = 0.5 * (lim.throttle_min + lim.throttle_max);
  return z;
}

// Every violated limit with its margin (see below), or "" if none.
std::string violated_limit(const Vec8& z, const TrimLimits& lim) {
  constexpr double rad2deg = 180.0 / std::numbers::pi;
  std::ostringstream os;
  auto check = [&](double v, double lo, double hi, const char* what, double scale,
                   const char* unit) {
    if (v < lo - 1e-12) {
      os << what << " " << v * scale << " " << unit << " below its limit " << lo * scale << " "
         << unit << " by " << (lo - v) * scale << " " << unit;
      return true;
    }
    if (v > hi + 1e-12) {
      os << what << " " << v * scale << " " << unit << " above its limit " << hi * scale << " "
         << unit << " by " << (v - hi) * scale << " " << unit;
      return true;
    }
    return false;
  };
  // Every violated limit, separated by "; " (the first one is usually the cause).
  bool any = false;
  auto add = [&](bool violated) {
    if (violated) {
      os << "; ";
      any = true;
    }
  };
  add(check(z(0), lim.alpha_min_rad, lim.alpha_max_rad, "angle of attack (stall)", rad2deg, "deg"));
  add(check(z(1), -lim.beta_max_rad, lim.beta_max_rad, "sideslip", rad2deg, "deg"));
  add(check(z(2), -lim.phi_max_rad, lim.phi_max_rad, "bank angle", rad2deg, "deg"));
  add(check(z(4), lim.surface_min_rad(0), lim.surface_max_rad(0), "aileron", rad2deg, "deg"));
  add(check(z(5), lim.surface_min_rad(1), lim.surface_max_rad(1), "elevator", rad2deg, "deg"));
  add(check(z(6), lim.surface_min_rad(2), lim.surface_max_rad(2), "rudder", rad2deg, "deg"));
  add(check(z(7), lim.throttle_min, lim.throttle_max, "throttle", 1.0, "(model unit)"));
  if (any) {
    const std::string text = os.str();
    return text.substr(0, text.size() - 2);
  }
  return {};
}

// A limit the point sits on (within 1e-9), for a solver that kept z inside the bounds.
std::string active_limit(const Vec8& z, const TrimLimits& lim) {
  TrimLimits inner = lim;
  constexpr double margin = 1e-9;
  inner.alpha_min_rad += margin;
  inner.alpha_max_rad -= margin;
  inner.beta_max_rad -= margin;
  inner.phi_max_rad -= margin;
  inner.surface_min_rad.array() += margin;
  inner.surface_max_rad.array() -= margin;
  inner.throttle_min += margin;
  inner.throttle_max -= margin;
  const std::string v = violated_limit(z, inner);
  return v.empty() ? v : v.substr(0, v.find(" by ")) + " (at the bound)";
}

void classify(TrimResult& r, const TrimLimits& lim, bool hit_iteration_limit,
              bool non_finite_jacobian) {
  r.residual_norm = r.residual.norm();
  std::string limit = violated_limit(r.unknowns, lim);
  if (limit.empty() && r.residual_norm > kTrimInaccurateTolerance)
    limit = active_limit(r.unknowns, lim);
  if (!std::isfinite(r.residual_norm)) {
    r.status = TrimStatus::infeasible;
    r.message = "the iteration diverged (non-finite residual)";
  } else if (non_finite_jacobian && r.residual_norm > kTrimInaccurateTolerance) {
    r.status = TrimStatus::infeasible;
    r.binding_limit = limit;
    r.message = "the iteration stopped: the Jacobian of the trim equations is not finite";
  } else if (r.residual_norm <= kTrimInaccurateTolerance && !limit.empty()) {
    r.status = TrimStatus::infeasible;
    r.binding_limit = limit;
    r.message = "the trim solution violates a limit: " + limit;
  } else if (r.residual_norm <= kTrimTolerance) {
    r.status = TrimStatus::converged;
  } else if (r.residual_norm <= kTrimInaccurateTolerance) {
    r.status = TrimStatus::converged_inaccurate;
  } else if (hit_iteration_limit) {
    r.status = TrimStatus::max_iterations;
    r.message = "no convergence within the iteration limit";
  } else {
    r.status = TrimStatus::infeasible;
    r.binding_limit = limit;
    r.message = "no trim: the residual stalled at a nonzero minimum" +
                (limit.empty() ? std::string() : " near a point where " + limit);
  }
}

// Levenberg–Marquardt with Marquardt scaling, becoming Newton near the solution (μ → 0). Stops
// at ‖r‖ ≤ 1e-13 (rounding level of the accelerations), when no step reduces ‖r‖ (a root at
// rounding level, or a nonzero local minimum: classify() tells), or after 100 iterations.
SolveOutcome solve_newton(const AirframeModel& model, const TrimRequest& rq, const AirData& air,
                          Vec8 z) {
  constexpr int kMaxIterations = 100;
  Vec8 r = trim_residual(model, rq, air, z);
  double cost = r.squaredNorm();
  double mu = 1e-3;
  SolveOutcome out;
  for (out.iterations = 0; out.iterations < kMaxIterations; ++out.iterations) {
    if (!std::isfinite(cost) || std::sqrt(cost) <= 1e-13) break;
    const Mat8 J = trim_jacobian(model, rq, air, z);
    const Mat8 JtJ = J.transpose() * J;
    const Vec8 g = J.transpose() * r;
    // A non-finite Jacobian (the model evaluated where it overflows) never reaches the
    // factorisation: the iteration stops, and classify() judges the point reached.
    if (!(std::isfinite(JtJ.norm()) && g.allFinite())) {
      out.non_finite_jacobian = true;
      break;
    }
    bool accepted = false;
    for (int inner = 0; inner < 30 && !accepted; ++inner) {
      Mat8 M = JtJ;
      M.diagonal() += mu * JtJ.diagonal().cwiseMax(1e-12);
      const Vec8 zn = z + M.fullPivLu().solve(-g);
      const Vec8 rn = trim_residual(model, rq, air, zn);
      const double cn = rn.squaredNorm();
      if (std::isfinite(cn) && cn < cost) {
        z = zn;
        r = rn;
        cost = cn;
        mu = std::max(mu / 10.0, 1e-12);
        accepted = true;
      } else {
        mu *= 10.0;
      }
    }
    if (!accepted) break;
  }
  out.z = z;
  out.hit_iteration_limit = out.iterations >= kMaxIterations;
  return out;
}

}  // namespace

TrimResult trim(const AirframeModel& model, const TrimRequest& rq, const TrimLimits& lim,
                TrimSolver solver, const std::optional<Vec8>& initial_guess) {
  if (!(std::isfinite(rq.airspeed_m_s) && rq.airspeed_m_s > 0.0)) {
    throw Error("airspeed_m_s",
                "airspeed must be a finite number > 0 m/s, got " + std::to_string(rq.airspeed_m_s));
  }
  if (!std::isfinite(rq.flight_path_rad) ||
      std::abs(rq.flight_path_rad) >= 0.5 * std::numbers::pi) {
    throw Error("flight_path_deg", "flight-path angle must be within (-90, 90) deg");
  }
  const AirData air = isa_troposphere(rq.altitude_m);
  const auto t0 = std::chrono::steady_clock::now();
  const Vec8 z0 = initial_guess ? *initial_guess : default_guess(rq, lim);
  const SolveOutcome s = solver == TrimSolver::ipopt ? solve_ipopt(model, rq, air, lim, z0)
                                                     : solve_newton(model, rq, air, z0);
  TrimResult out;
  out.unknowns = s.z;
  out.iterations = s.iterations;
  out.solver = solver;
  out.closing = rq.closing;
  out.point = trim_point(model, rq, air, out.unknowns);
  out.residual = trim_residual(model, rq, air, out.unknowns);
  classify(out, lim, s.hit_iteration_limit, s.non_finite_jacobian);
  out.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace l1andi::airframe
