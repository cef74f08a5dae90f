#include "l1andi/lti/l1_norm.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

#include "l1andi/core/error.hpp"
#include "l1andi/lti/lyapunov.hpp"

namespace l1andi::lti {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// Smallest K such that the Taylor remainder θ^{K+1}/(K+2)! of the φ₁-type series is below
// `target` (θ = norm of the scaled argument, ≤ 1 here, so the series converges monotonically).
int taylor_terms(double theta, double target) {
  double term = 1.0;
  int k = 0;
  while (k < 60) {
    term *= theta / (k + 2);
    if (term <= target) break;
    ++k;
  }
  return k + 1;
}

// Extended precision (x87 80-bit on x86-64: 64-bit mantissa) for the ladder of Φ and Ψ.
using MatrixL = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
constexpr long double kEpsL = std::numeric_limits<long double>::epsilon();

// Exact quantities for one step length Δ:
//   Φ = e^{AΔ},  Ψ = ∫₀^Δ e^{Aτ}dτ,  CΨ = C Ψ,  W_i = ∫₀^Δ e^{Aᵀτ} c_iᵀ c_i e^{Aτ} dτ.
struct Level {
  double dt = 0.0;
  Eigen::MatrixXd Phi, Psi, CPsi;
  Eigen::MatrixXd absPhi, absCPsi;  // |Φ|, |CΨ|: scales of their rounding
  std::vector<Eigen::MatrixXd> W;   // computed on first use (Ladder::gramians)
  MatrixL PhiL, PsiL;  // extended-precision originals of Φ and Ψ (levels ≥ 0, for doubling)
  bool ready = false;
};

// Step lengths Δ_ℓ = Δ₀ 2^ℓ with ‖A‖Δ₀ = ½, computed on demand: Taylor series for ℓ ≤ 0, the
// doubling formulas Φ(2Δ) = Φ², Ψ(2Δ) = Ψ + ΦΨ, W(2Δ) = W + ΦᵀWΦ for ℓ > 0.
// Why extended precision: Taylor series and doubling are backward stable with a backward error
// ‖δA‖ ~ ε‖A‖, which for a stiff A (fast mode 1e3, slow mode 1e-2) perturbs the slow rate by
// ε‖A‖/|λ_slow| ~ 1e-11 relative, more than the tolerance allows. Computing the ladder with a
// 64-bit mantissa and rounding each Φ_ℓ, Ψ_ℓ once to double leaves only the componentwise
// rounding of each step, which the allowance of l1_norm covers.
class Ladder {
 public:
  static constexpr int kMinLevel = -60;
  static constexpr int kMaxLevel = 80;

  Ladder(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C, double dt0)
      : A_(A), C_(C), AL_(A.cast<long double>()), dt0_(dt0), levels_(kMaxLevel - kMinLevel + 1) {
    for (Eigen::Index i = 0; i < C.rows(); ++i) {
      M_.push_back(C.row(i).transpose() * C.row(i));
    }
  }

  /// Φ, Ψ and CΨ of level l.
  const Level& at(int l) {
    Level& lv = level(l);
    if (lv.ready) return lv;
    lv.dt = std::ldexp(dt0_, l);
    if (l < 0) {
      // Sub-steps of a bisection: used once each, never chained, so double precision suffices.
      taylor_phi_psi(lv, std::ldexp(0.5, l));
    } else {
      if (l == 0) {
        taylor_phi_psi_extended(lv);
      } else {
        const Level& h = at(l - 1);
        lv.PhiL = h.PhiL * h.PhiL;
        lv.PsiL = h.PsiL + h.PhiL * h.PsiL;
      }
      lv.Phi = lv.PhiL.cast<double>();
      lv.Psi = lv.PsiL.cast<double>();
    }
    lv.CPsi = C_ * lv.Psi;
    lv.absPhi = lv.Phi.cwiseAbs();
    lv.absCPsi = lv.CPsi.cwiseAbs();
    lv.ready = true;
    return lv;
  }

