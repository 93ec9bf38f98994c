// The same task solved twice in one process gives the same iterates, bit for bit: every
// logged objective and infeasibility, the iteration count, the status and the final point,
// with Ipopt (MUMPS, and torq's KKT solver as its linear solver) and with torq's
// interior-point method. Nothing in a solve may depend on leftover state (caches of a
// transcription, static buffers, the order of a hash map). The same holds for any number of
// threads. Coarse shipped tasks: the iiwa circle (solved to the end by Ipopt, its first 12
// iterations by torq's method) and the ANYmal jump's first 5 iterations at 10 Hz.
#include <gtest/gtest.h>

#include <string>

#include "tasks/coarse_task.hpp"
#include "torq/solvers/solver_settings.hpp"
#include "torq/tasks/solve_task.hpp"
#include "torq/tasks/task.hpp"
#include "torq/transcription/transcription.hpp"

namespace torq {
namespace {

using test::coarse_task;

/// Solves `task` with a fresh transcription from its nominal guess.
SolveResult solve_fresh(const Task& task) {
  Transcription transcription(task.model(), task.problem);
  return solve_task(task, transcription, transcription.initial_guess(task.nominal_configuration));
}

void expect_identical(const SolveResult& first, const SolveResult& second) {
  EXPECT_EQ(first.status, second.status);
  EXPECT_EQ(first.iterations, second.iterations);
  ASSERT_EQ(first.log.size(), second.log.size());
  for (std::size_t i = 0; i < first.log.size(); ++i) {
    // Bit for bit: == on doubles (no tolerance), the wall time aside.
    EXPECT_EQ(first.log[i].iteration, second.log[i].iteration);
    EXPECT_EQ(first.log[i].objective, second.log[i].objective) << "iteration " << i;
    EXPECT_EQ(first.log[i].infeasibility, second.log[i].infeasibility) << "iteration " << i;
  }
  ASSERT_EQ(first.x.size(), second.x.size());
  EXPECT_TRUE((first.x.array() == second.x.array()).all())
      << "largest difference " << (first.x - second.x).lpNorm<Eigen::Infinity>();
  EXPECT_EQ(first.objective, second.objective);
  EXPECT_EQ(first.constraint_violation, second.constraint_violation);
}

struct RepeatCase {
  const char* task;
  int rate;
  int max_iterations;  // enough iterations to leave the start far behind
  SolverBackend solver;
  const char* linear_solver = nullptr;  // unset: the backend's own
};

/// The case's task at its rate, solved by its backend and linear solver.
Task case_task(const RepeatCase& c) {
  Task task = coarse_task(c.task, c.rate);
  task.solver.backend = c.solver;
  task.solver.max_iterations = c.max_iterations;
  if (c.linear_solver) task.solver.linear_solver = c.linear_solver;
  return task;
}

class RepeatedSolve : public ::testing::TestWithParam<RepeatCase> {};

TEST_P(RepeatedSolve, GivesIdenticalIteratesAndSolution) {
  const Task task = case_task(GetParam());
  const SolveResult first = solve_fresh(task);
  ASSERT_GE(first.iterations, 5) << first.message;
  // Again on one transcription solved twice, as a caller that solves again would: the
  // second solve starts where the first left the transcription's cached point.
  Transcription transcription(task.model(), task.problem);
  const VectorX<double> guess = transcription.initial_guess(task.nominal_configuration);
  const SolveResult second = solve_task(task, transcription, guess);
  const SolveResult third = solve_task(task, transcription, guess);
  expect_identical(first, second);
  expect_identical(first, third);
}

// The evaluations split over threads (Transcription::set_threads) sum every Hessian entry
// in one thread's order, and torq's KKT solver pairs each knot's link rows with its state
// the same way on any thread (under both backends), so the thread count changes nothing
// either.
TEST_P(RepeatedSolve, GivesIdenticalIteratesOnAnyNumberOfThreads) {
  Task task = case_task(GetParam());
  task.threads = 1;
  const SolveResult one = solve_fresh(task);
  ASSERT_GE(one.iterations, 5) << one.message;
  task.threads = 3;
  expect_identical(one, solve_fresh(task));
}

INSTANTIATE_TEST_SUITE_P(
    CoarseTasks, RepeatedSolve,
    ::testing::Values(RepeatCase{"iiwa_circle", 30, 3000, SolverBackend::Ipopt},
                      RepeatCase{"iiwa_circle", 30, 3000, SolverBackend::Torq},
                      RepeatCase{"anymal_jump", 10, 5, SolverBackend::Ipopt},
                      RepeatCase{"anymal_jump", 10, 5, SolverBackend::Torq},
                      RepeatCase{"anymal_jump", 10, 5, SolverBackend::Ipopt, kTorqLinearSolver}),
    [](const ::testing::TestParamInfo<RepeatCase>& info) {
      return std::string(info.param.task) +
             (info.param.solver == SolverBackend::Ipopt ? "_ipopt" : "_torq") +
             (info.param.linear_solver ? std::string("_") + info.param.linear_solver
                                       : std::string());
    });

}  // namespace
}  // namespace torq
