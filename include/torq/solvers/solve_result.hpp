#pragma once
// What a solver adapter returns, independent of the solver: the status (named as in
// FORMULATION.md's solution file), counts, timings, the final point and a per-iteration log.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "torq/spatial/types.hpp"

namespace torq {

enum class SolveStatus {
  Solved,
  SolvedToAcceptableLevel,
  Infeasible,
  IterationLimit,
  TimeLimit,
  EvaluationError,  // the problem functions returned an error or a non-finite number
  RestorationFailed,
  SearchDirectionTooSmall,
  Diverging,
  UserStop,
  NotEnoughDegreesOfFreedom,
  InvalidProblem,
  InvalidOption,
  SolverError,  // any other failure inside the solver
};

constexpr std::string_view solve_status_name(SolveStatus status) {
  switch (status) {
    case SolveStatus::Solved:
      return "solved";
    case SolveStatus::SolvedToAcceptableLevel:
      return "solved_to_acceptable_level";
    case SolveStatus::Infeasible:
      return "infeasible";
    case SolveStatus::IterationLimit:
      return "iteration_limit";
    case SolveStatus::TimeLimit:
      return "time_limit";
    case SolveStatus::EvaluationError:
      return "evaluation_error";
    case SolveStatus::RestorationFailed:
      return "restoration_failed";
    case SolveStatus::SearchDirectionTooSmall:
      return "search_direction_too_small";
    case SolveStatus::Diverging:
      return "diverging";
    case SolveStatus::UserStop:
      return "user_stop";
    case SolveStatus::NotEnoughDegreesOfFreedom:
      return "not_enough_degrees_of_freedom";
    case SolveStatus::InvalidProblem:
      return "invalid_problem";
    case SolveStatus::InvalidOption:
      return "invalid_option";
    case SolveStatus::SolverError:
      return "solver_error";
  }
  return "unknown";
}

struct IterationRecord {
  int iteration = 0;
  double objective = 0;
  double infeasibility = 0;  // the solver's primal infeasibility
  double time_s = 0;         // wall time since the solve started
};

/// The multipliers of a point of a transcription, in its order: of its rows, and of its
/// variables' lower and upper bounds (nonnegative; zero where a bound is absent or fixes the
/// variable). With the sign convention grad f + J^T y - z_lower + z_upper = 0 (Ipopt's).
/// A warm start of either solver takes them.
struct Multipliers {
  VectorX<double> constraint_multipliers, lower_bound_multipliers, upper_bound_multipliers;
};

/// The barrier parameter a warm start begins with, from the guess's largest constraint
/// violation: 1e-6 at a solution of the task, the violation itself from a nearby task's
/// solution, at most a cold start's 0.1. A tiny one from an infeasible guess keeps every
/// step short (the iiwa circle with effort, its centre moved 1 cm: Ipopt 40 iterations at
/// 1e-6, 22 at 1e-2, against 47 from a cold start).
inline double warm_start_barrier(double violation) {
  return violation < 1e-6 ? 1e-6 : violation > 0.1 ? 0.1 : violation;
}

struct SolveResult {
  SolveStatus status = SolveStatus::SolverError;
  std::string message;  // the solver's words for the status, and any evaluation error
  int iterations = 0;
  double solve_time_s = 0;  // wall time
  double objective = 0;
  /// The largest violation of a constraint or variable bound at x.
  double constraint_violation = 0;
  VectorX<double> x;  // the final point
  /// The multipliers at x (as Multipliers gives them; both solvers report them). Empty
  /// when x is the least infeasible iterate rather than the last.
  VectorX<double> constraint_multipliers, lower_bound_multipliers, upper_bound_multipliers;
  /// The three multipliers, if the result has them.
  std::optional<Multipliers> multipliers() const {
    if (constraint_multipliers.size() == 0 && lower_bound_multipliers.size() == 0) return {};
    return Multipliers{constraint_multipliers, lower_bound_multipliers, upper_bound_multipliers};
  }
  std::vector<IterationRecord> log;
  /// Factorizations of the KKT matrix and their total wall time, when the solver counts them
  /// (torq's own linear solver does; Ipopt's MUMPS does not report them here).
  std::optional<int> factorizations;
  double factorization_time_s = 0;
  /// Errors the solver's derivative checker reported, when it ran.
  std::optional<int> derivative_check_errors;
  std::string derivative_check_report;

  bool solved() const { return status == SolveStatus::Solved; }
  /// Solved, or solved to the acceptable level (Ipopt's acceptable_tol: a less accurate
  /// solution, not a failure). Only an unconverged result is replaced by its least
  /// infeasible iterate.
  bool converged() const {
    return status == SolveStatus::Solved || status == SolveStatus::SolvedToAcceptableLevel;
  }
};

}  // namespace torq