  /// W_i of level l for every output i (computed on first use: only the Cauchy–Schwarz bound of
  /// intervals that may hold a zero crossing needs them).
  const std::vector<Eigen::MatrixXd>& gramians(int l) {
    Level& lv = level(l);
    if (!lv.W.empty() || M_.empty()) return lv.W;
    const double dt = std::ldexp(dt0_, l);
    if (l <= 0) {
      const int KW = taylor_terms(2.0 * std::ldexp(0.5, l), kEps / 8);  // ‖L‖ ≤ 2‖A‖
      for (const Eigen::MatrixXd& M : M_) {
        Eigen::MatrixXd Y = M;
        for (int k = KW; k >= 1; --k) {
          Y = M + (dt / (k + 1)) * (A_.transpose() * Y + Y * A_);
        }
        lv.W.push_back(dt * 0.5 * (Y + Y.transpose()));
      }
    } else {
      const std::vector<Eigen::MatrixXd>& Wh = gramians(l - 1);
      const Eigen::MatrixXd& Phi = at(l - 1).Phi;
      for (const Eigen::MatrixXd& W : Wh) lv.W.push_back(W + Phi.transpose() * W * Phi);
    }
    return lv.W;
  }

 private:
  Level& level(int l) { return levels_[static_cast<std::size_t>(l - kMinLevel)]; }

  // Horner forms:  Ψ = Δ[I + (Δ/2)A(I + (Δ/3)A(…))],  Φ = I + AΨ,
  //                W = Δ[M + (Δ/2)L(M + (Δ/3)L(…))],  L(Y) = AᵀY + YA, M = cᵀc.
  template <typename Mat>
  static void taylor_series(const Mat& A, typename Mat::Scalar dt, int K, Mat& Phi, Mat& Psi) {
    const Mat I = Mat::Identity(A.rows(), A.cols());
    Mat R = I;
    for (int k = K; k >= 1; --k) R = I + (dt / (k + 1)) * (A * R);
    Psi = dt * R;
    Phi = I + A * Psi;
  }
  void taylor_phi_psi(Level& lv, double theta) {
    taylor_series<Eigen::MatrixXd>(A_, lv.dt, taylor_terms(theta, kEps / 8), lv.Phi, lv.Psi);
  }
  void taylor_phi_psi_extended(Level& lv) {
    taylor_series<MatrixL>(AL_, lv.dt, taylor_terms(0.5, static_cast<double>(kEpsL) / 8), lv.PhiL,
                           lv.PsiL);
  }

