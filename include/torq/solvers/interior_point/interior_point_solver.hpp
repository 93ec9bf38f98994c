#pragma once
// torq's own primal-dual interior-point method on a transcription, beside Ipopt: the
// algorithm of Waechter and Biegler (Math. Programming 2006) with its defaults (a filter
// line search with second-order corrections, inertia correction, the monotone barrier
// update, a feasibility restoration phase, Ipopt's termination test), on torq's
// knot-structured KKT solver (solvers/kkt/knot_kkt_solver.hpp), which works knot by knot.
// Its library (torq_interior_point) depends on neither Ipopt nor MUMPS.
#include <functional>
#include <optional>

#include "torq/solvers/corrector.hpp"
#include "torq/solvers/hessian_approximation.hpp"
#include "torq/solvers/kkt/knot_kkt_solver.hpp"
#include "torq/solvers/solve_result.hpp"
#include "torq/solvers/solver_settings.hpp"
#include "torq/transcription/transcription.hpp"

namespace torq {

/// How the barrier parameter mu is updated.
/// - Monotone: Fiacco-McCormick, as Ipopt's default: mu stays until the barrier problem is
///   solved to ten times mu, then falls by 0.2 or to the power 1.5.
/// - AdaptiveProbing: a new mu at every iteration from Mehrotra's probing heuristic (the
///   affine-scaling step's complementarity, sigma = (mu_affine / mu_average)^3), with
///   Nocedal, Waechter and Waltz's safeguard (SIAM J. Optim. 2009), as Ipopt's
///   `mu_strategy adaptive` with `mu_oracle probing` and its KKT-error globalization: where
///   the optimality error stops falling, the monotone rule takes over until the barrier
///   problem it set is solved. Knitro calls the heuristic `bar_murule probing`.
enum class BarrierUpdate { Monotone, AdaptiveProbing };

struct InteriorPointOptions {
  /// The scaled KKT error at which the solve ends `solved`, as Ipopt's `tol`.
  double tolerance = 1e-8;
  /// The unscaled measures a solved point must meet too (Ipopt's constr_viol_tol,
  /// dual_inf_tol, compl_inf_tol). The violation's is not Ipopt's 1e-4 but the tolerance
  /// itself: a solution is meant to satisfy the dynamics as posed to the tolerance, which
  /// the scaled test alone does not ensure where rows are scaled down (torque defects).
  double constraint_violation_tolerance = 1e-8;
  double dual_infeasibility_tolerance = 1;
  double complementarity_tolerance = 1e-4;
  /// A solve ends `solved_to_acceptable_level` after this many consecutive iterations with
  /// the KKT error below `acceptable_tolerance` (Ipopt's acceptable_tol, acceptable_iter).
  double acceptable_tolerance = 1e-6;
  int acceptable_iterations = 15;
  int max_iterations = 3000;
  /// Wall-clock seconds, and CPU seconds of the process (as Ipopt's max_cpu_time counts
  /// them): the solve ends time_limit at the first iteration past either.
  double max_wall_time_s = 1e6;
  double max_cpu_time_s = 1e6;
  /// The initial barrier parameter (Ipopt's mu_init).
  double initial_barrier = 0.1;
  /// The default measured fewer iterations on every reference task (README).
  BarrierUpdate barrier_update = BarrierUpdate::AdaptiveProbing;
  /// Mehrotra's corrector, in the adaptive update's free mode only (where the probing has
  /// solved for the affine-scaling step: the corrected step is a third solve with the same
  /// factorization). Where the filter line search accepts no step along the corrected
  /// direction, the step without the corrector is taken instead. The default: it took fewer
  /// factorizations on five of the eight reference problems and lost on one (README).
  Corrector corrector = Corrector::Affine;
  KktElimination elimination = KktElimination::Automatic;
  /// Scales the variables by their typical magnitudes (Transcription::
  /// typical_variable_magnitudes) before the objective and rows are scaled by their
  /// gradients; otherwise the gradients alone set the scales (Ipopt's gradient-based rule).
  bool physical_scaling = false;
  /// The exact Hessian of the Lagrangian, or a limited-memory BFGS approximation of it from
  /// the last `limited_memory_history` steps (Ipopt's hessian_approximation and
  /// limited_memory_max_history; here at most 32); with the approximation the Hessian is
  /// never evaluated.
  HessianApproximation hessian = HessianApproximation::Exact;
  int limited_memory_history = 6;
  /// A warm start from a solution of this problem or a nearby one: its multipliers (as a
  /// SolveResult gives them, all three set). The method then starts from the guess with
  /// these multipliers, the barrier parameter warm_start_barrier() of the guess's
  /// violation, and the guess moved only 1e-9 into its bounds (Ipopt's
  /// warm_start_bound_push), instead of Ipopt's cold start.
  using WarmStart = Multipliers;
  std::optional<WarmStart> warm_start;
  /// 0: quiet; 1: one line per iteration on standard output, as Ipopt prints; 2: also
  /// every factorization of the Newton system (regularization, inertia) and solve residual.
  int print_level = 0;
  /// Called after every iteration with its record; returning false stops the solve with
  /// the status user_stop.
  std::function<bool(const IterationRecord&)> on_iteration;
};

/// The method's options from the settings a caller gives either backend: the tolerance, the
/// limits, the Hessian, the barrier update (unset: the adaptive one) and the corrector
/// (unset: the affine one), the scaling, the print level, the progress callback, the warm
/// start, and the elimination a torq linear solver name selects. Throws InputError naming a
/// setting only Ipopt has (the quality-function and loqo oracles, the derivative test, a
/// linear solver of Ipopt's, pass-through Ipopt options).
InteriorPointOptions interior_point_options(const SolverSettings& settings);

/// Solves the transcription from `initial_guess` (every outcome is a status of the result).
SolveResult solve_with_interior_point(Transcription& transcription,
                                      const VectorX<double>& initial_guess,
                                      const InteriorPointOptions& options = {});

}  // namespace torq
