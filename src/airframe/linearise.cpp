#include "l1andi/airframe/linearise.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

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

// The Cholesky factor of J, memoised per thread on the exact J: the sampled controller asks for
// the same nominal J at every sample, and the comparison of 9 numbers is cheaper than the
// factorisation. The solves are unchanged (bit-identical f1, G1: the tuner's tests compare sim
// objectives exactly, and a product with J⁻¹ would move them by rounding).
const Eigen::LLT<Mat3>& inertia_factor(const Mat3& J) {
  struct Memo {
    Mat3 J = Mat3::Zero();
    Eigen::LLT<Mat3> llt;
    bool valid = false;
  };
  thread_local Memo memo;
  if (!(memo.valid && (J.array() == memo.J.array()).all())) {
    memo.valid = false;
    memo.llt.compute(J);
    memo.J = J;
    memo.valid = true;
  }
  return memo.llt;
}

}  // namespace

RateDynamics nominal_rate_dynamics(const AirframeModel& model, const MassProperties& nominal,
                                   const StateVector& x, const Controls& u) {
  MassProperties m = nominal;
  m.cg_offset_m.setZero();
  RateDynamics rd;
  if (model.moments_affine_in_surfaces()) {
    // With Δr = 0 the rotational equation (58) decouples: ω̇ = J⁻¹(M_O − ω×(Jω)), J = J_cg. For a
    // model whose moment is affine in the surfaces, G1 = J⁻¹ ∂M/∂δ follows exactly from one
    // unit-deflection difference per surface (a model property, not an approximation), and
    // f1 = ω̇ − G1 δ. Aerodynamics only: one atmosphere, one factorisation of J (the sampled
    // controller calls this every sample).
    const AirData air = isa_troposphere(x(state_index::altitude));
    const Eigen::VectorXd no_engine_state(0);
    const Vec3 M = model.forces_moments(x, u, air, no_engine_state).moment_O_Nm;
    Mat3 dM;
    for (int k = 0; k < 3; ++k) {
      dM.col(k) = model.forces_moments(x, with_input(u, k, 1.0), air, no_engine_state).moment_O_Nm -
                  M;
    }
    const Vec3 w = x.segment<3>(state_index::p);
    const Eigen::LLT<Mat3>& J = inertia_factor(m.J_cg);
    rd.G1 = J.solve(dM);
    rd.f1 = J.solve(Vec3(M - w.cross(Vec3(m.J_cg * w)))) - rd.G1 * u.surfaces_rad;
    return rd;
  }
  const Vec3 base = plant_derivative(model, m, x, u).segment<3>(state_index::p);
  for (int k = 0; k < 3; ++k) {
    const double h = step_for(u.surfaces_rad(k));
    const StateVector xp = plant_derivative(model, m, x, with_input(u, k, h));
    const StateVector xm = plant_derivative(model, m, x, with_input(u, k, -h));
    rd.G1.col(k) = (xp.segment<3>(state_index::p) - xm.segment<3>(state_index::p)) / (2 * h);
  }
  rd.f1 = base - rd.G1 * u.surfaces_rad;
  return rd;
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
    L.A.col(k) =
        (plant_derivative(model, mass, xp, op.u) - plant_derivative(model, mass, xm, op.u)) /
        (2 * h);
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
