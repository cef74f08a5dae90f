#pragma once
// Back ends of the tuner behind one interface: minimise f(y) subject to c(y) ≤ 0 and box bounds
// lower ≤ y ≤ upper (y is the search vector, for the tuner the logarithms of the gains).
//
//  * NLopt: a global stage (GN_ISRES, stochastic, seeded with nlopt::srand; inequality
//    constraints natively) on a share of the evaluation budget, then a local stage (LN_COBYLA,
//    derivative-free) from the best point of the global stage.
//  * Ipopt 3.11: interior point from the start point with central finite-difference gradients
//    and constraint Jacobians (the functions are smooth in y but have no analytic derivatives) and
//    a limited-memory BFGS Hessian. Ipopt with MUMPS is not thread-safe: calls are serialised
//    behind one mutex (as in the trim, trim_ipopt.cpp).
//
// Every call of `evaluate` counts as an evaluation, the finite-difference probes included. The
// returned point is the best one *seen* (lowest f among the points with max c ≤ 0; if none was
// feasible, the one with the smallest max c), so a back end that ends on a slightly infeasible
// iterate never returns it when a feasible point is known. Outcomes are statuses, never throws
// (except for misuse: inconsistent sizes, start outside the bounds).

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

namespace l1andi::tune {

/// f and the constraint values c (feasible: every c_i ≤ 0) at one point.
struct ProblemValues {
  double objective = 0.0;
  Eigen::VectorXd constraints;
  double max_constraint() const { return constraints.size() ? constraints.maxCoeff() : -1e300; }
};

struct OptimisationProblem {
  Eigen::VectorXd lower, upper, start;
  std::vector<std::string> constraint_names;  ///< one per entry of ProblemValues::constraints
  std::function<ProblemValues(const Eigen::VectorXd&)> evaluate;
};

enum class Backend { nlopt, ipopt };
const char* to_string(Backend b);
/// "nlopt" or "ipopt"; throws l1andi::Error("backend", …) otherwise.
Backend backend_from_string(const std::string& name);

enum class OptimiserStatus {
  converged,        ///< the local stage met its tolerance (NLopt x/f tolerance, Ipopt tol)
  max_evaluations,  ///< the evaluation budget was used up first
  stopped           ///< the back end stopped for another reason (see message)
};
const char* to_string(OptimiserStatus s);

struct OptimiserOptions {
  int max_evaluations = 3000;
  unsigned long seed = 1;
  double global_fraction = 0.5;          ///< NLopt: share of the budget for the global stage
  double x_tolerance = 1e-7;             ///< NLopt local stage: relative step in y
  double initial_step_fraction = 0.1;    ///< NLopt local stage: initial step, share of the box
  double ipopt_tolerance = 1e-8;         ///< Ipopt `tol`
  double finite_difference_step = 1e-5;  ///< Ipopt: central-difference step in y
};

struct OptimiserResult {
  OptimiserStatus status = OptimiserStatus::stopped;
  Eigen::VectorXd y;     ///< best point seen (see above)
  ProblemValues values;  ///< at y
  int evaluations = 0;
  std::string message;  ///< back-end return code, in words
};

OptimiserResult minimise_nlopt(const OptimisationProblem& problem, const OptimiserOptions& options);
OptimiserResult minimise_ipopt(const OptimisationProblem& problem, const OptimiserOptions& options);
OptimiserResult minimise(Backend backend, const OptimisationProblem& problem,
                         const OptimiserOptions& options);

}  // namespace l1andi::tune
