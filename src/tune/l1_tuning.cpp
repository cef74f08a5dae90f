#include "l1andi/tune/l1_tuning.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>

#include "l1andi/core/error.hpp"
#include "l1andi/lti/l1_norm.hpp"

namespace l1andi::tune {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr const char* kChannel[3] = {"p", "q", "r"};
// The search meets every constraint with this normalised backoff, so that the point it returns
// meets the constraints themselves despite the local stage's own feasibility tolerance.
constexpr double kBackoff = 1e-6;
// Active: within 0.1 % of the limit (normalised), or a variable within 1e-4 of a bound in log.
constexpr double kActive = 1e-3;
constexpr double kActiveBound = 1e-4;

void require_range(const Range& r, const std::string& name) {
  if (!(std::isfinite(r.min) && std::isfinite(r.max) && r.min > 0.0 && r.max >= r.min)) {
    std::ostringstream os;
    os << name << " range must satisfy 0 < min <= max, got [" << r.min << ", " << r.max << "]";
    throw Error(name, os.str());
  }
}

void require_positive(double v, const std::string& name, bool allow_zero = false) {
  if (!(std::isfinite(v) && (allow_zero ? v >= 0.0 : v > 0.0))) {
    std::ostringstream os;
    os << name << " must be a finite number " << (allow_zero ? ">= 0" : "> 0") << ", got " << v;
    throw Error(name, os.str());
  }
}

// ‖H1‖_L1 (best estimate and certified upper) at every envelope point for one filter bandwidth
// a = λmin K_D and one A_m; Γ and Q do not enter H1 (44), so the Ipopt sweeps over them and the
// ISRES/COBYLA steps that change only Γ, Q reuse the norms.
struct H1Norms {
  std::vector<double> value, upper;
};
using H1Key = std::array<double, 4>;
using H1Cache = std::map<H1Key, H1Norms>;

H1Norms h1_norms(const TuningSpec& spec, const std::vector<EnvelopePoint>& points, const Gains& g,
                 double tol, H1Cache* cache) {
  const H1Key key{spec.lambda_min * g.K_D, g.omega_rad_s(0), g.omega_rad_s(1), g.omega_rad_s(2)};
  if (cache != nullptr) {
    if (auto it = cache->find(key); it != cache->end()) return it->second;
  }
  lti::L1NormOptions opt;
  opt.relative_tolerance = tol;
  const Eigen::MatrixXd A_m = (-g.omega_rad_s).asDiagonal();  // (72)
  H1Norms n;
  for (const EnvelopePoint& pt : points) {
    const lti::L1NormResult r =
        lti::l1_norm(analysis::h1_system(A_m, pt.G, spec.lambda_min * g.K_D), opt);
    n.value.push_back(r.value);
    n.upper.push_back(r.upper);
  }
  if (cache != nullptr) {
    if (cache->size() > 4096) cache->clear();
    (*cache)[key] = n;
  }
  return n;
}

TuningFigures figures(const TuningSpec& spec, const std::vector<EnvelopePoint>& points,
                      const Gains& g, double tol, H1Cache* cache, const ClosedLoopModel* model,
                      bool with_sim) {
  TuningFigures f;
  f.gains = g;
  const UncertaintyBounds& u = spec.uncertainty;
  const H1Norms n = h1_norms(spec, points, g, tol, cache);
  std::size_t worst = 0;
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (n.value[k] > n.value[worst]) worst = k;
  }
  f.h1_worst = n.value[worst];
  f.h1_worst_upper = *std::max_element(n.upper.begin(), n.upper.end());
  f.worst_point = points[worst].name;
  f.condition_value = f.h1_worst * u.theta_b;
  f.condition_value_upper = f.h1_worst_upper * u.theta_b;

