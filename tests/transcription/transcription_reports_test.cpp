// The Transcription's reports and checks that a solver or a caller meets mid-solve: the
// violation reports evaluate beside the cached point (a solver's new_x stays true to it),
// the torques' typical magnitudes follow the bounds as posed, index checks and broken
// invariants throw in every build instead of reading past a block or aborting the process.
#include <gtest/gtest.h>

#include <algorithm>

#include "torq/common/error.hpp"
#include "torq/transcription/block_writers.hpp"
#include "torq/transcription/transcription.hpp"
#include "transcription/test_problems.hpp"

namespace torq {
namespace {

TrajectoryProblem pendulum_problem(int num_knots = 6) {
  TrajectoryProblem problem;
  problem.time_step = 0.05;
  problem.num_knots = num_knots;
  problem.initial_configuration = VectorX<double>::Zero(2);
  problem.final_configuration = VectorX<double>::Constant(2, 0.3);
  return problem;
}

TEST(TranscriptionReports, LeaveTheCurrentPointAndItsValuesAsTheyWere) {
  const Model<double> pendulum = test::pendulum_model(2);
  Transcription transcription(pendulum, pendulum_problem());
  const VectorX<double> a = transcription.initial_guess(VectorX<double>::Constant(2, 0.1));
  VectorX<double> b = a;
  b.setConstant(0.7);  // far from a: every dynamics row differs
  transcription.set_point(a);
  const VectorX<double> values_at_a = transcription.constraint_values();
  const VectorX<double> jacobian_at_a = transcription.jacobian_values();

  // At b: the reports see b ...
  const double violation_b = transcription.constraint_violation(b);
  const double defect_b = transcription.largest_dynamics_defect(b);
  const std::vector<Transcription::Violation> worst_b = transcription.worst_violations(b, 3);
  // ... and what the solver set is still a, computed or not.
  EXPECT_EQ(transcription.constraint_values(), values_at_a);
  EXPECT_EQ(transcription.jacobian_values(), jacobian_at_a);

  // The same reports at b from a fresh transcription, to show they were about b.
  Transcription fresh(pendulum, pendulum_problem());
  fresh.set_point(b);
  EXPECT_EQ(violation_b, fresh.constraint_violation(b));
  EXPECT_EQ(defect_b, fresh.largest_dynamics_defect(b));
  EXPECT_NE(fresh.constraint_values(), values_at_a);
  ASSERT_FALSE(worst_b.empty());
  EXPECT_EQ(worst_b.front().amount, fresh.worst_violations(b, 3).front().amount);
  // At the current point itself the reports agree with the cache.
  EXPECT_EQ(transcription.constraint_violation(a), fresh.constraint_violation(a));
}

TEST(TranscriptionReports, TorqueMagnitudesAreTheTasksTorqueLimitWhereItOverridesTheUrdf) {
  const Model<double> pendulum = test::pendulum_model(2, /*effort=*/300);
  TrajectoryProblem problem = pendulum_problem();
  Transcription from_urdf(pendulum, problem);
  problem.bounds.torque_limit = VectorX<double>::Constant(2, 5);
  problem.bounds.torque_limit->coeffRef(1) = 0.2;  // below 1: the magnitude is kept at 1
  Transcription from_task(pendulum, problem);
  const VectorX<double> urdf = from_urdf.typical_variable_magnitudes();
  const VectorX<double> task = from_task.typical_variable_magnitudes();
  for (int k = 0; k + 1 < problem.num_knots; ++k) {
    const VariableBlock tau = from_task.variables().torque(k);
    EXPECT_EQ(urdf[tau.offset], 300);
    EXPECT_EQ(task[tau.offset], 5);
    EXPECT_EQ(task[tau.offset + 1], 1);
    EXPECT_EQ(task[from_task.variables().configuration(k).offset], 1);
  }
}

TEST(TranscriptionReports, TheViolationsGradientVanishesAtASymmetricPoseAndMatchesDifferences) {
  // A pendulum hanging straight down whose tip must point straight up at the last knots:
  // at the hanging pose the target's rows have no gradient (a symmetric pose), a little
  // off it they have, and |J^T c| is that of |c|^2 / 2 by central differences.
  const Model<double> pendulum = test::pendulum_model(1);
  TrajectoryProblem problem;
  problem.time_step = 0.05;
  problem.num_knots = 4;
  problem.initial_configuration = VectorX<double>::Zero(1);
  problem.frame_targets.push_back({"tip", 2, Vector3<double>(0, 0, 0.5), {}});
  Transcription transcription(pendulum, problem);
  const VectorX<double> hanging = transcription.initial_guess(VectorX<double>::Zero(1));
  const Transcription::ViolationStationarity at_rest =
      transcription.violation_stationarity(hanging, 1e-8);
  EXPECT_EQ(at_rest.rows, 1);  // the target's z row; dynamics hold hanging still
  EXPECT_DOUBLE_EQ(at_rest.violation_norm, 1.0);
  // z = -0.5 cos q has no derivative at q = 0: the gradient vanishes, ratio 0.
  EXPECT_EQ(at_rest.gradient_norm, 0);
  EXPECT_EQ(at_rest.relative_gradient(), 0);

  VectorX<double> off = hanging;
  const int q2 = transcription.variables().configuration(2).offset;
  off[q2] = 0.1;  // q at knot 0 is fixed; knot 2's is free
  const Transcription::ViolationStationarity moved =
      transcription.violation_stationarity(off, 1e-8);
  EXPECT_GT(moved.relative_gradient(), 1e-4);
  // Central differences of |c|^2 / 2 over the rows violated at `off`, variable by variable.
  const auto half_square = [&](const VectorX<double>& x) {
    transcription.set_point(x);
    const VectorX<double>& g = transcription.constraint_values();
    double sum = 0;
    for (int i = 0; i < g.size(); ++i) {
      const double amount = std::max({0.0, transcription.constraint_lower_bounds()[i] - g[i],
                                      g[i] - transcription.constraint_upper_bounds()[i]});
      if (amount > 1e-8) sum += amount * amount / 2;
    }
    return sum;
  };
  VectorX<double> gradient = VectorX<double>::Zero(off.size());
  for (int j = 0; j < off.size(); ++j) {
    if (transcription.variable_lower_bounds()[j] == transcription.variable_upper_bounds()[j])
      continue;  // fixed: left out of the projected gradient
    VectorX<double> plus = off, minus = off;
    plus[j] += 1e-6;
    minus[j] -= 1e-6;
    gradient[j] = (half_square(plus) - half_square(minus)) / 2e-6;
  }
  EXPECT_NEAR(moved.gradient_norm, gradient.norm(), 1e-6 * gradient.norm());
}

TEST(TrajectoryVariablesChecks, IndicesOutsideTheTrajectoryThrowInEveryBuild) {
  const TrajectoryVariables variables(2, 2, 2, 0, 4);
  EXPECT_NO_THROW(variables.configuration(3));
  EXPECT_THROW(variables.configuration(4), InternalError);
  EXPECT_THROW(variables.velocity(-1), InternalError);
  EXPECT_THROW(variables.torque(3), InternalError);  // the last knot has no controls
  EXPECT_THROW(variables.contact_force(3), InternalError);
  EXPECT_THROW(variables.knot_of(variables.size()), InternalError);
  EXPECT_THROW(variables.knot_of(-1), InternalError);
  EXPECT_THROW(variables.configuration(0).sub(1, 2), InternalError);
  EXPECT_THROW(TrajectoryVariables(2, 2, 2, 0, 1), InputError);
  try {
    variables.torque(3);
  } catch (const InternalError& error) {
    EXPECT_NE(std::string(error.what()).find("knot 3"), std::string::npos) << error.what();
  }
}

TEST(InternalChecks, ABrokenInvariantThrowsInsteadOfAborting) {
  // A writer handed a block of the wrong shape: a bug in a constraint block, which must not
  // take an embedding process (Python) down.
  const std::vector<JacobianBlock> structure{{0, 2, {0, 3}, BlockPattern::Dense}};
  std::vector<double> values(6);
  JacobianWriter writer(structure, values.data());
  EXPECT_THROW(writer.dense(MatrixX<double>::Zero(3, 3)), InternalError);
}

}  // namespace
}  // namespace torq
