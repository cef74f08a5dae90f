#pragma once
// Shared by the back ends: counts evaluations, keeps the last one (NLopt asks for f and c at the
// same point in separate calls) and the best point seen.
#include <limits>

#include "l1andi/core/error.hpp"
#include "l1andi/tune/optimiser.hpp"

namespace l1andi::tune::detail {

class Tracker {
 public:
  explicit Tracker(const OptimisationProblem& p) : p_(p) {
    const Eigen::Index n = p.start.size();
    if (n == 0 || p.lower.size() != n || p.upper.size() != n) {
      throw Error("problem", "the search vector, its bounds and its start must have equal sizes");
    }
    if ((p.start.array() < p.lower.array()).any() || (p.start.array() > p.upper.array()).any()) {
      throw Error("problem", "the start point must lie inside the bounds");
    }
    if (!p.evaluate) throw Error("problem", "no evaluate function");
  }

  // Points are clamped into the box first: Ipopt may step a relative 1e-8 beyond a bound.
  const ProblemValues& at(const Eigen::VectorXd& y_in) {
    const Eigen::VectorXd y = y_in.cwiseMax(p_.lower).cwiseMin(p_.upper);
    if (has_last_ && y == last_y_) return last_;
    last_ = p_.evaluate(y);
    last_y_ = y;
    has_last_ = true;
    ++count_;
    if (last_.constraints.size() != static_cast<Eigen::Index>(p_.constraint_names.size())) {
      throw Error("problem", "evaluate returned a constraint vector of the wrong size");
    }
    const double v = std::max(last_.max_constraint(), 0.0);
    const bool better = !has_best_ || v < best_violation_ ||
                        (v == best_violation_ && last_.objective < best_.objective);
    if (better && std::isfinite(last_.objective)) {
      best_ = last_;
      best_y_ = y;
      best_violation_ = v;
      has_best_ = true;
    }
    return last_;
  }
  int count() const { return count_; }
  bool has_best() const { return has_best_; }
  const Eigen::VectorXd& best_y() const { return best_y_; }
  const ProblemValues& best() const { return best_; }
  const OptimisationProblem& problem() const { return p_; }

  void fill(OptimiserResult& r) {
    if (!has_best_) at(p_.start);
    r.y = best_y_;
    r.values = best_;
    r.evaluations = count_;
  }

 private:
  const OptimisationProblem& p_;
  ProblemValues last_, best_;
  Eigen::VectorXd last_y_, best_y_;
  bool has_last_ = false, has_best_ = false;
  double best_violation_ = std::numeric_limits<double>::infinity();
  int count_ = 0;
};

}  // namespace l1andi::tune::detail
