// A coarse ANYmal standing still: four point feet in stance at their nominal placement
// during the whole motion, from the standing pose to rest. Ipopt solves it with both
// dynamics formulations; the contact forces lie in the friction pyramids and carry the
// robot's weight.
#include <gtest/gtest.h>

#include "solvers/solver_test_problems.hpp"
#include "torq/solvers/ipopt/ipopt_solver.hpp"
#include "torq/transcription/transcription.hpp"
#include "transcription/test_problems.hpp"

namespace torq {
namespace {

constexpr double kFriction = 0.7;

class AnymalStanding : public ::testing::TestWithParam<DynamicsFormulation> {};

TEST_P(AnymalStanding, ContactForcesAreInTheirPyramidsAndCarryTheWeight) {
  const Robot anymal = load_robot("anymal_b");
  const Model<double>& model = anymal.model;
  const VectorX<double> standing = test::anymal_standing(anymal);
  TrajectoryProblem problem;
  problem.dynamics = GetParam();
  problem.num_knots = 5;
  problem.time_step = 0.1;
  problem.initial_configuration = standing;
  // Standing still: the base stays in its standing pose (bounds on its coordinates), so
  // with the feet in place the legs cannot move either.
  VectorX<double> lower = model.lower_position_limit, upper = model.upper_position_limit;
  lower.head<6>() = upper.head<6>() = standing.head<6>();
  problem.bounds.lower_configuration = lower;
  problem.bounds.upper_configuration = upper;
  problem.minimize_effort = true;
  for (const char* foot : test::kAnymalFeet) {
    problem.contacts.push_back(test::point_contact_at(model, standing, foot, {0, 1, 2, 3, 4}));
    problem.contacts.back().friction_coefficient = kFriction;
  }
  Transcription transcription(model, problem);
  const SolveResult result = solve_with_ipopt(transcription, transcription.initial_guess(standing));
  ASSERT_TRUE(result.solved()) << solve_status_name(result.status) << ": " << result.message;
  EXPECT_LT(result.constraint_violation, 1e-7);

  const Trajectory trajectory = transcription.variables().unpack(result.x);
  const double weight = model.total_mass() * 9.81;
  for (std::size_t k = 0; k < trajectory.lambda.size(); ++k) {
    Vector3<double> total = Vector3<double>::Zero();
    for (int foot = 0; foot < 4; ++foot) {
      const Vector3<double> f = trajectory.lambda[k].segment<3>(3 * foot);
      const double tolerance = 1e-7 * weight;
      EXPECT_GE(f.z(), -tolerance) << "knot " << k << " foot " << foot;
      EXPECT_LE(std::abs(f.x()), kFriction * f.z() + tolerance) << "knot " << k << " foot " << foot;
      EXPECT_LE(std::abs(f.y()), kFriction * f.z() + tolerance) << "knot " << k << " foot " << foot;
      total += f;
    }
    // Standing still, the feet carry the weight and nothing else.
    EXPECT_NEAR(total.z(), weight, 1e-6 * weight) << "knot " << k;
    EXPECT_NEAR(total.x(), 0.0, 1e-6 * weight) << "knot " << k;
    EXPECT_NEAR(total.y(), 0.0, 1e-6 * weight) << "knot " << k;
  }
  double largest_velocity = 0;
  for (const VectorX<double>& v : trajectory.v)
    largest_velocity = std::max(largest_velocity, v.cwiseAbs().maxCoeff());
  EXPECT_LT(largest_velocity, 1e-7);
}

INSTANTIATE_TEST_SUITE_P(ForwardAndInverse, AnymalStanding,
                         ::testing::Values(DynamicsFormulation::Forward,
                                           DynamicsFormulation::Inverse),
                         test::formulation_name);

}  // namespace
}  // namespace torq
