// Rigid body about the reference point O with the CG at Δr (NOTES §6; paper (57)-(60)).
// Conventions (see rigid_body.hpp): body x forward, y right, z down; NED; 3-2-1 Euler angles;
// R_NB maps body to NED, v_N = R_NB v_B; flat, non-rotating Earth.
//
// The coupled translation/rotation equations (57), (58) with (60)'s γ Δr = ω̇×Δr + ω×(ω×Δr) and
// the gravity moment at the CG (NOTES §6) are
//   [ m I       −m[Δr]× ] [v̇]   [b_F]   b_F = F + m g_b − m ω×v − m ω×(ω×Δr)
//   [ m[Δr]×    J_O     ] [ω̇] = [b_M],  b_M = M_O + Δr×m g_b − ω×(J_O ω) − m Δr×(ω×v).
// Block elimination of the m I block (exact, no approximation):
//   first row:   v̇ = b_F/m + [Δr]× ω̇                                                  (i)
//   second row:  (J_O − m[Δr]×(m I)⁻¹(−m[Δr]×)) ω̇ = b_M − m[Δr]× b_F/m
//            ⇔  (J_O + m[Δr]×[Δr]×) ω̇ = b_M − Δr × b_F.                             (ii)
// With [Δr]×[Δr]× = Δr Δrᵀ − |Δr|² I and J_O = J_cg + m(|Δr|² I − Δr Δrᵀ), the Schur complement
// J_O + m[Δr]×[Δr]× is exactly J_cg. So each evaluation costs one 3×3 SPD solve with J_cg (a
// fixed-size Cholesky, no heap) instead of a 6×6 factorisation, and v̇ follows from (i).
// (Physically, b_M − Δr×b_F = M_O − Δr×F − ω×(J_cg ω) = M_cg − ω×(J_cg ω): Euler's equation about
// the CG, where gravity has no moment. The code keeps the header's right-hand sides literally;
// the tests check this identity against the CG-form equations.)
#include "l1andi/airframe/rigid_body.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>  // cross products
#include <cmath>
#include <sstream>
#include <string>

#include "l1andi/core/error.hpp"

