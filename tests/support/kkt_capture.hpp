#pragma once
// The KKT matrices Ipopt factorizes on real iterates of a task, as it hands them to torq's
// knot-structured solver (--linear-solver torq), and the residual of a solution against
// one: what the tests and the KKT benchmark compare torq's solver and MUMPS on.
// Header-only, for the tests and the benchmarks.
#include <Eigen/Core>
#include <vector>

#include "torq/solvers/ipopt/ipopt_solver.hpp"
#include "torq/tasks/task.hpp"

namespace torq::test {

struct CapturedKktMatrix {
  KktLayout layout;
  std::vector<int> rows, columns;  // 0-based, as Ipopt gives them
  std::vector<double> values;
};

/// The matrices of the first `iterations` iterations of `task` solved with `dynamics`.
inline std::vector<CapturedKktMatrix> capture_kkt_matrices(const Task& task,
                                                           DynamicsFormulation dynamics,
                                                           int iterations) {
  TrajectoryProblem problem = task.problem;
  problem.dynamics = dynamics;
  Transcription transcription(task.model(), problem);
  SolverSettings options = task.solver;
  options.linear_solver = kTorqLinearSolver;
  options.max_iterations = iterations;
  options.print_level = 0;
  std::vector<CapturedKktMatrix> matrices;
  options.ipopt.on_kkt_factorization = [&](const KktMatrixView& view) {
    matrices.push_back({view.layout, view.rows, view.columns,
                        std::vector<double>(view.values, view.values + view.rows.size())});
  };
  solve_with_ipopt(transcription, transcription.initial_guess(task.nominal_configuration), options);
  return matrices;
}

/// b - K x for the symmetric matrix of `m`.
inline Eigen::VectorXd residual(const CapturedKktMatrix& m, const Eigen::VectorXd& x,
                                const Eigen::VectorXd& b) {
  Eigen::VectorXd r = b;
  for (std::size_t e = 0; e < m.rows.size(); ++e) {
    const int i = m.rows[e], j = m.columns[e];
    r[i] -= m.values[e] * x[j];
    if (i != j) r[j] -= m.values[e] * x[i];
  }
  return r;
}

/// max |K x - b| / max |b| for the symmetric matrix of `m`.
inline double relative_residual(const CapturedKktMatrix& m, const Eigen::VectorXd& x,
                                const Eigen::VectorXd& b) {
  return residual(m, x, b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}

}  // namespace torq::test
