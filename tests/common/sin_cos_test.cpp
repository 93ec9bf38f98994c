// The batched sines and cosines against long double libm: within one unit in the last place
// over the range the vector path covers, near the multiples of pi/2 (where the results are
// tiny and the reduction's error would show), and libm's values beyond it.
#include "torq/common/sin_cos.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace torq {
namespace {

/// |value - reference| in units in the last place of the reference rounded to double.
double ulps(double value, long double reference) {
  const double magnitude = std::abs(static_cast<double>(reference));
  const double unit =
      std::nextafter(magnitude, std::numeric_limits<double>::infinity()) - magnitude;
  return static_cast<double>(std::abs(static_cast<long double>(value) - reference)) / unit;
}

struct Accuracy {
  double sin_ulps = 0, cos_ulps = 0;
};

Accuracy accuracy(const std::vector<double>& angles) {
  std::vector<double> s(angles.size()), c(angles.size());
  sin_cos(angles.data(), static_cast<int>(angles.size()), s.data(), c.data());
  Accuracy worst;
  for (std::size_t i = 0; i < angles.size(); ++i) {
    worst.sin_ulps = std::max(worst.sin_ulps, ulps(s[i], sinl(angles[i])));
    worst.cos_ulps = std::max(worst.cos_ulps, ulps(c[i], cosl(angles[i])));
  }
  return worst;
}

TEST(SinCos, FaithfullyRoundedOverTheVectorRange) {
  std::mt19937_64 generator(7);
  for (double range : {1.0, 10.0, 100.0, kLargestVectorAngle}) {
    std::uniform_real_distribution<double> uniform(-range, range);
    // An odd count: whole blocks and a partial one.
    std::vector<double> angles(200003);
    for (double& angle : angles) angle = uniform(generator);
    const Accuracy worst = accuracy(angles);
    EXPECT_LT(worst.sin_ulps, 1.0) << "angles in +-" << range;
    EXPECT_LT(worst.cos_ulps, 1.0) << "angles in +-" << range;
  }
}

TEST(SinCos, FaithfullyRoundedNearMultiplesOfHalfPi) {
  // k pi/2 rounded to double and its neighbours: sin or cos there is of the size of the
  // rounding (1e-16 to 1e-12), which a reduction that dropped the low part of k pi/2 got
  // wrong by hundreds of its ulps.
  std::vector<double> angles;
  for (int k = -4000; k <= 4000; ++k) {
    double angle = k * (M_PI / 2);
    for (int step = 0; step < 3; ++step) angle = std::nextafter(angle, -1e300);
    for (int step = 0; step < 7; ++step) {
      angles.push_back(angle);
      angle = std::nextafter(angle, 1e300);
    }
  }
  const Accuracy worst = accuracy(angles);
  EXPECT_LT(worst.sin_ulps, 1.0);
  EXPECT_LT(worst.cos_ulps, 1.0);
}

TEST(SinCos, SpecialAndLargeAnglesTakeLibmsValues) {
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<double> angles{0.0,   -0.0,  1e-300, -1e-300, 2 * kLargestVectorAngle,
                                   -1e12, 1e300, inf,    -inf,    std::nan(""),
                                   0.5};
  std::vector<double> s(angles.size()), c(angles.size());
  sin_cos(angles.data(), static_cast<int>(angles.size()), s.data(), c.data());
  for (std::size_t i = 0; i < angles.size(); ++i) {
    const double expected_sin = std::sin(angles[i]), expected_cos = std::cos(angles[i]);
    if (std::isnan(expected_sin)) {
      EXPECT_TRUE(std::isnan(s[i]) && std::isnan(c[i])) << "angle " << angles[i];
      continue;
    }
    // Exactly libm's where libm is used; within an ulp elsewhere (0.5).
    EXPECT_NEAR(s[i], expected_sin, 2e-16) << "angle " << angles[i];
    EXPECT_NEAR(c[i], expected_cos, 2e-16) << "angle " << angles[i];
    EXPECT_EQ(std::signbit(s[i]), std::signbit(expected_sin)) << "angle " << angles[i];
  }
  EXPECT_EQ(s[4], std::sin(angles[4]));
  EXPECT_EQ(c[6], std::cos(angles[6]));
}

}  // namespace
}  // namespace torq
