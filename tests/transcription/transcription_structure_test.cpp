// The layout of a transcription: the order of the decision variables (FORMULATION.md), the
// bounds that encode limits, boundary conditions and the contact schedule, the stacked
// constraint blocks, the formulation switch, and the errors for an inconsistent problem.
#include <gtest/gtest.h>

#include <limits>

#include "torq/common/error.hpp"
#include "torq/transcription/transcription.hpp"
#include "transcription/test_problems.hpp"

namespace torq {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

VectorX<double> pair(double a, double b) {
  VectorX<double> v(2);
  v << a, b;
  return v;
}

TrajectoryProblem pendulum_problem(const Model<double>& model) {
  TrajectoryProblem problem;
  problem.num_knots = 4;
  problem.time_step = 0.1;
  problem.contacts.push_back(
      test::point_contact_at(model, VectorX<double>::Constant(2, 0.3), "tip", {1, 3}));
  return problem;
}

TEST(TranscriptionLayout, VariablesFollowTheKnotOrderOfTheFormulation) {
  const Model<double> model = test::pendulum_model(2);
  Transcription transcription(model, pendulum_problem(model));
  const TrajectoryVariables& variables = transcription.variables();
  // Per knot q (2), v (2), tau (2), lambda (3); the last knot has q and v only.
  EXPECT_EQ(variables.configuration(0), (VariableBlock{0, 2}));
  EXPECT_EQ(variables.velocity(0), (VariableBlock{2, 2}));
  EXPECT_EQ(variables.torque(0), (VariableBlock{4, 2}));
  EXPECT_EQ(variables.contact_force(0), (VariableBlock{6, 3}));
  EXPECT_EQ(variables.configuration(1), (VariableBlock{9, 2}));
  EXPECT_EQ(variables.velocity(3), (VariableBlock{29, 2}));
  EXPECT_EQ(transcription.num_variables(), 31);

  const VectorX<double> x = VectorX<double>::LinSpaced(31, 0, 30);
  const Trajectory trajectory = variables.unpack(x);
  ASSERT_EQ(trajectory.q.size(), 4u);
  ASSERT_EQ(trajectory.tau.size(), 3u);
  EXPECT_EQ(trajectory.lambda[1], Vector3<double>(15, 16, 17));
  EXPECT_EQ(variables.pack(trajectory), x);
}

TEST(TranscriptionLayout, BoundsEncodeLimitsBoundaryConditionsAndTheContactSchedule) {
  const Model<double> model = test::pendulum_model(2, 7.0);
  TrajectoryProblem problem = pendulum_problem(model);
  problem.initial_configuration = pair(0.1, 0.2);
  problem.bounds.velocity_limit = pair(3, 4);
  Transcription transcription(model, problem);
  const TrajectoryVariables& variables = transcription.variables();
  const VectorX<double>& lower = transcription.variable_lower_bounds();
  const VectorX<double>& upper = transcription.variable_upper_bounds();
  auto lower_of = [&](VariableBlock b) { return VectorX<double>(segment(lower, b)); };
  auto upper_of = [&](VariableBlock b) { return VectorX<double>(segment(upper, b)); };

  EXPECT_EQ(lower_of(variables.configuration(0)), pair(0.1, 0.2));  // q_1 fixed
  EXPECT_EQ(upper_of(variables.configuration(0)), pair(0.1, 0.2));
  EXPECT_EQ(lower_of(variables.configuration(2)), pair(-10, -10));  // URDF limits
  EXPECT_EQ(upper_of(variables.configuration(2)), pair(10, 10));
  for (int k : {0, 3}) {  // v_1 = v_M = 0
    EXPECT_TRUE(lower_of(variables.velocity(k)).isZero(0));
    EXPECT_TRUE(upper_of(variables.velocity(k)).isZero(0));
  }
  EXPECT_EQ(upper_of(variables.velocity(1)), pair(3, 4));  // overridden
  EXPECT_EQ(lower_of(variables.velocity(1)), pair(-3, -4));
  EXPECT_EQ(upper_of(variables.torque(2)), pair(7, 7));  // effort limit
  // Stance at knot 1: f_z >= 0, the rest free; knots 0 and 2 are not in stance: lambda = 0.
  EXPECT_EQ(lower_of(variables.contact_force(1)), Vector3<double>(-kInfinity, -kInfinity, 0));
  EXPECT_EQ(upper_of(variables.contact_force(1)), Vector3<double>::Constant(kInfinity));
  for (int k : {0, 2}) {
    EXPECT_TRUE(lower_of(variables.contact_force(k)).isZero(0));
    EXPECT_TRUE(upper_of(variables.contact_force(k)).isZero(0));
  }
}

TEST(TranscriptionLayout, BlocksAreStackedBySetAndOnlyTheDefectsDependOnTheFormulation) {
  const Model<double> model = test::pendulum_model(2);
  TrajectoryProblem problem = pendulum_problem(model);
  problem.frame_targets.push_back({"tip", 3, Vector3<double>(0, 0, 1), {}});
  problem.dynamics = DynamicsFormulation::Forward;
  Transcription forward(model, problem);
  problem.dynamics = DynamicsFormulation::Inverse;
  Transcription inverse(model, problem);

  const auto blocks = forward.constraint_blocks();
  std::vector<std::string> names;
  for (const auto& block : blocks) names.push_back(block.name);
  const std::vector<std::string> expected = {
      "forward dynamics defect at knot 0",         "forward dynamics defect at knot 1",
      "forward dynamics defect at knot 2",         "target position of frame 'tip' at knot 3",
      "contact position of frame 'tip' at knot 1", "contact position of frame 'tip' at knot 3",
      "friction pyramid of frame 'tip' at knot 1",  // knot 3 has no force
  };
  EXPECT_EQ(names, expected);
  EXPECT_EQ(forward.num_constraints(), 3 * 4 + 3 * 3 + 4);
  // The friction rows are inequalities g <= 0, the others equalities.
  EXPECT_EQ(forward.constraint_lower_bounds()[21], -kInfinity);
  EXPECT_EQ(forward.constraint_upper_bounds()[21], 0);
  EXPECT_EQ(forward.constraint_lower_bounds()[20], 0);

  EXPECT_EQ(inverse.num_variables(), forward.num_variables());
  EXPECT_EQ(inverse.num_constraints(), forward.num_constraints());
  EXPECT_EQ(inverse.variable_lower_bounds(), forward.variable_lower_bounds());
  EXPECT_EQ(inverse.constraint_lower_bounds(), forward.constraint_lower_bounds());
  EXPECT_EQ(inverse.constraint_blocks()[0].name, "inverse dynamics defect at knot 0");
  EXPECT_EQ(inverse.constraint_blocks()[3].name, blocks[3].name);
}

TEST(TranscriptionLayout, InitialGuessIsTheConfigurationAtEveryKnotAndZerosElsewhere) {
  const Model<double> model = test::pendulum_model(2);
  Transcription transcription(model, pendulum_problem(model));
  const Trajectory guess =
      transcription.variables().unpack(transcription.initial_guess(pair(0.5, -0.5)));
  for (const VectorX<double>& q : guess.q) EXPECT_EQ(q, pair(0.5, -0.5));
  for (const VectorX<double>& v : guess.v) EXPECT_TRUE(v.isZero(0));
  for (const VectorX<double>& tau : guess.tau) EXPECT_TRUE(tau.isZero(0));
  for (const VectorX<double>& lambda : guess.lambda) EXPECT_TRUE(lambda.isZero(0));
}

TEST(TranscriptionLayout, BlocksOverFixedVariablesOnlyAreCheckedAndLeftOut) {
  const Model<double> model = test::pendulum_model(2);
  const VectorX<double> start = pair(0.3, 0.3);
  TrajectoryProblem problem = pendulum_problem(model);
  problem.contacts[0].stances[0].knots = {0, 1};  // at the start configuration
  problem.initial_configuration = start;
  Transcription transcription(model, problem);
  for (const auto& block : transcription.constraint_blocks())
    EXPECT_EQ(block.name.find("contact position of frame 'tip' at knot 0"), std::string::npos);
  EXPECT_EQ(transcription.constraint_blocks().size(), 3u + 1u + 2u);  // defects, contact, friction

  // No longer where the start puts the tip: named before the constant block's own check
  // (evident_infeasibility.hpp), by the stance and the configuration that contradicts it.
  problem.contacts[0].stances[0].position.x() += 0.01;
  try {
    Transcription inconsistent(model, problem);
    ADD_FAILURE() << "no error for a violated constant block";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("contacts[0].stances[0]: contact 'tip' rests at ["),
              std::string::npos)
        << error.what();
    EXPECT_NE(
        std::string(error.what()).find("at knot 0 (t = 0 s), where the initial configuration"),
        std::string::npos)
        << error.what();
  }
}

