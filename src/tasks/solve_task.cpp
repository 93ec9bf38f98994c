#include "torq/tasks/solve_task.hpp"

namespace torq {

SolveResult solve_task(const Task& task, Transcription& transcription,
                       const VectorX<double>& initial_guess,
                       const std::optional<Multipliers>& warm_start) {
  transcription.set_threads(task.threads);
  if (!warm_start) return solve(transcription, initial_guess, task.solver);
  SolverSettings settings = task.solver;
  settings.warm_start = warm_start;
  return solve(transcription, initial_guess, settings);
}

}  // namespace torq
