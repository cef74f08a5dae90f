// Campaign statistics; definitions and derivations in include/l1andi/campaign/statistics.hpp.

#include "l1andi/campaign/statistics.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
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

// ── StatisticsPasses ──────────────────────────────────────────────────────────────────────────

namespace {

// Order-preserving 64-bit key of a non-NaN double: for x < y (IEEE order) key(x) < key(y).
// Positive values (sign bit 0) get the sign bit set; negative ones are complemented, so larger
// magnitudes sort lower. −0 is taken as +0 (they compare equal; the key must not split them).
std::uint64_t order_key(double x) {
  const std::uint64_t bits = std::bit_cast<std::uint64_t>(x == 0.0 ? 0.0 : x);
  return (bits >> 63) != 0 ? ~bits : bits | (std::uint64_t{1} << 63);
}
double from_order_key(std::uint64_t key) {
  const std::uint64_t bits = (key >> 63) != 0 ? key & ~(std::uint64_t{1} << 63) : ~key;
  return std::bit_cast<double>(bits);
}

constexpr int kDigitBits = 8;
constexpr int kDigits = 64 / kDigitBits;  // digit passes
constexpr std::size_t kBins = std::size_t{1} << kDigitBits;

// Radix selection of the order statistic x_(rank) (1-based) among the values of one series.
// After d digit passes the top d·8 bits of its key are known (`prefix`), and `rank` is its rank
// among the values that share them.
struct Selection {
  long wanted = 0;  // the rank asked for; 0: not wanted
  long rank = 0;    // its rank among the values that share `prefix`
  std::uint64_t prefix = 0;
  int known_bits = 0;
  std::array<long, kBins> bins{};

  void add(std::uint64_t key) {
    if (known_bits > 0 && (key >> (64 - known_bits)) != prefix) return;
    ++bins[(key >> (64 - known_bits - kDigitBits)) & (kBins - 1)];
  }
  void end_digit() {
    std::size_t d = 0;
    while (d < kBins && rank > bins[d]) rank -= bins[d++];
    if (d == kBins) {
      throw Error("statistics", "StatisticsPasses: the records changed between passes");
    }
    prefix = (prefix << kDigitBits) | d;
    known_bits += kDigitBits;
    bins.fill(0);
  }
};

}  // namespace

struct StatisticsPasses::Series {
  long n = 0, undefined = 0;
  CompensatedSum sum, d1, d2;
  double mean = kNaN, min = kNaN, max = kNaN;
  // p50, p95, p99, the 95 % and 99 % quantile bounds.
  std::array<Selection, 5> select;
};

StatisticsPasses::StatisticsPasses(std::size_t series, double bound_confidence)
    : series_(series), bound_confidence_(bound_confidence) {
  require_open_unit(bound_confidence, "bound_confidence");
}
StatisticsPasses::~StatisticsPasses() = default;
StatisticsPasses::StatisticsPasses(StatisticsPasses&&) noexcept = default;
StatisticsPasses& StatisticsPasses::operator=(StatisticsPasses&&) noexcept = default;

void StatisticsPasses::add(std::size_t series, double value) {
  Series& s = series_.at(series);
  if (std::isnan(value)) {
    if (pass_ == 0) ++s.undefined;
    return;
  }
  if (pass_ == 0) {
    if (s.n == 0 || value < s.min) s.min = value;
    if (s.n == 0 || value > s.max) s.max = value;
    ++s.n;
    s.sum.add(value);
    return;
  }
  if (pass_ == 1 && s.n >= 2) {
    // The corrected two-pass variance (Σd² − (Σd)²/n)/(n − 1), d = x − mean (Chan, Golub &
    // LeVeque 1983), in index order.
    const double d = value - s.mean;
    s.d1.add(d);
    s.d2.add(d * d);
  }
  const std::uint64_t key = order_key(value);
  for (Selection& sel : s.select) {
    if (sel.wanted > 0) sel.add(key);
  }
}

bool StatisticsPasses::next_pass() {
  if (done_) return false;
  if (pass_ == 0) {
    for (Series& s : series_) {
      if (s.n == 0) continue;
      s.mean = s.sum.value() / static_cast<double>(s.n);
      const long ranks[5] = {nearest_rank(s.n, 50), nearest_rank(s.n, 95), nearest_rank(s.n, 99),
                             quantile_upper_bound_rank(s.n, 0.95, bound_confidence_),
                             quantile_upper_bound_rank(s.n, 0.99, bound_confidence_)};
      for (std::size_t i = 0; i < 5; ++i) s.select[i].wanted = s.select[i].rank = ranks[i];
    }
  } else {
    for (Series& s : series_) {
      for (Selection& sel : s.select) {
        if (sel.wanted > 0) sel.end_digit();
      }
    }
  }
  ++pass_;
  done_ = pass_ > kDigits;
  return !done_;
}

SampleStatistics StatisticsPasses::result(std::size_t series) const {
  if (!done_) throw Error("statistics", "StatisticsPasses::result before the last pass");
  const Series& t = series_.at(series);
  SampleStatistics s;
  s.bound_confidence = bound_confidence_;
  s.count = t.n;
  s.undefined = t.undefined;
  const auto runs_needed = [&](double p) {
    return smallest_run_count(p, bound_confidence_, [&](long m) {
      return quantile_upper_bound_rank(m, p, bound_confidence_) > 0;
    });
  };
  s.p95_bound_runs_needed = runs_needed(0.95);
  s.p99_bound_runs_needed = runs_needed(0.99);
  if (t.n == 0) {
    s.mean = s.sd = s.min = s.max = s.p50 = s.p95 = s.p99 = kNaN;
    s.p95_upper_bound = s.p99_upper_bound = kNaN;
    return s;
  }
  s.mean = t.mean;
  if (t.n >= 2) {
    const double d1 = t.d1.value();
    const double ss = t.d2.value() - d1 * d1 / static_cast<double>(t.n);
    s.sd = std::isnan(ss) ? kNaN : std::sqrt(std::max(0.0, ss) / static_cast<double>(t.n - 1));
  } else {
    s.sd = kNaN;
  }
  const auto selected = [&](int i) {
    return t.select[static_cast<std::size_t>(i)].known_bits == 64
               ? from_order_key(t.select[static_cast<std::size_t>(i)].prefix)
               : kNaN;
  };
  s.min = t.min;
  s.max = t.max;
  s.p50 = selected(0);
  s.p95 = selected(1);
  s.p99 = selected(2);
  s.p95_bound_rank = t.select[3].wanted;
  s.p99_bound_rank = t.select[4].wanted;
  s.p95_upper_bound = s.p95_bound_rank > 0 ? selected(3) : kNaN;
  s.p99_upper_bound = s.p99_bound_rank > 0 ? selected(4) : kNaN;
  return s;
}

SampleStatistics compute_statistics(const std::vector<double>& values, double bound_confidence) {
  StatisticsPasses passes(1, bound_confidence);
  do {
    for (const double v : values) passes.add(0, v);
  } while (passes.next_pass());
  return passes.result(0);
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
