// A model with locked joints has the dynamics of the full model with those joints held.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include "support/robots.hpp"
#include "torq/algorithms/forward_dynamics.hpp"
#include "torq/algorithms/inverse_dynamics.hpp"
#include "torq/algorithms/kinematics.hpp"
#include "torq/algorithms/mass_matrix.hpp"

namespace torq {
namespace {

struct LockCase {
  std::string name;
  Model<double> full, reduced;
};

// Index maps from the reduced model's coordinates into the full model's.
struct CoordinateMap {
  std::vector<int> q, v;
};

CoordinateMap map_coordinates(const Model<double>& full, const Model<double>& reduced) {
  CoordinateMap map;
  for (int i = 1; i < reduced.num_bodies(); ++i) {
    const int body = full.find_joint(reduced.joint_names[i]);
    for (int k = 0; k < joint_nq(reduced.joint_types[i]); ++k)
      map.q.push_back(full.idx_q[body] + k);
    for (int k = 0; k < joint_nv(reduced.joint_types[i]); ++k)
      map.v.push_back(full.idx_v[body] + k);
  }
  return map;
}

void expect_same_dynamics(const LockCase& c) {
  const CoordinateMap map = map_coordinates(c.full, c.reduced);
  ASSERT_EQ(static_cast<int>(map.v.size()), c.reduced.nv);
  Data<double> full_data(c.full), reduced_data(c.reduced);
  std::mt19937 rng(51);
  for (int trial = 0; trial < 5; ++trial) {
    const auto s = test::random_state(c.reduced, rng);
    VectorX<double> q = VectorX<double>::Zero(c.full.nq), v = VectorX<double>::Zero(c.full.nv),
                    a = v;
    for (const auto& [joint, value] : c.reduced.locked_joints)
      q[c.full.idx_q[c.full.find_joint(joint)]] = value;
    for (int k = 0; k < c.reduced.nq; ++k) q[map.q[k]] = s.q[k];
    for (int k = 0; k < c.reduced.nv; ++k) {
      v[map.v[k]] = s.v[k];
      a[map.v[k]] = s.a[k];
    }
    const Eigen::VectorXi vi = Eigen::Map<const Eigen::VectorXi>(map.v.data(), map.v.size());
    const MatrixX<double> M_full = mass_matrix(c.full, full_data, q);
    const MatrixX<double> M_reduced = mass_matrix(c.reduced, reduced_data, s.q);
    EXPECT_LT((M_full(vi, vi) - M_reduced).norm(), 1e-10 * M_full.norm()) << c.name;

    const VectorX<double> tau_full = inverse_dynamics(c.full, full_data, q, v, a);
    const VectorX<double> tau_reduced = inverse_dynamics(c.reduced, reduced_data, s.q, s.v, s.a);
    EXPECT_LT((tau_full(vi) - tau_reduced).norm(), 1e-9 * (1 + tau_full.norm())) << c.name;

    // Forward dynamics with the locked accelerations held at zero.
    const VectorX<double> h = nonlinear_effects(c.full, full_data, q, v);
    const VectorX<double> expected = M_full(vi, vi).ldlt().solve(s.tau - h(vi));
    const VectorX<double> ddq = forward_dynamics(c.reduced, reduced_data, s.q, s.v, s.tau);
    EXPECT_LT((ddq - expected).norm(), 1e-8 * (1 + expected.norm())) << c.name;

    // Every frame of the full model sits at the same place.
    forward_kinematics(c.full, full_data, q);
    forward_kinematics(c.reduced, reduced_data, s.q);
    for (int f = 0; f < static_cast<int>(c.full.frames.size()); ++f) {
      const int g = c.reduced.find_frame(c.full.frames[f].name);
      ASSERT_GE(g, 0) << c.full.frames[f].name;
      const SE3<double> a_pose = frame_placement(c.full, full_data, f),
                        b_pose = frame_placement(c.reduced, reduced_data, g);
      EXPECT_LT((a_pose.translation - b_pose.translation).norm(), 1e-12) << c.full.frames[f].name;
      EXPECT_LT((a_pose.rotation - b_pose.rotation).norm(), 1e-12) << c.full.frames[f].name;
    }
  }
}

TEST(LockedJoints, TalosReducedModelEqualsFullModelAtTheLockedValues) {
  const Robot talos = load_robot("talos");
  EXPECT_EQ(talos.model.num_actuated(), 27);
  EXPECT_EQ(talos.model.locked_joints.size(), 5u);
  ModelOptions full_options;
  full_options.floating_base = true;
  const Model<double> full =
      model_from_urdf_string(builtin_model_file("talos/talos.urdf"), full_options);
  EXPECT_EQ(full.num_actuated(), 32);
  expect_same_dynamics({"talos", full, talos.model});
}

TEST(LockedJoints, RandomTreeWithLockedJointsOfEveryKind) {
  for (bool floating : {false, true}) {
    ModelOptions options;
    options.floating_base = floating;
    const std::string urdf = test::random_tree_urdf(9, 5);
    const Model<double> full = model_from_urdf_string(urdf, options);
    // joint1 revolute, joint2 continuous, joint3 prismatic (see random_tree_urdf).
    options.locked_joints = {{"joint1", 0.4}, {"joint2", -1.3}, {"joint3", 0.2}};
    const Model<double> reduced = model_from_urdf_string(urdf, options);
    EXPECT_EQ(reduced.nv, full.nv - 3);
    expect_same_dynamics({floating ? "floating" : "fixed", full, reduced});
  }
}

}  // namespace
}  // namespace torq
