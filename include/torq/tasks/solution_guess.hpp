#pragma once
// A solution file (FORMULATION.md, "Solution file") as the initial guess of another solve:
// `torq solve --initial-guess` and the Python module's solve(initial_guess=...) share it.
// Writing one (and solver_log.csv) is torq/tasks/task_solution.hpp's.
#include <string>

#include "torq/io/json.hpp"
#include "torq/transcription/transcription.hpp"

namespace torq {

/// The decision variables stored in a solution document, checked against the
/// transcription's sizes (knots, nq, nv, actuated joints, contact dimensions). `source`
/// names the document in messages. Throws InputError naming the source and the field.
VectorX<double> solution_as_guess(const io::Json& document, const std::string& source,
                                  const Transcription& transcription);

/// The same for a solution file. Throws MissingFileError for a missing file.
VectorX<double> read_solution_as_guess(const std::string& path, const Transcription& transcription);

}  // namespace torq
