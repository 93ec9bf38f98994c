// First derivatives of frame placement and of the floating-base map against central
// differences.
#include <gtest/gtest.h>

#include "support/finite_differences.hpp"
#include "support/robots.hpp"
#include "torq/algorithms/configuration.hpp"
#include "torq/algorithms/frame_derivatives.hpp"

namespace torq {
namespace {

class KinematicsDerivatives : public ::testing::TestWithParam<test::TestRobot> {};

TEST_P(KinematicsDerivatives, FramePositionAndOrientationErrorMatchCentralDifferences) {
  const Model<double>& model = GetParam().model;
  Data<double> data(model);
  std::mt19937 rng(91);
  Matrix6X<double> J6(6, model.nv);
  Matrix3X<double> analytic(3, model.nq);
  for (int trial = 0; trial < 3; ++trial) {
    const auto s = test::random_state(model, rng);
    for (int f = 0; f < static_cast<int>(model.frames.size()); f += 3) {
      // A reference orientation near the current one (an orientation target being approached).
      forward_kinematics(model, data, s.q);
      const Matrix3<double> reference =
          frame_placement(model, data, f).rotation * rotation_about_axis<double>(Vector3<double>(1, 2, 3).normalized(), 0.7);
      auto position = [&](const VectorX<double>& q) -> VectorX<double> {
        forward_kinematics(model, data, q);
        return frame_placement(model, data, f).translation;
      };
      auto orientation_error = [&](const VectorX<double>& q) -> VectorX<double> {
        forward_kinematics(model, data, q);
        return rotation_log_vector<double>(reference.transpose() * frame_placement(model, data, f).rotation);
      };
      const MatrixX<double> dp = test::central_differences(position, s.q);
      const MatrixX<double> de = test::central_differences(orientation_error, s.q);
      compute_joint_jacobians(model, data, s.q);
      frame_position_derivative(model, data, s.q, f, J6, analytic);
      EXPECT_TRUE(test::matches(analytic, dp, 1e-6)) << model.frames[f].name;
      const Vector3<double> e = frame_orientation_error_derivative(model, data, s.q, f, reference, J6, analytic);
      EXPECT_NEAR(e.norm(), 0.7, 1e-9);
      EXPECT_TRUE(test::matches(analytic, de, 1e-6)) << model.frames[f].name;
    }
  }
}

TEST_P(KinematicsDerivatives, ConfigurationRateMatchesCentralDifferences) {
  const Model<double>& model = GetParam().model;
  std::mt19937 rng(92);
  const auto s = test::random_state(model, rng);
  const MatrixX<double> dq = test::central_differences(
      [&](const VectorX<double>& q) -> VectorX<double> { return configuration_rate(model, q, s.v); }, s.q);
  const MatrixX<double> dv = test::central_differences(
      [&](const VectorX<double>& v) -> VectorX<double> { return configuration_rate(model, s.q, v); }, s.v);
  EXPECT_TRUE(test::matches(configuration_rate_derivative(model, s.q, s.v), dq, 1e-7));
  EXPECT_TRUE(test::matches(configuration_rate_matrix(model, s.q), dv, 1e-7));
}

INSTANTIATE_TEST_SUITE_P(Robots, KinematicsDerivatives, ::testing::ValuesIn(test::robots_under_test()),
                         [](const auto& info) { return info.param.name; });

TEST(RotationLog, IsExactNearTheIdentityAndInvertsExp) {
  for (double angle : {1e-9, 1e-5, 0.3, 2.0, 3.0}) {
    const Vector3<double> e = Vector3<double>(0.3, -0.5, 0.8).normalized() * angle;
    const Matrix3<double> R = rotation_about_axis<double>(e.normalized(), angle);
    EXPECT_LT((rotation_log_vector(R) - e).norm(), 1e-12 * (1 + angle)) << angle;
  }
}

}  // namespace
}  // namespace torq
