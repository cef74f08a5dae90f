#include "l1andi/analysis/l1_design.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>
#include <sstream>

#include "l1andi/core/error.hpp"

namespace l1andi::analysis {
namespace {

void require_scalar(double v, const char* name, bool strictly_positive, const char* expected) {
  const bool ok = std::isfinite(v) && (strictly_positive ? v > 0.0 : v >= 0.0);
  if (!ok) {
    std::ostringstream os;
    os << name << " must be " << expected << ", got " << v;
    throw Error(name, os.str());
  }
}

void validate(const L1DesignInputs& in) {
  const Eigen::Index m = in.A_m.rows();
  if (m == 0 || in.A_m.cols() != m) {
    throw Error("A_m", "matrix A_m must be square and non-empty, got " +
                           shape_string(in.A_m.rows(), in.A_m.cols()));
  }
  require_finite(in.A_m, "A_m");
  require_shape(in.G, m, m, "G", "m x m with m the size of A_m");
  require_finite(in.G, "G");
  require_shape(in.Q, m, m, "Q", "m x m with m the size of A_m");
  require_finite(in.Q, "Q");
  require_scalar(in.K_D, "K_D", true, "a finite number > 0");
  require_scalar(in.Gamma, "Gamma", true, "a finite number > 0");
  if (!(std::isfinite(in.lambda_min) && in.lambda_min > 0.0 && in.lambda_min <= 1.0)) {
    std::ostringstream os;
    os << "lambda_min must be in (0, 1], got " << in.lambda_min;
    throw Error("lambda_min", os.str());
  }
  require_scalar(in.theta_b, "theta_b", false, "a finite number >= 0");
  require_scalar(in.sigma_b, "sigma_b", false, "a finite number >= 0");
  require_scalar(in.d_theta, "d_theta", false, "a finite number >= 0");
  require_scalar(in.d_sigma, "d_sigma", false, "a finite number >= 0");

  const double abscissa = lti::spectral_abscissa(in.A_m);
  if (!(abscissa < 0.0)) {
    std::ostringstream os;
    os << "matrix A_m must be Hurwitz: it has an eigenvalue with real part " << abscissa
       << " >= 0 (the L1 norms would be infinite)";
    throw Error("A_m", os.str());
  }
  // Singular G: reciprocal 2-norm condition number at rounding level.
  const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(in.G).singularValues();
  const double rcond = sv(0) > 0 ? sv(m - 1) / sv(0) : 0.0;
  if (!(rcond > 1e3 * std::numeric_limits<double>::epsilon())) {
    std::ostringstream os;
    os << "matrix G must be invertible: its reciprocal condition number is " << rcond;
    throw Error("G", os.str());
  }
  if ((in.Q - in.Q.transpose()).norm() > 1e-12 * in.Q.norm()) {
    throw Error("Q", "matrix Q must be symmetric");
  }
  Eigen::LLT<Eigen::MatrixXd> llt(in.Q);
  if (llt.info() != Eigen::Success ||
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(in.Q, Eigen::EigenvaluesOnly)
              .eigenvalues()
              .minCoeff() <= 0.0) {
    throw Error("Q", "matrix Q must be positive definite");
  }
}

PerformanceBounds performance(const L1DesignAnalysis& r, double Theta, double theta_b,
                              double Gamma) {
  PerformanceBounds b;
  if (!r.condition_met) return b;
  const double root = std::sqrt(Theta / r.lyapunov.lambda_min);
  b.gamma1 = r.c.value / (1.0 - r.condition_value) * root;
  b.gamma2 = r.c_over_lambda.value * theta_b * *b.gamma1 + r.c_phi_inv_over_lambda.value * root;
  b.bound42_x = *b.gamma1 / std::sqrt(Gamma);
  b.bound42_u = *b.gamma2 / std::sqrt(Gamma);
  return b;
}

}  // namespace

lti::StateSpace low_pass_filter(Eigen::Index m, double a) {
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(m, m);
  return lti::StateSpace(-a * I, I, a * I);
}

lti::StateSpace h1_system(const Eigen::MatrixXd& A_m, const Eigen::MatrixXd& G, double a) {
  const Eigen::Index m = A_m.rows();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(m, m);
  // I − C(s) = s/(s + a)·I is scalar, so it commutes with G: H1 = (sI − A_m)⁻¹ (I − C(s)) G.
  // Realised as the series of (I − C(s))G and (sI − A_m)⁻¹, G sits in B only (well scaled A).
  const lti::StateSpace one_minus_c_times_g(-a * I, G, -a * I, G);
  const lti::StateSpace resolvent(A_m, I, I);  // (sI − A_m)⁻¹
  return lti::series(one_minus_c_times_g, resolvent);
}

lti::StateSpace c_phi_inv_system(const Eigen::MatrixXd& A_m, const Eigen::MatrixXd& G, double a) {
  const Eigen::Index m = A_m.rows();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(m, m);
  const Eigen::MatrixXd Ginv = G.fullPivLu().inverse();
  return lti::StateSpace(-a * I, I, -a * Ginv * (a * I + A_m), a * Ginv);
}

Bound35 bound35(const Bound35Inputs& in) {
  Bound35 b;
  const double pq = in.lambda_max_P / in.lambda_min_Q;
  auto bound = [&](double Theta) {
    return in.factored_gamma ? std::sqrt(Theta / in.lambda_min_P) / std::sqrt(in.Gamma)
                             : std::sqrt(Theta / (in.lambda_min_P * in.Gamma));
  };
  if (in.uncertainty) {
    const Bound35Inputs::UncertaintyBounds& u = *in.uncertainty;
    const double drift = u.theta_b * u.d_theta + u.sigma_b * u.d_sigma;
    const double tb2 = u.theta_b * u.theta_b, sb2 = u.sigma_b * u.sigma_b;
    const double dm = u.channels;
    b.Theta_paper = 4.0 * (1.0 + tb2 + sb2 + pq * drift);  // (22)
    b.Theta_mimo = dm * ((1.0 - u.lambda_min) * (1.0 - u.lambda_min) + 4.0 * tb2 + 4.0 * sb2) +
                   4.0 * dm * pq * drift;  // docs/method.md §5
    b.from_uncertainty_bounds_rad_s = bound(*b.Theta_mimo);
    b.from_uncertainty_bounds_paper_rad_s = bound(*b.Theta_paper);
  }
  if (in.boxes) {
    const Bound35Inputs::ProjectionBoxes& x = *in.boxes;
    auto widths = [](const control::Box& box) { return (box.upper - box.lower).squaredNorm(); };
    b.Theta_projection_boxes = widths(x.lambda) + widths(x.theta) + widths(x.sigma);
    // Without a rate (d_σ = 0) the term is 0 whatever P and Q (no 0·∞).
    b.Theta_projection_boxes_d_term =
        x.d_sigma == 0.0 ? 0.0 : 4.0 * pq * x.sigma.upper.cwiseAbs().sum() * x.d_sigma;
    b.from_projection_boxes_rad_s =
        bound(*b.Theta_projection_boxes + *b.Theta_projection_boxes_d_term);
  }
  return b;
}

L1DesignAnalysis analyse_l1_design(const L1DesignInputs& in, double relative_tolerance) {
  validate(in);
  L1DesignAnalysis r;
  const Eigen::Index m = in.A_m.rows();
  r.channels = m;
  r.lambda_worst = in.lambda_min;
  const double a = in.lambda_min * in.K_D;
  r.filter_bandwidth_rad_s = a;
  lti::L1NormOptions opt;
  opt.relative_tolerance = relative_tolerance;

  const lti::L1NormResult h1 = lti::l1_norm(h1_system(in.A_m, in.G, a), opt);
  r.h1 = NormEnclosure::of(h1);
  r.condition_value = h1.value * in.theta_b;
  r.condition_value_upper = h1.upper * in.theta_b;
  r.condition_met = r.condition_value_upper < 1.0;

  r.lyapunov = lti::solve_lyapunov(in.A_m, in.Q);
  r.lambda_min_Q =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(in.Q, Eigen::EigenvaluesOnly).eigenvalues()(0);
  Bound35Inputs bi;
  bi.lambda_min_P = r.lyapunov.lambda_min;
  bi.lambda_max_P = r.lyapunov.lambda_max;
  bi.lambda_min_Q = r.lambda_min_Q;
  bi.Gamma = in.Gamma;
  bi.uncertainty = {
      static_cast<double>(m), in.lambda_min, in.theta_b, in.sigma_b, in.d_theta, in.d_sigma};
  const Bound35 b35 = bound35(bi);
  r.Theta_paper = *b35.Theta_paper;
  r.Theta_mimo = *b35.Theta_mimo;
  r.bound35 = *b35.from_uncertainty_bounds_rad_s;
  r.bound35_paper = *b35.from_uncertainty_bounds_paper_rad_s;

  const lti::StateSpace filter = low_pass_filter(m, a);
  r.c = NormEnclosure::of(lti::l1_norm(filter, opt));
  r.c_over_lambda = NormEnclosure::of(lti::l1_norm(lti::scaled(filter, 1.0 / in.lambda_min), opt));
  r.c_phi_inv_over_lambda = NormEnclosure::of(
      lti::l1_norm(lti::scaled(c_phi_inv_system(in.A_m, in.G, a), 1.0 / in.lambda_min), opt));

  constexpr int kScanPoints = 9;
  for (int k = 0; k < kScanPoints; ++k) {
    const double lam = in.lambda_min + (1.0 - in.lambda_min) * k / (kScanPoints - 1);
    const double a_k = lam * in.K_D;
    const double h1_k = lti::l1_norm(h1_system(in.A_m, in.G, a_k), opt).value;
    const double cp_k =
        lti::l1_norm(lti::scaled(c_phi_inv_system(in.A_m, in.G, a_k), 1.0 / lam), opt).value;
    LambdaScan& sc = r.lambda_scan;
    sc.lambda.push_back(lam);
    sc.h1_l1_norm.push_back(h1_k);
    sc.c_phi_inv_over_lambda_l1_norm.push_back(cp_k);
    if (h1_k > sc.h1_worst) sc.h1_worst = h1_k, sc.h1_worst_lambda = lam;
    if (cp_k > sc.c_phi_inv_over_lambda_worst) {
      sc.c_phi_inv_over_lambda_worst = cp_k;
      sc.c_phi_inv_over_lambda_worst_lambda = lam;
    }
    if (in.lambda_min == 1.0) break;  // a single point
  }

  r.mimo = performance(r, r.Theta_mimo, in.theta_b, in.Gamma);
  r.paper = performance(r, r.Theta_paper, in.theta_b, in.Gamma);
  return r;
}

}  // namespace l1andi::analysis
