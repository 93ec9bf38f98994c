#pragma once
// What a caller asks of a solve, whichever backend solves it: Ipopt (solvers/ipopt) or
// torq's own interior-point method (solvers/interior_point). The settings both backends
// understand are fields of SolverSettings; what only Ipopt has is its `ipopt` part. Neither
// backend's header is included here, so the task layer, the command line and the Python
// module name a solve without naming a backend (solvers/solve.hpp runs it).
#include <functional>
#include <map>
#include <optional>
#include <string>

#include "torq/solvers/corrector.hpp"
#include "torq/solvers/hessian_approximation.hpp"
#include "torq/solvers/solve_result.hpp"

namespace torq {

/// Which solver solves: Ipopt, or torq's own interior-point method.
enum class SolverBackend { Ipopt, Torq };

/// The barrier parameter's update: Fiacco-McCormick's monotone rule, or a new value at every
/// iteration from an oracle (Ipopt's mu_strategy; torq's method: BarrierUpdate).
enum class MuStrategy { Monotone, Adaptive };
/// The adaptive update's oracle (Ipopt's mu_oracle). torq's method has Mehrotra's probing.
enum class MuOracle { QualityFunction, Probing, Loqo };
/// Ipopt's derivative checker at the initial guess.
enum class DerivativeTest { None, FirstOrder, SecondOrder };

/// The linear solver names that select torq's knot-structured KKT solver
/// (solvers/kkt/knot_kkt_solver.hpp): the automatic choice, or one elimination alone. Both
/// backends take them; Ipopt also takes its own (mumps, and the HSL or Pardiso solvers it
/// loads at run time).
inline constexpr const char* kTorqLinearSolver = "torq";
inline constexpr const char* kTorqPivotedLinearSolver = "torq-pivoted";
inline constexpr const char* kTorqRiccatiLinearSolver = "torq-riccati";
/// Ipopt's linear solver where none is named.
inline constexpr const char* kIpoptDefaultLinearSolver = "mumps";

/// Whether `name` selects torq's KKT solver.
inline bool is_torq_linear_solver(const std::string& name) {
  return name == kTorqLinearSolver || name == kTorqPivotedLinearSolver ||
         name == kTorqRiccatiLinearSolver;
}

struct KktMatrixView;  // solvers/ipopt/ipopt_solver.hpp

/// What only Ipopt has.
struct IpoptSettings {
  /// The adaptive update's oracle; unset: Ipopt's default (the quality function).
  std::optional<MuOracle> mu_oracle;
  /// Ipopt's derivative checker at the initial guess; its verdict goes to the result.
  DerivativeTest derivative_test = DerivativeTest::None;
  /// With torq's KKT solver in Ipopt: called with every matrix it factorizes (for tests and
  /// benchmarks that compare linear solvers on the matrices of real iterates).
  std::function<void(const KktMatrixView&)> on_kkt_factorization;
  /// Any other Ipopt option, by name and type (add_ipopt_option_from_text types them).
  std::map<std::string, std::string> string_options;
  std::map<std::string, int> integer_options;
  std::map<std::string, double> numeric_options;

  bool has_pass_through_options() const {
    return !string_options.empty() || !integer_options.empty() || !numeric_options.empty();
  }
};

struct SolverSettings {
  SolverBackend backend = SolverBackend::Ipopt;
  /// The scaled KKT error at which a solve ends `solved` (Ipopt's tol).
  double tolerance = 1e-8;
  int max_iterations = 3000;
  /// CPU seconds of the process (Ipopt's max_cpu_time), and wall-clock seconds (a task's
  /// max_time, --max-time; Ipopt 3.11 has no max_wall_time, so torq checks it at the end of
  /// every iteration): the solve ends time_limit past either.
  double max_cpu_time_s = 1e6;
  double max_wall_time_s = 1e6;
  HessianApproximation hessian = HessianApproximation::Exact;
  /// Unset: each backend's default, Ipopt's monotone and torq's method's adaptive update
  /// (which measured fewer iterations on every reference task, README).
  std::optional<MuStrategy> mu_strategy;
  /// Mehrotra's corrector; unset: each backend's default, Ipopt's none and torq's method's
  /// affine (fewer factorizations on the reference tasks, README).
  std::optional<Corrector> corrector;
  /// The linear solver of the Newton systems; unset: Ipopt's MUMPS, torq's method's
  /// automatic elimination (kTorqLinearSolver), its only solver.
  std::optional<std::string> linear_solver;
  /// Scales the NLP by physical magnitudes (Transcription::typical_variable_magnitudes:
  /// torques by their limits, forces by the robot's weight; each constraint row then by its
  /// largest derivative in the scaled variables) instead of by gradients alone.
  bool physical_scaling = false;
  /// Console output: Ipopt's print level 0..12; torq's method 0 (quiet), 1 (a line per
  /// iteration) or 2 (and every factorization).
  int print_level = 0;
  /// Called after every iteration with its record (for live progress); returning false
  /// stops the solve with the status user_stop.
  std::function<bool(const IterationRecord&)> on_iteration;
  /// A warm start from a solution of this problem or a nearby one: its multipliers (as a
  /// SolveResult gives them, all three set), with a small initial barrier parameter.
  std::optional<Multipliers> warm_start;
  IpoptSettings ipopt;
};

/// The linear solver a solve with these settings uses: the one named, else the backend's.
inline std::string linear_solver_name(const SolverSettings& settings) {
  return settings.linear_solver.value_or(
      settings.backend == SolverBackend::Torq ? kTorqLinearSolver : kIpoptDefaultLinearSolver);
}

/// The word Ipopt (and a task file) names an oracle by.
inline const char* mu_oracle_name(MuOracle oracle) {
  switch (oracle) {
    case MuOracle::QualityFunction:
      return "quality-function";
    case MuOracle::Probing:
      return "probing";
    case MuOracle::Loqo:
      return "loqo";
  }
  return "quality-function";
}

}  // namespace torq
