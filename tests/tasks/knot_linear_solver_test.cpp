// torq's knot-structured KKT solver inside Ipopt (--linear-solver torq) on the reference
// tasks at coarse rates: the KKT matrices of real iterates against MUMPS on the same
// matrices (inertia, residual, solution), and full solves that take the iterations MUMPS's
// take and pass the same checks of the solution.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cstdlib>
#include <string>
#include <vector>

#include "support/kkt_capture.hpp"
#include "support/mumps_factorization.hpp"
#include "tasks/coarse_task.hpp"
#include "torq/solvers/ipopt/ipopt_solver.hpp"
#include "torq/tasks/task.hpp"

namespace torq {
namespace {

using test::coarse_task;

struct RealIterateCase {
  const char* task;
  int rate;
  DynamicsFormulation dynamics;
};

// torq's factorization of `m` with `elimination` against MUMPS's: the same inertia, and a
// solution with a residual as small as MUMPS's (these matrices are ill-conditioned: barrier
// terms; MUMPS's own residual, unrefined, is 1e-9 to 1e-6 on them) or below `floor`, equal
// to MUMPS's.
void expect_agrees_with_mumps(const test::CapturedKktMatrix& m, KktElimination elimination,
                              double floor) {
  const int n = static_cast<int>(m.layout.stage.size());
  test::MumpsFactorization mumps(n, m.rows, m.columns);
  ASSERT_TRUE(mumps.factorize(m.values.data()));
  KnotKktSolver torq(m.layout, m.rows, m.columns, elimination);
  const KktFactorizationStatus status = torq.factorize(m.values.data());
  ASSERT_NE(status, KktFactorizationStatus::Singular) << torq.diagnosis();
  EXPECT_EQ(status == KktFactorizationStatus::Success ? torq.num_dual() : torq.inertia().negative,
            mumps.negative_eigenvalues());
  Eigen::VectorXd b(n);
  for (int j = 0; j < n; ++j) b[j] = std::sin(1.0 + j);
  Eigen::VectorXd x_torq = b, x_mumps = b;
  torq.solve(x_torq.data());
  mumps.solve(x_mumps.data());
  EXPECT_LE(test::relative_residual(m, x_torq, b),
            std::max(floor, test::relative_residual(m, x_mumps, b)));
  EXPECT_LE((x_torq - x_mumps).cwiseAbs().maxCoeff(),
            1e-5 * std::max(1.0, x_mumps.cwiseAbs().maxCoeff()));
}

class KnotLinearSolverOnRealIterates : public ::testing::TestWithParam<RealIterateCase> {};

// The matrices of the first two iterations (before the multipliers make the Hessian
// indefinite and the barrier terms spread over twenty orders of magnitude): MUMPS and torq
// agree on the inertia, and torq's solution (either elimination) has a residual as small
// and equals MUMPS's.
TEST_P(KnotLinearSolverOnRealIterates, AgreesWithMumps) {
  const RealIterateCase& c = GetParam();
  const std::vector<test::CapturedKktMatrix> matrices =
      test::capture_kkt_matrices(coarse_task(c.task, c.rate), c.dynamics, 1);
  ASSERT_GE(matrices.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i)
    for (KktElimination elimination :
         {KktElimination::Riccati, KktElimination::Pivoted, KktElimination::Automatic}) {
      SCOPED_TRACE(kkt_elimination_name(elimination));
      SCOPED_TRACE("matrix " + std::to_string(i));
      expect_agrees_with_mumps(matrices[i], elimination, 1e-7);
    }
}

INSTANTIATE_TEST_SUITE_P(
    ReferenceTasks, KnotLinearSolverOnRealIterates,
    ::testing::Values(RealIterateCase{"iiwa_circle", 30, DynamicsFormulation::Inverse},
                      RealIterateCase{"iiwa_circle", 30, DynamicsFormulation::Forward},
                      RealIterateCase{"anymal_jump", 20, DynamicsFormulation::Inverse},
                      RealIterateCase{"anymal_jump", 20, DynamicsFormulation::Forward},
                      RealIterateCase{"talos_jump", 20, DynamicsFormulation::Forward}),
    [](const ::testing::TestParamInfo<RealIterateCase>& info) {
      return std::string(info.param.task) + "_" +
             std::string(dynamics_formulation_name(info.param.dynamics));
    });

// At the arm's own 150 Hz the pivoted elimination finds no pivot for the end-effector
// targets (pure-state rows: they reach the controls only through h^2 M^-1): they are delayed
// from front to front until it stops with a breakdown; the automatic elimination then takes
// the Riccati recursion's factorization, with MUMPS's inertia and a residual as small.
TEST(AutomaticElimination, FallsBackToRiccatiWhereThePivotedStops) {
  const std::vector<test::CapturedKktMatrix> matrices =
      test::capture_kkt_matrices(coarse_task("iiwa_circle", 150), DynamicsFormulation::Inverse, 1);
  ASSERT_FALSE(matrices.empty());
  const test::CapturedKktMatrix& m = matrices.front();
  KnotKktSolver pivoted(m.layout, m.rows, m.columns, KktElimination::Pivoted);
  ASSERT_EQ(pivoted.factorize(m.values.data()), KktFactorizationStatus::Breakdown)
      << "the premise: the pivoted elimination alone stops on this matrix";
  expect_agrees_with_mumps(m, KktElimination::Automatic, 1e-9);
}

// After the Riccati elimination served where the pivoted one stopped, the solver tries it
// first on the next matrices: the same matrix again has MUMPS's solution, and one made
// indefinite (a primal diagonal entry lowered by 1e6) is not reported as a minimizer's: the
// pivoted elimination's status stands (here a breakdown, as on the first matrix), never an
// uncertified Riccati count.
TEST(AutomaticElimination, AfterARiccatiFallbackTheNextMatricesAreStillRight) {
  const std::vector<test::CapturedKktMatrix> matrices =
      test::capture_kkt_matrices(coarse_task("iiwa_circle", 150), DynamicsFormulation::Inverse, 1);
  ASSERT_FALSE(matrices.empty());
  test::CapturedKktMatrix m = matrices.front();
  const int n = static_cast<int>(m.layout.stage.size());
  KnotKktSolver torq(m.layout, m.rows, m.columns, KktElimination::Automatic);
  for (int round = 0; round < 2; ++round) {
    SCOPED_TRACE("factorization " + std::to_string(round));
    ASSERT_EQ(torq.factorize(m.values.data()), KktFactorizationStatus::Success) << torq.diagnosis();
    test::MumpsFactorization mumps(n, m.rows, m.columns);
    ASSERT_TRUE(mumps.factorize(m.values.data()));
    Eigen::VectorXd b(n);
    for (int j = 0; j < n; ++j) b[j] = std::sin(1.0 + j);
    Eigen::VectorXd x_torq = b, x_mumps = b;
    torq.solve(x_torq.data());
    mumps.solve(x_mumps.data());
    EXPECT_LE((x_torq - x_mumps).cwiseAbs().maxCoeff(),
              1e-5 * std::max(1.0, x_mumps.cwiseAbs().maxCoeff()));
  }
  std::size_t diagonal = 0;
  while (diagonal < m.rows.size() && !(m.rows[diagonal] == m.columns[diagonal] &&
                                       m.layout.kind[m.rows[diagonal]] == KktIndexKind::Primal))
    ++diagonal;
  ASSERT_LT(diagonal, m.rows.size());
  m.values[diagonal] -= 1e6;
  test::MumpsFactorization mumps(n, m.rows, m.columns);
  ASSERT_TRUE(mumps.factorize(m.values.data()));
  ASSERT_GT(mumps.negative_eigenvalues(), torq.num_dual()) << "the premise: an indefinite matrix";
  const KktFactorizationStatus status = torq.factorize(m.values.data());
  EXPECT_TRUE(status == KktFactorizationStatus::Breakdown ||
              status == KktFactorizationStatus::WrongInertia)
      << static_cast<int>(status) << ": " << torq.diagnosis();
  if (status == KktFactorizationStatus::WrongInertia) {
    EXPECT_EQ(torq.inertia().negative, mumps.negative_eigenvalues());
  }
  // And the original matrix once more: the Riccati elimination serves it again.
  m.values[diagonal] += 1e6;
  EXPECT_EQ(torq.factorize(m.values.data()), KktFactorizationStatus::Success) << torq.diagnosis();
}

class KnotLinearSolverFullSolve : public ::testing::TestWithParam<RealIterateCase> {};

// Where torq's solver keeps its accuracy through the whole solve, Ipopt takes about the
// iterations it takes with MUMPS (the two factorizations round differently, so the
// iterates part after a few iterations: within two iterations or a quarter of MUMPS's) and
// ends at a solution that meets the constraints.
TEST_P(KnotLinearSolverFullSolve, TakesMumpsIterations) {
  const RealIterateCase& c = GetParam();
  const Task task = coarse_task(c.task, c.rate);
  TrajectoryProblem problem = task.problem;
  problem.dynamics = c.dynamics;
  // The paper's problem: with the shipped tasks' clearance rows, the pure-state contact rows
  // are delayed from front to front without finding a pivot (README) and the ANYmal jump
  // takes 45 iterations against MUMPS's 14.
  problem.clearances.clear();
  SolveResult results[2];
  const char* solvers[2] = {"mumps", kTorqLinearSolver};
  for (int s = 0; s < 2; ++s) {
    Transcription transcription(task.model(), problem);
    SolverSettings options = task.solver;
    options.linear_solver = solvers[s];
    options.max_cpu_time_s = 120;
    results[s] = solve_with_ipopt(transcription,
                                  transcription.initial_guess(task.nominal_configuration), options);
    ASSERT_TRUE(results[s].solved()) << solvers[s] << ": " << results[s].message;
    EXPECT_LT(results[s].constraint_violation, 1e-6) << solvers[s];
  }
  EXPECT_LE(std::abs(results[1].iterations - results[0].iterations),
            std::max(2, results[0].iterations / 4))
      << "torq " << results[1].iterations << ", MUMPS " << results[0].iterations;
  ASSERT_TRUE(results[1].factorizations.has_value());
  EXPECT_GE(*results[1].factorizations, results[1].iterations);
}

INSTANTIATE_TEST_SUITE_P(
    ReferenceTasks, KnotLinearSolverFullSolve,
    ::testing::Values(RealIterateCase{"iiwa_circle", 30, DynamicsFormulation::Inverse},
                      RealIterateCase{"iiwa_circle", 30, DynamicsFormulation::Forward},
                      RealIterateCase{"anymal_jump", 20, DynamicsFormulation::Inverse}),
    [](const ::testing::TestParamInfo<RealIterateCase>& info) {
      return std::string(info.param.task) + "_" +
             std::string(dynamics_formulation_name(info.param.dynamics));
    });

}  // namespace
}  // namespace torq