  // P of A_mᵀP + PA_m = −Q for diagonal A_m = −diag(ω) and diagonal Q: P = diag(q_i/(2ω_i)).
  const Eigen::Vector3d P = g.q.cwiseQuotient(2.0 * g.omega_rad_s);
  f.lambda_min_P = P.minCoeff();
  analysis::Bound35Inputs b;
  b.lambda_min_P = f.lambda_min_P;
  b.lambda_max_P = P.maxCoeff();
  b.lambda_min_Q = g.q.minCoeff();
  b.Gamma = g.Gamma;
  b.factored_gamma = true;  // √(Θ/λmin(P)) is (43)'s root below
  b.uncertainty = {3.0, spec.lambda_min, u.theta_b, u.sigma_b, u.d_theta, u.d_sigma};
  const analysis::Bound35 b35 = analysis::bound35(b);
  f.Theta = *b35.Theta_mimo;                       // docs/method.md §5
  f.bound35 = *b35.from_uncertainty_bounds_rad_s;  // (35)
  const double root = std::sqrt(f.Theta / f.lambda_min_P);
  f.gamma1 = f.condition_value < 1.0 ? root / (1.0 - f.condition_value) : kInf;  // (43), ‖C‖ = 1
  f.objective = f.gamma1 / std::sqrt(g.Gamma);                                   // (42)

  for (std::size_t k = 0; k < points.size(); ++k) {
    f.constraints.push_back(
        {"condition(16)@" + points[k].name, n.upper[k] * u.theta_b, 1.0 - spec.condition_margin});
  }
  const Eigen::Vector3d limits = adaptation_step_limits(g, points, spec.adaptation_regressor);
  for (int i = 0; i < 3; ++i) {
    f.constraints.push_back({std::string("adaptation_step[") + kChannel[i] + "]",
                             spec.sample_time_s, spec.adaptation_step_fraction * limits(i)});
  }
  f.constraints.push_back({"filter_bandwidth", spec.lambda_min * g.K_D,
                           spec.filter_bandwidth_fraction * spec.actuator_bandwidth_rad_s});
  // docs/method.md §2: the nominal L1 loop broken at the plant input, at λ = 1 (largest crossover).
  f.time_delay_margin_s = time_delay_margin_s(g.K_D, spec.actuator_bandwidth_rad_s);
  if (spec.tau_min_s) {
    f.constraints.push_back({"time_delay_margin", f.time_delay_margin_s, *spec.tau_min_s, true});
  }
  if (model != nullptr && model->damping) {
    DampingFigure d = model->damping(g);
    if (!std::isfinite(d.damping)) d = {-1.0, d.frequency_rad_s, false};  // never a NaN limit
    f.damping = d;
    if (spec.zeta_min) {
      f.constraints.push_back(
          {"closed_loop_damping@" + model->damping_point, d.damping, *spec.zeta_min, true});
    } else {
      f.constraints.push_back({"closed_loop_stable@" + model->damping_point, d.damping, 0.0, true});
    }
  }
  if (with_sim && model != nullptr && model->sim_cost) f.sim = model->sim_cost(g);
  return f;
}

// The largest λK_D with τ(λK_D) ≥ τ_min (τ decreases in a: ω_c grows and φ_m falls), by
// bisection on ln a, from below (the returned a meets the limit).
double delay_margin_cap(double tau_min, double actuator_bandwidth) {
  double hi = std::numbers::pi / (2.0 * tau_min);  // the actuator only lowers τ
  if (time_delay_margin_s(hi, actuator_bandwidth) >= tau_min) return hi;
  double lo = hi * 1e-12;
  for (int k = 0; k < 200 && hi / lo > 1.0 + 1e-14; ++k) {
    const double mid = std::sqrt(lo * hi);
    (time_delay_margin_s(mid, actuator_bandwidth) >= tau_min ? lo : hi) = mid;
  }
  return lo;
}

// The free variables: K_D, Γ, q1..q3 and (when freed) ω_p, ω_q, ω_r, each searched as its log.
struct Variable {
  std::string name;
  Range range;
  double* (*field)(Gains&, int);
  int index;
};

