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

#include "torq/solvers/corrector.hpp"
#include "torq/solvers/hessian_approximation.hpp"
#include "torq/solvers/kkt/knot_kkt_solver.hpp"
#include "torq/solvers/solve_result.hpp"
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
enum class MuStrategy { Monotone, Adaptive };
enum class MuOracle { QualityFunction, Probing, Loqo };
enum class DerivativeTest { None, FirstOrder, SecondOrder };

struct IpoptOptions {
  double tolerance = 1e-8;      // tol
  int max_iterations = 3000;    // max_iter
  double max_cpu_time_s = 1e6;  // max_cpu_time: CPU seconds, Ipopt's own limit
  /// Wall-clock seconds (a task's max_time, --max-time). Ipopt 3.11 has no max_wall_time:
  /// torq checks it at the end of every iteration and ends the solve with time_limit.
  double max_wall_time_s = 1e6;
  HessianApproximation hessian = HessianApproximation::Exact;
  /// Unset: each solver's default, Ipopt's monotone and torq's method's adaptive update (which
  /// measured fewer iterations on every reference task, README).
  std::optional<MuStrategy> mu_strategy;
  std::optional<MuOracle> mu_oracle;  // for the adaptive strategy; unset: Ipopt's default
  /// Mehrotra's corrector (Ipopt's corrector_type); unset: each solver's default, Ipopt's
  /// none and torq's method's affine (fewer factorizations on the reference tasks, README).
  std::optional<Corrector> corrector;
  std::string linear_solver = "mumps";
  int print_level = 0;  // Ipopt's console output, 0..12
  /// Scales the NLP by physical magnitudes (torques by their limits, forces by the robot's
  /// weight; each constraint row then by its largest Jacobian entry, as Ipopt's
  /// gradient-based scaling does) instead of Ipopt's own gradient-based constraint scaling.
  bool physical_scaling = false;
  /// Ipopt's derivative checker at the initial guess; its verdict goes to the result.
  DerivativeTest derivative_test = DerivativeTest::None;
  /// Called after every iteration with its record (for live progress); returning false
  /// stops the solve with the status user_stop.
  std::function<bool(const IterationRecord&)> on_iteration;
  /// With the torq linear solver: called with every matrix it factorizes (for tests and
  /// benchmarks that compare linear solvers on the matrices of real iterates).
  std::function<void(const KktMatrixView&)> on_kkt_factorization;
  /// A warm start from a solution of this problem or a nearby one (its multipliers, all
  /// three set): Ipopt's warm_start_init_point with these multipliers, the bound pushes of
  /// 1e-9 and, unless an option sets mu_init, the barrier parameter 1e-6.
  std::optional<Multipliers> warm_start;
  /// Any other Ipopt option, by name and type.
  std::map<std::string, std::string> string_options;
  std::map<std::string, int> integer_options;
  std::map<std::string, double> numeric_options;
};

/// The linear solver names that select torq's knot-structured KKT solver
/// (solvers/kkt/knot_kkt_solver.hpp), which the adapter offers to Ipopt in MA27's place:
/// the automatic choice, or one elimination alone (KktElimination).
inline constexpr const char* kTorqLinearSolver = "torq";
inline constexpr const char* kTorqPivotedLinearSolver = "torq-pivoted";
inline constexpr const char* kTorqRiccatiLinearSolver = "torq-riccati";

/// Whether `name` selects torq's KKT solver.
inline bool is_torq_linear_solver(const std::string& name) {
  return name == kTorqLinearSolver || name == kTorqPivotedLinearSolver ||
         name == kTorqRiccatiLinearSolver;
}

/// The elimination a torq linear solver name selects.
inline KktElimination torq_elimination(const std::string& name) {
  return name == kTorqPivotedLinearSolver   ? KktElimination::Pivoted
         : name == kTorqRiccatiLinearSolver ? KktElimination::Riccati
                                            : KktElimination::Automatic;
}

/// The linear solvers this Ipopt build can use, torq's among them, found once per process by trying
/// each on a one-variable problem (HSL and Pardiso solvers are loaded at run time, if at all).
const std::vector<std::string>& available_linear_solvers();

/// Makes the C library keep freed memory for reuse rather than give it back to the system
/// (glibc: no separate mappings for large blocks, no trimming of the heap). MUMPS allocates
/// its workspace, ten times its estimate by Ipopt's default, for every factorization; given
/// back each time, it is faulted in afresh by the next one, which cost the ANYmal jump a
/// quarter of its solve time (490 000 page faults). A smaller workspace avoids that too but
/// makes MUMPS compact and refactorize more often. The setting is process-wide, so the
/// library never makes it by itself: `torq` and `torq_solve_bench` call this once at start.
void retain_freed_memory();

/// Adds the pass-through Ipopt option `name`, typed by how its value is written (a task
/// file's solver.options, `torq solve --ipopt-option`): a whole number in the range of int is
/// an integer option, any other finite number a numeric one, anything else a word. Ipopt
/// checks the name and the type when the options are set.
void add_ipopt_option_from_text(IpoptOptions& options, const std::string& name,
                                std::string_view text);

/// Throws the InputError solve_with_ipopt would throw for these options (an unknown option,
/// a value of the wrong type or range, a linear solver this build lacks), without solving:
/// a caller can reject bad options before it prepares anything for the solve.
void check_ipopt_options(const IpoptOptions& options);

/// Solves the transcription from `initial_guess`. Throws InputError for an unknown option,
/// an option value of the wrong type or range, or a linear solver this build lacks; every
/// other outcome is a status of the result.
SolveResult solve_with_ipopt(Transcription& transcription, const VectorX<double>& initial_guess,
                             const IpoptOptions& options = {});

}  // namespace torq
