#pragma once
// A task's solve as a solution file (FORMULATION.md, "Solution file") and a solver log: what
// `torq solve` writes and what the Python bindings save, from one writer.
#include <string>

#include "torq/io/json.hpp"
#include "torq/solvers/ipopt/ipopt_solver.hpp"
#include "torq/solvers/solve_result.hpp"
#include "torq/tasks/task.hpp"
#include "torq/transcription/transcription.hpp"

namespace torq {

/// The solution file's document: the robot, names, formulation, times, the trajectory split
/// per knot, the targets and limits, the status and counts (with `max_dynamics_defect`, the
/// transcription's largest_dynamics_defect at result.x), and the per-iteration log.
io::Json solution_document(const Task& task, const Transcription& transcription,
                           HessianApproximation hessian, const SolveResult& result,
                           double max_dynamics_defect);

/// solution_document as the file's text.
std::string solution_json(const Task& task, const Transcription& transcription,
                          HessianApproximation hessian, const SolveResult& result,
                          double max_dynamics_defect);

/// iteration,objective,infeasibility,time_s per line, after a header.
std::string solver_log_csv(const SolveResult& result);

}  // namespace torq
