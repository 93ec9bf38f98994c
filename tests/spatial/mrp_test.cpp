#include "torq/spatial/mrp.hpp"

#include <gtest/gtest.h>

#include <random>

namespace torq {
namespace {

Vector3<double> random_mrp(std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  return Vector3<double>(unit(rng), unit(rng), unit(rng)) * 0.55;
}

TEST(Mrp, RotationIsOrthonormalWithUnitDeterminant) {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 50; ++trial) {
    const Matrix3<double> R = rotation_from_mrp(random_mrp(rng));
    EXPECT_LT((R.transpose() * R - Matrix3<double>::Identity()).norm(), 1e-14);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
  }
}

TEST(Mrp, MatchesAxisAngleDefinition) {
  // psi = e tan(theta / 4) is a rotation by theta about e.
  const Vector3<double> axis = Vector3<double>(1, -2, 0.5).normalized();
  for (double theta : {0.1, 1.0, 2.5, 3.0}) {
    const Matrix3<double> expected = Eigen::AngleAxisd(theta, axis).toRotationMatrix();
    EXPECT_LT((rotation_from_mrp<double>(axis * std::tan(theta / 4)) - expected).norm(), 1e-14);
  }
}

TEST(Mrp, RoundTripsThroughRotationAndQuaternion) {
  std::mt19937 rng(2);
  for (int trial = 0; trial < 50; ++trial) {
    const Vector3<double> psi = random_mrp(rng);
    EXPECT_LT((mrp_from_rotation(rotation_from_mrp(psi)) - psi).norm(), 1e-13);
    EXPECT_LT((quaternion_from_mrp(psi).toRotationMatrix() - rotation_from_mrp(psi)).norm(), 1e-14);
  }
}

TEST(Mrp, RateMatrixMatchesFiniteDifferencesOfTheRotation) {
  // d/dt R(psi) = R [w]x for psi_dot = E(psi) w (w in the rotated frame).
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double h = 1e-6;
  for (int trial = 0; trial < 50; ++trial) {
    const Vector3<double> psi = random_mrp(rng);
    const Vector3<double> w(unit(rng), unit(rng), unit(rng));
    const Vector3<double> psi_dot = mrp_rate_matrix(psi) * w;
    const Matrix3<double> R_dot = (rotation_from_mrp<double>(psi + h * psi_dot) -
                                   rotation_from_mrp<double>(psi - h * psi_dot)) /
                                  (2 * h);
    EXPECT_LT((R_dot - rotation_from_mrp(psi) * skew(w)).norm(), 1e-8) << "trial " << trial;
  }
}

}  // namespace
}  // namespace torq
