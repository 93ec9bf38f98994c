#include "torq/solvers/interior_point/interior_point_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>
#include <memory>
#include <optional>

#include "filter.hpp"
#include "interior_point_nlp.hpp"
#include "limited_memory_bfgs.hpp"
#include "newton_system.hpp"
#include "torq/algorithms/check.hpp"

namespace torq {

namespace {

using detail::Filter;
using detail::InteriorPointNlp;
using detail::LimitedMemoryBfgs;
using detail::NewtonSystem;

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Ipopt's defaults (Waechter and Biegler 2006, and Ipopt's option list).
constexpr double kBoundPush = 1e-2;      // bound_push and bound_frac
constexpr double kWarmStartPush = 1e-9;  // warm_start_bound_push, _bound_frac, _mult_bound_push
constexpr double kLargestInitialMultiplier = 1e3;  // constr_mult_init_max
constexpr double kScalingThreshold = 100;          // s_max
constexpr double kBarrierTolerance = 10;           // barrier_tol_factor
constexpr double kBarrierFactor = 0.2,
                 kBarrierPower = 1.5;  // mu_linear_decrease_factor, _superlinear_power
constexpr double kSmallestFractionToBoundary = 0.99;  // tau_min
// The adaptive update (Ipopt's mu_strategy adaptive, mu_oracle probing).
constexpr double kSmallestAdaptiveBarrier = 1e-11;                            // mu_min
constexpr double kLargestAdaptiveBarrier = 1e5, kLargestBarrierFactor = 1e3;  // mu_max, _fact
constexpr double kLargestCentering = 100;                                     // sigma_max
constexpr double kFixedModeFactor = 0.8;  // adaptive_mu_monotone_init_factor
// The free mode continues while the optimality error falls below this fraction of one of
// the last few iterations' (adaptive_mu_kkterror_red_fact, _red_iters).
constexpr double kProgressFactor = 0.9999;
constexpr int kProgressIterations = 4;
// The fixed mode starts from mu at least this fraction of the optimality error, and at most
// the solve's initial mu.
// - The floor: the free mode can leave the complementarity far below the error (a coarse
//   iiwa task with effort: mu 1e-11 at a dual infeasibility of 0.2). From 0.8 times the
//   average complementarity alone, the fixed mode kept the iterates against their bounds
//   until a barrier term was infinite (restoration_failed); the floor re-centres them
//   (solved, 31 iterations). The same floor in the free mode (a tenth or a hundredth of
//   the error, or of the dual infeasibility) cost the paper's problems up to twice the
//   iterations.
// - The cap: the shipped ANYmal jump's error of 1e4 made the floor 1e3, which held the dual
//   infeasibility at 900 for 30 iterations.
constexpr double kFixedModeErrorFactor = 0.1;
constexpr double kMultiplierReset = 1e10;  // kappa_sigma
// The filter line search.
constexpr double kThetaDecrease = 1e-5, kPhiDecrease = 1e-8;  // gamma_theta, gamma_phi
constexpr double kSwitchingFactor = 1, kSwitchingTheta = 1.1,
                 kSwitchingPhi = 2.3;          // delta, s_theta, s_phi
constexpr double kArmijo = 1e-8;               // eta_phi
constexpr double kSmallestStepFactor = 0.05;   // alpha_min_frac
constexpr int kSecondOrderCorrections = 4;     // max_soc
constexpr double kSecondOrderDecrease = 0.99;  // kappa_soc
// Inertia correction.
constexpr double kFirstRegularization = 1e-4, kSmallestRegularization = 1e-20,
                 kLargestRegularization = 1e20;  // Ipopt: 1e40; a larger one makes no step
constexpr double kRegularizationDecrease = 1.0 / 3, kRegularizationIncrease = 8,
                 kFirstRegularizationIncrease = 100;
constexpr double kDualRegularization = 1e-8, kDualRegularizationPower = 0.25;
// A solve whose residual ratio after refinement exceeds this is treated as singular (Ipopt's
// residual_ratio_singular), and the matrix regularized more, up to a number of times.
constexpr double kLargestSolveResidual = 1e-5;
// How far a bound that the point has come too close to is moved out, relative to
// max(1, |bound|): Ipopt's slack_move, machine epsilon to the power 3/4.
const double kSlackMove = std::pow(std::numeric_limits<double>::epsilon(), 0.75);
constexpr int kInaccurateSolveRetries = 8;
// Where the restoration cannot reduce the violation, a violation above this (Ipopt's
// constr_viol_tol) makes the problem infeasible there; below it, the restoration failed.
constexpr double kInfeasibleViolation = 1e-4;
constexpr double kLargestRestoredBoundMultiplier = 1e3;

/// The primal-dual iterate: the free variables, the slacks, the multipliers of g, and the
/// multipliers of the bounds of x and s (zero where there is no bound).
struct Iterate {
  VectorX<double> x, s, y, z_lower, z_upper, v_lower, v_upper;
};

/// Per-bound additions to mu in the complementarity a Newton step aims at, (distance + d)
/// (z + dz) = mu + shift, over the bounds of x and s as the iterate's multipliers are
/// (Mehrotra's corrector); empty: none.
struct ComplementarityShift {
  VectorX<double> z_lower, z_upper, v_lower, v_upper;
  bool empty() const { return z_lower.size() == 0; }
};

/// Which entries of a vector have a finite lower or upper bound.
struct Bounded {
  std::vector<int> lower, upper;
  explicit Bounded(const VectorX<double>& lo, const VectorX<double>& up) {
    for (Eigen::Index i = 0; i < lo.size(); ++i) {
      if (std::isfinite(lo[i])) lower.push_back(static_cast<int>(i));
      if (std::isfinite(up[i])) upper.push_back(static_cast<int>(i));
    }
  }
};

/// Moves `value` into the interior of [lower, upper] by `relative_push` of the bound (at
/// least 1) or of the width, as Ipopt's bound_push and bound_frac (both the same here).
VectorX<double> pushed_into_bounds(VectorX<double> value, const VectorX<double>& lower,
                                   const VectorX<double>& upper, double relative_push) {
  for (Eigen::Index i = 0; i < value.size(); ++i) {
    const double l = lower[i], u = upper[i];
    const double width = u - l;
    if (std::isfinite(l)) {
      double push = relative_push * std::max(1.0, std::abs(l));
      if (std::isfinite(u)) push = std::min(push, relative_push * width);
      value[i] = std::max(value[i], l + push);
    }
    if (std::isfinite(u)) {
      double push = relative_push * std::max(1.0, std::abs(u));
      if (std::isfinite(l)) push = std::min(push, relative_push * width);
      value[i] = std::min(value[i], u - push);
    }
    if (std::isfinite(l) && std::isfinite(u) && value[i] <= l) value[i] = 0.5 * (l + u);
  }
  return value;
}

/// The largest step in (0, 1] with value + step * direction >= (1 - tau) of the distance to
/// each bound (the fraction-to-the-boundary rule).
double largest_step(const VectorX<double>& value, const VectorX<double>& direction,
                    const VectorX<double>& lower, const VectorX<double>& upper,
                    const Bounded& bounded, double tau) {
  double step = 1;
  for (int i : bounded.lower)
    if (direction[i] < 0) step = std::min(step, -tau * (value[i] - lower[i]) / direction[i]);
  for (int i : bounded.upper)
    if (direction[i] > 0) step = std::min(step, tau * (upper[i] - value[i]) / direction[i]);
  return step;
}

/// The same for multipliers, which must stay positive.
double largest_multiplier_step(const VectorX<double>& value, const VectorX<double>& direction,
                               const std::vector<int>& indices, double tau) {
  double step = 1;
  for (int i : indices)
    if (direction[i] < 0) step = std::min(step, -tau * value[i] / direction[i]);
  return step;
}

class InteriorPointMethod {
 public:
  InteriorPointMethod(Transcription& transcription, const VectorX<double>& guess,
                      const InteriorPointOptions& options)
      : options_(options),
        start_(std::chrono::steady_clock::now()),
        cpu_start_(std::clock()),
        nlp_(transcription, guess, options.physical_scaling),
        system_(nlp_, options.elimination,
                options.hessian == HessianApproximation::LimitedMemory
                    ? options.limited_memory_history
                    : 0),
        n_(nlp_.num_variables()),
        m_(nlp_.num_rows()),
        m_c_(nlp_.num_equalities()),
        m_d_(nlp_.num_inequalities()),
        x_bounded_(nlp_.variable_lower(), nlp_.variable_upper()),
        s_bounded_(nlp_.inequality_lower(), nlp_.inequality_upper()) {
    if (options.hessian == HessianApproximation::LimitedMemory)
      bfgs_ = std::make_unique<LimitedMemoryBfgs>(n_, options.limited_memory_history);
  }

