// The sensor noise's ziggurat normals (campaign/random.hpp): the layer table against the
// published constants and its own defining equations, and the draws against N(0, 1) (moments,
// tails through both rare paths, the Kolmogorov–Smirnov distance, independence of the four
// lanes), plus the counter contract.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <vector>

#include "l1andi/campaign/random.hpp"

namespace l1andi::campaign {
namespace {

double f(double x) { return std::exp(-0.5 * x * x); }

// Marsaglia & Tsang (2000), for 256 layers: r = 3.6541528853610088 and v = 0.00492867323399.
// r to 1e-13; v is printed to 12 significant digits (our bisection gives 0.0049286732339746),
// so it is held to 5 units of its last printed digit.
TEST(Ziggurat, TableHasThePublishedBaseEdgeAndLayerArea) {
  const detail::ZigguratTable& t = detail::ziggurat_table();
  EXPECT_NEAR(t.r, 3.6541528853610088, 1e-13);
  EXPECT_NEAR(t.v, 0.00492867323399, 5e-14);
}

// Every layer i ≥ 1 is the rectangle [0, x[i]] × [f(x[i]), f(x[i+1])] of area v, the base strip
// has area v too (x[0] f(r) = r f(r) + tail), the edges fall strictly to x[256] = 0 and f(x[k])
// is the stored height. The tolerance: the recursion accumulates a few ulp per layer over 255
// layers, and the bisection leaves the top within an ulp of 1.
TEST(Ziggurat, EveryLayerHasTheSameAreaAndTheTopReachesTheMode) {
  const detail::ZigguratTable& t = detail::ziggurat_table();
  EXPECT_NEAR(t.x[0] * t.fx[1] / t.v, 1.0, 1e-14);
  for (int i = 1; i < 256; ++i) {
    EXPECT_GT(t.x[i], t.x[i + 1]) << i;
    EXPECT_NEAR(t.x[i] * (t.fx[i + 1] - t.fx[i]) / t.v, 1.0, 1e-9) << i;
    EXPECT_NEAR(t.fx[i], f(t.x[i]), 1e-15) << i;
  }
  EXPECT_EQ(t.x[256], 0.0);
  EXPECT_NEAR(t.fx[255] + t.v / t.x[255], 1.0, 1e-12);
}

class ZigguratDraws : public ::testing::Test {
 protected:
  static constexpr int kBlocks = 250000;  // 10⁶ normals
  static void SetUpTestSuite() {
    lanes_.assign(4, {});
    for (int i = 0; i < kBlocks; ++i) {
      const auto z = normal_quad_at(20261212, 17, 2, static_cast<std::uint32_t>(i));
      for (int j = 0; j < 4; ++j)
        lanes_[static_cast<std::size_t>(j)].push_back(z[static_cast<std::size_t>(j)]);
    }
    for (const auto& l : lanes_) all_.insert(all_.end(), l.begin(), l.end());
  }
  static std::vector<std::vector<double>> lanes_;
  static std::vector<double> all_;
};
std::vector<std::vector<double>> ZigguratDraws::lanes_;
std::vector<double> ZigguratDraws::all_;

double moment(const std::vector<double>& v, int k) {
  double s = 0.0;
  for (double x : v) s += std::pow(x, k);
  return s / static_cast<double>(v.size());
}

// Sample moments of N(0, 1) over n draws have the standard errors √(Var z^k / n):
// Var z = 1, Var z² = 2, Var z³ = 15, Var z⁴ = 96; each within 4.5 of them.
TEST_F(ZigguratDraws, MomentsAreThoseOfTheStandardNormal) {
  const double n = static_cast<double>(all_.size());
  EXPECT_NEAR(moment(all_, 1), 0.0, 4.5 * std::sqrt(1.0 / n));
  EXPECT_NEAR(moment(all_, 2), 1.0, 4.5 * std::sqrt(2.0 / n));
  EXPECT_NEAR(moment(all_, 3), 0.0, 4.5 * std::sqrt(15.0 / n));
  EXPECT_NEAR(moment(all_, 4), 3.0, 4.5 * std::sqrt(96.0 / n));
}

// Tail masses P(|z| > a) = erfc(a/√2) within 4.5 binomial standard errors, at a = 1, 2, 3, at
// the base edge r (the values beyond r come only from the tail algorithm) and at 4.5; the wedges
// are exercised by every a inside (0, r).
TEST_F(ZigguratDraws, TailMassesIncludingBeyondTheBaseEdge) {
  const double n = static_cast<double>(all_.size());
  const double r = detail::ziggurat_table().r;
  for (double a : {1.0, 2.0, 3.0, r, 4.5}) {
    const double p = std::erfc(a / std::sqrt(2.0));
    const double got =
        std::count_if(all_.begin(), all_.end(), [a](double x) { return std::abs(x) > a; }) / n;
    EXPECT_NEAR(got, p, 4.5 * std::sqrt(p * (1.0 - p) / n) + 1.0 / n) << "a = " << a;
  }
}

// The values beyond r (the tail algorithm's) have the truncated normal's mean excess: with
// λ = φ(r)/Q(r), E[|z| − r | |z| > r] = λ − r and Var = 1 + rλ − λ² (about 260 values; within
// 4.5 standard errors).
TEST_F(ZigguratDraws, ValuesBeyondTheBaseEdgeHaveTheTruncatedNormalsMean) {
  const double r = detail::ziggurat_table().r;
  const double Q = 0.5 * std::erfc(r / std::sqrt(2.0));
  const double lambda = f(r) / std::sqrt(2.0 * std::numbers::pi) / Q;
  double sum = 0.0;
  int n = 0;
  for (double x : all_) {
    if (std::abs(x) > r) {
      sum += std::abs(x) - r;
      ++n;
    }
  }
  ASSERT_GT(n, 150);
  const double sd = std::sqrt(1.0 + r * lambda - lambda * lambda);
  EXPECT_NEAR(sum / n, lambda - r, 4.5 * sd / std::sqrt(n));
}

// Kolmogorov–Smirnov: D_n = sup |F_n − Φ| below 1.95/√n, the 0.1 % critical value.
TEST_F(ZigguratDraws, KolmogorovSmirnovDistanceIsBelowTheCriticalValue) {
  std::vector<double> v = all_;
  std::sort(v.begin(), v.end());
  const double n = static_cast<double>(v.size());
  double d = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const double phi = 0.5 * std::erfc(-v[i] / std::sqrt(2.0));
    d = std::max({d, std::abs(static_cast<double>(i + 1) / n - phi),
                  std::abs(phi - static_cast<double>(i) / n)});
  }
  EXPECT_LT(d, 1.95 / std::sqrt(n));
}

// The four lanes of one counter are independent: each pair's sample correlation within 4.5/√N
// of 0 (its standard error for independent normals is 1/√N).
TEST_F(ZigguratDraws, TheFourLanesAreUncorrelated) {
  const double n = static_cast<double>(kBlocks);
  for (int a = 0; a < 4; ++a) {
    for (int b = a + 1; b < 4; ++b) {
      const auto& x = lanes_[static_cast<std::size_t>(a)];
      const auto& y = lanes_[static_cast<std::size_t>(b)];
      double sxy = 0.0;
      for (int i = 0; i < kBlocks; ++i)
        sxy += x[static_cast<std::size_t>(i)] * y[static_cast<std::size_t>(i)];
      EXPECT_NEAR(sxy / n, 0.0, 4.5 / std::sqrt(n)) << a << ", " << b;
    }
  }
}

TEST(Ziggurat, DrawsArePureFunctionsOfTheCounter) {
  const auto a = normal_quad_at(5, 6, 2, 7);
  EXPECT_EQ(a, normal_quad_at(5, 6, 2, 7));
  EXPECT_NE(a, normal_quad_at(5, 6, 2, 8));
  EXPECT_NE(a, normal_quad_at(5, 6, 1, 7));
  EXPECT_NE(a, normal_quad_at(5, 7, 2, 7));
  EXPECT_NE(a, normal_quad_at(6, 6, 2, 7));
  EXPECT_THROW(normal_quad_at(5, 6, 1u << 16, 7), std::invalid_argument);
}

}  // namespace
}  // namespace l1andi::campaign