  const Eigen::MatrixXd& A_;
  const Eigen::MatrixXd& C_;
  MatrixL AL_;
  double dt0_;
  std::vector<Eigen::MatrixXd> M_;
  std::vector<Level> levels_;
};

// A quadratic form xᵀWx as computed, with its rounding scale |x|ᵀ|W||x|.
struct QuadForm {
  double value, scale;
  Eigen::Index n;
  /// xᵀWx with an allowance for its rounding (structural zeros stay exactly zero).
  double upper() const { return std::max(0.0, value) + 4.0 * (n + 2) * kEps * scale; }
  /// No cancellation among the terms (xᵀWx ≥ ½|x|ᵀ|W||x|): see tail_form_upper.
  bool without_cancellation() const { return value >= 0.5 * scale; }
};
QuadForm quad_form(const Eigen::MatrixXd& W, const Eigen::VectorXd& x) {
  return {x.dot(W * x), x.cwiseAbs().dot(W.cwiseAbs() * x.cwiseAbs()), x.size()};
}
double quad_upper(const Eigen::MatrixXd& W, const Eigen::VectorXd& x) {
  return quad_form(W, x).upper();
}

// A bound on ‖R‖₂ for the true residual R = MᵀW̃ + W̃M + Q of a computed solution W̃ of
// MᵀW + WM = −Q: the computed residual's Frobenius norm (≥ ‖·‖₂) plus its own rounding,
// (2n + 2)ε(2‖M‖_F‖W̃‖_F + ‖Q‖_F). With it, W − W̃ = ∫₀^∞ e^{Mᵀt} R e^{Mt} dt gives
// xᵀWx ≤ xᵀW̃x + ‖R‖₂ ∫‖e^{Mt}x‖² dt = xᵀW̃x + ‖R‖₂ xᵀGx (MᵀG + GM = −I), and for the computed G̃
// the same argument gives xᵀGx ≤ xᵀG̃x + ‖R_G‖₂ xᵀGx, so xᵀGx ≤ xᵀG̃x/(1 − ‖R_G‖₂).
// The tail bound needs this where W̃ is ~0 (a mode the output does not see): there the solve's
// rounding (−2e-16 for 0) made xᵀW̃x negative and dropped the tail (found by the l1norm_input
// fuzz target: an upper bound below the exact norm; regression test in l1_norm_properties_test).
double gramian_error(const Eigen::MatrixXd& M, const Eigen::MatrixXd& W, const Eigen::MatrixXd& Q) {
  const Eigen::MatrixXd R = M.transpose() * W + W * M + Q;
  const double n = static_cast<double>(M.rows());
  return R.norm() + (2.0 * n + 2.0) * kEps * (2.0 * M.norm() * W.norm() + Q.norm());
}

// A cubic p(s) = c0 + c1 s + c2 s² + c3 s³ on [0, Δ]: whether it has a root there, min |p| when
// it has none, and ∫₀^Δ |p| exactly (piecewise antiderivative between its roots).
struct CubicOnInterval {
  double integral_abs = 0.0;  // ∫₀^Δ |p(s)| ds
  double min_abs = 0.0;       // min over [0, Δ] of |p| (0 if p has a root there)
  bool has_root = false;
};

CubicOnInterval analyse_cubic(double c0, double c1, double c2, double c3, double dt) {
  auto p = [&](double s) { return c0 + s * (c1 + s * (c2 + s * c3)); };
  auto F = [&](double s) { return s * (c0 + s * (c1 / 2 + s * (c2 / 3 + s * c3 / 4))); };
  // Break points: the ends and the critical points (roots of p' = c1 + 2c2 s + 3c3 s²) inside,
  // so that p is monotone between consecutive break points.
  double pts[4];
  int np = 0;
  pts[np++] = 0.0;
  auto add_critical = [&](double s) {
    if (s > 0.0 && s < dt) pts[np++] = s;
  };
  const double qa = 3.0 * c3, qb = 2.0 * c2, qc = c1;
  if (qa != 0.0) {
    const double disc = qb * qb - 4.0 * qa * qc;
    if (disc >= 0.0) {
      // Stable quadratic roots: q = −(b + sign(b)√disc)/2, roots q/a and c/q.
      const double q = -0.5 * (qb + std::copysign(std::sqrt(disc), qb));
      if (q != 0.0) {
        add_critical(q / qa);
        add_critical(qc / q);
      }
    }
  } else if (qb != 0.0) {
    add_critical(-qc / qb);
  }
  pts[np++] = dt;
  if (np == 4 && pts[1] > pts[2]) std::swap(pts[1], pts[2]);  // order the critical points
  CubicOnInterval out;
  out.min_abs = std::numeric_limits<double>::infinity();
  double seg_start = 0.0, acc = 0.0;
  for (int k = 0; k + 1 < np; ++k) {
    const double u = pts[k], v = pts[k + 1];
    const double pu = p(u), pv = p(v);
    out.min_abs = std::min({out.min_abs, std::abs(pu), std::abs(pv)});
    if ((pu < 0.0 && pv > 0.0) || (pu > 0.0 && pv < 0.0)) {
      // One root in a monotone segment: bisection to full precision (∫|p| is stationary in the
      // root position, so its error is second order in the root's).
      double lo = u, hi = v;
      const bool neg_lo = pu < 0.0;
      for (int it = 0; it < 200 && hi - lo > 4 * kEps * std::max(std::abs(lo), std::abs(hi));
           ++it) {
        const double mid = 0.5 * (lo + hi);
        if ((p(mid) < 0.0) == neg_lo) {
          lo = mid;
        } else {
          hi = mid;
        }
      }
      const double root = 0.5 * (lo + hi);
      acc += std::abs(F(root) - F(seg_start));
      seg_start = root;
      out.has_root = true;
    }
  }
  acc += std::abs(F(dt) - F(seg_start));
  out.integral_abs = acc;
  if (out.has_root) out.min_abs = 0.0;
  return out;
}

struct Interval {
  double lower = 0.0, upper = 0.0;
  long leaves = 0, uncertified = 0;
  bool truncated = false;
};

// Everything a pass needs, computed once per call of l1_norm.
struct Problem {
  const Eigen::MatrixXd& C;
  Eigen::MatrixXd CA;           // C A: the derivative h' = C A x
  Eigen::MatrixXd A4;           // A⁴, for the interpolation remainder
  Eigen::MatrixXd CAinv;        // C A⁻¹, for the exact integral of the tail
  Eigen::MatrixXd sensitivity;  // (i, l): √(W_β,i(l,l)/(2β)) ≥ ∫|c_i e^{At} e_l| dt
  // h_ij ≡ 0: all Markov parameters c_i A^k b_j (k < n) are exactly zero (Cayley–Hamilton).
  // Only structural zeros are exact in floating point, which is the case this catches.
  Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic> structural_zero;
  Eigen::MatrixXd P;                   // AᵀP + PA = −I (certified)
  Eigen::VectorXd gamma;               // γ_i = ‖c_i‖_{P⁻¹} = √(c_i P⁻¹ c_iᵀ)
  std::vector<Eigen::MatrixXd> Wbeta;  // weighted tail Gramians per output (computed: W̃_β)
  double beta = 0.0;
  Ladder ladder;
  // The solve error of each W̃_β in the tail's quadratic form (see gramian_error): xᵀW_βx ≤
  // xᵀW̃_βx + Wbeta_residual[i] · xᵀG x, and xᵀG x ≤ xᵀG̃x · G_factor, where
  // (A + βI)ᵀG + G(A + βI) = −I; G_factor = 1/(1 − ‖R_G‖₂), or +∞ if ‖R_G‖₂ ≥ 1 (no tail).
  std::vector<double> Wbeta_residual;
  Eigen::MatrixXd Gbeta;
  double G_factor = 0.0;

