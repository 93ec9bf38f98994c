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

/// How many of the worst constraint rows, and of the worst variable bounds, a report names.
inline constexpr int kReportedViolations = 10;

/// The constraint rows and variable bounds that result.x violates beyond the task's
/// tolerance, worst first (kReportedViolations of each): what solution files and the
/// command line report.
std::vector<Transcription::Violation> reported_violations(const Task& task,
                                                          Transcription& transcription,
                                                          const SolveResult& result);

/// The solution file's document: the robot, names, formulation, times, the trajectory split
/// per knot, the targets and limits, the status and counts (with `max_dynamics_defect`, the
/// transcription's largest_dynamics_defect at result.x), `violations` (as
/// reported_violations gives them), and the per-iteration log.
io::Json solution_document(const Task& task, const Transcription& transcription,
                           HessianApproximation hessian, const SolveResult& result,
                           double max_dynamics_defect,
                           const std::vector<Transcription::Violation>& violations);

/// solution_document as the file's text.
std::string solution_json(const Task& task, const Transcription& transcription,
                          HessianApproximation hessian, const SolveResult& result,
                          double max_dynamics_defect,
                          const std::vector<Transcription::Violation>& violations);

/// One violation as a line of a report: "inverse dynamics defect at knot 57 (t = 0.57 s),
/// generalized force base linear z: 31.2 (bounds [0, 0], off by 31.2)".
std::string violation_text(const Transcription::Violation& violation);

/// iteration,objective,infeasibility,time_s per line, after a header.
std::string solver_log_csv(const SolveResult& result);

}  // namespace torq
