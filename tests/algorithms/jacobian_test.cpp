// Frame Jacobians against finite differences of forward kinematics along qdot = G(q) v.
#include "torq/algorithms/jacobian.hpp"

#include <gtest/gtest.h>

#include "support/robots.hpp"
#include "torq/algorithms/configuration.hpp"

namespace torq {
namespace {

class FrameJacobian : public ::testing::TestWithParam<test::TestRobot> {};

struct FrameVelocity {
  Vector3<double> linear, angular;  // world axes
};

// Velocity of a frame by central differences of its placement along the motion q(t) with
// qdot = G(q) v.
FrameVelocity finite_difference_velocity(const Model<double>& model, int frame,
                                         const VectorX<double>& q, const VectorX<double>& v) {
  const double h = 1e-6;
  Data<double> data(model);
  const VectorX<double> qdot = configuration_rate(model, q, v);
  forward_kinematics(model, data, VectorX<double>(q + h * qdot));
  const SE3<double> plus = frame_placement(model, data, frame);
  forward_kinematics(model, data, VectorX<double>(q - h * qdot));
  const SE3<double> minus = frame_placement(model, data, frame);
  forward_kinematics(model, data, q);
  const SE3<double> at = frame_placement(model, data, frame);
  const Matrix3<double> R_dot = (plus.rotation - minus.rotation) / (2 * h);
  const Matrix3<double> W = R_dot * at.rotation.transpose();  // [w]x in world axes
  return {(plus.translation - minus.translation) / (2 * h),
          Vector3<double>(W(2, 1), W(0, 2), W(1, 0))};
}

TEST_P(FrameJacobian, MatchesFiniteDifferencesOfKinematicsForEveryFrame) {
  const Model<double>& model = GetParam().model;
  Data<double> data(model);
  std::mt19937 rng(21);
  Matrix6X<double> J_world(6, model.nv), J_local(6, model.nv);
  for (int trial = 0; trial < 3; ++trial) {
    const auto s = test::random_state(model, rng);
    compute_joint_jacobians(model, data, s.q);
    for (int f = 0; f < static_cast<int>(model.frames.size()); ++f) {
      frame_jacobian(model, data, f, ReferenceFrame::LocalWorldAligned, J_world);
      frame_jacobian(model, data, f, ReferenceFrame::Local, J_local);
      const FrameVelocity expected = finite_difference_velocity(model, f, s.q, s.v);
      const Vector6<double> world = J_world * s.v, local = J_local * s.v;
      const std::string where = model.frames[f].name + ", trial " + std::to_string(trial);
      EXPECT_LT((world.head<3>() - expected.linear).norm(), 1e-7 * (1 + expected.linear.norm()))
          << where;
      EXPECT_LT((world.tail<3>() - expected.angular).norm(), 1e-7 * (1 + expected.angular.norm()))
          << where;
      const Matrix3<double> R = frame_placement(model, data, f).rotation;
      EXPECT_LT((R * local.head<3>() - world.head<3>()).norm(), 1e-12 * (1 + world.norm()))
          << where;
      EXPECT_LT((R * local.tail<3>() - world.tail<3>()).norm(), 1e-12 * (1 + world.norm()))
          << where;
    }
  }
}

// The supporting-path version fills the same columns and placements for each body's path.
TEST_P(FrameJacobian, SupportingJointJacobiansMatchTheWholeTree) {
  const Model<double>& model = GetParam().model;
  Data<double> full(model), path(model);
  std::mt19937 rng(22);
  const VectorX<double> q = random_configuration(model, rng);
  compute_joint_jacobians(model, full, q);
  Matrix6X<double> J_full(6, model.nv), J_path(6, model.nv);
  for (int f = 0; f < static_cast<int>(model.frames.size()); ++f) {
    compute_supporting_joint_jacobians(model, path, q, model.frames[f].body);
    frame_jacobian(model, full, f, ReferenceFrame::Local, J_full);
    frame_jacobian(model, path, f, ReferenceFrame::Local, J_path);
    EXPECT_LT((J_full - J_path).norm(), 1e-12) << model.frames[f].name;
    EXPECT_LT(
        (frame_placement(model, full, f).translation - frame_placement(model, path, f).translation)
            .norm(),
        1e-12)
        << model.frames[f].name;
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, FrameJacobian, ::testing::ValuesIn(test::robots_under_test()),
                         [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace torq