  double p_norm(const Eigen::VectorXd& y) const { return std::sqrt(std::max(0.0, y.dot(P * y))); }
};

// An upper bound on xᵀW_βx for the tail bound ∫_T^∞|h_i| ≤ √(xᵀW_βx/(2β)), x = x(T).
// The computed form q = xᵀW̃_βx carries the solve's error in W̃_β. Where q is well above its
// own rounding sensitivity s = |x|ᵀ|W̃_β||x| (q ≥ s/2: no cancellation among the terms, the
// output sees the state), q + 4(n+2)ε s (QuadForm::upper) is used. Where it is not (q < s/2: a
// direction the output (almost) does not see, where W̃_β's rounding, −2e-16 for an exact 0,
// dominates), the residual bound of gramian_error is added: xᵀW_βx ≤ q + ‖R‖₂ xᵀG x, rigorous
// whatever the conditioning. (It is not used everywhere because for strongly non-normal A its
// ‖R‖₂ xᵀGx is many orders above the error actually made: nonnormal_6 of the reference set would
// not converge. The first branch is therefore an engineering bound, not a proof, for A far from
// normal.) The same test guards the interval Cauchy–Schwarz bound of refine(), where the
// rigorous Hermite bound then stands alone. Found by the l1norm_input fuzz target.
double tail_form_upper(const Problem& pb, std::size_t i, const Eigen::VectorXd& x) {
  const QuadForm f = quad_form(pb.Wbeta[i], x);
  if (f.without_cancellation()) return f.upper();
  return f.upper() + pb.Wbeta_residual[i] * quad_upper(pb.Gbeta, x) * pb.G_factor;
}

struct Budget {
  double tol;
  double local_fraction;  // of the interval's own size
  double floor_per_s;     // absolute budget per second of interval length
};

constexpr int kMaxDepth = 48;
constexpr long kMaxLeavesPerEntryStep = 1 << 14;

// The local data of h_i at a point: value h, derivative d = h', and
// κ = γ_i ‖A⁴ x‖_P ≥ sup_{s ≥ 0} |h''''(· + s)|  (the P-norm is non-expansive, see header).
struct Jet {
  double h, d, kappa;
};

Jet jet_at(const Problem& pb, Eigen::Index i, const Eigen::VectorXd& x) {
  return {pb.C.row(i).dot(x), pb.CA.row(i).dot(x), pb.gamma(i) * pb.p_norm(pb.A4 * x)};
}

// Bounds on ∫_I |h_i| over I = [a, a + Δ_ℓ] from the state x(a), the jets at both ends and the
// exact integral of h over I. With p the cubic Hermite interpolant of (h, h') at both ends,
//   |h(a+s) − p(s)| ≤ κ s²(Δ−s)²/24 ≤ κΔ⁴/384, so ∫|p| − κΔ⁵/720 ≤ ∫_I|h| ≤ ∫|p| + κΔ⁵/720,
//   and if p has no root on I and min|p| > κΔ⁴/384, h has none either: ∫_I|h| = |∫_I h|.
//   Always |∫_I h| ≤ ∫_I|h| ≤ √(Δ ∫_I h²) (Cauchy–Schwarz).
Interval refine(Problem& pb, Eigen::Index i, const Eigen::VectorXd& xa, int level, const Jet& ja,
                double hb, double db, double integral, double budget, int depth) {
  const Level& lv = pb.ladder.at(level);
  const double dt = lv.dt;
  const double abs_int = std::abs(integral);
  const double dt4 = dt * dt * dt * dt;
  const double sup_rem = ja.kappa * dt4 / 384.0;
  const double slope = (hb - ja.h) / dt;
  const CubicOnInterval cubic = analyse_cubic(ja.h, ja.d, (3.0 * slope - 2.0 * ja.d - db) / dt,
                                              (ja.d + db - 2.0 * slope) / (dt * dt), dt);
  Interval r;
  r.leaves = 1;
  if (!cubic.has_root && cubic.min_abs > sup_rem) {
    r.lower = r.upper = abs_int;
    return r;
  }
  const double int_rem = ja.kappa * dt4 * dt / 720.0;
  r.upper = cubic.integral_abs + int_rem;
  r.lower = std::max(abs_int, cubic.integral_abs - int_rem);
  if (r.upper - r.lower > budget) {  // try the Cauchy–Schwarz bound (needs the Gramians)
    // Only where the form has no cancellation (see tail_form_upper): elsewhere the Gramian's
    // rounding could make it an underestimate, and the Hermite bound stands alone.
    const QuadForm f = quad_form(pb.ladder.gramians(level)[static_cast<std::size_t>(i)], xa);
    if (f.without_cancellation()) r.upper = std::min(r.upper, std::sqrt(dt * f.upper()));
  }
  r.lower = std::min(r.upper, r.lower);
  r.uncertified = r.upper > r.lower ? 1 : 0;  // equal: h ≡ 0 here (structural zero)
  if (r.upper - r.lower <= budget) return r;
  if (depth >= kMaxDepth || level <= Ladder::kMinLevel) {
    r.truncated = true;
    return r;
  }
  // Bisect: the half step's exact quantities give the midpoint state and both integrals.
  const Level& half = pb.ladder.at(level - 1);
  const Eigen::VectorXd xm = half.Phi * xa;
  const double int_left = half.CPsi.row(i).dot(xa);
  const double int_right = half.CPsi.row(i).dot(xm);
  const Jet jm = jet_at(pb, i, xm);
  const Interval left =
      refine(pb, i, xa, level - 1, ja, jm.h, jm.d, int_left, budget / 2, depth + 1);
  if (left.truncated || left.leaves > kMaxLeavesPerEntryStep) {
    r.truncated = true;  // give up on the split, keep this interval's own (valid) bounds
    return r;
  }
  const Interval right = refine(pb, i, xm, level - 1, jm, hb, db, int_right, budget / 2, depth + 1);
  Interval sum;
  // Both the parent's and the children's bounds are valid: keep the better of each.
  sum.lower = std::max(left.lower + right.lower, r.lower);
  sum.upper = std::min(left.upper + right.upper, r.upper);
  sum.leaves = left.leaves + right.leaves;
  sum.uncertified = left.uncertified + right.uncertified;
  sum.truncated = right.truncated;
  return sum;
}

struct PassResult {
  Eigen::MatrixXd lower, upper;  // entry bounds without D
  // First-order rounding scale of entry (i, j), in units of ε (see the allowance in l1_norm).
  Eigen::MatrixXd rounding;
  double horizon = 0.0;
  long steps = 0, leaves = 0, uncertified = 0;
  bool exhausted = false;  // max_steps reached
};

PassResult run_pass(Problem& pb, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Dabs,
                    double prior_lower, const Budget& budget, double tail_fraction,
                    long max_steps) {
  const Eigen::Index n = B.rows(), p = pb.C.rows(), m = B.cols();
  PassResult out;
  out.lower = Eigen::MatrixXd::Zero(p, m);
  out.upper = Eigen::MatrixXd::Zero(p, m);
  out.rounding = Eigen::MatrixXd::Zero(p, m);
  // Values and derivatives of h at the start (H0, D0) and the end (H1, D1) of the step.
  Eigen::MatrixXd X = B, X1(n, m), H0 = pb.C * B, D0 = pb.CA * B, H1(p, m), D1(p, m), Ints(p, m);
  Eigen::MatrixXd A4X(n, m), tails(p, m), absX(n, m);
  Eigen::VectorXd kappa_x(m);
  double t = 0.0;
  int level = 0;
  double running = prior_lower;
  for (;;) {
    if (out.steps >= max_steps) {
      out.exhausted = true;
      break;
    }
    const Level& lv = pb.ladder.at(level);
    Ints.noalias() = lv.CPsi * X;
    X1.noalias() = lv.Phi * X;
    H1.noalias() = pb.C * X1;
    D1.noalias() = pb.CA * X1;
    A4X.noalias() = pb.A4 * X;
    for (Eigen::Index j = 0; j < m; ++j) kappa_x(j) = pb.p_norm(A4X.col(j));
    long most_leaves = 1;
    for (Eigen::Index j = 0; j < m; ++j) {
      const Eigen::VectorXd xj = X.col(j);
      for (Eigen::Index i = 0; i < p; ++i) {
        if (pb.structural_zero(i, j)) continue;
        const Jet ja{H0(i, j), D0(i, j), pb.gamma(i) * kappa_x(j)};
        // Local budget: a fraction of this step's own contribution, plus an absolute floor
        // (per second) so that entries far below the norm are not resolved needlessly.
        const double scale = std::max(std::abs(Ints(i, j)), lv.dt * std::abs(ja.h));
        const double b = budget.tol * (budget.local_fraction * scale + budget.floor_per_s * lv.dt);
        const Interval r = refine(pb, i, xj, level, ja, H1(i, j), D1(i, j), Ints(i, j), b, 0);
        out.lower(i, j) += r.lower;
        out.upper(i, j) += r.upper;
        out.leaves += r.leaves - 1;
        out.uncertified += r.uncertified;
        most_leaves = std::max(most_leaves, r.leaves);
      }
    }
    ++out.steps;
    t += lv.dt;
    // Rounding of this step, in units of ε, with u_ℓ = n + 16 + 4 max(ℓ, 0) (products, the
    // Taylor series, and 2 roundings per doubling of Φ, Ψ): the propagation error
    // u_ℓ |Φ||x| seen through the sensitivities s_il, and the evaluation error of the exact
    // integrals, u_ℓ |CΨ||x| (twice: the bisection leaves are rounded too).
    const double u_step = static_cast<double>(n) + 16.0 + 4.0 * std::max(level, 0);
    absX = X.cwiseAbs();
    out.rounding.noalias() += u_step * (pb.sensitivity * (lv.absPhi * absX));
    out.rounding.noalias() += (2.0 * u_step) * (lv.absCPsi * absX);
    X.swap(X1);
    H0.swap(H1);
    D0.swap(D1);
    running = std::max(running, ((out.lower + Dabs).rowwise().sum()).maxCoeff());

    // Rigorous tail beyond t, per row (sum over the inputs).
    double worst_tail = 0.0;
    for (Eigen::Index i = 0; i < p; ++i) {
      for (Eigen::Index j = 0; j < m; ++j) {
        tails(i, j) =
            std::sqrt(tail_form_upper(pb, static_cast<std::size_t>(i), X.col(j)) / (2.0 * pb.beta));
      }
      worst_tail = std::max(worst_tail, tails.row(i).sum());
    }
    if (worst_tail <= tail_fraction * budget.tol * running) {
      out.upper += tails;
      // ∫_T^∞ |h| ≥ |∫_T^∞ h| = |c (−A)⁻¹ x(T)|: exact, and tight for a tail without sign change.
      out.lower += (pb.CAinv * X).cwiseAbs();
      out.rounding.noalias() +=
          (static_cast<double>(n) + 16.0) * (pb.CAinv.cwiseAbs() * X.cwiseAbs());
      break;
    }
    // Step control: double when every entry was settled without bisection, halve when
    // bisection was heavy (zero crossings closer than the step).
    if (most_leaves > 8 && level > Ladder::kMinLevel + 8) {
      --level;
    } else if (most_leaves == 1 && level < Ladder::kMaxLevel) {
      ++level;
    }
  }
  out.horizon = t;
  return out;
}

L1NormResult l1_norm_scaled(const StateSpace& sys, const L1NormOptions& options);

// 2^k nearest to 1/max|M| (1 for a zero matrix): scaling by it is exact in binary floating point.
double power_of_two_normaliser(const Eigen::MatrixXd& M) {
  const double mx = M.size() ? M.cwiseAbs().maxCoeff() : 0.0;
  if (!(mx > 0.0)) return 1.0;
  return std::ldexp(1.0, -std::ilogb(mx));
}

}  // namespace