/// Expects an InputError whose message contains `field`.
template <typename F>
void expect_input_error(const F& build, const std::string& field) {
  try {
    build();
    ADD_FAILURE() << "no error for " << field;
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find(field), std::string::npos) << error.what();
  }
}

int count_blocks(const Transcription& transcription, const std::string& name) {
  int count = 0;
  for (const Transcription::BlockRows& block : transcription.constraint_blocks())
    count += block.name.find(name) != std::string::npos;
  return count;
}

// v = 0 at the last knot makes q_M = q_{M-1}: a placement held at both is one constraint.
TEST(TranscriptionLayout, APlacementAtTheLastTwoKnotsIsOneConstraint) {
  const Model<double> model = test::pendulum_model(2);
  TrajectoryProblem problem = pendulum_problem(model);  // 4 knots, tip in stance at 1 and 3
  const Transcription at_one_and_three(model, problem);
  problem.contacts[0].stances[0].knots = {1, 2, 3};
  const Transcription at_one_to_three(model, problem);
  EXPECT_EQ(count_blocks(at_one_and_three, "contact position of frame 'tip'"), 2);
  EXPECT_EQ(count_blocks(at_one_to_three, "contact position of frame 'tip'"), 2);
  EXPECT_EQ(count_blocks(at_one_to_three, "contact position of frame 'tip' at knot 3"), 0);

  // A target at the last knot elsewhere than the contact before it cannot be met.
  problem.contacts[0].stances[0].knots = {1, 2};
  problem.frame_targets.push_back({"tip", 3, Vector3<double>(0.3, 0, -0.8), {}});
  expect_input_error([&] { Transcription transcription(model, problem); },
                     "at the last knot differs from the contact at the knot before it");
}

