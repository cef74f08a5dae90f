// Campaign statistics; definitions and derivations in include/l1andi/campaign/statistics.hpp.

#include "l1andi/campaign/statistics.hpp"

#include <algorithm>
#include <boost/math/distributions/binomial.hpp>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "l1andi/core/error.hpp"

namespace l1andi::campaign {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
using Binomial = boost::math::binomial_distribution<double>;

/// Neumaier-compensated sum, accumulated in the order of the calls (deterministic).
class CompensatedSum {
 public:
  void add(double x) {
    const double t = s_ + x;
    if (std::abs(s_) >= std::abs(x)) {
      c_ += (s_ - t) + x;
    } else {
      c_ += (x - t) + s_;
    }
    s_ = t;
  }
  /// s + c; with a non-finite value in the sum, the plain IEEE sum (Inf or NaN) instead of the
  /// NaN the compensation would produce.
  double value() const { return std::isfinite(s_) ? s_ + c_ : s_; }

 private:
  double s_ = 0.0, c_ = 0.0;
};

void require_open_unit(double v, const std::string& name) {
  if (!(v > 0.0 && v < 1.0)) {
    throw Error(name, name + " must lie in (0, 1), got " + std::to_string(v));
  }
}

void require_counts(long runs, long passes) {
  if (runs < 0) throw Error("runs", "runs must be >= 0, got " + std::to_string(runs));
  if (passes < 0 || passes > runs) {
    throw Error("passes", "passes must lie in [0, runs = " + std::to_string(runs) + "], got " +
                              std::to_string(passes));
  }
}

/// Smallest n ≥ 1 with p^n ≤ 1 − c according to `holds(n)` (monotone in n), started from the
/// closed form ⌈ln(1 − c)/ln p⌉ and corrected by single steps against `holds` itself.
template <class Predicate>
long smallest_run_count(double p, double confidence, Predicate holds) {
  const double guess = std::ceil(std::log1p(-confidence) / std::log(p));
  long n = std::max(1L, static_cast<long>(guess));
  while (n > 1 && holds(n - 1)) --n;
  while (!holds(n)) ++n;
  return n;
}

}  // namespace

long nearest_rank(long n, int percent) {
  if (n < 1) throw Error("n", "nearest_rank needs n >= 1, got " + std::to_string(n));
  if (percent < 0 || percent > 100) {
    throw Error("percent", "percent must lie in [0, 100], got " + std::to_string(percent));
  }
  return std::max(1L, (static_cast<long>(percent) * n + 99) / 100);
}

long quantile_upper_bound_rank(long n, double p, double confidence) {
  require_open_unit(p, "p");
  require_open_unit(confidence, "confidence");
  if (n < 0) throw Error("n", "n must be >= 0, got " + std::to_string(n));
  if (n == 0) return 0;
  const Binomial bin(static_cast<double>(n), p);
  // covers(k): P(Bin(n, p) ≤ k − 1) ≥ c, increasing in k.
  const auto covers = [&](long k) {
    return boost::math::cdf(bin, static_cast<double>(k - 1)) >= confidence;
  };
  if (!covers(n)) return 0;
  long lo = 1, hi = n;  // invariant: covers(hi); the answer lies in [lo, hi]
  while (lo < hi) {
    const long mid = lo + (hi - lo) / 2;
    if (covers(mid)) {
      hi = mid;
    } else {
      lo = mid + 1;
    }
  }
  return hi;
}