std::vector<Variable> variables(const TuningSpec& spec) {
  std::vector<Variable> v;
  v.push_back({"K_D", spec.K_D, [](Gains& g, int) { return &g.K_D; }, 0});
  v.push_back({"Gamma", spec.Gamma, [](Gains& g, int) { return &g.Gamma; }, 0});
  for (int i = 0; i < 3; ++i) {
    v.push_back({"Q_diag[" + std::to_string(i) + "]", spec.q[i],
                 [](Gains& g, int k) { return &g.q(k); }, i});
  }
  if (spec.omega_rad_s) {
    for (int i = 0; i < 3; ++i) {
      v.push_back({"omega_rad_s[" + std::to_string(i) + "]", (*spec.omega_rad_s)[i],
                   [](Gains& g, int k) { return &g.omega_rad_s(k); }, i});
    }
  }
  return v;
}

// The smooth objective the back ends see: ln(γ1/√Γ) with 1/(1 − c) continued below
// y0 = margin/2 by 1/(y0 e^{(y − y0)/y0}) (value and slope continuous), so that it stays finite
// and smooth where (16) fails; on the feasible set (y ≥ margin) it is ln γ1/√Γ exactly.
double search_objective(const TuningFigures& f, double margin) {
  const double y = 1.0 - f.condition_value, y0 = 0.5 * margin;
  const double log_inverse = y >= y0 ? -std::log(y) : -(std::log(y0) + (y - y0) / y0);
  return log_inverse + 0.5 * std::log(f.Theta / (f.lambda_min_P * f.gains.Gamma));
}

}  // namespace

const char* to_string(Objective o) {
  switch (o) {
    case Objective::sim:
      return "sim";
    case Objective::mixed:
      return "mixed";
    default:
      return "bound";
  }
}

const char* to_string(TuneStatus s) {
  switch (s) {
    case TuneStatus::converged:
      return "converged";
    case TuneStatus::max_evaluations:
      return "max_evaluations";
    case TuneStatus::infeasible:
      return "infeasible";
    default:
      return "stopped";
  }
}

void TuningSpec::validate() const {
  require_range(K_D, "K_D");
  require_range(Gamma, "Gamma");
  for (const Range& r : q) require_range(r, "Q_diag");
  if (omega_rad_s) {
    for (const Range& r : *omega_rad_s) require_range(r, "omega_rad_s");
  }
  if (!(std::isfinite(lambda_min) && lambda_min > 0.0 && lambda_min <= 1.0)) {
    throw Error("lambda_min", "lambda_min must be in (0, 1], got " + std::to_string(lambda_min));
  }
  require_positive(uncertainty.theta_b, "theta_b", true);
  require_positive(uncertainty.sigma_b, "sigma_b", true);
  require_positive(uncertainty.d_theta, "d_theta", true);
  require_positive(uncertainty.d_sigma, "d_sigma", true);
  if (!(condition_margin >= 0.0 && condition_margin < 1.0)) {
    throw Error("condition_margin",
                "condition_margin must be in [0, 1), got " + std::to_string(condition_margin));
  }
  require_positive(filter_bandwidth_fraction, "filter_bandwidth_fraction");
  require_positive(actuator_bandwidth_rad_s, "actuator_bandwidth_rad_s");
  require_positive(adaptation_step_fraction, "adaptation_step_fraction");
  require_positive(adaptation_regressor, "adaptation_regressor");
  require_positive(sample_time_s, "sample_time_s");
  if (max_evaluations < 10) {
    throw Error("max_evaluations",
                "max_evaluations must be >= 10, got " + std::to_string(max_evaluations));
  }
  require_positive(inner_tolerance, "inner_tolerance");
  require_positive(final_tolerance, "final_tolerance");
  if (zeta_min && !(std::isfinite(*zeta_min) && *zeta_min > 0.0 && *zeta_min < 1.0)) {
    throw Error("zeta_min", "zeta_min must be in (0, 1), got " + std::to_string(*zeta_min));
  }
  require_positive(zeta_min_frequency_rad_s, "zeta_min_frequency_rad_s", true);
  if (tau_min_s) require_positive(*tau_min_s, "tau_min_s");
  if (!(mixed_weight >= 0.0 && mixed_weight <= 1.0)) {
    throw Error("mixed_weight", "mixed_weight must be in [0, 1], got " + std::to_string(mixed_weight));
  }
  if (objective != Objective::bound && sim_scenarios.empty()) {
    throw Error("sim_scenarios", std::string("objective '") + to_string(objective) +
                                     "' needs at least one scenario in sim_scenarios");
  }
  if (sim_max_evaluations < 10) {
    throw Error("sim_max_evaluations",
                "sim_max_evaluations must be >= 10, got " + std::to_string(sim_max_evaluations));
  }
}

