#include "l1andi/airframe/linearise.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "l1andi/airframe/atmosphere.hpp"

namespace l1andi::airframe {
namespace {

double step_for(double v) { return 1e-6 * std::max(1.0, std::abs(v)); }

Controls with_input(const Controls& u, int k, double delta) {
  Controls c = u;
  if (k < 3) {
    c.surfaces_rad(k) += delta;
  } else {
    c.throttles(k - 3) += delta;
  }
  return c;
}

double input_value(const Controls& u, int k) {
  return k < 3 ? u.surfaces_rad(k) : u.throttles(k - 3);
}

// J⁻¹ (from the Cholesky factor; J is SPD), memoised per thread on the exact J: the sampled
// controller asks for the same nominal J at every sample, and the comparison of 9 numbers is
// cheaper than the factorisation. A product with J⁻¹ replaces the triangular solves (a 3×3
// right-hand side takes Eigen's general blocked solver); the difference is rounding.
const Mat3& inverse_inertia(const Mat3& J) {
  struct Memo {
    Mat3 J = Mat3::Zero();
    Mat3 J_inv = Mat3::Zero();
    bool valid = false;
  };
  thread_local Memo memo;
  if (!std::isfinite(J.norm())) {
    // Never factorised (linearise.hpp): a NaN inverse, the non-finite marker.
    static const Mat3 kNaN = Mat3::Constant(std::numeric_limits<double>::quiet_NaN());
    return kNaN;
  }
  if (!(memo.valid && (J.array() == memo.J.array()).all())) {
    memo.valid = false;
    memo.J_inv = Eigen::LLT<Mat3>(J).solve(Mat3::Identity());
    memo.J = J;
    memo.valid = true;
  }
  return memo.J_inv;
}

}  // namespace

RateDynamics nominal_rate_dynamics(const AirframeModel& model, const MassProperties& nominal,
                                   const StateVector& x, const Controls& u,
                                   const ForcesMoments& fm, const AirData& air) {
  RateDynamics rd;
  if (model.moments_affine_in_surfaces()) {
    // With Δr = 0 the rotational equation (58) decouples: ω̇ = J⁻¹(M_O − ω×(Jω)), J = J_cg. For a
    // model whose moment is affine in the surfaces, G1 = J⁻¹ ∂M/∂δ, with ∂M/∂δ in closed form
    // when the model has it, else exactly from one unit-deflection difference per surface (a
    // model property, not an approximation), and f1 = ω̇ − G1 δ. Aerodynamics only, and a
    // memoised J⁻¹ (the sampled controller calls this every sample).
    const Vec3& M = fm.moment_O_Nm;
    Mat3 dM;
    if (const std::optional<Mat3> analytic = model.surface_moment_jacobian(x, u, air)) {
      dM = *analytic;
    } else {
      const Eigen::VectorXd no_engine_state(0);
      for (int k = 0; k < 3; ++k) {
        dM.col(k) =
            model.forces_moments(x, with_input(u, k, 1.0), air, no_engine_state).moment_O_Nm - M;
      }
    }
    const Vec3 w = x.segment<3>(state_index::p);
    const Mat3& J = nominal.J_cg;
    const Mat3& J_inv = inverse_inertia(J);
    rd.G1 = J_inv * dM;
    rd.f1 = J_inv * Vec3(M - w.cross(Vec3(J * w))) - rd.G1 * u.surfaces_rad;
    return rd;
  }
  // General model: central differences of the nominal plant derivative.
  MassProperties m = nominal;
  m.cg_offset_m.setZero();
  const Vec3 base = rigid_body_derivative(x, m, fm, model.gravity_m_s2()).segment<3>(state_index::p);
  for (int k = 0; k < 3; ++k) {
    const double h = step_for(u.surfaces_rad(k));
    const StateVector xp = plant_derivative(model, m, x, with_input(u, k, h));
    const StateVector xm = plant_derivative(model, m, x, with_input(u, k, -h));
    rd.G1.col(k) = (xp.segment<3>(state_index::p) - xm.segment<3>(state_index::p)) / (2 * h);
  }
  rd.f1 = base - rd.G1 * u.surfaces_rad;
  return rd;
}

RateDynamics nominal_rate_dynamics(const AirframeModel& model, const MassProperties& nominal,
                                   const StateVector& x, const Controls& u) {
  const AirData air = isa_troposphere(x(state_index::altitude));
  const ForcesMoments fm = model.forces_moments(x, u, air, Eigen::VectorXd(0));
  return nominal_rate_dynamics(model, nominal, x, u, fm, air);
}

Linearisation linearise(const AirframeModel& model, const MassProperties& mass,
                        const MassProperties& nominal, const OperatingPoint& op) {
  Linearisation L;
  const int nu = 3 + model.engines();
  L.A.resize(12, 12);
  L.B.resize(12, nu);
  for (int k = 0; k < 12; ++k) {
    const double h = step_for(op.x(k));
    StateVector xp = op.x, xm = op.x;
    xp(k) += h;
    xm(k) -= h;
    // At an edge of the atmosphere's altitude band (a trim at −500 m or 11 000 m) the central
    // difference would leave it: a one-sided difference inside the band instead (O(h) error,
    // about 1e-6 relative: the altitude column is the density gradient, a weak coupling).
    const int alt = state_index::altitude;
    if (k == alt && xm(alt) < kIsaMinAltitude_m) {
      L.A.col(k) =
          (plant_derivative(model, mass, xp, op.u) - plant_derivative(model, mass, op.x, op.u)) / h;
    } else if (k == alt && xp(alt) > kIsaMaxAltitude_m) {
      L.A.col(k) =
          (plant_derivative(model, mass, op.x, op.u) - plant_derivative(model, mass, xm, op.u)) / h;
    } else {
      L.A.col(k) =
          (plant_derivative(model, mass, xp, op.u) - plant_derivative(model, mass, xm, op.u)) /
          (2 * h);
    }
  }
  for (int k = 0; k < nu; ++k) {
    const double h = step_for(input_value(op.u, k));
    L.B.col(k) = (plant_derivative(model, mass, op.x, with_input(op.u, k, h)) -
                  plant_derivative(model, mass, op.x, with_input(op.u, k, -h))) /
                 (2 * h);
  }
  L.A_p = L.A.block<3, 3>(state_index::p, state_index::p);
  L.B_p = L.B.block<3, 3>(state_index::p, 0);
  const RateDynamics rd = nominal_rate_dynamics(model, nominal, op.x, op.u);
  L.G1 = rd.G1;
  L.f1 = rd.f1;
  return L;
}

}  // namespace l1andi::airframe
