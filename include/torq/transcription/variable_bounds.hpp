#pragma once
// Bounds of the decision variables (FORMULATION.md, "Constraints"): the model's limits on q,
// v and tau (or the problem's overrides); v = 0 at the first and last knots; q fixed at the
// first and last knots when the problem says so; lambda = 0 outside stance and a
// nonnegative normal force in stance.
#include "torq/transcription/trajectory_problem.hpp"
#include "torq/transcription/transcription_context.hpp"

namespace torq {

struct VariableBounds {
  VectorX<double> lower, upper;
};

/// Expects a validated problem (Transcription checks it).
VariableBounds variable_bounds(const TrajectoryProblem& problem,
                               const TranscriptionContext& context);

}  // namespace torq