SampleStatistics compute_statistics(const std::vector<double>& values, double bound_confidence) {
  require_open_unit(bound_confidence, "bound_confidence");
  SampleStatistics s;
  s.bound_confidence = bound_confidence;

  std::vector<double> x;
  x.reserve(values.size());
  for (const double v : values) {
    if (std::isnan(v)) {
      ++s.undefined;
    } else {
      x.push_back(v);
    }
  }
  const long n = static_cast<long>(x.size());
  s.count = n;

  const auto runs_needed = [&](double p) {
    return smallest_run_count(p, bound_confidence, [&](long m) {
      return quantile_upper_bound_rank(m, p, bound_confidence) > 0;
    });
  };
  s.p95_bound_runs_needed = runs_needed(0.95);
  s.p99_bound_runs_needed = runs_needed(0.99);

  if (n == 0) {
    s.mean = s.sd = s.min = s.max = s.p50 = s.p95 = s.p99 = kNaN;
    s.p95_upper_bound = s.p99_upper_bound = kNaN;
    return s;
  }

  // Moments in index order: mean, then the corrected two-pass variance
  // (Σd² − (Σd)²/n)/(n − 1) with d = x − mean (Chan, Golub & LeVeque 1983).
  CompensatedSum sum;
  for (const double v : x) sum.add(v);
  s.mean = sum.value() / static_cast<double>(n);
  if (n >= 2) {
    CompensatedSum sd1, sd2;
    for (const double v : x) {
      const double d = v - s.mean;
      sd1.add(d);
      sd2.add(d * d);
    }
    const double d1 = sd1.value();
    const double ss = sd2.value() - d1 * d1 / static_cast<double>(n);
    s.sd = std::sqrt(std::max(0.0, ss) / static_cast<double>(n - 1));
    if (std::isnan(ss)) s.sd = kNaN;
  } else {
    s.sd = kNaN;
  }

  // Order statistics (no NaN left, so operator< is a strict weak order).
  std::sort(x.begin(), x.end());
  const auto order_stat = [&](long k) { return x[static_cast<std::size_t>(k - 1)]; };
  s.min = x.front();
  s.max = x.back();
  s.p50 = order_stat(nearest_rank(n, 50));
  s.p95 = order_stat(nearest_rank(n, 95));
  s.p99 = order_stat(nearest_rank(n, 99));

  s.p95_bound_rank = quantile_upper_bound_rank(n, 0.95, bound_confidence);
  s.p99_bound_rank = quantile_upper_bound_rank(n, 0.99, bound_confidence);
  s.p95_upper_bound = s.p95_bound_rank > 0 ? order_stat(s.p95_bound_rank) : kNaN;
  s.p99_upper_bound = s.p99_bound_rank > 0 ? order_stat(s.p99_bound_rank) : kNaN;
  return s;
}

double clopper_pearson_lower(long runs, long passes, double confidence) {
  require_counts(runs, passes);
  require_open_unit(confidence, "confidence");
  if (runs == 0) throw Error("runs", "a Clopper-Pearson bound needs runs >= 1");
  return Binomial::find_lower_bound_on_p(static_cast<double>(runs), static_cast<double>(passes),
                                         1.0 - confidence,
                                         Binomial::clopper_pearson_exact_interval);
}

double clopper_pearson_upper(long runs, long passes, double confidence) {
  require_counts(runs, passes);
  require_open_unit(confidence, "confidence");
  if (runs == 0) throw Error("runs", "a Clopper-Pearson bound needs runs >= 1");
  return Binomial::find_upper_bound_on_p(static_cast<double>(runs), static_cast<double>(passes),
                                         1.0 - confidence,
                                         Binomial::clopper_pearson_exact_interval);
}

long success_run_n(double required_probability, double confidence) {
  require_open_unit(required_probability, "required_probability");
  require_open_unit(confidence, "confidence");
  return smallest_run_count(required_probability, confidence, [&](long n) {
    return clopper_pearson_lower(n, n, confidence) >= required_probability;
  });
}

RequirementVerdict requirement_verdict(long runs, long passes, double required_probability,
                                       double confidence) {
  require_counts(runs, passes);
  require_open_unit(required_probability, "required_probability");
  if (!(confidence >= 0.5 && confidence < 1.0)) {
    throw Error("confidence", "confidence must lie in [0.5, 1), got " + std::to_string(confidence));
  }
  RequirementVerdict v;
  v.runs = runs;
  v.passes = passes;
  v.confidence = confidence;
  v.required_probability = required_probability;
  v.success_run_n = success_run_n(required_probability, confidence);
  if (runs == 0) {
    v.point_estimate = kNaN;
    v.lower_bound = 0.0;
    v.upper_bound = 1.0;
  } else {
    v.point_estimate = static_cast<double>(passes) / static_cast<double>(runs);
    v.lower_bound = clopper_pearson_lower(runs, passes, confidence);
    v.upper_bound = clopper_pearson_upper(runs, passes, confidence);
  }
  if (v.lower_bound >= required_probability) {
    v.verdict = "PASS";
  } else if (v.upper_bound < required_probability) {
    v.verdict = "FAIL";
  } else {
    v.verdict = "INCONCLUSIVE";
  }
  return v;
}

}  // namespace l1andi::campaign
