#pragma once
// Solving a transcription with Ipopt (Waechter and Biegler, Math. Programming 2006). The
// adapter only delegates to the Transcription; it lives for one solve, and only its sources
// include Ipopt's headers.
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "torq/solvers/kkt/knot_kkt_solver.hpp"
#include "torq/solvers/solve_result.hpp"
#include "torq/solvers/solver_settings.hpp"
#include "torq/transcription/transcription.hpp"

namespace torq {

/// A KKT matrix as Ipopt hands it to torq's linear solver: its layout, pattern (0-based, as
/// Ipopt gives it: either triangle, duplicates summed) and values.
struct KktMatrixView {
  const KktLayout& layout;
  const std::vector<int>& rows;
  const std::vector<int>& columns;
  const double* values;
};

/// The linear solvers this Ipopt build can use, torq's among them, found once per process by trying
/// each on a one-variable problem (HSL and Pardiso solvers are loaded at run time, if at all).
const std::vector<std::string>& available_linear_solvers();

/// Adds the pass-through Ipopt option `name`, typed by how its value is written (a task
/// file's solver.options, `torq solve --ipopt-option`): a whole number in the range of int is
/// an integer option, any other finite number a numeric one, anything else a word. Ipopt
/// checks the name and the type when the options are set.
void add_ipopt_option_from_text(IpoptSettings& settings, const std::string& name,
                                std::string_view text);

/// Throws the InputError solve_with_ipopt would throw for these settings (an unknown option,
/// a value of the wrong type or range, a linear solver this build lacks), without solving:
/// a caller can reject bad options before it prepares anything for the solve.
void check_ipopt_settings(const SolverSettings& settings);

/// Solves the transcription from `initial_guess` with Ipopt (whatever `settings.backend`
/// says), its common settings and its own (`settings.ipopt`). A warm start is Ipopt's
/// warm_start_init_point with the given multipliers, bound pushes of 1e-9 and, unless an
/// option sets mu_init, the barrier parameter warm_start_barrier() of the guess's violation.
/// Throws InputError for an unknown option, an option value of the wrong type or range, or a
/// linear solver this build lacks; every other outcome is a status of the result.
SolveResult solve_with_ipopt(Transcription& transcription, const VectorX<double>& initial_guess,
                             const SolverSettings& settings = {});

}  // namespace torq
