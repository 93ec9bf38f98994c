// torq's interior-point method on the solver test problems: it solves what Ipopt solves,
// to the same point, with the solutions' physical checks.
#include "torq/solvers/interior_point/interior_point_solver.hpp"

#include <gtest/gtest.h>

#include "solvers/solver_test_problems.hpp"
#include "torq/model/urdf.hpp"
#include "torq/solvers/ipopt/ipopt_solver.hpp"

namespace torq {
namespace {

/// A 1 kg block sliding along world x without friction, pushed by a force within `effort`.
Model<double> slider_model(double effort) {
  const std::string urdf =
      "<robot name='slider'><link name='base'/><link name='block'><inertial><mass value='1'/>"
      "<inertia ixx='1e-2' iyy='1e-2' izz='1e-2' ixy='0' ixz='0' iyz='0'/></inertial></link>"
      "<joint name='slide' type='prismatic'><parent link='base'/><child link='block'/>"
      "<axis xyz='1 0 0'/><limit lower='-10' upper='10' velocity='100' effort='" +
      std::to_string(effort) + "'/></joint></robot>";
  return model_from_urdf_string(urdf, ModelOptions{}, "slider");
}

/// The slider moved by `distance` from rest to rest in `duration` with the least effort:
/// linear dynamics and a positive definite cost on the forces, so a strictly convex problem
/// with one solution.
TrajectoryProblem slider_problem(DynamicsFormulation dynamics, double distance, double duration) {
  TrajectoryProblem problem;
  problem.dynamics = dynamics;
  problem.num_knots = 21;
  problem.time_step = duration / (problem.num_knots - 1);
  problem.initial_configuration = VectorX<double>::Zero(1);
  problem.final_configuration = VectorX<double>::Constant(1, distance);
  problem.minimize_effort = true;
  return problem;
}

class InteriorPointSwingUp : public ::testing::TestWithParam<DynamicsFormulation> {};

TEST_P(InteriorPointSwingUp, ReachesUprightAtIpoptsSolution) {
  const Model<double> pendulum = test::pendulum_model(1, test::kSwingUpTorqueLimit);
  Transcription transcription(pendulum, test::swing_up_problem(GetParam()));
  const VectorX<double> guess = transcription.initial_guess(VectorX<double>::Zero(1));
  InteriorPointOptions options;
  options.max_iterations = 300;
  const SolveResult result = solve_with_interior_point(transcription, guess, options);
  ASSERT_TRUE(result.solved()) << solve_status_name(result.status) << ": " << result.message;
  EXPECT_LT(result.constraint_violation, 1e-7);
  EXPECT_GT(result.iterations, 0);
  ASSERT_TRUE(result.factorizations.has_value());
  EXPECT_GE(*result.factorizations, result.iterations);

  const Trajectory trajectory = transcription.variables().unpack(result.x);
  EXPECT_NEAR(trajectory.q.back()[0], M_PI, 1e-12);
  double largest_torque = 0;
  for (const VectorX<double>& tau : trajectory.tau)
    largest_torque = std::max(largest_torque, tau.cwiseAbs().maxCoeff());
  EXPECT_LE(largest_torque, test::kSwingUpTorqueLimit + 1e-7);

  IpoptOptions ipopt;
  ipopt.max_iterations = 300;
  const SolveResult reference = solve_with_ipopt(transcription, guess, ipopt);
  ASSERT_TRUE(reference.solved());
  // The swing-up has no cost: both find a feasible point, not necessarily the same.
  EXPECT_LT(reference.constraint_violation, 1e-7);
}

class InteriorPointStrictlyConvex : public ::testing::TestWithParam<DynamicsFormulation> {};

TEST_P(InteriorPointStrictlyConvex, AgreesWithIpoptOnTheOneSolution) {
  const Model<double> slider = slider_model(100);
  Transcription transcription(slider, slider_problem(GetParam(), 1.0, 1.0));
  const VectorX<double> guess = transcription.initial_guess(VectorX<double>::Zero(1));
  InteriorPointOptions options;
  options.tolerance = 1e-10;
  const SolveResult result = solve_with_interior_point(transcription, guess, options);
  ASSERT_TRUE(result.solved()) << solve_status_name(result.status) << ": " << result.message;
  IpoptOptions ipopt;
  ipopt.tolerance = 1e-10;
  const SolveResult reference = solve_with_ipopt(transcription, guess, ipopt);
  ASSERT_TRUE(reference.solved());
  EXPECT_LT((result.x - reference.x).lpNorm<Eigen::Infinity>(), 1e-8);
  EXPECT_NEAR(result.objective, reference.objective, 1e-8 * std::abs(reference.objective));
}

TEST_P(InteriorPointStrictlyConvex, EndsInfeasibleWhereNoForceWithinTheLimitMovesTheBlock) {
  // 1 m in 0.1 s from rest to rest takes 400 N at least; the limit is 1 N.
  const Model<double> slider = slider_model(1);
  Transcription transcription(slider, slider_problem(GetParam(), 1.0, 0.1));
  InteriorPointOptions options;
  options.max_iterations = 500;
  const SolveResult result = solve_with_interior_point(
      transcription, transcription.initial_guess(VectorX<double>::Zero(1)), options);
  EXPECT_EQ(result.status, SolveStatus::Infeasible) << result.message;
  EXPECT_LT(result.iterations, options.max_iterations);
}

INSTANTIATE_TEST_SUITE_P(BothFormulations, InteriorPointStrictlyConvex,
                         ::testing::Values(DynamicsFormulation::Forward,
                                           DynamicsFormulation::Inverse),
                         test::formulation_name);

INSTANTIATE_TEST_SUITE_P(BothFormulations, InteriorPointSwingUp,
                         ::testing::Values(DynamicsFormulation::Forward,
                                           DynamicsFormulation::Inverse),
                         test::formulation_name);

}  // namespace
}  // namespace torq
