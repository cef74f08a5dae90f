// The tuner's closed-loop parts on the shipped design designs/rcam_cruise.json: the least-damping
// constraint ζ ≥ ζ_min of the loop linearised at the nominal trim, the time-delay margin, and the
// simulated objective J = ∫‖ω − ω_cmd‖² dt; each checked against an independent computation
// (sim::closed_loop_modes and app::run_scenario called directly, the tuned design reloaded).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

#include "l1andi/app/scenario_run.hpp"
#include "l1andi/app/tuning_closed_loop.hpp"
#include "l1andi/app/tuning_problem.hpp"
#include "l1andi/design/design_file.hpp"
#include "l1andi/design/tuning.hpp"
#include "support/temp_dir.hpp"

namespace l1andi::tune {
namespace {

const std::string kDesign = std::string(L1ANDI_SOURCE_DIR) + "/designs/rcam_cruise.json";
constexpr const char* kDamping = "closed_loop_damping@nominal";

struct Shipped {
  design::Design d = design::read_design(kDesign);
  app::TuningProblem setup = app::tuning_problem(d);
  ClosedLoopModel model = app::tuning_closed_loop(d, setup.spec);
  app::PreparedDesign prepared = app::prepare(d);
};

const Shipped& shipped() {
  static const Shipped s;
  return s;
}

// The damping check's configuration, written out here rather than taken from damping_config().
sim::SimConfig damping_config_by_hand(const design::Design& d) {
  sim::SimConfig c;  // defaults: rate loop, sampled, throttle hold, limited actuators
  c.controller_dt_s = d.controller_sample_time_s;
  c.plant_dt_s = d.controller_sample_time_s;
  return c;
}

const ConstraintValue& constraint(const TuningFigures& f, const std::string& name) {
  for (const ConstraintValue& c : f.constraints) {
    if (c.name == name) return c;
  }
  throw std::runtime_error("no constraint " + name);
}

// The nlopt tune of objective (i) under the design's ζ_min, shared by the tests below.
const TuneResult& tuned_bound() {
  static const TuneResult r =
      tune(shipped().setup.spec, shipped().setup.points, shipped().setup.start, {},
           &shipped().model);
  return r;
}

class ClosedLoopTuning : public testing::TempDirTest {
 protected:
  // The design with other gains, built through the document and the loader (not with_gains()).
  design::Design reloaded_with(const Gains& g) const {
    design::Provenance p;
    p.tool = "test";
    p.input_design = kDesign;
    p.input_design_fnv1a64 = design::file_fnv1a64(kDesign);
    const std::string path = write(
        "tuned.json", design::tuned_design_document(shipped().d, g, false, p).dump(2) + "\n");
    return design::read_design(path);
  }
};

sim::ClosedLoopModes modes_of(const design::Design& d) {
  return sim::closed_loop_modes(
      app::closed_loop_setup(d, app::prepare(d), control::ControllerKind::l1andi),
      damping_config_by_hand(d));
}

// Equivalent computations, identical inputs: equal to rounding (the hook edits the setup's gains
// instead of building it from a design copy; nothing else differs).
TEST_F(ClosedLoopTuning, DampingOfThePaperGainsIsThatOfClosedLoopModes) {
  const Shipped& s = shipped();
  ASSERT_TRUE(s.setup.spec.zeta_min.has_value());
  const TuningFigures f = evaluate_gains(s.setup.spec, s.setup.points, s.setup.start, 1e-9, &s.model);
  const sim::ClosedLoopModes m = modes_of(s.d);
  ASSERT_TRUE(f.damping.has_value());
  EXPECT_NEAR(constraint(f, kDamping).value, m.min_damping, 1e-12);
  EXPECT_NEAR(f.damping->frequency_rad_s, m.min_damping_frequency_rad_s, 1e-9);
  EXPECT_EQ(f.damping->stable, m.stable);
  EXPECT_EQ(constraint(f, kDamping).limit, *s.setup.spec.zeta_min);
  EXPECT_TRUE(constraint(f, kDamping).lower_limit);
  // The paper gains' least damped mode is below the design's ζ_min (what the constraint is for).
  EXPECT_GT(constraint(f, kDamping).normalised(), 0.0);

  // Other gains through the loader: the same equivalence away from the design's own gains.
  Gains g = s.setup.start;
  g.K_D = 7.0;
  g.Gamma = 150.0;
  g.q = Eigen::Vector3d(3.0, 2.0, 6.0);
  const sim::ClosedLoopModes m2 = modes_of(reloaded_with(g));
  EXPECT_NEAR(s.model.damping(g).damping, m2.min_damping, 1e-12);
}

TEST_F(ClosedLoopTuning, TunedDesignMeetsZetaMinWhenRecheckedIndependently) {
  const TuneResult& r = tuned_bound();
  const double zeta_min = *shipped().setup.spec.zeta_min;
  ASSERT_EQ(r.status, TuneStatus::converged) << r.message;
  EXPECT_LE(r.after.max_normalised_violation(), 0.0);
  EXPECT_LT(r.after.objective, r.before.objective);
  const sim::ClosedLoopModes m = modes_of(reloaded_with(r.after.gains));
  EXPECT_TRUE(m.stable);
  // No tolerance: the search meets every constraint with a 1e-6 normalised backoff, and the
  // (Γ, Q) ridge move afterwards changes Γ·P by rounding only.
  EXPECT_GE(m.min_damping, zeta_min);
  EXPECT_NEAR(m.min_damping, r.after.damping->damping, 1e-12);
  // The bound optimum sits on the damping constraint (it trades Γ·P against ζ).
  EXPECT_NE(std::find(r.active_constraints.begin(), r.active_constraints.end(), kDamping),
            r.active_constraints.end());
}

// With Γ·P free every mode can be damped (a small Γ·P leaves the NDI loop's real modes: the
// tuner meets even ζ ≥ 0.99). With Γ and Q fixed at the paper's, only K_D is left, and a scan
// of K_D over its range (done here, independently of the search) shows ζ < 0.1 everywhere.
TEST_F(ClosedLoopTuning, UnreachableZetaMinIsInfeasibleNamingTheDamping) {
  TuningSpec spec = shipped().setup.spec;
  spec.zeta_min = 0.1;
  spec.Gamma = {400.0, 400.0};
  spec.q = {Range{2.0, 2.0}, Range{5.0, 5.0}, Range{10.0, 10.0}};
  spec.K_D = {1.0, 150.0};
  spec.max_evaluations = 200;
  double best_zeta = -1.0;
  for (int k = 0; k <= 40; ++k) {
    Gains g = shipped().setup.start;
    g.K_D = std::pow(150.0, k / 40.0);
    best_zeta = std::max(best_zeta, shipped().model.damping(g).damping);
  }
  ASSERT_LT(best_zeta, 0.1);
  const TuneResult r =
      tune(spec, shipped().setup.points, shipped().setup.start, {}, &shipped().model);
  EXPECT_EQ(r.status, TuneStatus::infeasible);
  EXPECT_EQ(r.infeasible_constraint, kDamping);
  // value − limit in the constraint's own unit: here ζ_min − ζ > 0 ...
  EXPECT_NEAR(r.infeasible_violation, 0.1 - r.after.damping->damping, 1e-15);
  EXPECT_GT(r.infeasible_violation, 0.0);
  // ... the least violation found is at least as good as the scan's (the search maximises ζ
  // when no point is feasible), and the returned ζ is that of the loop itself.
  EXPECT_GE(r.after.damping->damping, best_zeta - 1e-3);
  EXPECT_NEAR(r.after.damping->damping, shipped().model.damping(r.after.gains).damping, 1e-15);
}

// Ipopt is local and the least damping is a minimum over modes (kinks where the least damped mode
// changes): from the paper gains it stalls at such a kink (docs/cli.md). From the nlopt optimum it
// must agree with it.
TEST_F(ClosedLoopTuning, IpoptFromTheNloptOptimumAgrees) {
  TuningSpec spec = shipped().setup.spec;
  spec.backend = Backend::ipopt;
  const TuneResult& n = tuned_bound();
  const TuneResult i = tune(spec, shipped().setup.points, n.after.gains, {}, &shipped().model);
  EXPECT_LE(i.after.max_normalised_violation(), 0.0);
  EXPECT_NEAR(i.after.objective / n.after.objective, 1.0, 1e-6);
  EXPECT_NEAR(i.after.gains.K_D / n.after.gains.K_D, 1.0, 1e-3);
}

// τ of L(s) = a/s · ω_a/(s + ω_a) found independently: the crossover by bisection on |L(jω)| = 1,
// the phase margin π + arg L(jω_c).
TEST(TimeDelayMargin, MatchesTheFrequencyResponseAndNotesFormula) {
  for (double a : {2.0, 20.0, 150.0}) {
    const double wa = 60.0;
    auto L = [&](double w) {
      const std::complex<double> s(0.0, w);
      return a / s * wa / (s + wa);
    };
    double lo = 1e-6, hi = 1e6;
    for (int k = 0; k < 200; ++k) {
      const double mid = std::sqrt(lo * hi);
      (std::abs(L(mid)) > 1.0 ? lo : hi) = mid;
    }
    const double wc = std::sqrt(lo * hi);
    const double tau = (std::numbers::pi + std::arg(L(wc))) / wc;
    EXPECT_NEAR(time_delay_margin_s(a, wa) / tau, 1.0, 1e-10) << a;
  }
  // docs/method.md §2: π/(2λK_D) = 78.5 ms for K_D = 20, λ = 1, without the actuator.
  EXPECT_NEAR(time_delay_margin_s(20.0, std::numeric_limits<double>::infinity()),
              std::numbers::pi / 40.0, 1e-15);
  EXPECT_NEAR(time_delay_margin_s(20.0, 1e9), std::numbers::pi / 40.0, 1e-8);
}

TEST(TimeDelayMargin, ConstraintCapsK_DAndAnUnreachableOneIsInfeasible) {
  TuningSpec spec = shipped().setup.spec;
  spec.zeta_min.reset();
  spec.tau_min_s = 0.25;
  spec.max_evaluations = 400;
  const TuneResult r = tune(spec, shipped().setup.points, shipped().setup.start);
  EXPECT_LE(r.after.max_normalised_violation(), 0.0);
  EXPECT_GE(time_delay_margin_s(r.after.gains.K_D, spec.actuator_bandwidth_rad_s), 0.25);
  EXPECT_NEAR(constraint(r.after, "time_delay_margin").value,
              time_delay_margin_s(r.after.gains.K_D, spec.actuator_bandwidth_rad_s), 0.0);

  spec.K_D = {50.0, 500.0};  // τ(50) = 26 ms < 0.25 s
  const TuneResult bad = tune(spec, shipped().setup.points, shipped().setup.start);
  EXPECT_EQ(bad.status, TuneStatus::infeasible);
  EXPECT_EQ(bad.infeasible_constraint, "time_delay_margin");
}

// J of the paper gains = an integration written here of the log of app::run_scenario flying the
// design's own scenario (with its reference system, which the tuner turns off: it must not act
// on the flown aircraft, so the logs agree to rounding).
TEST(SimObjective, PaperGainsEqualAnIndependentIntegrationOfTheLoggedError) {
  const Shipped& s = shipped();
  ASSERT_EQ(s.setup.spec.sim_scenarios.size(), 1u);
  const design::ScenarioSpec& spec = design::find_scenario(s.d, s.setup.spec.sim_scenarios[0]);
  const app::ScenarioRun run =
      app::run_scenario(s.d, s.prepared, spec, control::ControllerKind::l1andi);
  ASSERT_EQ(run.result.status, sim::RunStatus::ok);
  const auto& log = run.result.log;
  double J = 0.0;
  for (std::size_t k = 0; k + 1 < log.size(); ++k) {
    double e0 = 0.0, e1 = 0.0;
    for (int i = 0; i < 3; ++i) {
      e0 += std::pow(log[k].x(3 + i) - log[k].omega_cmd_rad_s(i), 2);
      e1 += std::pow(log[k + 1].x(3 + i) - log[k + 1].omega_cmd_rad_s(i), 2);
    }
    J += 0.5 * (e0 + e1) * (log[k + 1].t_s - log[k].t_s);
  }
  ASSERT_GT(J, 0.0);
  const SimCost c = s.model.sim_cost(s.setup.start);
  ASSERT_EQ(c.per_scenario.size(), 1u);
  EXPECT_EQ(c.status[0], "ok");
  EXPECT_NEAR(c.value / J, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(c.value, c.per_scenario[0]);
}

// The gains of the earlier bound-only tune (K_D at the filter limit 150, Γ·P at the Euler limit:
// the bound-only row in docs/cli.md) make the nominal closed loop unstable; (a) then saturates, and
// J is the integral of that run (app::run_scenario called here) plus K × the time on a limit.
// Divergence: the formula on a synthetic log (no gains found make the RCAM diverge within the
// gain ranges: the projection bounds the estimates, so even Γ = 1e5 only chatters).
TEST(SimObjective, SaturatedAndDivergedRunsAreFinitePenalties) {
  const Shipped& s = shipped();
  Gains g = s.setup.start;
  g.K_D = 150.0;
  g.Gamma = 400.0;
  g.q = Eigen::Vector3d(13.36, 11.60, 11.22);
  // An unstable loop (linearised) that the surface limits keep inside the envelope: the run
  // ends in a sustained oscillation on a limit, `unstable`, penalised as a whole run on a limit.
  EXPECT_FALSE(s.model.damping(g).stable);
  const SimCost c = s.model.sim_cost(g);
  ASSERT_EQ(c.status.size(), 1u);
  EXPECT_EQ(c.status[0], "unstable");
  design::ScenarioSpec spec = design::find_scenario(s.d, s.setup.spec.sim_scenarios[0]);
  const app::ScenarioRun run =
      app::run_scenario(app::with_gains(s.d, g), s.prepared, spec, control::ControllerKind::l1andi);
  ASSERT_EQ(run.result.status, sim::RunStatus::unstable) << run.result.reason;
  EXPECT_GT(run.result.saturation_time_s, spec.config.saturation_limit_s);
  EXPECT_NEAR(c.value / (app::rate_error_integral(run.result) +
                         app::kSimPenaltyRate * spec.config.duration_s),
              1.0, 1e-12);
  EXPECT_GT(c.value, app::kSimPenaltyRate * spec.config.saturation_limit_s);

  sim::SimResult r;  // e = (1, 0, 0) rad/s for 2 s, then diverged, in a 20-s scenario
  r.status = sim::RunStatus::diverged;
  r.end_time_s = 2.0;
  for (double t : {0.0, 1.0, 2.0}) {
    sim::LogSample ls;
    ls.t_s = t;
    ls.x(airframe::state_index::p) = 1.0;
    r.log.push_back(ls);
  }
  EXPECT_DOUBLE_EQ(app::rate_error_integral(r), 2.0);
  EXPECT_DOUBLE_EQ(app::penalised_rate_error(r, 20.0), 2.0 + 300.0 * (40.0 - 2.0));
  r.status = sim::RunStatus::saturated;
  r.saturation_time_s = 1.5;
  EXPECT_DOUBLE_EQ(app::penalised_rate_error(r, 20.0), 2.0 + 300.0 * 1.5);
  r.status = sim::RunStatus::unstable;
  EXPECT_DOUBLE_EQ(app::penalised_rate_error(r, 20.0), 2.0 + 300.0 * 20.0);
  r.status = sim::RunStatus::saturated;
  r.log[1].x(airframe::state_index::p) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_DOUBLE_EQ(app::penalised_rate_error(r, 20.0), 2.0 * 300.0 * 20.0);
}

// The sim stage starts at the bound-optimal point and keeps the best feasible point it sees, so
// J never gets worse than there; re-flying the result gives its J.
TEST(SimObjective, TuneWithTheSimObjectiveImprovesOrKeepsJ) {
  const Shipped& s = shipped();
  TuningSpec spec = s.setup.spec;
  spec.objective = Objective::sim;
  spec.max_evaluations = 600;
  spec.sim_max_evaluations = 20;
  const TuneResult r = tune(spec, s.setup.points, s.setup.start, {}, &s.model);
  ASSERT_NE(r.status, TuneStatus::infeasible) << r.message;
  ASSERT_TRUE(r.bound_optimal.has_value());
  EXPECT_LE(r.after.max_normalised_violation(), 0.0);
  EXPECT_LE(r.objective_after, r.bound_optimal->sim->value);
  EXPECT_EQ(r.objective_after, r.after.sim->value);
  EXPECT_NEAR(s.model.sim_cost(r.after.gains).value / r.objective_after, 1.0, 1e-12);
  EXPECT_NEAR(r.objective_before / s.model.sim_cost(s.setup.start).value, 1.0, 1e-12);
  EXPECT_EQ(r.after.gains.Gamma, r.bound_optimal->gains.Gamma);  // held on the (Γ, Q) ridge
  EXPECT_LE(r.sim_evaluations, spec.sim_max_evaluations);
  EXPECT_GT(r.sim_evaluations, 0);
}

}  // namespace
}  // namespace l1andi::tune
