// A pendulum swing-up from hanging to upright within its torque limit, solved by Ipopt
// with both dynamics formulations and both Hessian options from FORMULATION.md's initial
// guess (hanging at every knot); the solutions satisfy their boundary conditions and
// limits. And a solution of one formulation satisfies the other's defects.
#include <gtest/gtest.h>

#include <tuple>

#include "solvers/solver_test_problems.hpp"
#include "torq/solvers/ipopt/ipopt_solver.hpp"

namespace torq {
namespace {

SolveResult solve_swing_up(Transcription& transcription, HessianApproximation hessian) {
  SolverSettings options;
  options.hessian = hessian;
  options.max_iterations = 300;
  return solve_with_ipopt(transcription, transcription.initial_guess(VectorX<double>::Zero(1)),
                          options);
}

using SwingUpCase = std::tuple<DynamicsFormulation, HessianApproximation>;

class PendulumSwingUp : public ::testing::TestWithParam<SwingUpCase> {};

TEST_P(PendulumSwingUp, ReachesUprightFromRestToRestWithinTheTorqueLimit) {
  const auto [dynamics, hessian] = GetParam();
  const Model<double> pendulum = test::pendulum_model(1, test::kSwingUpTorqueLimit);
  Transcription transcription(pendulum, test::swing_up_problem(dynamics));
  const SolveResult result = solve_swing_up(transcription, hessian);
  ASSERT_TRUE(result.solved()) << solve_status_name(result.status) << ": " << result.message;
  EXPECT_LT(result.constraint_violation, 1e-7);
  EXPECT_GT(result.iterations, 0);
  ASSERT_FALSE(result.log.empty());
  EXPECT_LT(result.log.back().infeasibility, 1e-7);

  const Trajectory trajectory = transcription.variables().unpack(result.x);
  EXPECT_NEAR(trajectory.q.front()[0], 0.0, 1e-12);
  EXPECT_NEAR(trajectory.q.back()[0], M_PI, 1e-12);
  EXPECT_NEAR(trajectory.v.front()[0], 0.0, 1e-12);
  EXPECT_NEAR(trajectory.v.back()[0], 0.0, 1e-12);
  const Vector3<double> tip = test::frame_position(pendulum, trajectory.q.back(), "tip");
  EXPECT_LT((tip - Vector3<double>(0, 0, test::kPendulumLength)).norm(), 1e-9);
  double largest_torque = 0;
  for (const VectorX<double>& tau : trajectory.tau)
    largest_torque = std::max(largest_torque, tau.cwiseAbs().maxCoeff());
  EXPECT_LE(largest_torque, test::kSwingUpTorqueLimit + 1e-7);
}

INSTANTIATE_TEST_SUITE_P(BothFormulationsBothHessians, PendulumSwingUp,
                         ::testing::Combine(::testing::Values(DynamicsFormulation::Forward,
                                                              DynamicsFormulation::Inverse),
                                            ::testing::Values(HessianApproximation::Exact,
                                                              HessianApproximation::LimitedMemory)),
                         [](const auto& info) {
                           return std::string(dynamics_formulation_name(std::get<0>(info.param))) +
                                  (std::get<1>(info.param) == HessianApproximation::Exact
                                       ? "_exact"
                                       : "_lbfgs");
                         });

/// The largest dynamics defect of `transcription` at x (the rows of its defect blocks).
double largest_dynamics_defect(Transcription& transcription, const VectorX<double>& x) {
  transcription.set_point(x);
  const VectorX<double>& values = transcription.constraint_values();
  double largest = 0;
  for (const Transcription::BlockRows& block : transcription.constraint_blocks())
    if (block.name.find("dynamics defect") != std::string::npos)
      largest =
          std::max(largest, values.segment(block.first_row, block.num_rows).cwiseAbs().maxCoeff());
  return largest;
}

class CrossFormulation : public ::testing::TestWithParam<DynamicsFormulation> {};

TEST_P(CrossFormulation, SolutionSatisfiesTheOtherFormulationsDefects) {
  const DynamicsFormulation solved_with = GetParam();
  const DynamicsFormulation other = solved_with == DynamicsFormulation::Forward
                                        ? DynamicsFormulation::Inverse
                                        : DynamicsFormulation::Forward;
  const Model<double> pendulum = test::pendulum_model(1, test::kSwingUpTorqueLimit);
  Transcription transcription(pendulum, test::swing_up_problem(solved_with));
  Transcription other_transcription(pendulum, test::swing_up_problem(other));
  const SolveResult result = solve_swing_up(transcription, HessianApproximation::Exact);
  ASSERT_TRUE(result.solved()) << solve_status_name(result.status) << ": " << result.message;
  // The variables are the same; a velocity defect e is a torque defect of about M e / h.
  EXPECT_LT(largest_dynamics_defect(transcription, result.x), 1e-8);
  EXPECT_LT(largest_dynamics_defect(other_transcription, result.x), 1e-6);
  EXPECT_LT(other_transcription.constraint_violation(result.x), 1e-6);
}

INSTANTIATE_TEST_SUITE_P(ForwardAndInverse, CrossFormulation,
                         ::testing::Values(DynamicsFormulation::Forward,
                                           DynamicsFormulation::Inverse),
                         test::formulation_name);

}  // namespace
}  // namespace torq
