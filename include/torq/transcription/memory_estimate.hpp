#pragma once
// How much memory a transcription and its solve take at least, known from the problem's
// sizes before anything of the problem's size is allocated, so that a request the machine
// cannot hold is an error naming the sizes rather than an allocation failure (or the
// system's out-of-memory killer) minutes later.
#include <cstddef>

#include "torq/model/model.hpp"
#include "torq/transcription/trajectory_problem.hpp"

namespace torq {

/// The sizes of a transcription of `problem`, without its contacts, targets and clearances
/// (the dynamics defects, bounds and cost alone): measured on transcriptions of 3 and 4 knots
/// and extrapolated to the problem's knots, which is exact since each knot adds the same
/// blocks. A lower bound on the sizes of the full problem.
struct TranscriptionSizes {
  double variables = 0, constraints = 0, jacobian_nonzeros = 0, hessian_nonzeros = 0;
};
TranscriptionSizes minimum_transcription_sizes(const Model<double>& model,
                                               const TrajectoryProblem& problem);

/// A lower bound on the bytes a solve of those sizes holds at once: per Jacobian or Hessian
/// nonzero, the transcription's value and indices (16 bytes), the solver's copy of the value
/// (8) and the KKT matrix handed to the linear solver (16), which is 40 bytes before any
/// factor; per variable and row, 20 vectors of doubles (iterates, steps, multipliers,
/// scaling, bounds). The factorization needs more.
double minimum_solve_bytes(const TranscriptionSizes& sizes);

/// This machine's physical memory (MemTotal, /proc/meminfo), or 0 where it is unknown.
double physical_memory_bytes();

/// Throws InputError naming the sizes when minimum_solve_bytes exceeds the physical memory.
/// Problems of at most 4 knots are not checked (they are what the estimate is measured on).
void check_memory_need(const Model<double>& model, const TrajectoryProblem& problem);

}  // namespace torq
