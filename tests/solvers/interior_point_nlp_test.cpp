// The interior-point method's view of a transcription: here, the bounds it moves away from a
// point that has come too close to them (Ipopt's slack_move).
#include "solvers/interior_point/interior_point_nlp.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "solvers/solver_test_problems.hpp"

namespace torq::detail {
namespace {

TEST(InteriorPointNlp, MovesOnlyTheBoundsThePointIsTooCloseTo) {
  const Model<double> pendulum = test::pendulum_model(1, test::kSwingUpTorqueLimit);
  Transcription transcription(pendulum, test::swing_up_problem(DynamicsFormulation::Inverse, 11));
  const VectorX<double> guess = transcription.initial_guess(VectorX<double>::Zero(1));
  InteriorPointNlp nlp(transcription, guess);
  const VectorX<double> lower = nlp.variable_lower(), upper = nlp.variable_upper();
  int at_lower = -1, at_upper = -1;
  for (int i = 0; i < nlp.num_variables(); ++i) {
    if (at_lower < 0 && std::isfinite(lower[i]))
      at_lower = i;
    else if (at_upper < 0 && std::isfinite(upper[i]))
      at_upper = i;
  }
  ASSERT_GE(at_lower, 0);
  ASSERT_GE(at_upper, 0);
  // Every variable midway between its bounds (or at 0), but one on its lower bound and one
  // a hair below its upper bound.
  VectorX<double> x = VectorX<double>::Zero(nlp.num_variables());
  for (int i = 0; i < x.size(); ++i)
    if (std::isfinite(lower[i]) && std::isfinite(upper[i])) x[i] = (lower[i] + upper[i]) / 2;
  x[at_lower] = lower[at_lower];
  x[at_upper] = upper[at_upper] - 1e-300;
  const VectorX<double> s =
      (nlp.inequality_lower().cwiseMax(-1e3) + nlp.inequality_upper().cwiseMin(1e3)) / 2;
  const double smallest = std::numeric_limits<double>::epsilon() * 1e-3, move = 1e-12;
  EXPECT_EQ(nlp.move_bounds_away(x, s, smallest, move), 2);
  // Out to move max(1, |bound|), up to the rounding of a bound of that size.
  const double to_lower = move * std::max(1.0, std::abs(lower[at_lower]));
  const double to_upper = move * std::max(1.0, std::abs(upper[at_upper]));
  EXPECT_NEAR(x[at_lower] - nlp.variable_lower()[at_lower], to_lower, 1e-3 * to_lower);
  EXPECT_NEAR(nlp.variable_upper()[at_upper] - x[at_upper], to_upper, 1e-3 * to_upper);
  for (int i = 0; i < x.size(); ++i) {
    if (i != at_lower) {
      EXPECT_EQ(nlp.variable_lower()[i], lower[i]) << i;
    }
    if (i != at_upper) {
      EXPECT_EQ(nlp.variable_upper()[i], upper[i]) << i;
    }
  }
  // Now far enough from every bound: nothing moves again.
  EXPECT_EQ(nlp.move_bounds_away(x, s, smallest, move), 0);
}

}  // namespace
}  // namespace torq::detail
