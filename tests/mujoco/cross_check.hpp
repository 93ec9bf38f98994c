#pragma once
// The checks both MuJoCo cross-checks make of torq's rigid-body dynamics: the MJCF that
// torq_simulation writes (mujoco_cross_check_test.cpp) and, sharing nothing with torq's
// model, MuJoCo's own URDF reader (urdf_cross_check_test.cpp). A cross-checked robot R has
// model() (torq's), mujoco_model(), set_state(q, v) (torq's coordinates, then mj_forward),
// mujoco_mass_matrix() and mujoco_bias_forces() (in torq's coordinate order).
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <random>

#include "torq/algorithms/configuration.hpp"
#include "torq/algorithms/inverse_dynamics.hpp"
#include "torq/algorithms/kinematics.hpp"
#include "torq/algorithms/mass_matrix.hpp"
#include "torq/model/data.hpp"

namespace torq::test {

// Relative: |torq - MuJoCo| / max(1, |MuJoCo|). The observed agreement is ~1e-15 for the
// iiwa and ~1e-11 for ANYmal, whose link inertias have products of inertia: MuJoCo stores
// each inertia in its principal axes, and its 3x3 eigen-solver reproduces them only to ~1e-11.
inline constexpr double kCrossCheckTolerance = 1e-8;
inline constexpr int kCrossCheckStates = 20;

/// Keeps only rigid-body dynamics: no armature (it would add to M), no damping, stiffness or
/// friction loss (passive forces are not in qfrc_bias anyway), no constraints.
inline void disable_everything_but_rigid_body_dynamics(mjModel* m) {
  for (int k = 0; k < m->nv; ++k) {
    m->dof_armature[k] = 0;
    m->dof_damping[k] = 0;
    m->dof_frictionloss[k] = 0;
  }
  for (int j = 0; j < m->njnt; ++j) m->jnt_stiffness[j] = 0;
  m->opt.disableflags |= mjDSBL_CONSTRAINT | mjDSBL_PASSIVE;
}

inline double relative_error(const MatrixX<double>& torq_value,
                             const MatrixX<double>& mujoco_value) {
  return (torq_value - mujoco_value).norm() / std::max(1.0, mujoco_value.norm());
}

inline VectorX<double> random_velocity(int nv, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  VectorX<double> v(nv);
  for (int k = 0; k < nv; ++k) v[k] = unit(rng);
  return v;
}

template <class Robot>
void expect_same_coordinates_and_gravity(const Robot& robot) {
  const Model<double>& model = robot.model();
  const mjModel* m = robot.mujoco_model();
  EXPECT_EQ(m->nv, model.nv);
  EXPECT_EQ(m->nq, model.nq + (model.floating_base ? 1 : 0));  // quaternion vs MRP
  EXPECT_EQ(m->njnt, model.num_bodies() - 1);                  // every MuJoCo joint is matched
  for (int k = 0; k < 3; ++k) EXPECT_EQ(m->opt.gravity[k], model.gravity.linear[k]);
}

// torq drops links welded to the world (they do not move: the iiwa's iiwa_link_0), so
// compare with the mass of MuJoCo's bodies that are not welded to the world.
template <class Robot>
void expect_same_total_mass(const Robot& robot) {
  const mjModel* m = robot.mujoco_model();
  double moving_mass = 0;
  for (int b = 1; b < m->nbody; ++b)
    if (m->body_weldid[b] != 0) moving_mass += m->body_mass[b];
  EXPECT_NEAR(robot.model().total_mass(), moving_mass, 1e-12 * moving_mass);
}

template <class Robot>
void expect_same_mass_matrix(const Robot& robot) {
  const Model<double>& model = robot.model();
  Data<double> data(model);
  std::mt19937 rng(11);
  for (int trial = 0; trial < kCrossCheckStates; ++trial) {
    const VectorX<double> q = random_configuration(model, rng);
    const VectorX<double> v = random_velocity(model.nv, rng);
    robot.set_state(q, v);
    const MatrixX<double> M_mujoco = robot.mujoco_mass_matrix();
    const MatrixX<double> M_torq = mass_matrix(model, data, q);
    EXPECT_LE(relative_error(M_torq, M_mujoco), kCrossCheckTolerance)
        << "state " << trial << ", q = " << q.transpose() << "\ntorq - MuJoCo:\n"
        << M_torq - M_mujoco;
  }
}

template <class Robot>
void expect_same_nonlinear_effects(const Robot& robot) {
  const Model<double>& model = robot.model();
  Data<double> data(model);
  std::mt19937 rng(12);
  for (int trial = 0; trial < kCrossCheckStates; ++trial) {
    const VectorX<double> q = random_configuration(model, rng);
    const VectorX<double> v = random_velocity(model.nv, rng);
    robot.set_state(q, v);
    const VectorX<double> h_mujoco = robot.mujoco_bias_forces();
    const VectorX<double> h_torq = nonlinear_effects(model, data, q, v);
    EXPECT_LE(relative_error(h_torq, h_mujoco), kCrossCheckTolerance)
        << "state " << trial << ", q = " << q.transpose() << ", v = " << v.transpose()
        << "\ntorq   " << h_torq.transpose() << "\nMuJoCo " << h_mujoco.transpose();
  }
}

/// A frame's world placement in both at random configurations; `mujoco_pose(position,
/// rotation)` points them at MuJoCo's (3, row-major 3 x 3) for the state last set. M and h
/// do not see every joint placement error (e.g. a wrong offset of a massless frame).
template <class Robot, class MujocoPose>
void expect_same_frame_placement(const Robot& robot, const std::string& frame_name,
                                 MujocoPose mujoco_pose) {
  const Model<double>& model = robot.model();
  Data<double> data(model);
  const int frame = model.frame_index(frame_name);
  std::mt19937 rng(13);
  for (int trial = 0; trial < kCrossCheckStates; ++trial) {
    const VectorX<double> q = random_configuration(model, rng);
    robot.set_state(q, VectorX<double>::Zero(model.nv));
    forward_kinematics(model, data, q);
    const SE3<double> oMf = frame_placement(model, data, frame);
    const mjtNum *position_data = nullptr, *rotation_data = nullptr;
    mujoco_pose(position_data, rotation_data);
    const Eigen::Map<const Eigen::Vector3d> position(position_data);
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> rotation(rotation_data);
    EXPECT_LE((oMf.translation - position).norm(), 1e-12)
        << "state " << trial << ": torq " << oMf.translation.transpose() << ", MuJoCo "
        << position.transpose();
    EXPECT_LE((oMf.rotation - rotation).norm(), 1e-12) << "state " << trial;
  }
}

}  // namespace torq::test
