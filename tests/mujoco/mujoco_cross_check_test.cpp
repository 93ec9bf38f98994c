// Cross-checks torq's rigid-body dynamics against MuJoCo (2.2.x) on the bundled robots:
// the joint-space mass matrix M(q), the bias forces h(q, v) = C(q, v) v + g(q), the total
// mass and a frame placement. MuJoCo builds its model from the MJCF that torq_simulation
// writes from torq's Model (torq/simulation/mjcf.hpp), the one `torq simulate` plays plans
// back in; these tests are what shows that MJCF to be the same rigid-body system.
//
// Coordinates: torq's floating base v = [v_B (world), w_B (base frame), qdot_j] is exactly
// MuJoCo's free-joint qvel = [linear velocity of the body origin in the world frame, angular
// velocity in the body frame], so M and h compare entry by entry once the joints are matched
// by name (MujocoRobot). Only the orientation coordinates differ (MRP vs quaternion).
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "mujoco/cross_check.hpp"
#include "torq/algorithms/configuration.hpp"
#include "torq/algorithms/inverse_dynamics.hpp"
#include "torq/algorithms/kinematics.hpp"
#include "torq/algorithms/mass_matrix.hpp"
#include "torq/model/robot_library.hpp"
#include "torq/simulation/mujoco_robot.hpp"

namespace torq {
namespace {

/// The robot in both libraries. LF_FOOT is named as a contact so that the MJCF has a site
/// at it (and no ground: nothing but the robot).
struct CrossCheckedRobot {
  Robot robot;
  std::unique_ptr<simulation::MujocoRobot> mujoco;
  mjModel* m;
  mjData* d;

  explicit CrossCheckedRobot(const std::string& name) : robot(load_robot(name)) {
    simulation::MjcfOptions options;
    options.ground = false;
    if (name == "anymal_b") options.contacts = {{"LF_FOOT", ContactType::Point, {}}};
    mujoco = std::make_unique<simulation::MujocoRobot>(robot, options);
    m = mujoco->mujoco_model();
    d = mujoco->mujoco_data();
    test::disable_everything_but_rigid_body_dynamics(m);
  }

  const Model<double>& model() const { return robot.model; }
  const mjModel* mujoco_model() const { return m; }
  void set_state(const VectorX<double>& q, const VectorX<double>& v) const {
    mujoco->set_state(q, v);
  }
  MatrixX<double> mujoco_mass_matrix() const { return mujoco->mass_matrix(); }
  VectorX<double> mujoco_bias_forces() const { return mujoco->bias_forces(); }
};

// ---------------------------------------------------------------------------------------
// Tests
// ---------------------------------------------------------------------------------------

class MujocoCrossCheck : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { robot_ = std::make_unique<CrossCheckedRobot>(GetParam()); }
  std::unique_ptr<CrossCheckedRobot> robot_;
};

TEST_P(MujocoCrossCheck, SameCoordinatesAndGravity) {
  test::expect_same_coordinates_and_gravity(*robot_);
}
TEST_P(MujocoCrossCheck, TotalMass) { test::expect_same_total_mass(*robot_); }
TEST_P(MujocoCrossCheck, MassMatrix) { test::expect_same_mass_matrix(*robot_); }
TEST_P(MujocoCrossCheck, NonlinearEffects) { test::expect_same_nonlinear_effects(*robot_); }

INSTANTIATE_TEST_SUITE_P(BundledRobots, MujocoCrossCheck,
                         ::testing::Values("iiwa14", "anymal_b", "talos"),
                         [](const auto& info) { return info.param; });

// LF_FOOT is a link on a fixed joint: torq keeps it as a frame of LF_SHANK, the MJCF as a
// site of that body.
TEST(MujocoCrossCheckAnymal, LeftFrontFootPlacement) {
  const CrossCheckedRobot robot("anymal_b");
  const int site = mj_name2id(robot.m, mjOBJ_SITE, "LF_FOOT");
  ASSERT_GE(site, 0) << "the MJCF has no site at the contact frame LF_FOOT";
  test::expect_same_frame_placement(robot, "LF_FOOT",
                                    [&](const mjtNum*& position, const mjtNum*& rotation) {
                                      position = robot.d->site_xpos + 3 * site;
                                      rotation = robot.d->site_xmat + 9 * site;
                                    });
}

}  // namespace
}  // namespace torq
