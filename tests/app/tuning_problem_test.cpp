// app::tuning_problem: the airframe work of a tuning (envelope trims, uncertainty bounds) on the
// settings design::tuning_setup read, and its errors named by the design file and pointer.
#include "l1andi/app/tuning_problem.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "l1andi/design/json_input.hpp"

namespace l1andi::app {
namespace {

using nlohmann::json;

const std::string kCruisePath =
    (std::filesystem::path(L1ANDI_SOURCE_DIR) / "designs" / "rcam_cruise.json").string();

TEST(TuningProblem, GivenBoundsAreTakenAsTheyAreOverTheTrimmedEnvelope) {
  const design::Design d = design::read_design(
      kCruisePath, {{"/tuning/uncertainty", json::parse(R"({"method": "given", "theta_b": 0.1,
                      "sigma_b": 0.2, "d_theta": 0.01, "d_sigma": 0.02})")}});
  const TuningProblem p = tuning_problem(d);
  EXPECT_EQ(p.uncertainty_method, "given");
  EXPECT_FALSE(p.estimate.has_value());
  EXPECT_EQ(p.spec.uncertainty.theta_b, 0.1);
  EXPECT_EQ(p.spec.uncertainty.d_sigma, 0.02);
  // The nominal point and the 8 corners of the CG envelope, one G per point.
  EXPECT_EQ(p.envelope.size(), 9u);
  EXPECT_EQ(p.points.size(), p.envelope.size());
  EXPECT_EQ(p.envelope.front().name, "nominal");
  EXPECT_EQ(p.spec.actuator_bandwidth_rad_s, 60.0);  // the slowest surface of the paper set
  EXPECT_EQ(p.start.K_D, d.rate_controller.K_D);
}

TEST(TuningProblem, EstimatedBoundsComeFromTheEnvelope) {
  const TuningProblem p = tuning_problem(design::read_design(kCruisePath));
  EXPECT_EQ(p.uncertainty_method, "estimate");
  ASSERT_TRUE(p.estimate.has_value());
  EXPECT_EQ(p.spec.uncertainty.sigma_b, p.estimate->bounds.sigma_b);
  EXPECT_GT(p.spec.uncertainty.sigma_b, 0.0);
}

TEST(TuningProblem, AnEnvelopeTheAirframeCannotTrimIsAnInputErrorAtCgEnvelope) {
  const design::Design d =
      design::read_design(kCruisePath, {{"/cg/envelope/max_m", json::array({25.0, 5.0, 8.0})}});
  try {
    (void)tuning_problem(d);
    ADD_FAILURE() << "no InputError";
  } catch (const design::InputError& e) {
    EXPECT_EQ(e.file(), kCruisePath);
    EXPECT_EQ(e.pointer(), "/cg/envelope");
    EXPECT_EQ(e.message().rfind("trim at cg[+25.000,", 0), 0u) << e.message();
    EXPECT_NE(e.message().find("did not converge"), std::string::npos) << e.message();
  }
}

}  // namespace
}  // namespace l1andi::app