  SolveResult solve(const VectorX<double>& guess);

 private:
  // Evaluations at a point (x, s), scaled.
  struct Evaluation {
    double objective = 0, barrier_objective = 0, theta = 0;
    VectorX<double> residual;  // [c(x); d(x) - s]
  };
  /// Evaluates f and g at (x, s); false if they are not finite or throw.
  bool evaluate(const VectorX<double>& x, const VectorX<double>& s, Evaluation& evaluation);
  double barrier_terms(const VectorX<double>& x, const VectorX<double>& s) const;

  /// The starting point: x pushed into its bounds, s into the rows' bounds at x, bound
  /// multipliers 1, and y the least-squares multipliers (zero if they are large).
  bool initialize(const VectorX<double>& guess);
  /// y: the least-squares multipliers at the current iterate, or zero if they are large.
  void estimate_multipliers();
  /// The multipliers of a warm start, into the scaled problem; false if their sizes are
  /// wrong.
  bool warm_start_multipliers(const InteriorPointOptions::WarmStart& start);
  /// The gradient and Jacobian at the current x (after a step was taken).
  bool evaluate_derivatives();
  /// The dual residual of the barrier problem (mu = 0: of the NLP) at the current iterate,
  /// over x then s.
  VectorX<double> dual_residual(double mu) const;
  /// The barrier problem's dual residual, also for mu = 0 (the affine-scaling step's).
  VectorX<double> barrier_dual_residual(double mu) const;
  /// Calls visit(distance * multiplier) for every bound of x and s.
  template <typename Visit>
  void for_each_complementarity_product(Visit visit) const;
  /// The average of distance * multiplier over every bound (0 without bounds).
  double average_complementarity() const;
  /// Mehrotra's probing: the barrier parameter sigma * mu_average, sigma = (mu_affine /
  /// mu_average)^3, from the affine-scaling direction `affine` (the Newton step with mu = 0)
  /// and the complementarity a full step to the boundary along it would leave.
  /// `affine_step` holds the direction's bound multiplier steps (bound_multiplier_steps with
  /// mu = 0), which the corrector uses too.
  double probing_barrier(const VectorX<double>& affine, const Iterate& affine_step) const;
  /// Mehrotra's corrector: minus the product of each bound's distance and multiplier
  /// changes along the affine-scaling direction `affine`.
  ComplementarityShift mehrotra_shift(const VectorX<double>& affine,
                                      const Iterate& affine_step) const;
  /// What `shift` adds to the barrier problem's dual residual, over x then s (the shift over
  /// the distance, with the sign of the barrier gradient's term of the bound).
  VectorX<double> shift_gradient(const ComplementarityShift& shift) const;
  /// Sigma: the barrier terms' diagonal of the Newton system over x then s (bound
  /// multiplier over distance to the bound, summed over both bounds).
  VectorX<double> barrier_diagonal() const;
  /// The Hessian of the barrier terms with parameter mu over x then s (mu / distance^2,
  /// summed over both bounds).
  VectorX<double> barrier_hessian(double mu) const;
  /// The gradient of the barrier objective over x then s.
  VectorX<double> barrier_gradient(double mu) const;
  /// The largest complementarity residual |distance * multiplier - mu|.
  double complementarity(double mu) const;
  /// Ipopt's optimality error of the barrier problem (mu = 0: of the NLP), scaled.
  double optimality_error(double mu, const VectorX<double>& dual) const;
  /// The rhs of the Newton system with dual residual `dual_mu` and row residual `rows`.
  VectorX<double> newton_rhs(const VectorX<double>& dual_mu, const VectorX<double>& rows) const;
  /// Factorizes the Newton system at the current iterate with inertia correction; false if
  /// no regularization gives a minimizer's inertia. `inaccurate`: the last factorization
  /// solved inaccurately, so regularize more.
  bool factorize_newton_system(double mu, bool inaccurate);
  bool solve_newton_system(VectorX<double>& rhs);
  // Each column of rhs, in one pass over the factors: whether each solve is accurate.
  void solve_newton_systems(MatrixX<double>& rhs, bool* accurate);
  bool accurate_solve(double relative, double rhs_norm,
                      const Eigen::Ref<const VectorX<double>>& solution) const;
  /// The bound multipliers' steps of the primal step (dx, ds), aiming at mu plus `shift`.
  void bound_multiplier_steps(double mu, const ComplementarityShift& shift,
                              const VectorX<double>& dx, const VectorX<double>& ds,
                              Iterate& step) const;
  double primal_step_limit(const VectorX<double>& dx, const VectorX<double>& ds, double tau) const;
  /// The same for the bound multipliers' steps in `step`.
  double dual_step_limit(const Iterate& step, double tau) const;
  /// The product of the primal and dual steps to the fraction-to-the-boundary of `direction`
  /// aiming at mu + `shift`.
  double step_lengths(double mu, const ComplementarityShift& shift,
                      const VectorX<double>& direction) const;
  /// The filter line search with second-order corrections along `direction`, the Newton
  /// step of the dual residual `dual_mu` and the complementarity mu + `shift`; true if a
  /// step was taken.
  bool line_search(double mu, const VectorX<double>& dual_mu, const ComplementarityShift& shift,
                   const VectorX<double>& direction);
  /// Whether a trial point is acceptable to the filter and the current iterate; sets
  /// `f_type` if the step is one of the objective (switching condition holds).
  bool acceptable(double theta_trial, double phi_trial, double alpha, double slope, double theta,
                  double phi, bool& f_type) const;
  void take_step(double mu, const ComplementarityShift& shift, const VectorX<double>& direction,
                 double alpha);
  /// The feasibility restoration, when the line search finds no step: minimum-norm
  /// Gauss-Newton steps on the constraint violation (the Newton system without the
  /// Hessian, in the metric of the barrier terms plus a proximity term), kept inside the
  /// bounds, until a point is acceptable to the filter with a tenth less violation.
  enum class Restoration { Restored, Stationary, Failed };
  Restoration restore(double mu);
  /// Keeps each bound multiplier within a factor kMultiplierReset of mu / distance.
  void reset_bound_multipliers(double mu);
  /// With a limited-memory Hessian: keeps the point and derivatives before a step, and after
  /// it adds the pair of the step and the change of the Lagrangian's gradient.
  void remember_point_before_step();
  void update_limited_memory_hessian();

  /// Unscaled measures of the current iterate: the largest violation of a row, and of the
  /// dual residual `dual` (of the method's variables) the largest in the transcription's.
  double unscaled_violation() const;
  double unscaled_dual_infeasibility(const VectorX<double>& dual) const;
  void record(int iteration, double dual_infeasibility, double mu);
  double elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  double cpu_seconds() const { return double(std::clock() - cpu_start_) / CLOCKS_PER_SEC; }
  SolveResult finish(SolveStatus status, std::string message, int iterations);

  const InteriorPointOptions& options_;
  // Started before the scaling and the KKT solver's analysis are made, so that the solve
  // time counts them, as Ipopt's counts its own (the TNLP's structure, MUMPS's analysis).
  std::chrono::steady_clock::time_point start_;
  std::clock_t cpu_start_;
  InteriorPointNlp nlp_;
  NewtonSystem system_;
  // The limited-memory Hessian (unset: the exact one), and the point and derivatives before
  // the last step, of which its pairs are made.
  std::unique_ptr<LimitedMemoryBfgs> bfgs_;
  VectorX<double> previous_x_, previous_gradient_, previous_jacobian_, pair_step_, pair_change_;
  const int n_, m_, m_c_, m_d_;
  const Bounded x_bounded_, s_bounded_;