TEST(TranscriptionLayout, InconsistentProblemsAreInputErrorsNamingTheField) {
  const Model<double> model = test::pendulum_model(2);
  auto with = [&](auto change) {
    return [&model, change] {
      TrajectoryProblem problem = pendulum_problem(model);
      change(problem);
      Transcription transcription(model, problem);
    };
  };
  expect_input_error(with([](TrajectoryProblem& p) { p.num_knots = 1; }), "num_knots");
  expect_input_error(with([](TrajectoryProblem& p) { p.time_step = 0; }), "time_step");
  expect_input_error(with([](TrajectoryProblem& p) { p.contacts[0].frame = "nose"; }),
                     "contacts[0].frame: unknown frame 'nose'");
  expect_input_error(with([](TrajectoryProblem& p) { p.contacts[0].stances[0].knots = {4}; }),
                     "contacts[0].stances[0].knots");
  expect_input_error(
      with([](TrajectoryProblem& p) { p.contacts[0].stances.push_back(p.contacts[0].stances[0]); }),
      "contacts[0].stances[1].knots: knot");
  expect_input_error(with([](TrajectoryProblem& p) {
                       p.frame_targets.push_back({"tip", -1, Vector3<double>::Zero(), {}});
                     }),
                     "frame_targets[0].knot");
  expect_input_error(with([](TrajectoryProblem& p) {
                       p.frame_targets.push_back({"hand", 1, Vector3<double>::Zero(), {}});
                     }),
                     "frame_targets[0].frame");
  expect_input_error(with([](TrajectoryProblem& p) {
                       p.frame_targets.push_back({"tip", 1, {}, {}});
                     }),
                     "frame_targets[0]: expected a position, a rotation or both");
  expect_input_error(with([](TrajectoryProblem& p) {
                       p.contacts[0].type = ContactType::Surface;
                       p.contacts[0].sole_half_length_y = 0;
                     }),
                     "contacts[0].sole_half_length");
  expect_input_error(
      with([](TrajectoryProblem& p) { p.initial_configuration = VectorX<double>::Zero(3); }),
      "initial_configuration: expected 2 entries, got 3");
  expect_input_error(
      with([](TrajectoryProblem& p) { p.bounds.torque_limit = VectorX<double>::Zero(1); }),
      "bounds.torque_limit");
}

}  // namespace
}  // namespace torq
