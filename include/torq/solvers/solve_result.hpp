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

struct SolveResult {
  SolveStatus status = SolveStatus::SolverError;
  std::string message;  // the solver's words for the status, and any evaluation error
  int iterations = 0;
  double solve_time_s = 0;  // wall time
  double objective = 0;
  /// The largest violation of a constraint or variable bound at x.
  double constraint_violation = 0;
  VectorX<double> x;  // the final point
  /// The multipliers at x, where the solver reports them (torq's interior-point method): of
  /// the transcription's rows, and of the variables' lower and upper bounds (nonnegative;
  /// zero where a bound is absent or fixes the variable). Empty otherwise, and when x is
  /// the least infeasible iterate rather than the last.
  VectorX<double> constraint_multipliers, lower_bound_multipliers, upper_bound_multipliers;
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
