#pragma once
// A solution file (FORMULATION.md, "Solution file") as the initial guess of another solve, and
// its multipliers as a warm start:
// `torq solve --initial-guess` and the Python module's solve(initial_guess=...) share it.
// Writing one (and solver_log.csv) is torq/tasks/task_solution.hpp's.
#include <optional>
#include <string>

#include "torq/io/json.hpp"
#include "torq/solvers/solve_result.hpp"
#include "torq/transcription/transcription.hpp"

namespace torq {

/// The decision variables stored in a solution document, checked against the
/// transcription's sizes (knots, nq, nv, actuated joints, contact dimensions). `source`
/// names the document in messages. Throws InputError naming the source and the field.
VectorX<double> solution_as_guess(const io::Json& document, const std::string& source,
                                  const Transcription& transcription);

/// The multipliers a solution document keeps (`multipliers`, written by torq solve), for a
/// warm start of the same problem or a nearby one: empty, with `why_not` saying why, when the
/// document has none or they are of a problem of other sizes or the other formulation.
/// Throws InputError naming the source and the field for malformed ones.
std::optional<Multipliers> solution_multipliers(const io::Json& document, const std::string& source,
                                                const Transcription& transcription,
                                                std::string& why_not);

/// A solve's start from a solution: its trajectory, and its multipliers where they serve.
struct SolutionStart {
  VectorX<double> guess;
  std::optional<Multipliers> warm_start;
  std::string no_warm_start;  // why warm_start is empty ("it has no multipliers", ...)
};

/// solution_as_guess and solution_multipliers of one document.
SolutionStart solution_start(const io::Json& document, const std::string& source,
                             const Transcription& transcription);

/// The same for a solution file, read once. Throws MissingFileError for a missing file.
SolutionStart read_solution_start(const std::string& path, const Transcription& transcription);

}  // namespace torq
