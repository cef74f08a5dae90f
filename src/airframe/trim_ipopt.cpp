// Ipopt back end of the trim: the 8 trim equations as equality constraints g(z) = r(z) = 0 with
// a zero objective (a feasibility problem) and the limits as variable bounds, so that a
// condition beyond the limits ends at a bound with a nonzero residual. Exact first derivatives
// are replaced by the central differences of trim.cpp; the Hessian by limited-memory BFGS.
#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <mutex>

#include "trim_internal.hpp"

namespace l1andi::airframe {
namespace {

using Ipopt::Index;
using Ipopt::Number;

class TrimNlp final : public Ipopt::TNLP {
 public:
  TrimNlp(const AirframeModel& model, const TrimRequest& rq, const AirData& air,
          const TrimLimits& lim, const Vec8& z0)
      : model_(model), rq_(rq), air_(air), z0_(z0) {
    lower_ << lim.alpha_min_rad, -lim.beta_max_rad, -lim.phi_max_rad, -1.4, lim.surface_min_rad(0),
        lim.surface_min_rad(1), lim.surface_min_rad(2), lim.throttle_min;
    upper_ << lim.alpha_max_rad, lim.beta_max_rad, lim.phi_max_rad, 1.4, lim.surface_max_rad(0),
        lim.surface_max_rad(1), lim.surface_max_rad(2), lim.throttle_max;
    solution_ = z0_.cwiseMax(lower_).cwiseMin(upper_);
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = 8;
    m = 8;
    nnz_jac_g = 64;
    nnz_h_lag = 0;
    index_style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index, Number* x_l, Number* x_u, Index, Number* g_l, Number* g_u) override {
    for (int k = 0; k < 8; ++k) {
      x_l[k] = lower_(k);
      x_u[k] = upper_(k);
      g_l[k] = g_u[k] = 0.0;
    }
    return true;
  }
  bool get_starting_point(Index, bool init_x, Number* x, bool, Number*, Number*, Index, bool,
                          Number*) override {
    if (init_x) {
      const Vec8 start = z0_.cwiseMax(lower_).cwiseMin(upper_);
      for (int k = 0; k < 8; ++k) x[k] = start(k);
    }
    return true;
  }
  bool eval_f(Index, const Number*, bool, Number& obj_value) override {
    obj_value = 0.0;
    return true;
  }
  bool eval_grad_f(Index, const Number*, bool, Number* grad_f) override {
    for (int k = 0; k < 8; ++k) grad_f[k] = 0.0;
    return true;
  }
  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    const Vec8 r = trim_residual(model_, rq_, air_, Eigen::Map<const Vec8>(x));
    for (int k = 0; k < 8; ++k) g[k] = r(k);
    return r.allFinite();
  }
  bool eval_jac_g(Index, const Number* x, bool, Index, Index, Index* iRow, Index* jCol,
                  Number* values) override {
    if (values == nullptr) {
      for (int i = 0, k = 0; i < 8; ++i) {
        for (int j = 0; j < 8; ++j, ++k) {
          iRow[k] = i;
          jCol[k] = j;
        }
      }
      return true;
    }
    const Mat8 J = trim_jacobian(model_, rq_, air_, Eigen::Map<const Vec8>(x));
    for (int i = 0, k = 0; i < 8; ++i) {
      for (int j = 0; j < 8; ++j, ++k) values[k] = J(i, j);
    }
    return J.allFinite();
  }
  void finalize_solution(Ipopt::SolverReturn status, Index, const Number* x, const Number*,
                         const Number*, Index, const Number*, const Number*, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    solution_ = Eigen::Map<const Vec8>(x);
    status_ = status;
  }

  const Vec8& solution() const { return solution_; }
  Ipopt::SolverReturn status() const { return status_; }

 private:
  const AirframeModel& model_;
  const TrimRequest& rq_;
  const AirData& air_;
  Vec8 z0_, lower_, upper_, solution_;
  Ipopt::SolverReturn status_ = Ipopt::INTERNAL_ERROR;
};

std::mutex& ipopt_mutex() {
  static std::mutex m;
  return m;
}

}  // namespace

SolveOutcome solve_ipopt(const AirframeModel& model, const TrimRequest& rq, const AirData& air,
                         const TrimLimits& lim, const Vec8& z0) {
  std::lock_guard<std::mutex> lock(ipopt_mutex());
  Ipopt::SmartPtr<TrimNlp> nlp = new TrimNlp(model, rq, air, lim, z0);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetStringValue("sb", "yes");  // no banner
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("hessian_approximation", "limited-memory");
  app->Options()->SetNumericValue("tol", 1e-14);
  app->Options()->SetNumericValue("constr_viol_tol", 1e-13);
  app->Options()->SetNumericValue("acceptable_tol", 1e-10);
  app->Options()->SetIntegerValue("max_iter", 300);
  SolveOutcome out;
  out.z = z0;
  // Initialize("") so that a stray ./ipopt.opt in the working directory is not read.
  if (app->Initialize("") != Ipopt::Solve_Succeeded) return out;
  const Ipopt::ApplicationReturnStatus st = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(nlp));
  out.z = nlp->solution();
  if (Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app->Statistics(); Ipopt::IsValid(stats)) {
    out.iterations = stats->IterationCount();
  }
  out.hit_iteration_limit = st == Ipopt::Maximum_Iterations_Exceeded;
  return out;
}

}  // namespace l1andi::airframe
