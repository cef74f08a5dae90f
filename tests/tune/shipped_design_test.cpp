// The tuner on the shipped design designs/rcam_cruise.json: both back ends, the uncertainty
// estimate, and the round trip of the tuned design through the loader.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <random>

#include "l1andi/airframe/linearise.hpp"
#include "l1andi/app/tuning_problem.hpp"
#include "l1andi/design/design_file.hpp"
#include "l1andi/design/tuning.hpp"
#include "l1andi/report/json_results.hpp"
#include "support/temp_dir.hpp"

namespace l1andi::tune {
namespace {

const std::string kDesign = std::string(L1ANDI_SOURCE_DIR) + "/designs/rcam_cruise.json";

struct Shipped {
  design::Design d = design::read_design(kDesign);
  app::TuningProblem setup = app::tuning_problem(d);
};

const Shipped& shipped() {
  static const Shipped s;
  return s;
}

// The bound-only problem (the design's ζ_min dropped): both back ends from the paper gains.
// With the damping constraint Ipopt, a local method, stalls at a kink of the least damping from
// there (closed_loop_tuning_test.cpp, docs/cli.md).
TuneResult run(Backend b) {
  TuningSpec spec = shipped().setup.spec;
  spec.backend = b;
  spec.zeta_min.reset();
  return tune(spec, shipped().setup.points, shipped().setup.start);
}

// Tolerances: the bound is flat in K_D near its optimum (the condition is far from binding, so
// d ln(γ1/√Γ)/d ln K_D ≈ θ_b ‖H1‖ ≈ 0.4 %): Ipopt's interior point stops within 0.5 % of the
// filter-bandwidth limit, which moves the objective by a few 1e-6. Γ and the scale of Q are one
// knob (l1_tuning.hpp): compare Γ λmin(P) (the tuner then moves both to the design's Γ).
TEST(ShippedDesign, BothBackEndsAgreeAndImproveOnThePaperGains) {
  const TuneResult n = run(Backend::nlopt), i = run(Backend::ipopt);
  ASSERT_EQ(n.status, TuneStatus::converged) << n.message;
  ASSERT_EQ(i.status, TuneStatus::converged) << i.message;
  EXPECT_NEAR(n.after.objective / i.after.objective, 1.0, 1e-4);
  EXPECT_NEAR(n.after.gains.K_D / i.after.gains.K_D, 1.0, 5e-3);
  EXPECT_NEAR(
      n.after.gains.Gamma * n.after.lambda_min_P / (i.after.gains.Gamma * i.after.lambda_min_P),
      1.0, 1e-4);
  for (const TuneResult* r : {&n, &i}) {
    // Moved along the (Γ, Q) ridge to the design's Γ = 400 (inside the default range).
    EXPECT_NEAR(r->after.gains.Gamma / shipped().setup.start.Gamma, 1.0, 1e-12);
    EXPECT_LT(r->after.objective, r->before.objective);
    EXPECT_LE(r->after.max_normalised_violation(), 0.0);
    EXPECT_LE(r->after.condition_value_upper, 1.0 - shipped().setup.spec.condition_margin);
  }
}

TEST(ShippedDesign, EnvelopeHasTheNominalPointAndTheEightCornersAllTrimmed) {
  const auto& env = shipped().setup.envelope;
  ASSERT_EQ(env.size(), 9u);
  EXPECT_EQ(env[0].name, "nominal");
  for (const EnvelopeTrim& e : env) {
    EXPECT_LT(e.trim.residual_norm, 1e-9) << e.name;
    EXPECT_GT(std::abs(e.G1.determinant()), 0.0) << e.name;
  }
}

// With Δr = 0 the plant is the controller's model: δ ≡ 0 at the nominal point, exactly up to
// rounding (the two derivatives are the same computation).
TEST(UncertaintyEstimate, NominalCgAloneGivesZeroBounds) {
  const auto& s = shipped().setup;
  const auto model = design::make_airframe(shipped().d);
  airframe::MassProperties nominal = s.envelope[0].mass;
  nominal.cg_offset_m.setZero();
  const UncertaintyEstimate e = estimate_uncertainty(*model, nominal, {s.envelope[0]});
  EXPECT_LT(e.fit.sigma_b, 1e-12);
  EXPECT_LT(e.fit.theta_b, 1e-12);
  EXPECT_EQ(e.samples, 125);
}

// Off-grid check of the fit: δ at random rates inside [−r, r]³ at random envelope points stays
// below θ_b‖ω‖∞ + σ_b (the bounds carry the 25 % margin; δ is smooth in ω, so a 5³ grid plus the
// margin covers the box).
TEST(UncertaintyEstimate, BoundsCoverRandomRatesOffTheGrid) {
  const auto& s = shipped().setup;
  ASSERT_TRUE(s.estimate.has_value());
  const UncertaintyBounds& b = s.spec.uncertainty;
  const auto model = design::make_airframe(shipped().d);
  airframe::MassProperties nominal = s.envelope[0].mass;
  nominal.cg_offset_m.setZero();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(-0.5, 0.5);
  for (int k = 0; k < 200; ++k) {
    const EnvelopeTrim& e = s.envelope[static_cast<std::size_t>(k) % s.envelope.size()];
    airframe::StateVector x = e.trim.point.x;
    const Vec3 w(U(rng), U(rng), U(rng));
    x.segment<3>(3) = w;
    const Vec3 truth = airframe::plant_derivative(*model, e.mass, x, e.trim.point.u).segment<3>(3);
    const Vec3 nom = airframe::plant_derivative(*model, nominal, x, e.trim.point.u).segment<3>(3);
    const Mat3 G1 = airframe::nominal_rate_dynamics(*model, nominal, x, e.trim.point.u).G1;
    const double d = Vec3(G1.inverse() * (truth - nom)).lpNorm<Eigen::Infinity>();
    EXPECT_LE(d, b.theta_b * w.lpNorm<Eigen::Infinity>() + b.sigma_b) << e.name;
  }
}

class RoundTrip : public testing::TempDirTest {};

// The tuned design reloads through the schema and the typed reader, carries the tuned gains
// bit for bit, and its figures (the tuner's evaluation and the `l1andi bounds` analysis at the
// worst point) are the tuner's.
TEST_F(RoundTrip, TunedDesignReloadsWithTheTunersFigures) {
  const TuneResult r = run(Backend::ipopt);
  design::Provenance p;
  p.tool = "test";
  p.backend = "ipopt";
  p.objective = "bound";
  p.status = to_string(r.status);
  p.date_utc = "2000-01-01T00:00:00Z";
  p.input_design = kDesign;
  p.input_design_fnv1a64 = design::file_fnv1a64(kDesign);
  EXPECT_EQ(p.input_design_fnv1a64.size(), 16u);
  const std::string path =
      write("tuned.json",
            design::tuned_design_document(shipped().d, r.after.gains, false, p).dump(2) + "\n");
  const design::Design d = design::read_design(path);
  EXPECT_EQ(d.rate_controller.K_D, r.after.gains.K_D);
  EXPECT_EQ(d.rate_controller.Gamma, r.after.gains.Gamma);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(d.rate_controller.Q(k, k), r.after.gains.q(k));
  app::TuningProblem s2 = app::tuning_problem(d);
  s2.spec.zeta_min.reset();  // as run() tuned it
  Gains g;
  g.K_D = d.rate_controller.K_D;
  g.Gamma = d.rate_controller.Gamma;
  g.q = d.rate_controller.Q.diagonal();
  g.omega_rad_s = d.rate_controller.omega_rad_s;
  const TuningFigures f = evaluate_gains(s2.spec, s2.points, g, 1e-9);
  EXPECT_NEAR(f.objective / r.after.objective, 1.0, 1e-12);
  EXPECT_NEAR(f.condition_value_upper / r.after.condition_value_upper, 1.0, 1e-12);
  ASSERT_TRUE(r.analysis_after.mimo.bound42_x.has_value());
  EXPECT_NEAR(*r.analysis_after.mimo.bound42_x / f.objective, 1.0, 1e-12);
  EXPECT_NEAR(r.analysis_after.bound35 / f.bound35, 1.0, 1e-12);
  EXPECT_NEAR(r.analysis_after.condition_value_upper / f.condition_value_upper, 1.0, 1e-12);
}

}  // namespace
}  // namespace l1andi::tune
