// The link poses `torq view` embeds are torq's forward kinematics: against a two-link arm
// worked by hand, against the frame placements of every bundled robot, and with locked
// joints (TALOS's head rides rigidly on its torso).
#include "torq/viewer/link_placements.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "support/robots.hpp"
#include "torq/algorithms/kinematics.hpp"
#include "torq/model/robot_library.hpp"

namespace torq {
namespace {

// base -> elbow (about y, 0.5 m up) -> arm -> fixed weld 1 m along the arm's z -> tip.
constexpr const char* kArmUrdf = R"(<robot name="arm">
  <link name="base"><inertial><mass value="1"/>
    <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="arm"><inertial><mass value="1"/>
    <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <visual><geometry><box size="0.1 0.1 1"/></geometry></visual></link>
  <link name="tip"><visual><geometry><sphere radius="0.05"/></geometry></visual></link>
  <joint name="elbow" type="revolute"><parent link="base"/><child link="arm"/>
    <origin xyz="0 0 0.5"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="weld" type="fixed"><parent link="arm"/><child link="tip"/>
    <origin xyz="0 0 1"/></joint>
</robot>)";

TEST(LinkPlacements, TwoLinkArmByHand) {
  const Model<double> model = model_from_urdf_string(kArmUrdf, {});
  const std::vector<LinkVisual> visuals = visual_shapes_from_urdf_string(kArmUrdf, "arm.urdf");
  const std::vector<int> frames = viewer::link_frames(model, visuals);
  ASSERT_EQ(frames.size(), 2u);
  std::vector<VectorX<double>> q;
  for (double angle : {0.0, 0.4, -1.2}) q.push_back(VectorX<double>::Constant(1, angle));
  const auto placements = viewer::frame_placements_along(model, frames, q);
  ASSERT_EQ(placements.size(), q.size());
  for (std::size_t k = 0; k < q.size(); ++k) {
    const double angle = q[k][0];
    for (std::size_t i = 0; i < frames.size(); ++i) {
      // A rotation by `angle` about y maps the arm's z axis to (sin, 0, cos).
      const Vector3<double> expected =
          visuals[i].link == "tip" ? Vector3<double>(std::sin(angle), 0, 0.5 + std::cos(angle))
                                   : Vector3<double>(0, 0, 0.5);
      EXPECT_TRUE(placements[k][i].translation.isApprox(expected, 1e-12))
          << visuals[i].link << " at " << angle << ": " << placements[k][i].translation.transpose();
      EXPECT_NEAR(placements[k][i].rotation(0, 2), std::sin(angle), 1e-12);
    }
  }
}

TEST(LinkPlacements, MatchForwardKinematicsOfEveryBundledRobot) {
  std::mt19937 rng(14);
  for (const std::string& name : builtin_robot_names()) {
    const Robot robot = load_robot(name);
    const Model<double>& model = robot.model;
    const std::vector<int> frames = viewer::link_frames(model, robot.visuals);
    std::vector<VectorX<double>> q;
    for (int k = 0; k < 5; ++k) q.push_back(test::random_state(model, rng).q);
    const auto placements = viewer::frame_placements_along(model, frames, q);
    Data<double> data(model);
    for (std::size_t k = 0; k < q.size(); ++k) {
      forward_kinematics(model, data, q[k]);
      update_frame_placements(model, data);
      for (std::size_t i = 0; i < frames.size(); ++i) {
        const SE3<double>& expected = data.oMf[frames[i]];
        EXPECT_TRUE(placements[k][i].translation.isApprox(expected.translation, 1e-12)) << name;
        EXPECT_TRUE(placements[k][i].rotation.isApprox(expected.rotation, 1e-12)) << name;
      }
    }
  }
}

TEST(LinkPlacements, LockedHeadMovesRigidlyWithTheTorso) {
  const Robot talos = load_robot("talos");
  const Model<double>& model = talos.model;
  const std::vector<int> frames = {model.frame_index("torso_2_link"),
                                   model.frame_index("head_2_link")};
  std::mt19937 rng(7);
  std::vector<VectorX<double>> q;
  for (int k = 0; k < 4; ++k) q.push_back(test::random_state(model, rng).q);
  const auto placements = viewer::frame_placements_along(model, frames, q);
  const SE3<double> torso_head = placements[0][0].inverse_times(placements[0][1]);
  for (std::size_t k = 1; k < q.size(); ++k) {
    const SE3<double> relative = placements[k][0].inverse_times(placements[k][1]);
    EXPECT_TRUE(relative.translation.isApprox(torso_head.translation, 1e-12));
    EXPECT_TRUE(relative.rotation.isApprox(torso_head.rotation, 1e-12));
  }
  EXPECT_GT((placements[1][0].translation - placements[0][0].translation).norm(), 1e-3)
      << "random configurations move the torso";
}

}  // namespace
}  // namespace torq
