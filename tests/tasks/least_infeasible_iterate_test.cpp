// A solve that stops before it succeeds writes its least infeasible iterate, not Ipopt's
// last one: the full ANYmal jump's first Newton step raises the infeasibility (299 -> 487,
// Ipopt 3.11.9 with MUMPS), so one iteration must return the starting iterate.
#include <gtest/gtest.h>

#include "torq/solvers/ipopt/ipopt_solver.hpp"
#include "torq/tasks/task.hpp"

namespace torq {
namespace {

TEST(LeastInfeasibleIterate, IsWhatAnUnfinishedSolveReturns) {
  Task task = load_task(std::string(TORQ_SOURCE_DIR) + "/tasks/anymal_jump.yaml");
  Transcription transcription(task.model(), task.problem);
  const VectorX<double> guess = transcription.initial_guess(task.nominal_configuration);
  const double guess_violation = transcription.constraint_violation(guess);
  task.solver.max_iterations = 1;
  const SolveResult result = solve_with_ipopt(transcription, guess, task.solver);
  ASSERT_EQ(result.status, SolveStatus::IterationLimit);
  ASSERT_EQ(result.log.size(), 2u);
  // The premise: the last iterate is the worse one.
  ASSERT_GT(result.log[1].infeasibility, result.log[0].infeasibility);
  EXPECT_NE(result.message.find("least infeasible iterate, iteration 0"), std::string::npos)
      << result.message;
  EXPECT_LE(result.constraint_violation, 1.01 * guess_violation);
  EXPECT_DOUBLE_EQ(result.constraint_violation, transcription.constraint_violation(result.x));
  // Iteration 0 is the guess moved inside its bounds (Ipopt's bound_push), fixed variables
  // kept where they were.
  for (Eigen::Index i = 0; i < guess.size(); ++i) {
    if (transcription.variable_lower_bounds()[i] == transcription.variable_upper_bounds()[i]) {
      ASSERT_EQ(result.x[i], guess[i]) << "fixed variable " << i;
    }
  }
  EXPECT_LT((result.x - guess).lpNorm<Eigen::Infinity>(), 0.1);
}

}  // namespace
}  // namespace torq