namespace l1andi::airframe {
namespace {

constexpr const char* kStateNames[12] = {"u_m_s",   "v_m_s",   "w_m_s",   "p_rad_s",
                                         "q_rad_s", "r_rad_s", "phi_rad", "theta_rad",
                                         "psi_rad", "north_m", "east_m",  "altitude_m"};

// Relative asymmetry accepted in J_cg: a tensor assembled or rotated in floating point is
// symmetric to a few ε; a typing error is not. The Cholesky factor reads the lower triangle only,
// so a larger asymmetry would be silently ignored.
constexpr double kSymmetryTolerance = 1e-12;

// Misuse checks (cheap: about 30 comparisons, no allocation on the success path).
void validate(const MassProperties& mass) {
  if (!(std::isfinite(mass.mass_kg) && mass.mass_kg > 0.0)) {
    std::ostringstream os;
    os << "mass_kg = " << mass.mass_kg << " must be finite and > 0";
    throw Error("mass_kg", os.str());
  }
  if (!mass.J_cg.allFinite()) {
    throw Error("J_cg", "inertia tensor J_cg has a non-finite entry");
  }
  if (!mass.cg_offset_m.allFinite()) {
    throw Error("cg_offset_m", "CG offset cg_offset_m has a non-finite entry");
  }
  const double scale = mass.J_cg.cwiseAbs().maxCoeff();
  const double asym = (mass.J_cg - mass.J_cg.transpose()).cwiseAbs().maxCoeff();
  if (asym > kSymmetryTolerance * scale) {
    std::ostringstream os;
    os << "inertia tensor J_cg is not symmetric (max |J - J^T| = " << asym << " kg m^2, "
       << "max |J| = " << scale << " kg m^2)";
    throw Error("J_cg", os.str());
  }
}

// R_NB from the sines and cosines of φ, θ, ψ (shared so that one derivative evaluates each
// trigonometric function once).
Mat3 rotation_321(double sf, double cf, double st, double ct, double ss, double cs) {
  Mat3 R;
  R << ct * cs, sf * st * cs - cf * ss, cf * st * cs + sf * ss,  //
      ct * ss, sf * st * ss + cf * cs, cf * st * ss - sf * cs,   //
      -st, sf * ct, cf * ct;
  return R;
}

// The Cholesky factor of J_cg, memoised per thread: a simulation evaluates the derivative with the
// same J_cg millions of times (the comparison of 9 numbers is cheaper than the factorisation;
// thread_local keeps it safe for parallel campaigns; any other J_cg is factorised afresh).
const Eigen::LLT<Mat3>& factor_inertia(const Mat3& J_cg) {
  thread_local Mat3 last = Mat3::Zero();
  thread_local bool valid = false;
  thread_local Eigen::LLT<Mat3> llt;
  if (!valid || !(J_cg.array() == last.array()).all()) {
    valid = false;
    llt.compute(J_cg);
    if (llt.info() != Eigen::Success) {
      throw Error("J_cg", "inertia tensor J_cg is not positive definite");
    }
    last = J_cg;
    valid = true;
  }
  return llt;
}

}  // namespace

const char* state_name(int index) {
  if (index < 0 || index >= 12) {
    throw Error("index",
                "state index " + std::to_string(index) + " is out of range (valid: 0 ... 11)");
  }
  return kStateNames[index];
}

// Parallel-axis (Huygens–Steiner) theorem in tensor form: J_O = J_cg + m(|Δr|² I − Δr Δrᵀ).
// With (59)'s convention J = [Ixx −Ixy −Ixz; …] this is where products of inertia appear after a
// CG shift (NOTES §6).
Mat3 MassProperties::J_O() const {
  const Vec3& d = cg_offset_m;
  return J_cg + mass_kg * (d.squaredNorm() * Mat3::Identity() - d * d.transpose());
}

// g_b = R_NBᵀ [0, 0, g]: the third row of R_NB times g.
Vec3 gravity_body(double phi, double theta, double g) {
  const double cth = std::cos(theta);
  return g * Vec3(-std::sin(theta), cth * std::sin(phi), cth * std::cos(phi));
}

// R_NB = R_z(ψ) R_y(θ) R_x(φ) (3-2-1: yaw, then pitch, then roll, from NED to body).
Mat3 body_to_ned(double phi, double theta, double psi) {
  return rotation_321(std::sin(phi), std::cos(phi), std::sin(theta), std::cos(theta), std::sin(psi),
                      std::cos(psi));
}

StateVector rigid_body_derivative(const StateVector& x, const MassProperties& mass,
                                  const ForcesMoments& fm, double g) {
  namespace si = state_index;
  validate(mass);

  const double m = mass.mass_kg;
  const Vec3& dr = mass.cg_offset_m;
  const Vec3 v = x.segment<3>(si::u);
  const Vec3 w = x.segment<3>(si::p);
  const double sf = std::sin(x(si::phi)), cf = std::cos(x(si::phi));
  const double st = std::sin(x(si::theta)), ct = std::cos(x(si::theta));
  const double ss = std::sin(x(si::psi)), cs = std::cos(x(si::psi));
  const Mat3 R_NB = rotation_321(sf, cf, st, ct, ss, cs);

  // m g_b = m R_NBᵀ [0, 0, g] = m g × (third row of R_NB), as gravity_body().
  const Vec3 mg_b = (m * g) * R_NB.row(2).transpose();
  const Vec3 w_x_v = w.cross(v);
  const Mat3 J_O = mass.J_O();

  // Right-hand sides of the coupled system (57)/(60b) and (58)/(60a), NOTES §6.
  const Vec3 b_F = fm.force_N + mg_b - m * w_x_v - m * w.cross(w.cross(dr));
  const Vec3 b_M = fm.moment_O_Nm + dr.cross(mg_b) - w.cross(J_O * w) - m * dr.cross(w_x_v);

  // Exact block elimination: Schur complement of m I is J_cg (see the top of this file).
  const Eigen::LLT<Mat3>& J_cg_llt = factor_inertia(mass.J_cg);
  const Vec3 w_dot = J_cg_llt.solve(b_M - dr.cross(b_F));  // (ii)
  const Vec3 v_dot = b_F / m + dr.cross(w_dot);            // (i)

  // Euler kinematics (3-2-1); singular at cos θ = 0 (the result is then ±Inf/NaN, not a throw).
  const double q_s_r_c = w.y() * sf + w.z() * cf;

  // Navigation: [ṅ, ė, ḋ] = R_NB v (velocity of O, not of the CG), altitude rate = −ḋ.
  const Vec3 ned_dot = R_NB * v;

  StateVector xdot;
  xdot.segment<3>(si::u) = v_dot;
  xdot.segment<3>(si::p) = w_dot;
  xdot(si::phi) = w.x() + q_s_r_c * (st / ct);
  xdot(si::theta) = w.y() * cf - w.z() * sf;
  xdot(si::psi) = q_s_r_c / ct;
  xdot(si::north) = ned_dot.x();
  xdot(si::east) = ned_dot.y();
  xdot(si::altitude) = -ned_dot.z();
  return xdot;
}

}  // namespace l1andi::airframe
