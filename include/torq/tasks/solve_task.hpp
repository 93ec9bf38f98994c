#pragma once
// Solving a task's transcription with the solver and settings the task names
// (solvers/solve.hpp), on the task's threads.
#include <optional>

#include "torq/solvers/solve.hpp"
#include "torq/tasks/task.hpp"

namespace torq {

/// Solves `transcription` (of `task`) from `initial_guess` with the task's solver settings;
/// with `warm_start`, the multipliers of a solution of this problem or a nearby one, a warm
/// start (either solver's, with a small initial barrier parameter).
SolveResult solve_task(const Task& task, Transcription& transcription,
                       const VectorX<double>& initial_guess,
                       const std::optional<Multipliers>& warm_start = std::nullopt);

}  // namespace torq
