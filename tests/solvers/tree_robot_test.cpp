// A generated robot of 60 revolute joints in a tree (each link carries up to two children),
// far more joints than the shipped robots: its transcription is built and a short motion
// solved by Ipopt and by torq's interior-point method, each ending with a status and a
// finite point (solved here), never a crash or a non-finite result.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "torq/model/urdf.hpp"
#include "torq/solvers/interior_point/interior_point_solver.hpp"
#include "torq/solvers/ipopt/ipopt_solver.hpp"
#include "torq/transcription/transcription.hpp"

namespace torq {
namespace {

constexpr int kJoints = 60;

/// Link i > 0 hangs from link (i - 1) / 2 by a revolute joint about x, y or z in turn, 0.1 m
/// along its parent's z: a binary tree of `joints` joints on a fixed base.
std::string tree_urdf(int joints) {
  std::string urdf = "<robot name='tree'>\n<link name='link0'/>\n";
  const char* axes[] = {"1 0 0", "0 1 0", "0 0 1"};
  for (int i = 1; i <= joints; ++i) {
    const std::string link = "link" + std::to_string(i);
    const std::string parent = "link" + std::to_string((i - 1) / 2);
    urdf += "<link name='" + link +
            "'><inertial><origin xyz='0 0 0.05'/><mass value='0.2'/>"
            "<inertia ixx='1e-3' iyy='1e-3' izz='1e-3' ixy='0' ixz='0' iyz='0'/></inertial>"
            "</link>\n";
    urdf += "<joint name='joint" + std::to_string(i) + "' type='revolute'><parent link='" + parent +
            "'/><child link='" + link + "'/><origin xyz='0 0 0.1'/><axis xyz='" + axes[i % 3] +
            "'/><limit lower='-3' upper='3' velocity='20' effort='50'/></joint>\n";
  }
  return urdf + "</robot>\n";
}

TrajectoryProblem tree_motion(int nq) {
  TrajectoryProblem problem;
  problem.num_knots = 4;
  problem.time_step = 0.05;
  problem.initial_configuration = VectorX<double>::Zero(nq);
  problem.final_configuration = VectorX<double>::Constant(nq, 0.02);
  problem.minimize_effort = true;
  return problem;
}

TEST(TreeRobot, SixtyJointsSolveWithBothSolvers) {
  const Model<double> tree = model_from_urdf_string(tree_urdf(kJoints), ModelOptions{}, "tree");
  ASSERT_EQ(tree.nv, kJoints);
  for (DynamicsFormulation dynamics :
       {DynamicsFormulation::Inverse, DynamicsFormulation::Forward}) {
    TrajectoryProblem problem = tree_motion(tree.nq);
    problem.dynamics = dynamics;
    Transcription transcription(tree, problem);
    const VectorX<double> guess = transcription.initial_guess(VectorX<double>::Zero(tree.nq));
    SolverSettings ipopt;
    ipopt.max_iterations = 200;
    const SolveResult by_ipopt = solve_with_ipopt(transcription, guess, ipopt);
    InteriorPointOptions interior_point;
    interior_point.max_iterations = 200;
    const SolveResult by_torq = solve_with_interior_point(transcription, guess, interior_point);
    for (const SolveResult* result : {&by_ipopt, &by_torq}) {
      EXPECT_TRUE(result->x.allFinite());
      EXPECT_TRUE(std::isfinite(result->constraint_violation));
      EXPECT_TRUE(result->solved()) << solve_status_name(result->status) << ": " << result->message;
    }
    EXPECT_NEAR(by_ipopt.objective, by_torq.objective, 1e-5 * (1 + std::abs(by_ipopt.objective)));
  }
}

}  // namespace
}  // namespace torq
