// NLopt back end: GN_ISRES (global, seeded) then LN_COBYLA (local), see optimiser.hpp.
#include <algorithm>
#include <cmath>
#include <nlopt.hpp>

#include "optimiser_internal.hpp"

namespace l1andi::tune {
namespace {

struct Context {
  detail::Tracker* tracker;
};

double objective(unsigned n, const double* y, double* grad, void* data) {
  auto* c = static_cast<Context*>(data);
  (void)grad;  // derivative-free algorithms only: grad is null
  const Eigen::VectorXd v = Eigen::Map<const Eigen::VectorXd>(y, n);
  const double f = c->tracker->at(v).objective;
  return std::isfinite(f) ? f : 1e300;
}

void constraints(unsigned m, double* result, unsigned n, const double* y, double* grad,
                 void* data) {
  auto* c = static_cast<Context*>(data);
  (void)grad;
  const Eigen::VectorXd v = Eigen::Map<const Eigen::VectorXd>(y, n);
  const ProblemValues& pv = c->tracker->at(v);
  for (unsigned i = 0; i < m; ++i) {
    result[i] = std::isfinite(pv.constraints(i)) ? pv.constraints(i) : 1e300;
  }
}

std::vector<double> vec(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

const char* result_text(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS:
      return "success";
    case nlopt::STOPVAL_REACHED:
      return "stopval reached";
    case nlopt::FTOL_REACHED:
      return "relative objective tolerance reached";
    case nlopt::XTOL_REACHED:
      return "relative step tolerance reached";
    case nlopt::MAXEVAL_REACHED:
      return "evaluation budget used up";
    case nlopt::MAXTIME_REACHED:
      return "time limit reached";
    default:
      return "failure";
  }
}

}  // namespace

OptimiserResult minimise_nlopt(const OptimisationProblem& p, const OptimiserOptions& o) {
  detail::Tracker tracker(p);
  Context ctx{&tracker};
  OptimiserResult r;
  const unsigned n = static_cast<unsigned>(p.start.size());
  const unsigned m = static_cast<unsigned>(p.constraint_names.size());
  const std::vector<double> tol(m, 0.0);
  const int global_budget =
      std::clamp(static_cast<int>(o.global_fraction * o.max_evaluations), 0, o.max_evaluations);

  nlopt::srand(o.seed);  // ISRES is stochastic: the seed makes the run reproducible
  std::vector<double> y = vec(p.start);
  double f = 0.0;
  try {
    if (global_budget > 0) {
      nlopt::opt global(nlopt::GN_ISRES, n);
      global.set_lower_bounds(vec(p.lower));
      global.set_upper_bounds(vec(p.upper));
      global.set_min_objective(objective, &ctx);
      if (m > 0) global.add_inequality_mconstraint(constraints, &ctx, tol);
      global.set_maxeval(global_budget);
      (void)global.optimize(y, f);
    }
    (void)tracker.at(p.start);  // the start is a candidate too
    y = vec(tracker.best_y());
    const int local_budget = o.max_evaluations - tracker.count();
    if (local_budget <= 0) {
      r.status = OptimiserStatus::max_evaluations;
      r.message = "evaluation budget used up by the global stage";
    } else {
      nlopt::opt local(nlopt::LN_COBYLA, n);
      local.set_lower_bounds(vec(p.lower));
      local.set_upper_bounds(vec(p.upper));
      local.set_min_objective(objective, &ctx);
      if (m > 0) local.add_inequality_mconstraint(constraints, &ctx, tol);
      local.set_maxeval(local_budget);
      local.set_xtol_rel(o.x_tolerance);
      // Initial simplex: a tenth of the box by default (COBYLA's own, half the box, wastes
      // evaluations).
      std::vector<double> step(n);
      for (unsigned i = 0; i < n; ++i) step[i] = o.initial_step_fraction * (p.upper(i) - p.lower(i));
      local.set_initial_step(step);
      const nlopt::result res = local.optimize(y, f);
      r.status = res == nlopt::MAXEVAL_REACHED ? OptimiserStatus::max_evaluations
                                               : OptimiserStatus::converged;
      r.message = std::string("COBYLA: ") + result_text(res);
    }
  } catch (const nlopt::roundoff_limited&) {
    r.status = OptimiserStatus::converged;
    r.message = "NLopt: halted by roundoff (the tolerance is below the accuracy of f)";
  } catch (const std::exception& e) {
    r.status = OptimiserStatus::stopped;
    r.message = std::string("NLopt: ") + e.what();
  }
  tracker.fill(r);
  return r;
}

}  // namespace l1andi::tune
