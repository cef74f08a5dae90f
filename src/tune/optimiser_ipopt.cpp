// Ipopt back end (see optimiser.hpp): interior point on the box-bounded search vector with the
// constraints c(y) ≤ 0 as general inequalities, central finite differences for ∇f and ∂c/∂y
// (one sweep of 2n evaluations per point serves both), limited-memory BFGS Hessian.
#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <cmath>
#include <mutex>

#include "optimiser_internal.hpp"

namespace l1andi::tune {
namespace {

using Ipopt::Index;
using Ipopt::Number;

class TuneNlp final : public Ipopt::TNLP {
 public:
  TuneNlp(detail::Tracker& t, const OptimiserOptions& o) : t_(t), o_(o) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = static_cast<Index>(p().start.size());
    m = static_cast<Index>(p().constraint_names.size());
    nnz_jac_g = n * m;
    nnz_h_lag = 0;
    index_style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    for (Index k = 0; k < n; ++k) x_l[k] = p().lower(k), x_u[k] = p().upper(k);
    for (Index k = 0; k < m; ++k) g_l[k] = -2e19, g_u[k] = 0.0;  // -2e19: Ipopt's -infinity
    return true;
  }
  bool get_starting_point(Index n, bool init_x, Number* x, bool, Number*, Number*, Index, bool,
                          Number*) override {
    if (init_x) {
      for (Index k = 0; k < n; ++k) x[k] = p().start(k);
    }
    return true;
  }
  bool eval_f(Index n, const Number* x, bool, Number& f) override {
    f = t_.at(vec(n, x)).objective;
    return std::isfinite(f);
  }
  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    const ProblemValues& v = t_.at(vec(n, x));
    for (Index k = 0; k < m; ++k) g[k] = v.constraints(k);
    return v.constraints.allFinite();
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* grad) override {
    if (!sweep(vec(n, x))) return false;
    for (Index k = 0; k < n; ++k) grad[k] = grad_f_(k);
    return true;
  }
  bool eval_jac_g(Index n, const Number* x, bool, Index m, Index, Index* iRow, Index* jCol,
                  Number* values) override {
    if (values == nullptr) {
      for (Index i = 0, k = 0; i < m; ++i) {
        for (Index j = 0; j < n; ++j, ++k) iRow[k] = i, jCol[k] = j;
      }
      return true;
    }
    if (!sweep(vec(n, x))) return false;
    for (Index i = 0, k = 0; i < m; ++i) {
      for (Index j = 0; j < n; ++j, ++k) values[k] = jac_(i, j);
    }
    return true;
  }
  bool intermediate_callback(Ipopt::AlgorithmMode, Index, Number, Number, Number, Number, Number,
                             Number, Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    // Stop (User_Requested_Stop) when the next iteration's sweep would exceed the budget.
    const int sweep_cost = 2 * static_cast<int>(p().start.size()) + 2;
    budget_hit_ = t_.count() + sweep_cost > o_.max_evaluations;
    return !budget_hit_;
  }
  void finalize_solution(Ipopt::SolverReturn status, Index, const Number*, const Number*,
                         const Number*, Index, const Number*, const Number*, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    status_ = status;
  }

  Ipopt::SolverReturn status() const { return status_; }
  bool budget_hit() const { return budget_hit_; }

 private:
  const OptimisationProblem& p() const { return t_.problem(); }
  static Eigen::VectorXd vec(Index n, const Number* x) {
    return Eigen::Map<const Eigen::VectorXd>(x, n);
  }
  // Central differences with step h inside the (relaxed) bounds; one-sided at a bound. Error
  // O(h²·f''') plus O(noise/h): with the inner L1-norm tolerance 1e-8 … 1e-6 relative and h = 1e-5
  // … 1e-4 in log space the gradient is good to about 1e-3 relative, enough for the line search.
  bool sweep(const Eigen::VectorXd& y) {
    if (has_sweep_ && y == sweep_y_) return true;
    const Eigen::Index n = y.size(), m = static_cast<Eigen::Index>(p().constraint_names.size());
    grad_f_.resize(n);
    jac_.resize(m, n);
    for (Eigen::Index j = 0; j < n; ++j) {
      const double h = o_.finite_difference_step * std::max(1.0, std::abs(y(j)));
      Eigen::VectorXd yp = y, ym = y;
      double hp = h, hm = h;
      if (y(j) + h > p().upper(j)) hp = 0.0;
      if (y(j) - h < p().lower(j)) hm = 0.0;
      if (hp == 0.0 && hm == 0.0) hp = hm = 0.5 * h;  // a box narrower than 2h
      yp(j) += hp;
      ym(j) -= hm;
      const ProblemValues fp = t_.at(yp);
      const ProblemValues fm = t_.at(ym);
      grad_f_(j) = (fp.objective - fm.objective) / (hp + hm);
      jac_.col(j) = (fp.constraints - fm.constraints) / (hp + hm);
    }
    sweep_y_ = y;
    has_sweep_ = true;
    return grad_f_.allFinite() && jac_.allFinite();
  }

