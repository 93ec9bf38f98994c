// A pendulum held still at a nonzero angle needs exactly the gravity torque g(q), with both
// dynamics formulations, solved by Ipopt.
#include <gtest/gtest.h>

#include "solvers/solver_test_problems.hpp"
#include "torq/algorithms/inverse_dynamics.hpp"
#include "torq/solvers/ipopt/ipopt_solver.hpp"

namespace torq {
namespace {

class PendulumHold : public ::testing::TestWithParam<DynamicsFormulation> {};

TEST_P(PendulumHold, NeedsExactlyTheGravityTorque) {
  const double angle = 0.7;
  const Model<double> pendulum = test::pendulum_model(1);
  Transcription transcription(pendulum, test::pendulum_hold_problem(angle, GetParam()));
  // q is fixed at every knot, so the last position defect repeats v_M = 0 and Ipopt, short of
  // degrees of freedom, relaxes the fixed bounds by bound_relax_factor (1e-8 by default),
  // which would move the torques by about M 1e-8 / h^2. A tighter relaxation (passed
  // through) keeps the answer exact.
  SolverSettings options;
  options.tolerance = 1e-10;
  options.ipopt.numeric_options["bound_relax_factor"] = 1e-12;
  const SolveResult result = solve_with_ipopt(
      transcription, transcription.initial_guess(VectorX<double>::Constant(1, angle)), options);
  ASSERT_TRUE(result.solved()) << solve_status_name(result.status) << ": " << result.message;

  Data<double> data(pendulum);
  const double gravity = gravity_terms(pendulum, data, VectorX<double>::Constant(1, angle))[0];
  ASSERT_GT(std::abs(gravity), 1.0);  // m g L sin(0.7) = 3.2 N m
  const Trajectory trajectory = transcription.variables().unpack(result.x);
  for (std::size_t k = 0; k < trajectory.tau.size(); ++k) {
    EXPECT_NEAR(trajectory.tau[k][0], gravity, 1e-9) << "knot " << k;
    EXPECT_NEAR(trajectory.v[k][0], 0.0, 1e-10) << "knot " << k;
  }
}

INSTANTIATE_TEST_SUITE_P(ForwardAndInverse, PendulumHold,
                         ::testing::Values(DynamicsFormulation::Forward,
                                           DynamicsFormulation::Inverse),
                         test::formulation_name);

}  // namespace
}  // namespace torq
