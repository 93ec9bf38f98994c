// Tasks that no trajectory satisfies, seen before solving: a target beyond the reach of its
// chain (the bound checked against forward kinematics at random configurations), and
// placements that a fixed initial or final configuration contradicts.
#include "torq/transcription/evident_infeasibility.hpp"

#include <gtest/gtest.h>

#include <random>

#include "torq/algorithms/kinematics.hpp"
#include "torq/common/error.hpp"
#include "torq/model/data.hpp"
#include "torq/model/robot_library.hpp"
#include "torq/transcription/transcription.hpp"
#include "transcription/test_problems.hpp"

namespace torq {
namespace {

/// Expects building a transcription of `problem` to throw an InputError containing `parts`.
void expect_rejected(const Model<double>& model, const TrajectoryProblem& problem,
                     std::initializer_list<std::string> parts) {
  try {
    Transcription transcription(model, problem);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& error) {
    for (const std::string& part : parts)
      EXPECT_NE(std::string(error.what()).find(part), std::string::npos) << error.what();
  }
}

TrajectoryProblem short_problem(int num_knots = 5) {
  TrajectoryProblem problem;
  problem.num_knots = num_knots;
  problem.time_step = 0.05;
  return problem;
}

TEST(ChainReach, IsExactForAStraightPendulumAndBoundsTheIiwaAtRandomConfigurations) {
  const Model<double> pendulum = test::pendulum_model(2);
  const ChainReach straight = chain_reach(pendulum, pendulum.frame_index("tip"));
  EXPECT_DOUBLE_EQ(straight.radius, 1.0);  // two rods of 0.5 m
  EXPECT_TRUE(straight.anchor.isZero(0));

  const Robot iiwa = load_robot("iiwa14");
  const int ee = iiwa.model.frame_index("iiwa_link_ee");
  const ChainReach reach = chain_reach(iiwa.model, ee);
  Data<double> data(iiwa.model);
  std::mt19937 random(16);
  double farthest = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    VectorX<double> q(iiwa.model.nq);
    for (int i = 0; i < q.size(); ++i)
      q[i] = std::uniform_real_distribution<double>(iiwa.model.lower_position_limit[i],
                                                    iiwa.model.upper_position_limit[i])(random);
    forward_kinematics(iiwa.model, data, q);
    farthest = std::max(farthest,
                        (frame_placement(iiwa.model, data, ee).translation - reach.anchor).norm());
  }
  EXPECT_LE(farthest, reach.radius);
  // Straight up at q = 0, the arm reaches its bound: the bound is the reach itself here.
  forward_kinematics(iiwa.model, data, VectorX<double>::Zero(iiwa.model.nq));
  EXPECT_NEAR((frame_placement(iiwa.model, data, ee).translation - reach.anchor).norm(),
              reach.radius, 1e-9);

  const Robot anymal = load_robot("anymal_b");
  EXPECT_TRUE(std::isinf(chain_reach(anymal.model, anymal.model.frame_index("LF_FOOT")).radius));
}

TEST(EvidentInfeasibility, ATargetBeyondTheChainsReachIsAnError) {
  const Model<double> pendulum = test::pendulum_model(2);
  TrajectoryProblem problem = short_problem();
  problem.frame_targets.push_back({"tip", 4, Vector3<double>(0, 0, -1.0), {}});
  EXPECT_NO_THROW(Transcription(pendulum, problem));  // straight down: just reachable
  problem.frame_targets.push_back({"tip", 3, Vector3<double>(0.8, 0, -0.8), {}});
  expect_rejected(pendulum, problem,
                  {"frame_targets[1]", "'tip'", "knot 3 (t = 0.15 s)", "1.13137 m",
                   "beyond the chain's reach (at most 1 m"});
}

TEST(EvidentInfeasibility, AStanceThatTheInitialOrFinalConfigurationContradictsIsAnError) {
  const Model<double> pendulum = test::pendulum_model(2);
  const VectorX<double> fixed = VectorX<double>::Constant(2, 0.3);
  TrajectoryProblem problem = short_problem();
  problem.final_configuration = fixed;
  // In stance at knot 3, the last but one, where v_M = 0 makes the final configuration hold.
  problem.contacts.push_back(test::point_contact_at(pendulum, fixed, "tip", {1, 2, 3}));
  EXPECT_NO_THROW(Transcription(pendulum, problem));
  problem.contacts[0].stances[0].position.z() += 0.05;
  expect_rejected(pendulum, problem,
                  {"contacts[0].stances[0]", "contact 'tip'", "knot 3 (t = 0.15 s)",
                   "final configuration", "0.05 m away"});
  // The same stance at knots 1-2 only: nothing fixes the configuration there.
  problem.contacts[0].stances[0].knots = {1, 2};
  EXPECT_NO_THROW(Transcription(pendulum, problem));

  problem = short_problem();
  problem.initial_configuration = fixed;
  problem.frame_targets.push_back(
      {"tip", 0, test::frame_position(pendulum, fixed, "tip") + Vector3<double>(0.02, 0, 0), {}});
  expect_rejected(pendulum, problem,
                  {"frame_targets[0]", "knot 0 (t = 0 s)", "initial configuration puts it at"});
}

}  // namespace
}  // namespace torq