double time_delay_margin_s(double a, double actuator_bandwidth_rad_s) {
  if (!(a > 0.0)) return kInf;
  const double wa = actuator_bandwidth_rad_s;
  if (!std::isfinite(wa)) return std::numbers::pi / (2.0 * a);
  // |L(jω)| = 1: ω⁴ + ω_a²ω² − a²ω_a² = 0, written without cancellation for a ≪ ω_a.
  const double r = a / wa;
  const double wc = a * std::sqrt(2.0 / (1.0 + std::sqrt(1.0 + 4.0 * r * r)));
  const double phase_margin = 0.5 * std::numbers::pi - std::atan(wc / wa);
  return phase_margin / wc;
}

double TuningFigures::max_normalised_violation() const {
  double v = -kInf;
  for (const ConstraintValue& c : constraints) v = std::max(v, c.normalised());
  return v;
}

Eigen::Vector3d adaptation_step_limits(const Gains& g, const std::vector<EnvelopePoint>& points,
                                       double regressor) {
  const double phi = std::max(regressor, 1.0);
  Eigen::Vector3d out;
  for (int i = 0; i < 3; ++i) {
    double gi = 0.0;
    for (const EnvelopePoint& pt : points) gi = std::max(gi, std::abs(pt.G(i, i)));
    const double p_ii = g.q(i) / (2.0 * g.omega_rad_s(i));
    out(i) = gi > 0.0 ? g.omega_rad_s(i) / (g.Gamma * gi * gi * p_ii * phi * phi) : kInf;
  }
  return out;
}

TuningFigures evaluate_gains(const TuningSpec& spec, const std::vector<EnvelopePoint>& points,
                             const Gains& gains, double tolerance, const ClosedLoopModel* model,
                             bool with_sim) {
  if (points.empty()) throw Error("envelope", "the envelope has no points");
  return figures(spec, points, gains, tolerance, nullptr, model, with_sim);
}