  detail::Tracker& t_;
  const OptimiserOptions& o_;
  Eigen::VectorXd grad_f_, sweep_y_;
  Eigen::MatrixXd jac_;
  bool has_sweep_ = false, budget_hit_ = false;
  Ipopt::SolverReturn status_ = Ipopt::INTERNAL_ERROR;
};

std::mutex& ipopt_mutex() {
  static std::mutex m;
  return m;
}

const char* status_text(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
      return "optimal solution found";
    case Ipopt::Solved_To_Acceptable_Level:
      return "solved to acceptable level";
    case Ipopt::Infeasible_Problem_Detected:
      return "converged to a point of local infeasibility";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "search direction too small";
    case Ipopt::Diverging_Iterates:
      return "diverging iterates";
    case Ipopt::User_Requested_Stop:
      return "evaluation budget used up";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "maximum iterations exceeded";
    case Ipopt::Restoration_Failed:
      return "restoration phase failed";
    case Ipopt::Error_In_Step_Computation:
      return "error in step computation";
    case Ipopt::Invalid_Number_Detected:
      return "invalid number (NaN or Inf) in a function";
    default:
      return "failure";
  }
}

}  // namespace

OptimiserResult minimise_ipopt(const OptimisationProblem& problem, const OptimiserOptions& o) {
  detail::Tracker tracker(problem);
  OptimiserResult r;
  std::lock_guard<std::mutex> lock(ipopt_mutex());
  Ipopt::SmartPtr<TuneNlp> nlp = new TuneNlp(tracker, o);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetStringValue("sb", "yes");  // no banner
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("hessian_approximation", "limited-memory");
  app->Options()->SetNumericValue("tol", o.ipopt_tolerance);
  app->Options()->SetNumericValue("acceptable_tol", 1e-6);
  // Every sweep costs 2n + 1 evaluations: the budget bounds the iterations.
  const int n = static_cast<int>(problem.start.size());
  app->Options()->SetIntegerValue("max_iter", std::max(1, o.max_evaluations / (2 * n + 1)));
  // Start in the interior near the design's gains, not pushed far from the bounds.
  app->Options()->SetNumericValue("bound_push", 1e-6);
  app->Options()->SetNumericValue("bound_relax_factor", 0.0);  // bounds are bounds
  app->Options()->SetNumericValue("bound_frac", 1e-6);
  try {
    // Initialize("") so that a stray ./ipopt.opt in the working directory is not read.
    if (app->Initialize("") != Ipopt::Solve_Succeeded) {
      r.status = OptimiserStatus::stopped;
      r.message = "Ipopt: initialisation failed";
    } else {
      const Ipopt::ApplicationReturnStatus st =
          app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(nlp));
      r.message = std::string("Ipopt: ") + status_text(st);
      if (st == Ipopt::Solve_Succeeded || st == Ipopt::Solved_To_Acceptable_Level) {
        r.status = OptimiserStatus::converged;
      } else if (st == Ipopt::Maximum_Iterations_Exceeded ||
                 (st == Ipopt::User_Requested_Stop && nlp->budget_hit())) {
        r.status = OptimiserStatus::max_evaluations;
      } else {
        r.status = OptimiserStatus::stopped;
      }
    }
  } catch (const std::exception& e) {
    r.status = OptimiserStatus::stopped;
    r.message = std::string("Ipopt: ") + e.what();
  }
  tracker.fill(r);
  return r;
}

const char* to_string(Backend b) { return b == Backend::ipopt ? "ipopt" : "nlopt"; }

Backend backend_from_string(const std::string& name) {
  if (name == "nlopt") return Backend::nlopt;
  if (name == "ipopt") return Backend::ipopt;
  throw Error("backend", "back end must be nlopt or ipopt, got '" + name + "'");
}

const char* to_string(OptimiserStatus s) {
  switch (s) {
    case OptimiserStatus::converged:
      return "converged";
    case OptimiserStatus::max_evaluations:
      return "max_evaluations";
    default:
      return "stopped";
  }
}

OptimiserResult minimise(Backend backend, const OptimisationProblem& problem,
                         const OptimiserOptions& options) {
  return backend == Backend::ipopt ? minimise_ipopt(problem, options)
                                   : minimise_nlopt(problem, options);
}

}  // namespace l1andi::tune
