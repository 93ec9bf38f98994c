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

/// The multipliers a solution file keeps (`multipliers`, written by torq solve), for a warm
/// start of the same problem or a nearby one: empty, with `why_not` saying why, when the file
/// has none or they are of a problem of other sizes or the other formulation. Throws
/// InputError naming the file and the field for malformed ones.
std::optional<Multipliers> read_solution_multipliers(const std::string& path,
                                                     const Transcription& transcription,
                                                     std::string& why_not);

}  // namespace torq::cli