// The norm is linear in (B, C, D) jointly: H → s_b s_c H. Scaling B and C by powers of two
// brings them to unit size, so that squared quantities (cᵀc, h², the Gramians) neither underflow
// nor overflow, and the results are scaled back exactly.
L1NormResult l1_norm(const StateSpace& sys, const L1NormOptions& options) {
  if (!(options.relative_tolerance > 0.0) || !(options.relative_tolerance < 1.0)) {
    throw Error("tol", "relative tolerance must be in (0, 1), got " +
                           std::to_string(options.relative_tolerance));
  }
  const double sb = power_of_two_normaliser(sys.B()), sc = power_of_two_normaliser(sys.C());
  if (sb == 1.0 && sc == 1.0) return l1_norm_scaled(sys, options);
  L1NormResult r =
      l1_norm_scaled(StateSpace(sys.A(), sb * sys.B(), sc * sys.C(), (sb * sc) * sys.D()), options);
  const double back = 1.0 / sb / sc;  // two exact steps (each a power of two)
  r.value *= back;
  r.lower *= back;
  r.upper *= back;
  r.row_norms *= back;
  r.row_lower *= back;
  r.row_upper *= back;
  r.entry_lower *= back;
  r.entry_upper *= back;
  return r;
}

namespace {

L1NormResult l1_norm_scaled(const StateSpace& sys, const L1NormOptions& options) {
  const Eigen::Index n = sys.states(), m = sys.inputs(), p = sys.outputs();
  const Eigen::MatrixXd Dabs = sys.D().cwiseAbs();
  L1NormResult res;
  res.passes = 0;
  auto finish = [&](const Eigen::MatrixXd& lo, const Eigen::MatrixXd& up) {
    res.entry_lower = lo + Dabs;
    res.entry_upper = up + Dabs;
    res.row_lower = res.entry_lower.rowwise().sum();
    res.row_upper = res.entry_upper.rowwise().sum();
    res.row_norms = 0.5 * (res.row_lower + res.row_upper);
    if (p == 0) {
      res.lower = res.upper = res.value = 0.0;
      return;
    }
    Eigen::Index imax = 0;
    res.lower = res.row_lower.maxCoeff();
    res.upper = res.row_upper.maxCoeff();
    res.row_norms.maxCoeff(&imax);
    res.value = std::clamp(res.row_norms(imax), res.lower, res.upper);
  };

  const double abscissa = n > 0 ? require_hurwitz(sys.A(), "L1 norm is infinite") : 0.0;
  if (n == 0 || m == 0 || p == 0 || sys.B().isZero(0.0) || sys.C().isZero(0.0)) {
    finish(Eigen::MatrixXd::Zero(p, m), Eigen::MatrixXd::Zero(p, m));
    res.converged = true;
    return res;
  }

  const Eigen::MatrixXd& A = sys.A();
  const Eigen::MatrixXd& C = sys.C();
  LyapunovSolver solver(A);
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd P = solver.solve(I);
  // Certificate: AᵀP + PA = −I + E with ‖E‖₂ ≤ ‖E‖_F < ½ keeps V = xᵀPx non-increasing
  // (V̇ = −xᵀ(I − E)x ≤ −½‖x‖²).
  const double e = (A.transpose() * P + P * A + I).norm();
  Eigen::LLT<Eigen::MatrixXd> llt(P);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> peig(P, Eigen::EigenvaluesOnly);
  const double pmin = peig.eigenvalues().minCoeff(), pmax = peig.eigenvalues().maxCoeff();
  if (!(e < 0.5) || llt.info() != Eigen::Success || !(pmin > 0.0)) {
    std::ostringstream os;
    os << "cannot certify the decay of e^{At}: the Lyapunov certificate A^T P + P A = -I failed"
       << " (residual " << e << ", min eig(P) " << pmin
       << "); A is too close to instability for a certified L1 norm";
    throw Error("A", os.str());
  }
  res.decay_rate = (1.0 - e) / (2.0 * pmax);

  const double anorm = A.cwiseAbs().rowwise().sum().maxCoeff();  // ‖A‖_∞ ≥ spectral radius
  const Eigen::MatrixXd A2 = A * A;
  const Eigen::MatrixXd CAinv = A.transpose().partialPivLu().solve(C.transpose()).transpose();
  Problem pb{C,
             C * A,
             A2 * A2,
             CAinv,
             Eigen::MatrixXd(p, n),
             {},
             P,
             Eigen::VectorXd(p),
             {},
             0.5 * (-abscissa),
             Ladder(A, C, 0.5 / anorm),
             {},
             Eigen::MatrixXd(),
             0.0};
  const Eigen::MatrixXd PinvCt = llt.solve(C.transpose());
  const Eigen::MatrixXd M_beta = A + pb.beta * I;
  for (Eigen::Index i = 0; i < p; ++i) {
    pb.gamma(i) = std::sqrt(std::max(0.0, C.row(i).dot(PinvCt.col(i))));
    const Eigen::MatrixXd Qi = C.row(i).transpose() * C.row(i);
    pb.Wbeta.push_back(solver.solve(Qi, pb.beta));
    pb.Wbeta_residual.push_back(gramian_error(M_beta, pb.Wbeta.back(), Qi));
  }
  pb.Gbeta = solver.solve(I, pb.beta);
  const double rG = gramian_error(M_beta, pb.Gbeta, I);
  pb.G_factor = rG < 1.0 ? 1.0 / (1.0 - rG) : std::numeric_limits<double>::infinity();

  {
    pb.structural_zero.setConstant(p, m, true);
    Eigen::MatrixXd AkB = sys.B();
    for (Eigen::Index k = 0; k < n; ++k) {
      pb.structural_zero = pb.structural_zero.array() && (C * AkB).array() == 0.0;
      AkB = A * AkB;
    }
  }
  for (Eigen::Index i = 0; i < p; ++i) {
    pb.sensitivity.row(i) =
        (pb.Wbeta[static_cast<std::size_t>(i)].diagonal().cwiseMax(0.0) / (2.0 * pb.beta))
            .cwiseSqrt()
            .transpose();
  }

  // A-priori lower bound of the value, for the absolute budget floor: every entry's L1 norm
  // bounds |G_ij(jω)| at any ω (G = H − D), so sample ω at 0 and at the modes' frequencies.
  Eigen::EigenSolver<Eigen::MatrixXd> eig(A, false);
  std::vector<double> omegas{0.0};
  for (Eigen::Index k = 0; k < n; ++k) {
    omegas.push_back(std::abs(eig.eigenvalues()(k)));
    omegas.push_back(std::abs(eig.eigenvalues()(k).imag()));
  }
  Eigen::MatrixXd gpeak = Eigen::MatrixXd::Zero(p, m);
  const StateSpace strict(A, sys.B(), C);
  for (double w : omegas) gpeak = gpeak.cwiseMax(strict.frequency_response(w).cwiseAbs());
  const double prior = (gpeak + Dabs).rowwise().sum().maxCoeff();
  // Horizon scale for the floor: the time the slowest mode needs to decay below the tolerance.
  const double tol = options.relative_tolerance;
  const double t_scale = (std::log(1.0 / tol) + 3.0) / (-abscissa);

  double local_fraction = 0.25, floor_fraction = 0.1, tail_fraction = 0.2;
  for (int pass = 1; pass <= std::max(1, options.max_passes); ++pass) {
    const Budget budget{tol, local_fraction, floor_fraction * prior / t_scale};
    PassResult pr = run_pass(pb, sys.B(), Dabs, prior, budget, tail_fraction, options.max_steps);
    res.passes = pass;
    res.steps += pr.steps + pr.leaves;
    res.sign_change_intervals = pr.uncertified;
    res.horizon_s = pr.horizon;
    // Rounding allowance (see header). Step k perturbs x_j componentwise by at most
    // u |Φ||x_j| (u = u_ℓ ε); a perturbation of component l changes the remaining ∫|h_i| by at
    // most ∫|c_i e^{At} e_l| ≤ s_il, the tail bound from state e_l. The exact integrals carry
    // their own evaluation error u |CΨ||x|. run_pass accumulates both in pr.rounding.
    const Eigen::MatrixXd allowance = kEps * pr.rounding;
    finish((pr.lower - allowance).cwiseMax(0.0), pr.upper + allowance);
    const double gap = res.upper - res.lower;
    res.converged = !pr.exhausted && gap <= tol * res.lower;
    if (res.converged || pr.exhausted) break;
    const double shrink = std::clamp(0.5 * tol * res.lower / gap, 1e-4, 0.5);
    local_fraction *= shrink;
    floor_fraction *= shrink;
    tail_fraction *= shrink;
  }
  return res;
}

}  // namespace
}  // namespace l1andi::lti
