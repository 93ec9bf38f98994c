#pragma once
// One entry for solving a transcription with either backend: Ipopt (solvers/ipopt) or torq's
// own interior-point method (solvers/interior_point), as the settings name it. The tasks,
// the command line, the benchmarks and the Python module solve through this; its library
// (torq_solve) is the only one that links both backends.
#include "torq/solvers/solve_result.hpp"
#include "torq/solvers/solver_settings.hpp"
#include "torq/transcription/transcription.hpp"

namespace torq {

/// Throws the InputError that solve() would throw for these settings (an option the chosen
/// backend does not have, or a value it rejects), without solving: a caller can reject bad
/// settings before it prepares anything for the solve.
void check_solver_settings(const SolverSettings& settings);

/// Solves `transcription` from `initial_guess` with the backend `settings.backend` names.
/// Every outcome but bad settings (InputError) is a status of the result.
SolveResult solve(Transcription& transcription, const VectorX<double>& initial_guess,
                  const SolverSettings& settings = {});

}  // namespace torq
