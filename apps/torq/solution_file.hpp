#pragma once
// solution.json (FORMULATION.md, "Solution file") and solver_log.csv: writing the result of
// a solve, and reading a solution back as the initial guess of another.
#include <string>

#include "torq/solvers/ipopt/ipopt_solver.hpp"
#include "torq/solvers/solve_result.hpp"
#include "torq/tasks/task.hpp"
#include "torq/transcription/transcription.hpp"

namespace torq::cli {

/// The solution file's text: the robot, names, formulation, times, the trajectory split per
/// knot, the status and counts (with `max_dynamics_defect`, the transcription's
/// largest_dynamics_defect at result.x), and the per-iteration log.
std::string solution_json(const Task& task, const Transcription& transcription,
                          HessianApproximation hessian, const SolveResult& result,
                          double max_dynamics_defect);

/// iteration,objective,infeasibility,time_s per line, after a header.
std::string solver_log_csv(const SolveResult& result);

/// The decision variables stored in a solution file, checked against the transcription's
/// sizes (knots, nq, nv, actuated joints, contact dimensions). Throws InputError naming the
/// file and the field.
VectorX<double> read_solution_as_guess(const std::string& path, const Transcription& transcription);

}  // namespace torq::cli
