#include "torq/solvers/ipopt/ipopt_solver.hpp"

#include <IpoptConfig.h>

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <algorithm>
#include <chrono>
#include <limits>
#include <optional>
#include <regex>

#include "capture_journal.hpp"
#include "knot_linear_solver.hpp"
#include "torq/algorithms/check.hpp"
#include "torq/common/error.hpp"
#include "torq/common/number_text.hpp"
#include "transcription_nlp.hpp"

namespace torq {

namespace {

using Ipopt::ApplicationReturnStatus;

/// Sets Ipopt options, turning a rejected name or value into an InputError that names them.
class OptionSetter {
 public:
  explicit OptionSetter(Ipopt::OptionsList& options) : options_(options) {}
  void set(const std::string& name, const std::string& value) {
    if (!options_.SetStringValue(name, value)) reject(name, "'" + value + "'");
  }
  /// An integer is also a valid value of a Number option ("tol=1", "bound_push: 1").
  void set(const std::string& name, int value) {
    if (!options_.SetIntegerValue(name, value) && !options_.SetNumericValue(name, value))
      reject(name, std::to_string(value));
  }
  void set(const std::string& name, double value) {
    if (!options_.SetNumericValue(name, value)) reject(name, std::to_string(value));
  }

 private:
  [[noreturn]] static void reject(const std::string& name, const std::string& value) {
    throw InputError("Ipopt option " + name + ": cannot set it to " + value +
                     " (an unknown option, or a value of the wrong type or out of range)");
  }
  Ipopt::OptionsList& options_;
};

void check_linear_solver(const std::string& name) {
  const std::vector<std::string>& available = available_linear_solvers();
  if (std::find(available.begin(), available.end(), name) != available.end()) return;
  std::string list;
  for (const std::string& solver : available) list += (list.empty() ? "" : ", ") + solver;
  throw InputError("Ipopt option linear_solver: '" + name +
                   "' is not available in this Ipopt build (" IPOPT_VERSION "); available: " +
                   (list.empty() ? "none" : list));
}

/// The linear solver Ipopt is to use: the settings', or MUMPS (whatever the backend says).
std::string linear_solver_of(const SolverSettings& settings) {
  return settings.linear_solver.value_or(kIpoptDefaultLinearSolver);
}

void set_options(Ipopt::OptionsList& list, const SolverSettings& options) {
  OptionSetter setter(list);
  setter.set("sb", std::string("yes"));  // no banner
  setter.set("print_level", options.print_level);
  setter.set("tol", options.tolerance);
  setter.set("max_iter", options.max_iterations);
  if (options.physical_scaling) setter.set("nlp_scaling_method", std::string("user-scaling"));
  setter.set("max_cpu_time", options.max_cpu_time_s);
  setter.set(
      "hessian_approximation",
      std::string(options.hessian == HessianApproximation::Exact ? "exact" : "limited-memory"));
  setter.set("mu_strategy",
             std::string(options.mu_strategy.value_or(MuStrategy::Monotone) == MuStrategy::Monotone
                             ? "monotone"
                             : "adaptive"));
  if (options.ipopt.mu_oracle)
    setter.set("mu_oracle", std::string(mu_oracle_name(*options.ipopt.mu_oracle)));
  if (options.corrector)
    setter.set("corrector_type",
               std::string(*options.corrector == Corrector::Affine ? "affine" : "none"));
  const std::string linear_solver = linear_solver_of(options);
  if (is_torq_linear_solver(linear_solver)) {
    // torq's solver takes MA27's place (knot_linear_solver.hpp); MA27's companion scaling
    // routine (MC19) is not there, and a knot-wise elimination needs none.
    setter.set("linear_solver", std::string("ma27"));
    setter.set("linear_system_scaling", std::string("none"));
  } else {
    setter.set("linear_solver", linear_solver);
  }
  if (options.ipopt.derivative_test != DerivativeTest::None)
    setter.set(
        "derivative_test",
        std::string(options.ipopt.derivative_test == DerivativeTest::FirstOrder ? "first-order"
                                                                                : "second-order"));
  if (options.warm_start) {
    // The point and multipliers kept as given (the barrier parameter: solve_with_ipopt).
    setter.set("warm_start_init_point", std::string("yes"));
    for (const char* name :
         {"warm_start_bound_push", "warm_start_bound_frac", "warm_start_slack_bound_push",
          "warm_start_slack_bound_frac", "warm_start_mult_bound_push"})
      setter.set(name, 1e-9);
  }
  for (const auto& [name, value] : options.ipopt.string_options) setter.set(name, value);
  for (const auto& [name, value] : options.ipopt.integer_options) setter.set(name, value);
  for (const auto& [name, value] : options.ipopt.numeric_options) setter.set(name, value);
}

struct StatusMeaning {
  SolveStatus status;
  const char* message;
};

StatusMeaning meaning_of(ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded:
      return {SolveStatus::Solved, "optimal solution found"};
    case Ipopt::Solved_To_Acceptable_Level:
      return {SolveStatus::SolvedToAcceptableLevel, "solved to an acceptable level"};
    case Ipopt::Feasible_Point_Found:
      return {SolveStatus::Solved, "feasible point found (square problem)"};
    case Ipopt::Infeasible_Problem_Detected:
      return {SolveStatus::Infeasible, "converged to a point of local infeasibility"};
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return {SolveStatus::SearchDirectionTooSmall, "search direction became too small"};
    case Ipopt::Diverging_Iterates:
      return {SolveStatus::Diverging, "iterates diverging"};
    case Ipopt::User_Requested_Stop:
      return {SolveStatus::UserStop, "stopped on request"};
    case Ipopt::Maximum_Iterations_Exceeded:
      return {SolveStatus::IterationLimit, "maximum number of iterations exceeded"};
    case Ipopt::Maximum_CpuTime_Exceeded:
      return {SolveStatus::TimeLimit, "maximum CPU time exceeded (max_cpu_time)"};
    case Ipopt::Restoration_Failed:
      return {SolveStatus::RestorationFailed, "restoration phase failed"};
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return {SolveStatus::NotEnoughDegreesOfFreedom, "more equality constraints than variables"};
    case Ipopt::Invalid_Problem_Definition:
      return {SolveStatus::InvalidProblem, "invalid problem definition"};
    case Ipopt::Invalid_Option:
      return {SolveStatus::InvalidOption, "invalid option"};
    case Ipopt::Invalid_Number_Detected:
      return {SolveStatus::EvaluationError, "a problem function returned an invalid number"};
    case Ipopt::Error_In_Step_Computation:
      return {SolveStatus::SolverError, "error in the step computation"};
    default:
      return {SolveStatus::SolverError, "Ipopt failed"};
  }
}

/// The number of errors in the derivative checker's report, or none if it has no verdict.
std::optional<int> derivative_check_errors(const std::string& report) {
  if (report.find("No errors detected by derivative checker") != std::string::npos) return 0;
  std::smatch match;
  if (std::regex_search(report, match, std::regex("Derivative checker detected (\\d+) error")))
    return std::stoi(match[1]);
  return std::nullopt;
}

/// An application with `options` set: throws InputError for a bad option.
Ipopt::SmartPtr<Ipopt::IpoptApplication> configured_application(const SolverSettings& options,
                                                                bool console_output) {
  // A pass-through linear_solver overrides the option; check the one Ipopt will use.
  const auto linear_solver = options.ipopt.string_options.find("linear_solver");
  check_linear_solver(linear_solver != options.ipopt.string_options.end()
                          ? linear_solver->second
                          : linear_solver_of(options));
  Ipopt::SmartPtr<Ipopt::IpoptApplication> application =
      new Ipopt::IpoptApplication(console_output);
  set_options(*application->Options(), options);
  return application;
}

}  // namespace

