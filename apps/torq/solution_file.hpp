#pragma once
// Reading a solution file (FORMULATION.md, "Solution file") back as the initial guess of
// another solve. Writing one (and solver_log.csv) is the library's: torq/tasks/task_solution.hpp.
#include <string>

#include "torq/solvers/ipopt/ipopt_solver.hpp"
#include "torq/solvers/solve_result.hpp"
#include "torq/tasks/task.hpp"
#include "torq/tasks/task_solution.hpp"
#include "torq/transcription/transcription.hpp"

namespace torq::cli {

/// The decision variables stored in a solution file, checked against the transcription's
/// sizes (knots, nq, nv, actuated joints, contact dimensions). Throws InputError naming the
/// file and the field.
VectorX<double> read_solution_as_guess(const std::string& path, const Transcription& transcription);

}  // namespace torq::cli
