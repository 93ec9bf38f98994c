#include "torq/solvers/solve.hpp"

#include "torq/solvers/interior_point/interior_point_solver.hpp"
#include "torq/solvers/ipopt/ipopt_solver.hpp"

namespace torq {

void check_solver_settings(const SolverSettings& settings) {
  if (settings.backend == SolverBackend::Torq)
    interior_point_options(settings);
  else
    check_ipopt_settings(settings);
}

SolveResult solve(Transcription& transcription, const VectorX<double>& initial_guess,
                  const SolverSettings& settings) {
  if (settings.backend == SolverBackend::Torq)
    return solve_with_interior_point(transcription, initial_guess,
                                     interior_point_options(settings));
  return solve_with_ipopt(transcription, initial_guess, settings);
}

}  // namespace torq
