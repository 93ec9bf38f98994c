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

#include "torq/algorithms/configuration.hpp"
#include "torq/algorithms/inverse_dynamics.hpp"
#include "torq/algorithms/kinematics.hpp"
#include "torq/algorithms/mass_matrix.hpp"
#include "torq/model/robot_library.hpp"
#include "torq/simulation/mujoco_robot.hpp"

namespace torq {
namespace {

// Relative: |torq - MuJoCo| / max(1, |MuJoCo|). The observed agreement is ~1e-15 for the
// iiwa and ~1e-11 for ANYmal, whose link inertias have products of inertia: MuJoCo stores
// each inertia in its principal axes, and its 3x3 eigen-solver reproduces them only to ~1e-11.
constexpr double kTolerance = 1e-8;
constexpr int kStates = 20;

/// Keeps only rigid-body dynamics: no armature (it would add to M), no damping, stiffness or
/// friction loss (passive forces are not in qfrc_bias anyway), no constraints.
void disable_everything_but_rigid_body_dynamics(mjModel* m) {
  for (int k = 0; k < m->nv; ++k) {
    m->dof_armature[k] = 0;
    m->dof_damping[k] = 0;
    m->dof_frictionloss[k] = 0;
  }
  for (int j = 0; j < m->njnt; ++j) m->jnt_stiffness[j] = 0;
  m->opt.disableflags |= mjDSBL_CONSTRAINT | mjDSBL_PASSIVE;
}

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
    disable_everything_but_rigid_body_dynamics(m);
  }

  const Model<double>& model() const { return robot.model; }
  void set_state(const VectorX<double>& q, const VectorX<double>& v) const {
    mujoco->set_state(q, v);
  }
  MatrixX<double> mujoco_mass_matrix() const { return mujoco->mass_matrix(); }
  VectorX<double> mujoco_bias_forces() const { return mujoco->bias_forces(); }
};

double relative_error(const MatrixX<double>& torq_value, const MatrixX<double>& mujoco_value) {
  return (torq_value - mujoco_value).norm() / std::max(1.0, mujoco_value.norm());
}

VectorX<double> random_velocity(int nv, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  VectorX<double> v(nv);
  for (int k = 0; k < nv; ++k) v[k] = unit(rng);
  return v;
}

// ---------------------------------------------------------------------------------------
// Tests
// ---------------------------------------------------------------------------------------

class MujocoCrossCheck : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { robot_ = std::make_unique<CrossCheckedRobot>(GetParam()); }
  std::unique_ptr<CrossCheckedRobot> robot_;
};

TEST_P(MujocoCrossCheck, SameCoordinatesAndGravity) {
  const Model<double>& model = robot_->model();
  const mjModel* m = robot_->m;
  EXPECT_EQ(m->nv, model.nv);
  EXPECT_EQ(m->nq, model.nq + (model.floating_base ? 1 : 0));  // quaternion vs MRP
  EXPECT_EQ(m->njnt, model.num_bodies() - 1);                  // every MuJoCo joint is matched
  for (int k = 0; k < 3; ++k) EXPECT_EQ(m->opt.gravity[k], model.gravity.linear[k]);
}

TEST_P(MujocoCrossCheck, TotalMass) {
  // torq drops links welded to the world (they do not move: the iiwa's iiwa_link_0), so
  // compare with the mass of MuJoCo's bodies that are not welded to the world.
  const mjModel* m = robot_->m;
  double moving_mass = 0;
  for (int b = 1; b < m->nbody; ++b)
    if (m->body_weldid[b] != 0) moving_mass += m->body_mass[b];
  EXPECT_NEAR(robot_->model().total_mass(), moving_mass, 1e-12 * moving_mass);
}

TEST_P(MujocoCrossCheck, MassMatrix) {
  const Model<double>& model = robot_->model();
  Data<double> data(model);
  std::mt19937 rng(11);
  for (int trial = 0; trial < kStates; ++trial) {
    const VectorX<double> q = random_configuration(model, rng);
    const VectorX<double> v = random_velocity(model.nv, rng);
    robot_->set_state(q, v);
    const MatrixX<double> M_mujoco = robot_->mujoco_mass_matrix();
    const MatrixX<double> M_torq = mass_matrix(model, data, q);
    EXPECT_LE(relative_error(M_torq, M_mujoco), kTolerance)
        << "state " << trial << ", q = " << q.transpose() << "\ntorq - MuJoCo:\n"
        << M_torq - M_mujoco;
  }
}

TEST_P(MujocoCrossCheck, NonlinearEffects) {
  const Model<double>& model = robot_->model();
  Data<double> data(model);
  std::mt19937 rng(12);
  for (int trial = 0; trial < kStates; ++trial) {
    const VectorX<double> q = random_configuration(model, rng);
    const VectorX<double> v = random_velocity(model.nv, rng);
    robot_->set_state(q, v);
    const VectorX<double> h_mujoco = robot_->mujoco_bias_forces();
    const VectorX<double> h_torq = nonlinear_effects(model, data, q, v);
    EXPECT_LE(relative_error(h_torq, h_mujoco), kTolerance)
        << "state " << trial << ", q = " << q.transpose() << ", v = " << v.transpose()
        << "\ntorq   " << h_torq.transpose() << "\nMuJoCo " << h_mujoco.transpose();
  }
}

INSTANTIATE_TEST_SUITE_P(BundledRobots, MujocoCrossCheck,
                         ::testing::Values("iiwa14", "anymal_b", "talos"),
                         [](const auto& info) { return info.param; });

// M and h do not see every joint placement error (e.g. a wrong offset of a massless frame),
// so compare a foot's world placement too. LF_FOOT is a link on a fixed joint: torq keeps it
// as a frame of LF_SHANK, the MJCF as a site of that body.
TEST(MujocoCrossCheckAnymal, LeftFrontFootPlacement) {
  const CrossCheckedRobot robot("anymal_b");
  const Model<double>& model = robot.model();
  Data<double> data(model);
  const int frame = model.frame_index("LF_FOOT");
  const int site = mj_name2id(robot.m, mjOBJ_SITE, "LF_FOOT");
  ASSERT_GE(site, 0) << "the MJCF has no site at the contact frame LF_FOOT";
  std::mt19937 rng(13);
  for (int trial = 0; trial < kStates; ++trial) {
    const VectorX<double> q = random_configuration(model, rng);
    robot.set_state(q, VectorX<double>::Zero(model.nv));
    forward_kinematics(model, data, q);
    const SE3<double> oMf = frame_placement(model, data, frame);
    const Eigen::Map<const Eigen::Vector3d> position(robot.d->site_xpos + 3 * site);
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> rotation(
        robot.d->site_xmat + 9 * site);
    EXPECT_LE((oMf.translation - position).norm(), 1e-12)
        << "state " << trial << ": torq " << oMf.translation.transpose() << ", MuJoCo "
        << position.transpose();
    EXPECT_LE((oMf.rotation - rotation).norm(), 1e-12) << "state " << trial;
  }
}

}  // namespace
}  // namespace torq
