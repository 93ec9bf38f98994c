#include "torq/tasks/solve_task.hpp"

#include "torq/common/error.hpp"
#include "torq/tasks/option_words.hpp"

namespace torq {

InteriorPointOptions interior_point_options(const IpoptOptions& options) {
  auto reject = [](const std::string& what) {
    throw InputError("solver torq: " + what +
                     " is an Ipopt option; torq's interior-point method does not have it "
                     "(use solver ipopt)");
  };
  // The adaptive strategy with Mehrotra's probing, torq's only oracle (Ipopt's default
  // oracle is the quality function; unset, torq's method takes probing).
  if (options.mu_oracle && *options.mu_oracle != MuOracle::Probing)
    reject(std::string("mu_oracle: ") + option_word_text(kMuOracleWords, *options.mu_oracle));
  if (options.physical_scaling) reject("scaling: physical");
  if (options.derivative_test != DerivativeTest::None) reject("the derivative test");
  if (options.linear_solver != "mumps" && !is_torq_linear_solver(options.linear_solver))
    reject("linear_solver: " + options.linear_solver);
  if (!options.string_options.empty() || !options.integer_options.empty() ||
      !options.numeric_options.empty())
    reject("a pass-through option (solver.options, --ipopt-option)");
  InteriorPointOptions result;
  result.tolerance = options.tolerance;
  result.constraint_violation_tolerance = options.tolerance;
  result.max_iterations = options.max_iterations;
  result.max_wall_time_s = options.max_wall_time_s;
  result.max_cpu_time_s = options.max_cpu_time_s;
  result.print_level = options.print_level;
  result.hessian = options.hessian;
  result.on_iteration = options.on_iteration;
  result.barrier_update = options.mu_strategy.value_or(MuStrategy::Adaptive) == MuStrategy::Adaptive
                              ? BarrierUpdate::AdaptiveProbing
                              : BarrierUpdate::Monotone;
  result.corrector = options.corrector.value_or(Corrector::Affine);
  if (is_torq_linear_solver(options.linear_solver))
    result.elimination = torq_elimination(options.linear_solver);
  return result;
}

void check_solver_options(const Task& task) {
  if (task.solver_backend == SolverBackend::Torq)
    interior_point_options(task.solver);
  else
    check_ipopt_options(task.solver);
}

SolveResult solve_task(const Task& task, Transcription& transcription,
                       const VectorX<double>& initial_guess,
                       const std::optional<Multipliers>& warm_start) {
  transcription.set_threads(task.threads);
  if (task.solver_backend == SolverBackend::Torq) {
    InteriorPointOptions options = interior_point_options(task.solver);
    options.warm_start = warm_start;
    return solve_with_interior_point(transcription, initial_guess, options);
  }
  if (!warm_start) return solve_with_ipopt(transcription, initial_guess, task.solver);
  IpoptOptions options = task.solver;
  options.warm_start = warm_start;
  return solve_with_ipopt(transcription, initial_guess, options);
}

}  // namespace torq
