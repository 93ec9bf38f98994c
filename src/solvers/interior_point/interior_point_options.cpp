#include "torq/common/error.hpp"
#include "torq/solvers/interior_point/interior_point_solver.hpp"

namespace torq {

InteriorPointOptions interior_point_options(const SolverSettings& settings) {
  auto reject = [](const std::string& what) {
    throw InputError("solver torq: " + what +
                     " is an Ipopt option; torq's interior-point method does not have it "
                     "(use solver ipopt)");
  };
  // The adaptive update with Mehrotra's probing is torq's only oracle (Ipopt's default
  // oracle is the quality function; unset, torq's method takes probing).
  const IpoptSettings& ipopt = settings.ipopt;
  if (ipopt.mu_oracle && *ipopt.mu_oracle != MuOracle::Probing)
    reject(std::string("mu_oracle: ") + mu_oracle_name(*ipopt.mu_oracle));
  if (ipopt.derivative_test != DerivativeTest::None) reject("the derivative test");
  if (settings.linear_solver && !is_torq_linear_solver(*settings.linear_solver))
    reject("linear_solver: " + *settings.linear_solver);
  if (ipopt.has_pass_through_options())
    reject("a pass-through option (solver.options, --ipopt-option)");
  InteriorPointOptions options;
  options.tolerance = settings.tolerance;
  options.constraint_violation_tolerance = settings.tolerance;
  options.max_iterations = settings.max_iterations;
  options.max_wall_time_s = settings.max_wall_time_s;
  options.max_cpu_time_s = settings.max_cpu_time_s;
  options.print_level = settings.print_level;
  options.hessian = settings.hessian;
  options.on_iteration = settings.on_iteration;
  options.warm_start = settings.warm_start;
  options.physical_scaling = settings.physical_scaling;
  options.barrier_update =
      settings.mu_strategy.value_or(MuStrategy::Adaptive) == MuStrategy::Adaptive
          ? BarrierUpdate::AdaptiveProbing
          : BarrierUpdate::Monotone;
  options.corrector = settings.corrector.value_or(Corrector::Affine);
  options.elimination = torq_elimination(linear_solver_name(settings));
  return options;
}

}  // namespace torq