  Iterate current_;
  Evaluation evaluation_;                // at the current iterate
  VectorX<double> gradient_, jacobian_;  // at the current iterate
  Filter filter_;
  double theta_max_ = 0, theta_min_ = 0;
  double tau_ = kSmallestFractionToBoundary;
  double regularization_ = 0, last_regularization_ = 0, dual_regularization_ = 0;
  // Of the last step, for the log.
  double alpha_primal_ = 0, alpha_dual_ = 0, step_norm_ = 0;
  int trials_ = 0;
  std::string evaluation_error_;
  bool non_finite_ = false;  // an evaluation returned a NaN or an infinity: the solve stops
  SolveResult result_;
  VectorX<double> least_infeasible_;
  double least_infeasibility_ = kInfinity;
  int least_infeasible_iteration_ = -1;
};

bool InteriorPointMethod::evaluate(const VectorX<double>& x, const VectorX<double>& s,
                                   Evaluation& evaluation) {
  try {
    nlp_.set_point(x);
    evaluation.objective = nlp_.objective();
    const VectorX<double>& g = nlp_.constraints();
    evaluation.residual = g;
    evaluation.residual.tail(m_d_) -= s;
  } catch (const std::exception& error) {
    evaluation_error_ = error.what();
    return false;
  }
  if (!std::isfinite(evaluation.objective) || !evaluation.residual.allFinite()) {
    non_finite_ = true;
    const std::string where = nlp_.transcription().describe_non_finite_evaluation();
    evaluation_error_ = "not finite: " + (where.empty() ? "a problem function" : where);
    return false;
  }
  evaluation.theta = evaluation.residual.lpNorm<1>();
  return true;
}

double InteriorPointMethod::barrier_terms(const VectorX<double>& x,
                                          const VectorX<double>& s) const {
  double sum = 0;
  for (int i : x_bounded_.lower) sum += std::log(x[i] - nlp_.variable_lower()[i]);
  for (int i : x_bounded_.upper) sum += std::log(nlp_.variable_upper()[i] - x[i]);
  for (int i : s_bounded_.lower) sum += std::log(s[i] - nlp_.inequality_lower()[i]);
  for (int i : s_bounded_.upper) sum += std::log(nlp_.inequality_upper()[i] - s[i]);
  return -sum;
}

VectorX<double> InteriorPointMethod::dual_residual(double mu) const {
  VectorX<double> dual = barrier_dual_residual(mu);
  // The NLP's: the bound multipliers in place of the barrier terms mu / distance.
  if (mu == 0) {
    dual.head(n_) += current_.z_upper - current_.z_lower;
    dual.tail(m_d_) += current_.v_upper - current_.v_lower;
  }
  return dual;
}

template <typename Visit>
void InteriorPointMethod::for_each_complementarity_product(Visit visit) const {
  const Iterate& it = current_;
  for (int i : x_bounded_.lower) visit((it.x[i] - nlp_.variable_lower()[i]) * it.z_lower[i]);
  for (int i : x_bounded_.upper) visit((nlp_.variable_upper()[i] - it.x[i]) * it.z_upper[i]);
  for (int i : s_bounded_.lower) visit((it.s[i] - nlp_.inequality_lower()[i]) * it.v_lower[i]);
  for (int i : s_bounded_.upper) visit((nlp_.inequality_upper()[i] - it.s[i]) * it.v_upper[i]);
}

double InteriorPointMethod::average_complementarity() const {
  double sum = 0;
  std::size_t count = 0;
  for_each_complementarity_product([&](double product) {
    sum += product;
    ++count;
  });
  return count > 0 ? sum / static_cast<double>(count) : 0;
}

double InteriorPointMethod::probing_barrier(const VectorX<double>& affine,
                                            const Iterate& step) const {
  const Iterate& it = current_;
  const VectorX<double> dx = affine.head(n_), ds = affine.segment(n_, m_d_);
  // The longest steps to the boundary (tau = 1), primal and dual apart.
  const double alpha = primal_step_limit(dx, ds, 1);
  const double alpha_dual = dual_step_limit(step, 1);
  double sum = 0;
  std::size_t count = 0;
  auto add = [&](const std::vector<int>& indices, auto distance, const VectorX<double>& direction,
                 double sign, const VectorX<double>& z, const VectorX<double>& dz) {
    for (int i : indices) {
      sum += (distance(i) + sign * alpha * direction[i]) * (z[i] + alpha_dual * dz[i]);
      ++count;
    }
  };
  const VectorX<double>&x_lower = nlp_.variable_lower(), &x_upper = nlp_.variable_upper();
  const VectorX<double>&s_lower = nlp_.inequality_lower(), &s_upper = nlp_.inequality_upper();
  add(
      x_bounded_.lower, [&](int i) { return it.x[i] - x_lower[i]; }, dx, 1, it.z_lower,
      step.z_lower);
  add(
      x_bounded_.upper, [&](int i) { return x_upper[i] - it.x[i]; }, dx, -1, it.z_upper,
      step.z_upper);
  add(
      s_bounded_.lower, [&](int i) { return it.s[i] - s_lower[i]; }, ds, 1, it.v_lower,
      step.v_lower);
  add(
      s_bounded_.upper, [&](int i) { return s_upper[i] - it.s[i]; }, ds, -1, it.v_upper,
      step.v_upper);
  const double average = average_complementarity();
  if (count == 0 || !(average > 0)) return 0;
  const double affine_average = std::max(0.0, sum / static_cast<double>(count));
  const double sigma = std::min(kLargestCentering, std::pow(affine_average / average, 3));
  return sigma * average;
}

ComplementarityShift InteriorPointMethod::mehrotra_shift(const VectorX<double>& affine,
                                                         const Iterate& step) const {
  const VectorX<double> dx = affine.head(n_), ds = affine.segment(n_, m_d_);
  ComplementarityShift shift;
  // A lower bound's distance changes by the step, an upper one's by minus it.
  auto products = [](const std::vector<int>& indices, const VectorX<double>& direction, double sign,
                     const VectorX<double>& multiplier_step, VectorX<double>& out) {
    out.setZero(multiplier_step.size());
    for (int i : indices) out[i] = -sign * direction[i] * multiplier_step[i];
  };
  products(x_bounded_.lower, dx, 1, step.z_lower, shift.z_lower);
  products(x_bounded_.upper, dx, -1, step.z_upper, shift.z_upper);
  products(s_bounded_.lower, ds, 1, step.v_lower, shift.v_lower);
  products(s_bounded_.upper, ds, -1, step.v_upper, shift.v_upper);
  return shift;
}

VectorX<double> InteriorPointMethod::shift_gradient(const ComplementarityShift& shift) const {
  const Iterate& it = current_;
  VectorX<double> gradient = VectorX<double>::Zero(n_ + m_d_);
  for (int i : x_bounded_.lower)
    gradient[i] -= shift.z_lower[i] / (it.x[i] - nlp_.variable_lower()[i]);
  for (int i : x_bounded_.upper)
    gradient[i] += shift.z_upper[i] / (nlp_.variable_upper()[i] - it.x[i]);
  for (int i : s_bounded_.lower)
    gradient[n_ + i] -= shift.v_lower[i] / (it.s[i] - nlp_.inequality_lower()[i]);
  for (int i : s_bounded_.upper)
    gradient[n_ + i] += shift.v_upper[i] / (nlp_.inequality_upper()[i] - it.s[i]);
  return gradient;
}

VectorX<double> InteriorPointMethod::barrier_dual_residual(double mu) const {
  const Iterate& it = current_;
  // The barrier problem's: the barrier objective's gradient plus J^T y over x and -y over s.
  VectorX<double> dual = barrier_gradient(mu);  // with mu = 0: the objective's alone
  for (std::size_t e = 0; e < nlp_.jacobian_rows().size(); ++e)
    dual[nlp_.jacobian_columns()[e]] +=
        jacobian_[static_cast<Eigen::Index>(e)] * it.y[nlp_.jacobian_rows()[e]];
  dual.tail(m_d_) -= it.y.tail(m_d_);
  return dual;
}

double InteriorPointMethod::complementarity(double mu) const {
  double largest = 0;
  for_each_complementarity_product(
      [&](double product) { largest = std::max(largest, std::abs(product - mu)); });
  return largest;
}

double InteriorPointMethod::optimality_error(double mu, const VectorX<double>& dual) const {
  const Iterate& it = current_;
  const double bound_multipliers = it.z_lower.lpNorm<1>() + it.z_upper.lpNorm<1>() +
                                   it.v_lower.lpNorm<1>() + it.v_upper.lpNorm<1>();
  const int num_bounds = static_cast<int>(x_bounded_.lower.size() + x_bounded_.upper.size() +
                                          s_bounded_.lower.size() + s_bounded_.upper.size());
  const double dual_scale = std::max(kScalingThreshold, (it.y.lpNorm<1>() + bound_multipliers) /
                                                            std::max(1, m_ + num_bounds)) /
                            kScalingThreshold;
  const double complementarity_scale =
      std::max(kScalingThreshold, bound_multipliers / std::max(1, num_bounds)) / kScalingThreshold;
  const double primal = m_ > 0 ? evaluation_.residual.lpNorm<Eigen::Infinity>() : 0;
  const double dual_error = dual.size() > 0 ? dual.lpNorm<Eigen::Infinity>() : 0;
  return std::max({dual_error / dual_scale, primal, complementarity(mu) / complementarity_scale});
}

VectorX<double> InteriorPointMethod::newton_rhs(const VectorX<double>& dual_mu,
                                                const VectorX<double>& rows) const {
  VectorX<double> rhs(system_.dimension());
  rhs.head(n_ + m_d_) = -dual_mu;
  rhs.tail(m_) = -rows;
  return rhs;
}

bool InteriorPointMethod::factorize_newton_system(double mu, bool inaccurate) {
  const Iterate& it = current_;
  // A limited-memory Hessian is never evaluated: that is its point (Ipopt's likewise).
  const VectorX<double> no_hessian;
  const VectorX<double>& hessian = bfgs_ ? no_hessian : nlp_.hessian_values(1, it.y);
  const VectorX<double> sigma = barrier_diagonal();

  auto attempt = [&](double delta_w, double delta_c) {
    const VectorX<double> primal = sigma.array() + delta_w;
    const VectorX<double> rows = VectorX<double>::Constant(m_, -delta_c);
    const KktFactorizationStatus status = bfgs_
                                              ? system_.factorize(*bfgs_, jacobian_, primal, rows)
                                              : system_.factorize(hessian, jacobian_, primal, rows);
    if (options_.print_level >= 2)
      std::printf("  factorize dw %.2e dc %.2e: %d %s (+%d -%d 0:%d)\n", delta_w, delta_c,
                  static_cast<int>(status), system_.solver().diagnosis().c_str(),
                  system_.inertia().positive, system_.inertia().negative, system_.inertia().zero);
    return status;
  };
  // Ipopt's inertia correction (Waechter and Biegler 2006, Algorithm IC). After an
  // inaccurate solve the matrix counts as singular: both regularizations, larger than the
  // last ones.
  const double first_dual_regularization =
      kDualRegularization * std::pow(mu, kDualRegularizationPower);
  const double previous = regularization_;
  regularization_ = 0;
  dual_regularization_ = inaccurate ? first_dual_regularization : 0;
  if (!inaccurate) {
    const KktFactorizationStatus status = attempt(0, 0);
    if (status == KktFactorizationStatus::Success) return true;
    // A breakdown of the elimination is no inertia to correct: a primal regularization only
    // makes it worse (KktFactorizationStatus::Breakdown), so the caller takes a restoration
    // step instead of sweeping delta_w up to its limit (20 failed factorizations).
    if (status == KktFactorizationStatus::Breakdown) return false;
    if (status == KktFactorizationStatus::Singular)
      dual_regularization_ = first_dual_regularization;
  }
  if (inaccurate && previous > 0)
    regularization_ = previous * kRegularizationIncrease;
  else
    regularization_ =
        last_regularization_ == 0
            ? kFirstRegularization
            : std::max(kSmallestRegularization, kRegularizationDecrease * last_regularization_);
  while (regularization_ <= kLargestRegularization) {
    const KktFactorizationStatus status = attempt(regularization_, dual_regularization_);
    if (status == KktFactorizationStatus::Success) {
      last_regularization_ = regularization_;
      return true;
    }
    if (status == KktFactorizationStatus::Breakdown) return false;
    if (status == KktFactorizationStatus::Singular && dual_regularization_ == 0)
      dual_regularization_ = first_dual_regularization;
    regularization_ *=
        last_regularization_ == 0 ? kFirstRegularizationIncrease : kRegularizationIncrease;
  }
  return false;
}

bool InteriorPointMethod::solve_newton_system(VectorX<double>& rhs) {
  const double rhs_norm = rhs.size() ? rhs.lpNorm<Eigen::Infinity>() : 0;
  const double relative = system_.solve(rhs);
  return accurate_solve(relative, rhs_norm, rhs);
}

void InteriorPointMethod::solve_newton_systems(MatrixX<double>& rhs, bool* accurate) {
  VectorX<double> rhs_norms(rhs.cols()), relative;
  for (Eigen::Index c = 0; c < rhs.cols(); ++c)
    rhs_norms[c] = rhs.rows() ? rhs.col(c).lpNorm<Eigen::Infinity>() : 0;
  system_.solve(rhs, relative);
  for (Eigen::Index c = 0; c < rhs.cols(); ++c)
    accurate[c] = accurate_solve(relative[c], rhs_norms[c], rhs.col(c));
}

bool InteriorPointMethod::accurate_solve(double relative, double rhs_norm,
                                         const Eigen::Ref<const VectorX<double>>& solution) const {
  // Ipopt's residual ratio: the residual against the solution's size as well as the
  // right-hand side's, so that a long step with a small relative error counts as accurate.
  const double solution_norm = solution.size() ? solution.lpNorm<Eigen::Infinity>() : 0;
  const double ratio = kkt_residual_ratio(relative * rhs_norm, solution_norm, rhs_norm);
  if (options_.print_level >= 2)
    std::printf("  solve: relative residual %.2e, residual ratio %.2e\n", relative, ratio);
  return std::isfinite(ratio) && ratio <= kLargestSolveResidual;
}

void InteriorPointMethod::bound_multiplier_steps(double mu, const ComplementarityShift& shift,
                                                 const VectorX<double>& dx,
                                                 const VectorX<double>& ds, Iterate& step) const {
  const Iterate& it = current_;
  step.z_lower.setZero(n_);
  step.z_upper.setZero(n_);
  step.v_lower.setZero(m_d_);
  step.v_upper.setZero(m_d_);
  // (distance + sign d) (z + dz) = mu + shift linearized: dz = (mu + shift - sign z d) /
  // distance - z, with d the bounded entry's step and sign +1 for a lower bound, -1 for an
  // upper one.
  auto steps = [&](const std::vector<int>& indices, const VectorX<double>& multipliers,
                   const VectorX<double>& direction, auto distance, double sign,
                   const VectorX<double>& shifts, VectorX<double>& multiplier_step) {
    for (int i : indices)
      multiplier_step[i] =
          (mu + (shift.empty() ? 0 : shifts[i]) - sign * multipliers[i] * direction[i]) /
              distance(i) -
          multipliers[i];
  };
  const VectorX<double>&x_lower = nlp_.variable_lower(), &x_upper = nlp_.variable_upper();
  const VectorX<double>&s_lower = nlp_.inequality_lower(), &s_upper = nlp_.inequality_upper();
  steps(
      x_bounded_.lower, it.z_lower, dx, [&](int i) { return it.x[i] - x_lower[i]; }, 1,
      shift.z_lower, step.z_lower);
  steps(
      x_bounded_.upper, it.z_upper, dx, [&](int i) { return x_upper[i] - it.x[i]; }, -1,
      shift.z_upper, step.z_upper);
  steps(
      s_bounded_.lower, it.v_lower, ds, [&](int i) { return it.s[i] - s_lower[i]; }, 1,
      shift.v_lower, step.v_lower);
  steps(
      s_bounded_.upper, it.v_upper, ds, [&](int i) { return s_upper[i] - it.s[i]; }, -1,
      shift.v_upper, step.v_upper);
}

double InteriorPointMethod::primal_step_limit(const VectorX<double>& dx, const VectorX<double>& ds,
                                              double tau) const {
  return std::min(
      largest_step(current_.x, dx, nlp_.variable_lower(), nlp_.variable_upper(), x_bounded_, tau),
      largest_step(current_.s, ds, nlp_.inequality_lower(), nlp_.inequality_upper(), s_bounded_,
                   tau));
}

double InteriorPointMethod::dual_step_limit(const Iterate& step, double tau) const {
  return std::min({largest_multiplier_step(current_.z_lower, step.z_lower, x_bounded_.lower, tau),
                   largest_multiplier_step(current_.z_upper, step.z_upper, x_bounded_.upper, tau),
                   largest_multiplier_step(current_.v_lower, step.v_lower, s_bounded_.lower, tau),
                   largest_multiplier_step(current_.v_upper, step.v_upper, s_bounded_.upper, tau)});
}

double InteriorPointMethod::step_lengths(double mu, const ComplementarityShift& shift,
                                         const VectorX<double>& direction) const {
  const VectorX<double> dx = direction.head(n_), ds = direction.segment(n_, m_d_);
  Iterate step;
  bound_multiplier_steps(mu, shift, dx, ds, step);
  return primal_step_limit(dx, ds, tau_) * dual_step_limit(step, tau_);
}

void InteriorPointMethod::take_step(double mu, const ComplementarityShift& shift,
                                    const VectorX<double>& direction, double alpha) {
  Iterate step;
  const VectorX<double> dx = direction.head(n_), ds = direction.segment(n_, m_d_);
  bound_multiplier_steps(mu, shift, dx, ds, step);
  const double alpha_dual = dual_step_limit(step, tau_);
  current_.x += alpha * dx;
  current_.s += alpha * ds;
  current_.y += alpha * direction.tail(m_);
  current_.z_lower += alpha_dual * step.z_lower;
  current_.z_upper += alpha_dual * step.z_upper;
  current_.v_lower += alpha_dual * step.v_lower;
  current_.v_upper += alpha_dual * step.v_upper;
  alpha_primal_ = alpha;
  alpha_dual_ = alpha_dual;
  step_norm_ = alpha * direction.head(n_ + m_d_).lpNorm<Eigen::Infinity>();
  // Ipopt's slack_move, with its threshold machine epsilon times min(1, mu): the coarse
  // ANYmal jump minimizing effort reached mu = 1.6e-10 with a variable at a distance of 0
  // from its bound, and every factorization after had an infinite barrier term.
  nlp_.move_bounds_away(current_.x, current_.s,
                        std::numeric_limits<double>::epsilon() * std::min(1.0, mu), kSlackMove);
}

bool InteriorPointMethod::evaluate_derivatives() {
  try {
    nlp_.set_point(current_.x);
    gradient_ = nlp_.gradient();
    jacobian_ = nlp_.jacobian_values();
  } catch (const std::exception& error) {
    evaluation_error_ = error.what();
    return false;
  }
  if (!gradient_.allFinite() || !jacobian_.allFinite()) {
    non_finite_ = true;
    const std::string where = nlp_.transcription().describe_non_finite_evaluation();
    evaluation_error_ = "not finite: " + (where.empty() ? "a derivative" : where);
    return false;
  }
  return true;
}

bool InteriorPointMethod::initialize(const VectorX<double>& guess) {
  Iterate& it = current_;
  const double push = options_.warm_start ? kWarmStartPush : kBoundPush;
  it.x =
      pushed_into_bounds(nlp_.free_part(guess), nlp_.variable_lower(), nlp_.variable_upper(), push);
  it.s = VectorX<double>::Zero(m_d_);
  if (!evaluate(it.x, it.s, evaluation_)) return false;
  it.s = pushed_into_bounds(evaluation_.residual.tail(m_d_), nlp_.inequality_lower(),
                            nlp_.inequality_upper(), push);
  if (!evaluate(it.x, it.s, evaluation_) || !evaluate_derivatives()) return false;
  theta_max_ = 1e4 * std::max(1.0, evaluation_.theta);
  theta_min_ = 1e-4 * std::max(1.0, evaluation_.theta);
  if (options_.warm_start) return warm_start_multipliers(*options_.warm_start);
  auto ones_where = [](const std::vector<int>& indices, int size) {
    VectorX<double> value = VectorX<double>::Zero(size);
    for (int i : indices) value[i] = 1;
    return value;
  };
  it.z_lower = ones_where(x_bounded_.lower, n_);
  it.z_upper = ones_where(x_bounded_.upper, n_);
  it.v_lower = ones_where(s_bounded_.lower, m_d_);
  it.v_upper = ones_where(s_bounded_.upper, m_d_);

  estimate_multipliers();
  return true;
}

bool InteriorPointMethod::warm_start_multipliers(const InteriorPointOptions::WarmStart& start) {
  Transcription& transcription = nlp_.transcription();
  const int variables = transcription.num_variables(), rows = transcription.num_constraints();
  if (start.constraint_multipliers.size() != rows ||
      start.lower_bound_multipliers.size() != variables ||
      start.upper_bound_multipliers.size() != variables) {
    evaluation_error_ = "the warm start's multipliers have the wrong sizes (expected " +
                        std::to_string(rows) + " rows and " + std::to_string(variables) +
                        " variables)";
    return false;
  }
  // Into the scaled problem: y = y_t s_f / D (a row of g is D times the transcription's),
  // z = z_t s_f m (a variable of the method is the transcription's over m); the bound
  // multipliers of s are those of the inequality rows' bounds in g, which the
  // transcription's multiplier of the row carries with its sign (negative at the lower).
  Iterate& it = current_;
  const double scale = nlp_.objective_scale();
  it.y.resize(m_);
  for (int r = 0; r < m_; ++r)
    it.y[r] = start.constraint_multipliers[nlp_.rows()[r]] * scale / nlp_.row_scales()[r];
  it.z_lower.setZero(n_);
  it.z_upper.setZero(n_);
  const VectorX<double>& magnitudes = nlp_.variable_magnitudes();
  for (int i : x_bounded_.lower)
    it.z_lower[i] =
        std::max(kWarmStartPush,
                 start.lower_bound_multipliers[nlp_.free_variables()[i]] * scale * magnitudes[i]);
  for (int i : x_bounded_.upper)
    it.z_upper[i] =
        std::max(kWarmStartPush,
                 start.upper_bound_multipliers[nlp_.free_variables()[i]] * scale * magnitudes[i]);
  // The slack's bound multipliers follow from the row's: -y_d - v_lower + v_upper = 0.
  it.v_lower.setZero(m_d_);
  it.v_upper.setZero(m_d_);
  for (int i : s_bounded_.lower) it.v_lower[i] = std::max(kWarmStartPush, -it.y[m_c_ + i]);
  for (int i : s_bounded_.upper) it.v_upper[i] = std::max(kWarmStartPush, it.y[m_c_ + i]);
  return true;
}

void InteriorPointMethod::estimate_multipliers() {
  // The least-squares multipliers: [I J^T; J 0] [w; y] = -[grad f - z; 0].
  Iterate& it = current_;
  it.y = VectorX<double>::Zero(m_);
  const VectorX<double> no_hessian = VectorX<double>::Zero(system_.num_hessian_values());
  if (m_ == 0 || system_.factorize(no_hessian, jacobian_, VectorX<double>::Ones(n_ + m_d_),
                                   VectorX<double>::Zero(m_)) != KktFactorizationStatus::Success)
    return;
  VectorX<double> rhs = VectorX<double>::Zero(system_.dimension());
  rhs.head(n_) = -(gradient_ - it.z_lower + it.z_upper);
  rhs.segment(n_, m_d_) = -(it.v_upper - it.v_lower);
  if (solve_newton_system(rhs) &&
      rhs.tail(m_).lpNorm<Eigen::Infinity>() <= kLargestInitialMultiplier)
    it.y = rhs.tail(m_);
}

VectorX<double> InteriorPointMethod::barrier_diagonal() const {
  const Iterate& it = current_;
  VectorX<double> sigma = VectorX<double>::Zero(n_ + m_d_);
  for (int i : x_bounded_.lower) sigma[i] += it.z_lower[i] / (it.x[i] - nlp_.variable_lower()[i]);
  for (int i : x_bounded_.upper) sigma[i] += it.z_upper[i] / (nlp_.variable_upper()[i] - it.x[i]);
  for (int i : s_bounded_.lower)
    sigma[n_ + i] += it.v_lower[i] / (it.s[i] - nlp_.inequality_lower()[i]);
  for (int i : s_bounded_.upper)
    sigma[n_ + i] += it.v_upper[i] / (nlp_.inequality_upper()[i] - it.s[i]);
  return sigma;
}

VectorX<double> InteriorPointMethod::barrier_hessian(double mu) const {
  const Iterate& it = current_;
  VectorX<double> hessian = VectorX<double>::Zero(n_ + m_d_);
  auto add = [&](int position, double distance) {
    hessian[position] += mu / (distance * distance);
  };
  for (int i : x_bounded_.lower) add(i, it.x[i] - nlp_.variable_lower()[i]);
  for (int i : x_bounded_.upper) add(i, nlp_.variable_upper()[i] - it.x[i]);
  for (int i : s_bounded_.lower) add(n_ + i, it.s[i] - nlp_.inequality_lower()[i]);
  for (int i : s_bounded_.upper) add(n_ + i, nlp_.inequality_upper()[i] - it.s[i]);
  return hessian;
}

VectorX<double> InteriorPointMethod::barrier_gradient(double mu) const {
  const Iterate& it = current_;
  VectorX<double> gradient = VectorX<double>::Zero(n_ + m_d_);
  gradient.head(n_) = gradient_;
  for (int i : x_bounded_.lower) gradient[i] -= mu / (it.x[i] - nlp_.variable_lower()[i]);
  for (int i : x_bounded_.upper) gradient[i] += mu / (nlp_.variable_upper()[i] - it.x[i]);
  for (int i : s_bounded_.lower) gradient[n_ + i] -= mu / (it.s[i] - nlp_.inequality_lower()[i]);
  for (int i : s_bounded_.upper) gradient[n_ + i] += mu / (nlp_.inequality_upper()[i] - it.s[i]);
  return gradient;
}

bool InteriorPointMethod::acceptable(double theta_trial, double phi_trial, double alpha,
                                     double slope, double theta, double phi, bool& f_type) const {
  f_type = false;
  if (theta_trial > theta_max_ || !filter_.acceptable(theta_trial, phi_trial)) return false;
  // Round-off in phi must not reject a step that changes nothing.
  const double roundoff = 10 * std::numeric_limits<double>::epsilon() * std::abs(phi);
  const bool switching = slope < 0 && alpha * std::pow(-slope, kSwitchingPhi) >
                                          kSwitchingFactor * std::pow(theta, kSwitchingTheta);
  if (theta <= theta_min_ && switching) {
    f_type = true;
    return phi_trial - phi - roundoff <= kArmijo * alpha * slope;
  }
  return theta_trial <= (1 - kThetaDecrease) * theta ||
         phi_trial - roundoff <= phi - kPhiDecrease * theta;
}

bool InteriorPointMethod::line_search(double mu, const VectorX<double>& dual_mu,
                                      const ComplementarityShift& shift,
                                      const VectorX<double>& direction) {
  const Iterate& it = current_;
  const VectorX<double> dx = direction.head(n_), ds = direction.segment(n_, m_d_);
  const double theta = evaluation_.theta;
  const double phi = evaluation_.objective + mu * barrier_terms(it.x, it.s);
  const double slope = barrier_gradient(mu).dot(direction.head(n_ + m_d_));
  double smallest = kThetaDecrease;
  if (slope < 0) {
    smallest = std::min(smallest, kPhiDecrease * theta / -slope);
    if (theta <= theta_min_)
      smallest = std::min(smallest, kSwitchingFactor * std::pow(theta, kSwitchingTheta) /
                                        std::pow(-slope, kSwitchingPhi));
  }
  smallest *= kSmallestStepFactor;

  Evaluation trial;
  auto try_point = [&](const VectorX<double>& step, double alpha, double alpha_test) {
    const VectorX<double> x = it.x + alpha * step.head(n_);
    const VectorX<double> s = it.s + alpha * step.segment(n_, m_d_);
    if (!evaluate(x, s, trial)) return false;
    const double phi_trial = trial.objective + mu * barrier_terms(x, s);
    bool f_type = false;
    if (!acceptable(trial.theta, phi_trial, alpha_test, slope, theta, phi, f_type)) return false;
    if (!f_type) filter_.add((1 - kThetaDecrease) * theta, phi - kPhiDecrease * theta);
    take_step(mu, shift, step, alpha);
    evaluation_ = trial;
    return true;
  };

  const double alpha_max = primal_step_limit(dx, ds, tau_);
  double alpha = alpha_max;
  for (trials_ = 1;; ++trials_) {
    if (try_point(direction, alpha, alpha)) return true;
    if (non_finite_) return false;  // the solve stops (issue 16): no step around a NaN
    // Second-order corrections of the first trial, if it did not reduce the violation.
    if (trials_ == 1 && std::isfinite(trial.theta) && trial.residual.size() == m_ &&
        trial.theta >= theta) {
      VectorX<double> corrected_rows = alpha * evaluation_.residual + trial.residual;
      double theta_before = trial.theta;
      for (int correction = 0; correction < kSecondOrderCorrections; ++correction) {
        VectorX<double> step = newton_rhs(dual_mu, corrected_rows);
        if (!solve_newton_system(step)) break;
        const double alpha_correction =
            primal_step_limit(step.head(n_), step.segment(n_, m_d_), tau_);
        if (try_point(step, alpha_correction, alpha)) return true;
        if (trial.residual.size() != m_ || trial.theta > kSecondOrderDecrease * theta_before) break;
        theta_before = trial.theta;
        corrected_rows = alpha_correction * corrected_rows + trial.residual;
      }
    }
    trial.theta = kInfinity;
    trial.residual.resize(0);
    alpha *= 0.5;
    if (alpha < smallest) return false;
  }
}

InteriorPointMethod::Restoration InteriorPointMethod::restore(double mu) {
  constexpr int kMaxRestorationSteps = 100;
  constexpr double kRequiredDecrease = 0.9, kSufficientDecrease = 1e-4;
  const double theta_start = evaluation_.theta;
  const double phi_start = evaluation_.objective + mu * barrier_terms(current_.x, current_.s);
  filter_.add((1 - kThetaDecrease) * theta_start, phi_start - kPhiDecrease * theta_start);
  // The restoration has no other step to take where its matrix breaks down: there the
  // pivoted fronts are let grow (KktBreakdown::Late). With the early stop alone, torq's
  // method took the paper's TALOS inverse jump (gradient-based scaling) to a false
  // `infeasible` after 7 iterations, where it solves it in 18. But its matrices have no
  // Hessian and a positive primal diagonal, where the early stop's Riccati elimination
  // mostly certifies a minimizer's inertia at a fraction of the grown fronts' cost (the
  // paper's ANYmal jump, inverse: each of its three restorations' factorizations), so each
  // step tries the early stop first, and the late one where it fails or solves inaccurately.
  struct EarlyAgain {
    NewtonSystem& system;
    ~EarlyAgain() { system.set_breakdown(KktBreakdown::Early); }
  } early_again{system_};
  VectorX<double> reference(n_ + m_d_);
  reference << current_.x, current_.s;
  // Ipopt's restoration objective weighs the distance to the start by sqrt(mu) D_R^2, and
  // its barrier parameter is at least the violation, which keeps the steps away from the
  // bounds (a restoration that ends against them leaves the next steps no room).
  const double barrier = std::max(mu, evaluation_.residual.lpNorm<Eigen::Infinity>());
  VectorX<double> proximity(n_ + m_d_);
  for (int i = 0; i < n_ + m_d_; ++i)
    proximity[i] = std::sqrt(mu) * std::pow(std::min(1.0, 1 / std::abs(reference[i])), 2);
  const VectorX<double> no_hessian = VectorX<double>::Zero(system_.num_hessian_values());
  VectorX<double> point(n_ + m_d_), objective_gradient = VectorX<double>::Zero(n_ + m_d_);
  for (int step = 0; step < kMaxRestorationSteps; ++step) {
    // Two steps, of which the one that reduces the violation more is taken: the Newton
    // step of min barrier terms + proximity s.t. the linearized rows (Hessian
    // barrier / distance^2 plus the proximity weight), which keeps away from the bounds
    // (after a restoration against them the next steps have no room: ANYmal jump, inverse,
    // 47 iterations with the second step alone, 15 with both), and the minimum-norm step in
    // the metric of the bound multipliers, which near a feasible point decreases the
    // violation faster than the barrier's pull lets the first (iiwa, inverse).
    point << current_.x, current_.s;
    objective_gradient.head(n_) = gradient_;
    VectorX<double> direction, best_direction;
    double alpha = 0, best_alpha = 0;
    Evaluation trial, best_trial;
    bool decreased = false, factorized = false;
    for (const bool centered : {true, false}) {
      const VectorX<double> sigma =
          proximity + (centered ? barrier_hessian(barrier) : barrier_diagonal());
      const VectorX<double> gradient =
          centered ? VectorX<double>(barrier_gradient(barrier) - objective_gradient +
                                     proximity.cwiseProduct(point - reference))
                   : VectorX<double>::Zero(n_ + m_d_);
      system_.set_breakdown(KktBreakdown::Early);
      KktFactorizationStatus status =
          system_.factorize(no_hessian, jacobian_, sigma, VectorX<double>::Zero(m_));
      if (status == KktFactorizationStatus::Success) {
        direction = newton_rhs(gradient, evaluation_.residual);
        if (!solve_newton_system(direction)) status = KktFactorizationStatus::Breakdown;
      }
      if (status != KktFactorizationStatus::Success) {
        system_.set_breakdown(KktBreakdown::Late);
        status = system_.factorize(no_hessian, jacobian_, sigma, VectorX<double>::Zero(m_));
        for (double delta_c = 1e-8; status != KktFactorizationStatus::Success && delta_c <= 1e2;
             delta_c *= 100)
          status = system_.factorize(no_hessian, jacobian_, sigma,
                                     VectorX<double>::Constant(m_, -delta_c));
        if (status == KktFactorizationStatus::Success) {
          direction = newton_rhs(gradient, evaluation_.residual);
          system_.solve(direction);
        }
      }
      if (options_.print_level >= 2)
        std::printf("  restoration step %d (%s): factorization %d %s\n", step,
                    centered ? "centered" : "minimum norm", static_cast<int>(status),
                    system_.solver().diagnosis().c_str());
      if (status != KktFactorizationStatus::Success) continue;
      factorized = true;
      direction.tail(m_).setZero();  // the multipliers restart from zero when it ends
      const VectorX<double> dx = direction.head(n_), ds = direction.segment(n_, m_d_);
      for (alpha = primal_step_limit(dx, ds, tau_); alpha > 1e-12; alpha *= 0.5)
        if (evaluate(current_.x + alpha * dx, current_.s + alpha * ds, trial) &&
            trial.theta <= (1 - kSufficientDecrease * alpha) * evaluation_.theta) {
          if (!decreased || trial.theta < best_trial.theta) {
            best_direction = direction;
            best_alpha = alpha;
            best_trial = trial;
          }
          decreased = true;
          break;
        }
    }
    direction = best_direction;
    alpha = best_alpha;
    trial = best_trial;
    // A point is stationary for the violation only where a step was computed: with no
    // factorization at all nothing is known of it (the paper's ANYmal jump minimizing effort,
    // 20 Hz, inverse, was called infeasible at a violation of 4e-4 so).
    if (!decreased) return factorized ? Restoration::Stationary : Restoration::Failed;
    take_step(mu, {}, direction, alpha);
    evaluation_ = trial;
    reset_bound_multipliers(mu);
    if (!evaluate_derivatives()) return Restoration::Failed;
    const double phi = evaluation_.objective + mu * barrier_terms(current_.x, current_.s);
    if (evaluation_.theta <= kRequiredDecrease * theta_start &&
        filter_.acceptable(evaluation_.theta, phi)) {
      // As Ipopt leaves its restoration phase (constr_mult_reset_threshold 0,
      // bound_mult_reset_threshold 1000): the constraint multipliers start again from zero,
      // so that the Hessian of the Lagrangian does not carry the infeasible point's
      // multipliers, and bound multipliers above 1000 from 1.
      current_.y.setZero();
      // The restoration's steps use no Hessian and are no pairs, and the Lagrangian whose
      // curvature the pairs held had the old multipliers: a limited-memory Hessian starts
      // again from sigma = 1.
      if (bfgs_) bfgs_->clear();
      for (VectorX<double>* multipliers :
           {&current_.z_lower, &current_.z_upper, &current_.v_lower, &current_.v_upper})
        if (multipliers->size() > 0 &&
            multipliers->lpNorm<Eigen::Infinity>() > kLargestRestoredBoundMultiplier)
          for (double& z : *multipliers)
            if (z != 0) z = 1;
      return Restoration::Restored;
    }
  }
  return Restoration::Failed;
}

void InteriorPointMethod::remember_point_before_step() {
  if (!bfgs_) return;
  previous_x_ = current_.x;
  previous_gradient_ = gradient_;
  previous_jacobian_ = jacobian_;
}

void InteriorPointMethod::update_limited_memory_hessian() {
  if (!bfgs_) return;
  // The pair: the step in x and the change of the gradient of the Lagrangian f + y^T g over
  // it, at the new multipliers for both points (the curvature along the step of the
  // Lagrangian the next Newton system models). The bound multipliers' terms are constant in x and
  // cancel; the slacks enter the Lagrangian linearly, so the Hessian has no slack block.
  pair_step_ = current_.x - previous_x_;
  pair_change_ = gradient_ - previous_gradient_;
  for (std::size_t e = 0; e < nlp_.jacobian_rows().size(); ++e) {
    const auto entry = static_cast<Eigen::Index>(e);
    pair_change_[nlp_.jacobian_columns()[e]] +=
        (jacobian_[entry] - previous_jacobian_[entry]) * current_.y[nlp_.jacobian_rows()[e]];
  }
  bfgs_->update(pair_step_, pair_change_);
}

void InteriorPointMethod::reset_bound_multipliers(double mu) {
  Iterate& it = current_;
  auto reset = [&](double& multiplier, double distance) {
    multiplier = std::max(std::min(multiplier, kMultiplierReset * mu / distance),
                          mu / (kMultiplierReset * distance));
  };
  for (int i : x_bounded_.lower) reset(it.z_lower[i], it.x[i] - nlp_.variable_lower()[i]);
  for (int i : x_bounded_.upper) reset(it.z_upper[i], nlp_.variable_upper()[i] - it.x[i]);
  for (int i : s_bounded_.lower) reset(it.v_lower[i], it.s[i] - nlp_.inequality_lower()[i]);
  for (int i : s_bounded_.upper) reset(it.v_upper[i], nlp_.inequality_upper()[i] - it.s[i]);
}

double InteriorPointMethod::unscaled_dual_infeasibility(const VectorX<double>& dual) const {
  // The slacks' part over the objective's scale alone (the rows' scales left in).
  double largest = 0;
  for (int i = 0; i < n_; ++i)
    largest = std::max(largest, std::abs(dual[i]) / nlp_.variable_magnitudes()[i]);
  for (int i = n_; i < dual.size(); ++i) largest = std::max(largest, std::abs(dual[i]));
  return largest / nlp_.objective_scale();
}

double InteriorPointMethod::unscaled_violation() const {
  double largest = 0;
  for (int r = 0; r < m_; ++r)
    largest = std::max(largest, std::abs(evaluation_.residual[r]) / nlp_.row_scales()[r]);
  return largest;
}

void InteriorPointMethod::record(int iteration, double dual_infeasibility, double mu) {
  IterationRecord record;
  record.iteration = iteration;
  record.objective = evaluation_.objective / nlp_.objective_scale();
  record.infeasibility = unscaled_violation();
  record.time_s = elapsed();
  result_.log.push_back(record);
  if (record.infeasibility < least_infeasibility_) {
    least_infeasibility_ = record.infeasibility;
    least_infeasible_ = current_.x;
    least_infeasible_iteration_ = iteration;
  }
  if (options_.print_level <= 0) return;
  if (iteration % 10 == 0)
    std::printf(
        "iter    objective    inf_pr   inf_du lg(mu)  ||d||  lg(rg) alpha_du alpha_pr  ls\n");
  std::printf(
      "%4d %14.7e %7.2e %7.2e %5.1f %7.2e %5s %7.2e %7.2e %3d\n", iteration, record.objective,
      record.infeasibility, dual_infeasibility, std::log10(mu), step_norm_,
      regularization_ > 0 ? std::to_string(std::log10(regularization_)).substr(0, 5).c_str() : "-",
      alpha_dual_, alpha_primal_, trials_);
  std::fflush(stdout);
}

SolveResult InteriorPointMethod::finish(SolveStatus status, std::string message, int iterations) {
  Transcription& transcription = nlp_.transcription();
  result_.status = status;
  result_.message = std::move(message);
  result_.iterations = iterations;
  auto full_point = [&](const VectorX<double>& free) -> VectorX<double> {
    // Back inside the original bounds, which the method relaxed.
    return nlp_.full_point(free)
        .cwiseMax(transcription.variable_lower_bounds())
        .cwiseMin(transcription.variable_upper_bounds());
  };
  result_.x = full_point(current_.x);
  result_.constraint_violation = transcription.constraint_violation(result_.x);
  if (current_.y.size() == m_) {
    const double scale = nlp_.objective_scale();
    result_.constraint_multipliers = nlp_.transcription_multipliers(current_.y);
    result_.lower_bound_multipliers = VectorX<double>::Zero(transcription.num_variables());
    result_.upper_bound_multipliers = VectorX<double>::Zero(transcription.num_variables());
    for (int i = 0; i < n_; ++i) {
      const double divisor = scale * nlp_.variable_magnitudes()[i];
      result_.lower_bound_multipliers[nlp_.free_variables()[i]] = current_.z_lower[i] / divisor;
      result_.upper_bound_multipliers[nlp_.free_variables()[i]] = current_.z_upper[i] / divisor;
    }
  }
  if (!result_.converged() && least_infeasible_.size() == n_ && least_infeasible_.allFinite()) {
    const VectorX<double> least = full_point(least_infeasible_);
    const double violation = transcription.constraint_violation(least);
    if (violation < result_.constraint_violation) {
      result_.x = least;
      result_.constraint_violation = violation;
      result_.constraint_multipliers.resize(0);
      result_.lower_bound_multipliers.resize(0);
      result_.upper_bound_multipliers.resize(0);
      result_.message += "; the point returned is the least infeasible iterate, iteration " +
                         std::to_string(least_infeasible_iteration_);
    }
  }
  transcription.set_point(result_.x);
  result_.objective = transcription.objective();
  result_.factorizations = system_.factorizations();
  result_.factorization_time_s = system_.factorization_seconds();
  result_.solve_time_s = elapsed();
  return std::move(result_);
}

SolveResult InteriorPointMethod::solve(const VectorX<double>& guess) {
  if (!initialize(guess))
    return finish(SolveStatus::EvaluationError,
                  "the problem functions failed at the initial point: " + evaluation_error_, 0);
  double mu =
      options_.warm_start ? warm_start_barrier(unscaled_violation()) : options_.initial_barrier;
  const double initial_barrier = mu;
  tau_ = std::max(kSmallestFractionToBoundary, 1 - mu);
  const double smallest_barrier = options_.tolerance / (kBarrierTolerance + 1);
  int acceptable_count = 0;
  // The adaptive update: its free mode (mu from the probing heuristic) while the optimality
  // error keeps falling (the last iterations' errors in `references`), else the fixed
  // mode: the monotone rule, from a mu set by the complementarity and the error.
  const bool adaptive = options_.barrier_update == BarrierUpdate::AdaptiveProbing;
  bool free_mode = adaptive;
  std::vector<double> references;
  const double largest_barrier =
      std::min(kLargestAdaptiveBarrier, kLargestBarrierFactor * average_complementarity());
  for (int iteration = 0;; ++iteration) {
    const VectorX<double> dual = dual_residual(0);
    const double error = optimality_error(0, dual);
    const double dual_infeasibility = dual.size() ? dual.lpNorm<Eigen::Infinity>() : 0;
    record(iteration, dual_infeasibility, mu);
    if (options_.on_iteration && !options_.on_iteration(result_.log.back()))
      return finish(SolveStatus::UserStop, "stopped on request", iteration);

    const double violation = unscaled_violation();
    const double scale = nlp_.objective_scale();
    if (error <= options_.tolerance && violation <= options_.constraint_violation_tolerance &&
        unscaled_dual_infeasibility(dual) <= options_.dual_infeasibility_tolerance &&
        complementarity(0) / scale <= options_.complementarity_tolerance)
      return finish(SolveStatus::Solved, "optimal solution found", iteration);
    // Ipopt's acceptable_constr_viol_tol and acceptable_compl_inf_tol.
    const bool acceptable_point = error <= options_.acceptable_tolerance && violation <= 1e-2 &&
                                  complementarity(0) / scale <= 1e-2;
    acceptable_count = acceptable_point ? acceptable_count + 1 : 0;
    if (options_.acceptable_iterations > 0 && acceptable_count >= options_.acceptable_iterations)
      return finish(SolveStatus::SolvedToAcceptableLevel, "solved to an acceptable level",
                    iteration);
    if (iteration >= options_.max_iterations)
      return finish(SolveStatus::IterationLimit, "maximum number of iterations exceeded",
                    iteration);
    if (elapsed() > options_.max_wall_time_s)
      return finish(SolveStatus::TimeLimit, "maximum wall time exceeded", iteration);
    if (cpu_seconds() > options_.max_cpu_time_s)
      return finish(SolveStatus::TimeLimit, "maximum CPU time exceeded", iteration);

    if (adaptive) {
      const bool progress =
          references.size() < static_cast<std::size_t>(kProgressIterations) ||
          std::any_of(references.begin(), references.end(),
                      [&](double reference) { return error <= kProgressFactor * reference; });
      if (free_mode && !progress) {
        // Into the fixed mode: the monotone rule from here, from a mu matched to the
        // complementarity and the error.
        free_mode = false;
        mu = std::clamp(
            std::max(kFixedModeFactor * average_complementarity(), kFixedModeErrorFactor * error),
            smallest_barrier, std::max(smallest_barrier, initial_barrier));
        tau_ = std::max(kSmallestFractionToBoundary, 1 - mu);
        filter_.clear();
      } else if (!free_mode && optimality_error(mu, dual_residual(mu)) <= kBarrierTolerance * mu &&
                 progress) {
        // The fixed mode's barrier problem is solved and the error fell: free again.
        free_mode = true;
        references.clear();
      }
      if (free_mode) {
        references.push_back(error);
        if (references.size() > static_cast<std::size_t>(kProgressIterations))
          references.erase(references.begin());
      }
    }
    // The monotone barrier update (Fiacco-McCormick): a smaller mu once the barrier
    // problem is solved to within a multiple of mu.
    VectorX<double> dual_mu = dual_residual(mu);
    while (!free_mode && mu > smallest_barrier &&
           optimality_error(mu, dual_mu) <= kBarrierTolerance * mu) {
      mu = std::max(smallest_barrier, std::min(kBarrierFactor * mu, std::pow(mu, kBarrierPower)));
      tau_ = std::max(kSmallestFractionToBoundary, 1 - mu);
      filter_.clear();
      dual_mu = dual_residual(mu);
    }

    // The Newton step; where no regularization corrects the inertia, the solve stays
    // inaccurate, or the line search finds no acceptable step, the restoration phase (as
    // Ipopt's emergency mode).
    VectorX<double> direction;
    // The dual residual the step is of (dual_mu, plus the corrector's terms if it has one),
    // and with the corrector the step without it.
    VectorX<double> step_dual, plain;
    ComplementarityShift shift;
    remember_point_before_step();
    bool accurate = false, factorized = true;
    for (int attempt = 0; attempt < kInaccurateSolveRetries && !accurate; ++attempt) {
      shift = {};
      factorized = factorize_newton_system(mu, attempt > 0);
      if (!factorized) break;
      if (free_mode) {
        // The matrix does not depend on mu: the affine-scaling step (mu = 0) and the step
        // with the mu it suggests share the factorization.
        VectorX<double> affine = newton_rhs(barrier_dual_residual(0), evaluation_.residual);
        if (!solve_newton_system(affine)) continue;
        Iterate affine_step;
        bound_multiplier_steps(0, {}, affine.head(n_), affine.segment(n_, m_d_), affine_step);
        // Unlike Ipopt's, the free mode never raises mu: from the paper's problems' starting
        // points (bound multipliers 1, torques 80 N m from their limits) the heuristic asks
        // for mu of 25 and more, and the solves took more iterations (ANYmal forward 15
        // against 9 with mu capped so, iiwa 8 and 13 against 7 and 6).
        const double probed =
            std::min(mu, std::clamp(probing_barrier(affine, affine_step),
                                    std::min(kSmallestAdaptiveBarrier, smallest_barrier),
                                    std::max(largest_barrier, smallest_barrier)));
        if (probed != mu) filter_.clear();  // the filter holds the last barrier problem's
        mu = probed;
        tau_ = std::max(kSmallestFractionToBoundary, 1 - mu);
        dual_mu = dual_residual(mu);
        // Not where the inertia was corrected (Ipopt's skip_corr_if_neg_curv): that step is
        // not the Newton step whose second-order term the corrector adds.
        if (options_.corrector == Corrector::Affine && regularization_ == 0)
          shift = mehrotra_shift(affine, affine_step);
      }
      step_dual = dual_mu;
      direction = newton_rhs(dual_mu, evaluation_.residual);
      if (shift.empty()) {
        accurate = solve_newton_system(direction);
      } else {
        // The step with the corrector and the one without, solved together: a pass over the
        // factors costs about as much for two right-hand sides as for one.
        VectorX<double> corrected_dual = dual_mu + shift_gradient(shift);
        MatrixX<double> steps(direction.size(), 2);
        steps.col(0) = direction;
        steps.col(1) = newton_rhs(corrected_dual, evaluation_.residual);
        bool steps_accurate[2];
        solve_newton_systems(steps, steps_accurate);
        direction = steps.col(0);
        accurate = steps_accurate[0];
        VectorX<double> corrected = steps.col(1);
        if (accurate && steps_accurate[1] &&
            step_lengths(mu, shift, corrected) >= step_lengths(mu, {}, direction)) {
          plain = std::move(direction);
          direction = std::move(corrected);
          step_dual = std::move(corrected_dual);
        } else {
          shift = {};
        }
      }
    }
    bool stepped = factorized && accurate && line_search(mu, step_dual, shift, direction);
    if (factorized && accurate && !stepped && !shift.empty()) {
      // No step along the corrected direction: the Newton step without the corrector.
      stepped = line_search(mu, dual_mu, {}, plain);
    }
    if (!stepped) {
      const std::string reason =
          !factorized ? "no factorization of the Newton system had a minimizer's inertia (" +
                            system_.solver().diagnosis() + ")"
          : !accurate ? std::string("the Newton system was solved inaccurately")
                      : std::string("the line search found no acceptable step");
      const Restoration restoration = non_finite_ ? Restoration::Failed : restore(mu);
      if (non_finite_)
        return finish(SolveStatus::EvaluationError, evaluation_error_, iteration + 1);
      switch (restoration) {
        case Restoration::Restored:
          continue;
        case Restoration::Stationary:
          if (unscaled_violation() > kInfeasibleViolation)
            return finish(SolveStatus::Infeasible, "converged to a point of local infeasibility",
                          iteration + 1);
          [[fallthrough]];
        case Restoration::Failed:
          return finish(SolveStatus::RestorationFailed,
                        "restoration phase failed; it started where " + reason, iteration + 1);
      }
    }
    reset_bound_multipliers(mu);
    if (!evaluate_derivatives())
      return finish(SolveStatus::EvaluationError,
                    "the derivatives failed at an accepted point: " + evaluation_error_,
                    iteration + 1);
    update_limited_memory_hessian();
  }
}

}  // namespace

SolveResult solve_with_interior_point(Transcription& transcription,
                                      const VectorX<double>& initial_guess,
                                      const InteriorPointOptions& options) {
  check_size(initial_guess.size(), transcription.num_variables(), "initial guess");
  if (options.hessian == HessianApproximation::LimitedMemory &&
      (options.limited_memory_history < 1 ||
       options.limited_memory_history > detail::kMostLimitedMemoryPairs))
    throw std::invalid_argument("limited_memory_history: expected 1 to " +
                                std::to_string(detail::kMostLimitedMemoryPairs) + " pairs, got " +
                                std::to_string(options.limited_memory_history));
  InteriorPointMethod method(transcription, initial_guess, options);
  return method.solve(initial_guess);
}

}  // namespace torq
