// Transcription::worst_violations names what a point violates: the constraint block, its
// knot and time, what the row measures, its value and bounds, worst first; then the variable
// bounds, named by the variable (q of a joint, a contact force's component).
#include <gtest/gtest.h>

#include "torq/model/coordinate_names.hpp"
#include "torq/model/robot_library.hpp"
#include "torq/transcription/transcription.hpp"
#include "transcription/test_problems.hpp"

namespace torq {
namespace {

class WorstViolations : public ::testing::TestWithParam<DynamicsFormulation> {
 protected:
  WorstViolations() : anymal_(load_robot("anymal_b")), nominal_(test::anymal_standing(anymal_)) {
    problem_.dynamics = GetParam();
    problem_.time_step = 0.05;
    problem_.num_knots = 6;
    for (const char* foot : test::kAnymalFeet)
      problem_.contacts.push_back(
          test::point_contact_at(anymal_.model, nominal_, foot, {0, 1, 2, 3, 4, 5}));
  }
  Robot anymal_;
  VectorX<double> nominal_;
  TrajectoryProblem problem_;
};

TEST_P(WorstViolations, NameTheRowAndTheBoundThatAreViolatedMost) {
  Transcription transcription(anymal_.model, problem_);
  VectorX<double> x = transcription.initial_guess(nominal_);
  // A torque far off at knot 3 makes one dynamics row of knot 3 the worst (directly in the
  // inverse formulation's generalized force; through the acceleration in the forward one's
  // velocity defect), and a knee far beyond its limit at knot 2 the worst bound.
  const int knee = anymal_.model.find_joint("LF_KFE");
  ASSERT_GT(knee, 0);
  const int knee_v = anymal_.model.idx_v[knee], knee_q = anymal_.model.idx_q[knee];
  x[transcription.variables().torque(3).offset + knee_v - anymal_.model.first_actuated_dof()] = 1e4;
  x[transcription.variables().configuration(2).offset + knee_q] =
      anymal_.model.upper_position_limit[knee_q] + 50;

  const std::vector<Transcription::Violation> violations =
      transcription.worst_violations(x, 3, 1e-9);
  ASSERT_FALSE(violations.empty());
  const Transcription::Violation& worst = violations.front();
  EXPECT_FALSE(worst.bound);
  EXPECT_EQ(worst.where,
            std::string(dynamics_formulation_name(GetParam())) + " dynamics defect at knot 3");
  if (GetParam() == DynamicsFormulation::Inverse)
    EXPECT_EQ(worst.row, "generalized force " + velocity_coordinate_name(anymal_.model, knee_v));
  else  // the torque accelerates the whole leg and the base: some velocity row
    EXPECT_TRUE(worst.row.starts_with("velocity ")) << worst.row;
  EXPECT_EQ(velocity_coordinate_name(anymal_.model, knee_v), "LF_KFE");
  EXPECT_EQ(worst.knot, 3);
  EXPECT_DOUBLE_EQ(worst.time, 0.15);
  EXPECT_GT(worst.amount, 1e2);
  EXPECT_DOUBLE_EQ(worst.amount, std::abs(worst.value));  // an equality row: bounds [0, 0]

  int rows = 0, bounds = 0;
  for (std::size_t i = 0; i < violations.size(); ++i) {
    (violations[i].bound ? bounds : rows)++;
    if (i > 0 && violations[i].bound == violations[i - 1].bound) {
      EXPECT_LE(violations[i].amount, violations[i - 1].amount) << "worst first";
    }
  }
  EXPECT_EQ(rows, 3);  // at most `count` of each kind
  // The torque beyond its effort limit, then the knee beyond its position limit.
  ASSERT_EQ(bounds, 2);
  const Transcription::Violation& torque = violations[violations.size() - 2];
  EXPECT_TRUE(torque.bound);
  EXPECT_EQ(torque.where, "variable bounds at knot 3");
  EXPECT_EQ(torque.row, "tau LF_KFE");
  EXPECT_DOUBLE_EQ(torque.value, 1e4);
  EXPECT_NEAR(torque.amount, 1e4 - anymal_.model.effort_limit[knee_v], 1e-9);
  const Transcription::Violation& bound = violations.back();
  EXPECT_TRUE(bound.bound);
  EXPECT_EQ(bound.where, "variable bounds at knot 2");
  EXPECT_EQ(bound.row, "q LF_KFE");
  EXPECT_NEAR(bound.amount, 50, 1e-9);
  EXPECT_DOUBLE_EQ(bound.upper, anymal_.model.upper_position_limit[knee_q]);
}

TEST_P(WorstViolations, NameTheBaseAndTheContactForces) {
  Transcription transcription(anymal_.model, problem_);
  EXPECT_EQ(transcription.variable_name(transcription.variables().configuration(1).offset + 2),
            "q base z");
  EXPECT_EQ(transcription.variable_name(transcription.variables().velocity(1).offset + 5),
            "v base angular z");
  const int lambda = transcription.variables().contact_force(1).offset;
  EXPECT_EQ(transcription.variable_name(lambda), "lambda LF_FOOT x");
  EXPECT_EQ(transcription.variable_name(lambda + 5), "lambda RF_FOOT z");
}

TEST_P(WorstViolations, NothingAtAFeasiblePointOrBelowTheThreshold) {
  Transcription transcription(anymal_.model, problem_);
  const VectorX<double> x = transcription.initial_guess(nominal_);
  // Standing still without contact forces violates the dynamics (gravity), by about g h in
  // the forward formulation's velocity rows and the weight in the inverse one's forces.
  EXPECT_FALSE(transcription.worst_violations(x, 5, 0).empty());
  EXPECT_TRUE(transcription.worst_violations(x, 5, 1e6).empty());
  EXPECT_TRUE(transcription.worst_violations(x, 0, 0).empty());
}

INSTANTIATE_TEST_SUITE_P(BothFormulations, WorstViolations,
                         ::testing::Values(DynamicsFormulation::Inverse,
                                           DynamicsFormulation::Forward),
                         [](const ::testing::TestParamInfo<DynamicsFormulation>& info) {
                           return std::string(dynamics_formulation_name(info.param));
                         });

}  // namespace
}  // namespace torq
