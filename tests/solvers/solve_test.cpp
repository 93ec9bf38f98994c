// The one entry for a solve with either backend (solvers/solve.hpp): it runs the backend the
// settings name, and refuses what that backend does not have before any solve.
#include "torq/solvers/solve.hpp"

#include <gtest/gtest.h>

#include <string>

#include "solvers/solver_test_problems.hpp"
#include "torq/common/error.hpp"

namespace torq {
namespace {

using test::SwingUp;

/// Expects check_solver_settings and solve to throw an InputError containing `part`.
void expect_rejected(const SolverSettings& settings, const std::string& part) {
  try {
    check_solver_settings(settings);
    ADD_FAILURE() << "check_solver_settings accepted it";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find(part), std::string::npos) << error.what();
  }
  SwingUp swing_up;
  EXPECT_THROW(solve(swing_up.transcription, swing_up.guess, settings), InputError);
}

TEST(Solve, RunsTheBackendTheSettingsName) {
  SwingUp swing_up;
  SolverSettings settings;
  settings.max_iterations = 300;
  // Ipopt with MUMPS counts no factorizations of torq's KKT solver; torq's method always
  // solves with it.
  const SolveResult ipopt = solve(swing_up.transcription, swing_up.guess, settings);
  ASSERT_TRUE(ipopt.solved()) << ipopt.message;
  EXPECT_FALSE(ipopt.factorizations.has_value());
  settings.backend = SolverBackend::Torq;
  const SolveResult torq = solve(swing_up.transcription, swing_up.guess, settings);
  ASSERT_TRUE(torq.solved()) << torq.message;
  ASSERT_TRUE(torq.factorizations.has_value());
  EXPECT_GE(*torq.factorizations, torq.iterations);
  // The settings both share reach either backend: an iteration limit.
  for (const SolverBackend backend : {SolverBackend::Ipopt, SolverBackend::Torq}) {
    settings.backend = backend;
    settings.max_iterations = 2;
    const SolveResult limited = solve(swing_up.transcription, swing_up.guess, settings);
    EXPECT_EQ(limited.status, SolveStatus::IterationLimit) << solve_status_name(limited.status);
    EXPECT_EQ(limited.iterations, 2);
  }
}

TEST(Solve, IpoptOnlySettingsAreRefusedForTorqsMethodByName) {
  SolverSettings settings;
  settings.backend = SolverBackend::Torq;
  {
    SolverSettings oracle = settings;
    oracle.ipopt.mu_oracle = MuOracle::QualityFunction;
    expect_rejected(oracle, "solver torq: mu_oracle: quality-function is an Ipopt option");
  }
  {
    SolverSettings test = settings;
    test.ipopt.derivative_test = DerivativeTest::FirstOrder;
    expect_rejected(test, "the derivative test");
  }
  {
    SolverSettings mumps = settings;
    mumps.linear_solver = "mumps";
    expect_rejected(mumps, "linear_solver: mumps");
  }
  {
    SolverSettings pass_through = settings;
    pass_through.ipopt.integer_options["max_iter"] = 3;
    expect_rejected(pass_through, "a pass-through option");
  }
  // Probing is torq's own oracle, and torq's linear solver names are both backends'.
  SolverSettings probing = settings;
  probing.ipopt.mu_oracle = MuOracle::Probing;
  probing.linear_solver = kTorqPivotedLinearSolver;
  EXPECT_NO_THROW(check_solver_settings(probing));
  EXPECT_EQ(linear_solver_name(probing), kTorqPivotedLinearSolver);
}

TEST(Solve, TheLinearSolverUnsetIsEachBackendsOwn) {
  SolverSettings settings;
  EXPECT_EQ(linear_solver_name(settings), "mumps");
  settings.backend = SolverBackend::Torq;
  EXPECT_EQ(linear_solver_name(settings), "torq");
  // Ipopt checks its own names.
  SolverSettings ipopt;
  ipopt.linear_solver = "no_such_solver";
  expect_rejected(ipopt, "Ipopt option linear_solver: 'no_such_solver' is not available");
}

}  // namespace
}  // namespace torq