void add_ipopt_option_from_text(IpoptSettings& options, const std::string& name,
                                std::string_view text) {
  const std::optional<double> number = parse_finite_number(text);
  const bool whole = number && text.find_first_of(".eE") == std::string_view::npos &&
                     *number >= std::numeric_limits<int>::min() &&
                     *number <= std::numeric_limits<int>::max();
  options.integer_options.erase(name);
  options.numeric_options.erase(name);
  options.string_options.erase(name);
  if (whole)
    options.integer_options[name] = static_cast<int>(*number);
  else if (number)
    options.numeric_options[name] = *number;
  else
    options.string_options[name] = std::string(text);
}

void check_ipopt_settings(const SolverSettings& options) {
  configured_application(options, /*console_output=*/false);
}

SolveResult solve_with_ipopt(Transcription& transcription, const VectorX<double>& initial_guess,
                             const SolverSettings& options) {
  check_size(initial_guess.size(), transcription.num_variables(), "initial guess");
  SolverSettings effective = options;
  if (options.warm_start && !options.ipopt.numeric_options.count("mu_init"))
    effective.ipopt.numeric_options["mu_init"] =
        warm_start_barrier(transcription.constraint_violation(initial_guess));
  Ipopt::SmartPtr<Ipopt::IpoptApplication> application =
      configured_application(effective, /*console_output=*/options.print_level > 0);
  Ipopt::SmartPtr<detail::CaptureJournal> derivative_report;
  if (options.ipopt.derivative_test != DerivativeTest::None) {
    derivative_report = new detail::CaptureJournal(Ipopt::J_NLP, Ipopt::J_WARNING);
    application->Jnlst()->AddJournal(Ipopt::GetRawPtr(derivative_report));
  }
  if (application->Initialize() != Ipopt::Solve_Succeeded)
    throw InputError("Ipopt: the options could not be initialized");

  if (options.warm_start) {
    check_size(options.warm_start->constraint_multipliers.size(), transcription.num_constraints(),
               "warm start's constraint multipliers");
    check_size(options.warm_start->lower_bound_multipliers.size(), transcription.num_variables(),
               "warm start's lower bound multipliers");
    check_size(options.warm_start->upper_bound_multipliers.size(), transcription.num_variables(),
               "warm start's upper bound multipliers");
  }
  SolveResult result;
  result.x = initial_guess;
  Ipopt::SmartPtr<detail::TranscriptionNlp> nlp = new detail::TranscriptionNlp(
      transcription, initial_guess, result, options.on_iteration, options.max_wall_time_s);
  if (options.warm_start) nlp->set_warm_start(&*options.warm_start);
  const auto start = std::chrono::steady_clock::now();
  std::optional<detail::KnotLinearSolverScope> knot_solver;
  if (const std::string linear_solver = linear_solver_of(options);
      is_torq_linear_solver(linear_solver))
    knot_solver.emplace(transcription, torq_elimination(linear_solver),
                        options.ipopt.on_kkt_factorization);
  const ApplicationReturnStatus status = application->OptimizeTNLP(Ipopt::GetRawPtr(nlp));
  result.solve_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const StatusMeaning meaning = meaning_of(status);
  result.status = meaning.status;
  result.message = meaning.message;
  const bool failed = status < 0 || status == Ipopt::Infeasible_Problem_Detected;
  if (knot_solver) {
    result.factorizations = knot_solver->factorizations();
    result.factorization_time_s = knot_solver->factorization_seconds();
    if (!knot_solver->error().empty()) result.message += "; " + knot_solver->error();
  }
  if (nlp->wall_time_exceeded()) {
    result.status = SolveStatus::TimeLimit;
    result.message = "maximum wall time exceeded";
  }
  if (!nlp->non_finite_evaluation().empty()) {
    result.status = SolveStatus::EvaluationError;
    result.message = "stopped: " + nlp->non_finite_evaluation();
  } else if (failed && nlp->last_evaluation_failed()) {
    result.status = SolveStatus::EvaluationError;
    result.message += std::string("; last evaluation failed: ") + nlp->evaluation_error();
  }
  // Ipopt reports its own scaled measures; the violation is measured on the problem as posed.
  result.constraint_violation = transcription.constraint_violation(result.x);
  // A solve that ends unsolved returns its least infeasible iterate, if it beats the last. A
  // converged one (solved to an acceptable level too) keeps the point Ipopt converged to: an
  // earlier iterate of smaller violation is no solution (its multipliers, objective and dual
  // residual are those of an unconverged point).
  const VectorX<double>& least_infeasible = nlp->least_infeasible_iterate();
  if (!result.converged() && least_infeasible.size() == result.x.size() &&
      least_infeasible.allFinite()) {
    const double least_violation = transcription.constraint_violation(least_infeasible);
    if (least_violation < result.constraint_violation) {
      result.x = least_infeasible;
      result.constraint_violation = least_violation;
      result.constraint_multipliers.resize(0);  // they are of Ipopt's last iterate
      result.lower_bound_multipliers.resize(0);
      result.upper_bound_multipliers.resize(0);
      result.message += "; the point returned is the least infeasible iterate, iteration " +
                        std::to_string(nlp->least_infeasible_iteration());
    }
  }
  transcription.set_point(result.x);
  result.objective = transcription.objective();
  if (Ipopt::IsValid(application->Statistics()))
    result.iterations = application->Statistics()->IterationCount();
  else if (!result.log.empty())
    result.iterations = result.log.back().iteration;
  if (Ipopt::IsValid(derivative_report)) {
    result.derivative_check_report = derivative_report->text();
    result.derivative_check_errors = derivative_check_errors(result.derivative_check_report);
  }
  return result;
}

}  // namespace torq
