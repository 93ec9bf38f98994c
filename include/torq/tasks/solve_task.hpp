#pragma once
// One entry for solving a task's transcription with the solver the task names: Ipopt, or
// torq's own interior-point method (solvers/interior_point), which takes the settings the
// two share from the task's solver options. The command line, the benchmarks and the
// experiments call this, not a backend.
#include "torq/solvers/interior_point/interior_point_solver.hpp"
#include "torq/solvers/ipopt/ipopt_solver.hpp"
#include "torq/tasks/task.hpp"

namespace torq {

/// The interior-point method's options from the settings it shares with Ipopt's: the
/// tolerance, the iteration limit, the time limit (wall time for torq's method), the print
/// level, the progress callback, the Hessian (exact or limited-memory), and the KKT
/// elimination of a torq linear solver name, and the barrier update (unset: the adaptive one).
/// Throws InputError naming an option that only Ipopt has (the quality-function and loqo
/// oracles, physical scaling, a linear solver other than torq's, pass-through Ipopt options).
InteriorPointOptions interior_point_options(const IpoptOptions& options);

/// Throws the InputError that solve_task would throw for the task's solver options,
/// without solving.
void check_solver_options(const Task& task);

/// Solves `transcription` (of `task`) from `initial_guess` with the task's solver; with
/// `warm_start`, the multipliers of a solution of this problem or a nearby one, a warm start
/// (either solver's, with a small initial barrier parameter).
SolveResult solve_task(const Task& task, Transcription& transcription,
                       const VectorX<double>& initial_guess,
                       const std::optional<Multipliers>& warm_start = std::nullopt);

}  // namespace torq