TuneResult tune(const TuningSpec& spec, const std::vector<EnvelopePoint>& points,
                const Gains& start, const TuneCallbacks& callbacks, const ClosedLoopModel* model) {
  const auto t0 = std::chrono::steady_clock::now();
  spec.validate();
  if (points.empty()) throw Error("envelope", "the envelope has no points");
  if (spec.zeta_min && !(model != nullptr && model->damping)) {
    throw Error("zeta_min",
                "the closed-loop damping constraint needs the linearised closed loop "
                "(a ClosedLoopModel with damping)");
  }
  const bool staged = spec.objective != Objective::bound;
  if (staged && !(model != nullptr && model->sim_cost)) {
    throw Error("objective", std::string("objective '") + to_string(spec.objective) +
                                 "' needs the simulated cost (a ClosedLoopModel with sim_cost)");
  }
  TuneResult res;
  res.backend = spec.backend;

  // filter_bandwidth, λmin K_D ≤ fraction·ω_act, and time_delay_margin, τ(K_D) ≥ τ_min, are
  // bounds on K_D alone: they are searched as the upper end of the K_D range, so that an
  // infeasible search cannot trade them against (16) or the damping (those then show as the
  // constraint that cannot be met). They stay in the constraint list for the report; with K_D.min
  // above them the result is `infeasible` naming one.
  TuningSpec search = spec;
  double cap = spec.filter_bandwidth_fraction * spec.actuator_bandwidth_rad_s / spec.lambda_min;
  std::string cap_constraint = "filter_bandwidth";  // the K_D-only constraint that sets the cap
  if (spec.tau_min_s) {
    const double tau_cap = delay_margin_cap(*spec.tau_min_s, spec.actuator_bandwidth_rad_s);
    if (tau_cap < cap) {
      cap = tau_cap;
      cap_constraint = "time_delay_margin";
    }
  }
  search.K_D.max = std::max(spec.K_D.min, std::min(spec.K_D.max, cap));
  const std::vector<Variable> all = variables(search);
  std::vector<Variable> free;
  Gains base = start;
  for (const Variable& v : all) {
    double* x = v.field(base, v.index);
    *x = std::clamp(*x, v.range.min, v.range.max);
    if (!v.range.fixed()) free.push_back(v);
  }
  auto gains_of = [](const Gains& from, const std::vector<Variable>& vars,
                     const Eigen::VectorXd& y) {
    Gains g = from;
    for (std::size_t k = 0; k < vars.size(); ++k) {
      *vars[k].field(g, vars[k].index) = std::exp(y(static_cast<Eigen::Index>(k)));
    }
    return g;
  };
  auto problem_over = [&](const std::vector<Variable>& vars, Gains from) {
    OptimisationProblem p;
    const Eigen::Index n = static_cast<Eigen::Index>(vars.size());
    p.lower.resize(n);
    p.upper.resize(n);
    p.start.resize(n);
    for (Eigen::Index k = 0; k < n; ++k) {
      const Variable& v = vars[static_cast<std::size_t>(k)];
      p.lower(k) = std::log(v.range.min);
      p.upper(k) = std::log(v.range.max);
      p.start(k) = std::clamp(std::log(*v.field(from, v.index)), p.lower(k), p.upper(k));
    }
    p.constraint_names = res.constraint_names;
    return p;
  };

  H1Cache cache;
  const TuningFigures start_figures =
      figures(spec, points, base, spec.inner_tolerance, &cache, model, false);
  for (const ConstraintValue& c : start_figures.constraints) res.constraint_names.push_back(c.name);
  double best = kInf;
  // Logs one evaluation and returns the constraint vector with the backoff.
  auto record = [&](const TuningFigures& f, int stage, double objective_value) {
    ProblemValues v;
    v.constraints.resize(static_cast<Eigen::Index>(f.constraints.size()));
    EvaluationRecord rec;
    rec.index = static_cast<int>(res.history.size());
    rec.stage = stage;
    rec.gains = f.gains;
    rec.objective = f.objective;
    if (f.sim) rec.sim_objective = f.sim->value;
    if (f.damping) rec.damping = f.damping->damping;
    for (std::size_t i = 0; i < f.constraints.size(); ++i) {
      rec.constraints.push_back(f.constraints[i].normalised());
      v.constraints(static_cast<Eigen::Index>(i)) = f.constraints[i].normalised() + kBackoff;
    }
    if (v.max_constraint() <= 0.0) best = std::min(best, objective_value);
    res.history.push_back(std::move(rec));
    if (callbacks.progress) callbacks.progress(static_cast<int>(res.history.size()), best);
    return v;
  };

  // Stage 1: the bound (42), every constraint, the chosen back end.
  Gains tuned = base;
  OptimiserResult opt;
  if (!free.empty()) {
    OptimisationProblem p = problem_over(free, base);
    p.evaluate = [&](const Eigen::VectorXd& y) {
      const TuningFigures f = figures(spec, points, gains_of(base, free, y), spec.inner_tolerance,
                                      &cache, model, false);
      ProblemValues v = record(f, 1, f.objective);
      v.objective = search_objective(f, spec.condition_margin);
      return v;
    };
    OptimiserOptions oo;
    oo.max_evaluations = spec.max_evaluations;
    oo.seed = spec.seed;
    opt = minimise(spec.backend, p, oo);
    tuned = gains_of(base, free, opt.y);
    res.message = opt.message;
  } else {
    opt.status = OptimiserStatus::converged;
    res.message = "every variable is fixed: nothing to search";
  }

  // (Γ, Q) → (Γ/s, sQ) leaves the bound, every constraint and the adaptive law (Γ G P e) exactly
  // as they are (l1_tuning.hpp), so the search result is one point of a ridge. Report the point
  // of that ridge with Γ closest to the design's own Γ, within the ranges: a canonical answer,
  // the same for both back ends, and the smallest change of Γ.
  if (!spec.Gamma.fixed()) {
    double lo = tuned.Gamma / spec.Gamma.max, hi = tuned.Gamma / spec.Gamma.min;
    for (int i = 0; i < 3; ++i) {
      lo = std::max(lo, spec.q[i].min / tuned.q(i));
      hi = std::min(hi, spec.q[i].max / tuned.q(i));
    }
    if (lo <= hi) {
      const double scale = std::clamp(tuned.Gamma / base.Gamma, lo, hi);
      tuned.Gamma /= scale;
      tuned.q *= scale;
    }
  }

  // Re-certify at the final tolerance, without the cache.
  res.before = figures(spec, points, start, spec.final_tolerance, nullptr, model, staged);
  res.after = figures(spec, points, tuned, spec.final_tolerance, nullptr, model, false);
  OptimiserStatus final_status = opt.status;

  // Stage 2 (sim, mixed): local COBYLA from the bound-optimal point, every constraint kept, Γ
  // held (the ridge above: the simulation sees Γ·P only). Only from a feasible stage 1.
  if (staged && !free.empty() && res.after.max_normalised_violation() <= 0.0) {
    res.after = figures(spec, points, tuned, spec.final_tolerance, nullptr, model, true);
    res.bound_optimal = res.after;
    const double b_star = res.after.objective, J_star = res.after.sim->value;
    const double w = spec.mixed_weight;
    auto mixed_of = [&](double b, double J) { return w * b / b_star + (1.0 - w) * J / J_star; };
    std::vector<Variable> free2;
    const bool q_free = std::any_of(free.begin(), free.end(), [](const Variable& v) {
      return v.name.rfind("Q_diag", 0) == 0;
    });
    for (const Variable& v : free) {
      if (!(v.name == "Gamma" && q_free)) free2.push_back(v);
    }
    const Gains base2 = tuned;
    OptimisationProblem p2 = problem_over(free2, base2);
    p2.evaluate = [&](const Eigen::VectorXd& y) {
      const TuningFigures f = figures(spec, points, gains_of(base2, free2, y),
                                      spec.inner_tolerance, &cache, model, true);
      const double J = f.sim->value;
      const double value =
          spec.objective == Objective::sim
              ? J
              : mixed_of(std::exp(search_objective(f, spec.condition_margin)), J);
      ProblemValues v = record(f, 2, value);
      v.objective = std::log(std::max(value, 1e-300));  // J and the mixed value are > 0
      return v;
    };
    OptimiserOptions o2;
    o2.max_evaluations = spec.sim_max_evaluations;
    o2.global_fraction = 0.0;  // local only: every evaluation is a set of simulations
    o2.x_tolerance = 1e-3;
    o2.initial_step_fraction = 0.02;
    const int before2 = static_cast<int>(res.history.size());
    const OptimiserResult opt2 = minimise_nlopt(p2, o2);
    res.sim_evaluations = static_cast<int>(res.history.size()) - before2;
    tuned = gains_of(base2, free2, opt2.y);
    res.after = figures(spec, points, tuned, spec.final_tolerance, nullptr, model, true);
    res.message += "; " + std::string(to_string(spec.objective)) + " stage: " + opt2.message;
    final_status = opt2.status;
    if (spec.objective == Objective::mixed) {
      auto set_mixed = [&](TuningFigures& f) {
        if (f.sim) f.mixed = mixed_of(f.objective, f.sim->value);
      };
      set_mixed(res.before);
      set_mixed(res.after);
      set_mixed(*res.bound_optimal);
    }
    // The stage never returns a worse point than its start: the start passes through the
    // parameterisation (a change of about one ulp), so the two are compared and the better kept.
    auto stage_value = [&](const TuningFigures& f) {
      return spec.objective == Objective::sim ? f.sim->value : f.mixed.value_or(kInf);
    };
    if (!(res.after.max_normalised_violation() <= 0.0) ||
        stage_value(res.after) > stage_value(*res.bound_optimal)) {
      res.after = *res.bound_optimal;
      tuned = res.after.gains;
    }
  }
  res.evaluations = static_cast<int>(res.history.size());
  auto chosen = [&](const TuningFigures& f) {
    if (spec.objective == Objective::sim) return f.sim ? f.sim->value : kInf;
    if (spec.objective == Objective::mixed) return f.mixed ? *f.mixed : kInf;
    return f.objective;
  };
  res.objective_before = chosen(res.before);
  res.objective_after = chosen(res.after);

  auto worst_it = std::max_element(res.after.constraints.begin(), res.after.constraints.end(),
                                   [](const ConstraintValue& a, const ConstraintValue& b) {
                                     return a.normalised() < b.normalised();
                                   });
  if (spec.K_D.min > cap) {
    // Infeasible by the K_D range alone: name the K_D-only constraint that no K_D in the range
    // meets, not whichever other constraint the search happened to leave most violated.
    const auto capped = std::find_if(res.after.constraints.begin(), res.after.constraints.end(),
                                     [&](const ConstraintValue& c) { return c.name == cap_constraint; });
    if (capped != res.after.constraints.end() && capped->normalised() > 0.0) worst_it = capped;
  }
  if (worst_it->normalised() > 0.0) {
    res.status = TuneStatus::infeasible;
    res.infeasible_constraint = worst_it->name;
    res.infeasible_violation = worst_it->lower_limit ? worst_it->limit - worst_it->value
                                                     : worst_it->value - worst_it->limit;
    std::ostringstream os;
    os << "no point meets every constraint within the bounds; the least violated one found "
          "misses "
       << worst_it->name << ": " << worst_it->value << (worst_it->lower_limit ? " < " : " > ")
       << worst_it->limit << " (" << opt.message << ")";
    res.message = os.str();
  } else {
    res.status = final_status == OptimiserStatus::converged         ? TuneStatus::converged
                 : final_status == OptimiserStatus::max_evaluations ? TuneStatus::max_evaluations
                                                                    : TuneStatus::stopped;
  }
  // Say when the search had to start from an infeasible point, and which constraint it missed.
  const auto start_worst =
      std::max_element(res.before.constraints.begin(), res.before.constraints.end(),
                       [](const ConstraintValue& a, const ConstraintValue& b) {
                         return a.normalised() < b.normalised();
                       });
  if (start_worst != res.before.constraints.end() && start_worst->normalised() > 0.0) {
    std::ostringstream os;
    os << (res.message.empty() ? "" : "; ") << "the start point was already infeasible: it misses "
       << start_worst->name << ": " << start_worst->value
       << (start_worst->lower_limit ? " < " : " > ") << start_worst->limit;
    res.message += os.str();
  }
  for (const ConstraintValue& c : res.after.constraints) {
    if (c.normalised() > -kActive) res.active_constraints.push_back(c.name);
  }
  for (const Variable& v : free) {
    const double y = std::log(*v.field(tuned, v.index));
    const double max = v.name == "K_D" ? spec.K_D.max : v.range.max;  // not the folded cap
    if (y > std::log(max) - kActiveBound) res.active_constraints.push_back(v.name + " max");
    if (y < std::log(v.range.min) + kActiveBound) res.active_constraints.push_back(v.name + " min");
  }

  // The full analysis at the worst point, for the report and the consistency checks.
  analysis::L1DesignInputs in;
  const auto wp = std::find_if(points.begin(), points.end(), [&](const EnvelopePoint& p) {
    return p.name == res.after.worst_point;
  });
  in.A_m = (-tuned.omega_rad_s).asDiagonal();
  in.G = wp->G;
  in.K_D = tuned.K_D;
  in.lambda_min = spec.lambda_min;
  in.Gamma = tuned.Gamma;
  in.Q = tuned.q.asDiagonal();
  in.theta_b = spec.uncertainty.theta_b;
  in.sigma_b = spec.uncertainty.sigma_b;
  in.d_theta = spec.uncertainty.d_theta;
  in.d_sigma = spec.uncertainty.d_sigma;
  res.analysis_after = analysis::analyse_l1_design(in, spec.final_tolerance);
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace l1andi::tune
