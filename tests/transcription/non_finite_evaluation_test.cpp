// Transcription::describe_non_finite_evaluation names where a NaN or an infinity comes from:
// the variable, or the first block (its knot and time, the row) whose values, derivatives or
// second derivatives are not finite; nothing when all are finite.
#include <gtest/gtest.h>

#include <limits>

#include "torq/transcription/transcription.hpp"
#include "transcription/test_problems.hpp"

namespace torq {
namespace {

class NonFiniteEvaluation : public ::testing::TestWithParam<DynamicsFormulation> {
 protected:
  NonFiniteEvaluation() : model_(test::pendulum_model(2)) {
    problem_.num_knots = 6;
    problem_.time_step = 0.02;
    problem_.dynamics = GetParam();
    problem_.minimize_effort = true;
  }
  Model<double> model_;
  TrajectoryProblem problem_;
};

TEST_P(NonFiniteEvaluation, NothingWhenEverythingIsFinite) {
  Transcription transcription(model_, problem_);
  transcription.set_point(VectorX<double>::Constant(transcription.num_variables(), 0.3));
  const VectorX<double> multipliers = VectorX<double>::Ones(transcription.num_constraints());
  EXPECT_EQ(transcription.describe_non_finite_evaluation(1.0, &multipliers), "");
}

TEST_P(NonFiniteEvaluation, NamesTheVariable) {
  Transcription transcription(model_, problem_);
  VectorX<double> x = VectorX<double>::Zero(transcription.num_variables());
  const int variable = transcription.variables().velocity(4).offset + 1;
  x[variable] = std::numeric_limits<double>::quiet_NaN();
  transcription.set_point(x);
  EXPECT_EQ(transcription.describe_non_finite_evaluation(),
            "decision variable " + std::to_string(variable) + " at knot 4 (t = 0.08 s) is nan");
}

TEST_P(NonFiniteEvaluation, NamesTheBlockItsKnotAndRow) {
  // A speed whose square overflows: the Coriolis terms of the dynamics at knot 3 are
  // infinite, while the configuration defect of knot 2 (q_3 = q_2 + h v_3) is still finite.
  Transcription transcription(model_, problem_);
  VectorX<double> x = VectorX<double>::Zero(transcription.num_variables());
  x.segment(transcription.variables().velocity(3).offset, 2).setConstant(1e200);
  transcription.set_point(x);
  const std::string where = transcription.describe_non_finite_evaluation();
  const std::string block = GetParam() == DynamicsFormulation::Inverse
                                ? "the inverse dynamics defect at knot "
                                : "the forward dynamics defect at knot ";
  EXPECT_TRUE(where.starts_with(block)) << where;
  EXPECT_NE(where.find("t = 0.0"), std::string::npos) << where;
  EXPECT_NE(where.find(", row "), std::string::npos) << where;
}

INSTANTIATE_TEST_SUITE_P(BothFormulations, NonFiniteEvaluation,
                         ::testing::Values(DynamicsFormulation::Inverse,
                                           DynamicsFormulation::Forward),
                         [](const auto& info) {
                           return info.param == DynamicsFormulation::Inverse ? "Inverse"
                                                                             : "Forward";
                         });

}  // namespace
}  // namespace torq
