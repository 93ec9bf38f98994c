#pragma once
// The NLP of a trajectory problem by direct transcription (FORMULATION.md): the decision
// variables and their bounds, the constraint blocks stacked in sets (dynamics defects at
// every knot, position targets, contact placements, friction pyramids, links above the
// ground), the cost, and the sparsity of the constraint Jacobian and of the lower triangle of
// the Hessian of the Lagrangian, fixed once at construction. A solver adapter only delegates to it.
//
// A block whose variables are all fixed by their bounds (e.g. a contact at knot 0 when the
// initial configuration is given) is checked once and left out of the NLP.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "torq/common/worker_pool.hpp"
#include "torq/transcription/constraint_block.hpp"
#include "torq/transcription/cost_block.hpp"
#include "torq/transcription/knot_layout.hpp"
#include "torq/transcription/trajectory_problem.hpp"
#include "torq/transcription/transcription_context.hpp"

namespace torq {

class Transcription {
 public:
  /// Builds the NLP of `problem` for `model`, which must outlive it. Throws InputError naming
  /// the field of an inconsistent problem.
  Transcription(const Model<double>& model, const TrajectoryProblem& problem);
  ~Transcription();
  Transcription(const Transcription&) = delete;
  Transcription& operator=(const Transcription&) = delete;

  const Model<double>& model() const { return context_->model; }
  DynamicsFormulation dynamics() const { return dynamics_; }
  const TrajectoryVariables& variables() const { return context_->variables; }
  /// The contacts in the order of lambda.
  const std::vector<Contact>& contacts() const { return context_->contacts; }

  int num_variables() const { return variables().size(); }
  int num_constraints() const { return num_constraints_; }
  const VectorX<double>& variable_lower_bounds() const { return variable_lower_; }
  const VectorX<double>& variable_upper_bounds() const { return variable_upper_; }
  const VectorX<double>& constraint_lower_bounds() const { return constraint_lower_; }
  const VectorX<double>& constraint_upper_bounds() const { return constraint_upper_; }

  /// A typical magnitude of each decision variable, for scaling the NLP: 1 for
  /// configurations and velocities, the torque's bound for torques (the task's torque_limit
  /// or else the URDF's effort limit; 1 if unlimited, at least 1), the robot's weight for
  /// contact forces and wrenches.
  VectorX<double> typical_variable_magnitudes() const;

  /// FORMULATION.md's initial guess: `configuration` at every knot, zero v, tau and lambda.
  VectorX<double> initial_guess(const VectorX<double>& configuration) const;

  /// The rows of each constraint block, in order (for messages and tests).
  struct BlockRows {
    std::string name;
    int first_row = 0;
    int num_rows = 0;
  };
  std::vector<BlockRows> constraint_blocks() const;

  /// Which knot each variable and row belongs to, and which variables the bounds fix.
  const KnotLayout& knot_layout() const { return knot_layout_; }

  // Sparsity: the entries (row, column) of the constraint Jacobian, and of the lower
  // triangle of the Hessian of the Lagrangian (row >= column, each entry once).
  const std::vector<int>& jacobian_rows() const { return jacobian_rows_; }
  const std::vector<int>& jacobian_columns() const { return jacobian_columns_; }
  const std::vector<int>& hessian_rows() const { return hessian_rows_; }
  const std::vector<int>& hessian_columns() const { return hessian_columns_; }

  /// Evaluates the constraint blocks (values, Jacobian, Hessian) on `threads` threads, the
  /// calling one among them; 0 takes the hardware's count, 1 (the default) evaluates on the
  /// calling thread alone. The knots are split into contiguous ranges of about equal work,
  /// cut only between knots that no Hessian entry spans, so that every entry is summed by one
  /// thread in the order one thread would sum it: the results are the same bit for bit
  /// whatever the count. Each thread has its own dynamics work space.
  void set_threads(int threads);
  /// The threads the evaluations run on.
  int threads() const { return static_cast<int>(parts_.size()); }
  /// Of those, the threads that have knots to evaluate (fewer when there are fewer knots, or
  /// fewer knots a Hessian entry does not span, than threads).
  int threads_with_work() const;

  /// Sets the point at which the functions below are evaluated. Each of them computes its
  /// result at most once per point; the Jacobian pass also yields the constraint values, so
  /// the dynamics run once for both.
  void set_point(const VectorX<double>& x);
  double objective();
  const VectorX<double>& objective_gradient();
  const VectorX<double>& constraint_values();
  /// In the order of jacobian_rows() / jacobian_columns().
  const VectorX<double>& jacobian_values();
  /// The Hessian of objective_factor f + multipliers^T g, in the order of hessian_rows().
  const VectorX<double>& hessian_values(double objective_factor,
                                        const VectorX<double>& multipliers);

  /// Where the functions stop being finite at the current point (set_point), for a message
  /// such as "inverse dynamics defect at knot 57 (t = 0.57 s), row 3: inf": the first
  /// variable, or the first block whose values, Jacobian or (given multipliers) second
  /// derivatives hold a NaN or an infinity. Empty when everything is finite.
  std::string describe_non_finite_evaluation(double objective_factor = 0,
                                             const VectorX<double>* multipliers = nullptr);

  /// A constraint row or a variable bound violated at a point, named for a report.
  struct Violation {
    bool bound = false;  // a variable's bound, not a constraint row
    std::string where;   // the block ("inverse dynamics defect at knot 57") or, for a bound,
                         // "variable bounds at knot 3" (the variable is in `row`)
    std::string row;     // what the row or variable measures ("generalized force base linear z")
    int knot = 0;
    double time = 0;   // s
    double value = 0;  // the row's or variable's value
    double lower = 0, upper = 0;
    double amount = 0;  // how far outside [lower, upper] (> 0)
  };
  /// The constraint rows and, separately, the variable bounds that x violates by more than
  /// `threshold`, each list worst first and at most `count` long: the constraint rows, then
  /// the bounds. Leaves the current point as it is.
  std::vector<Violation> worst_violations(const VectorX<double>& x, int count,
                                          double threshold = 0);
  /// Whether the violation at x is at a stationary point of itself: for the constraint rows
  /// violated by more than `threshold`, c (each row's amount outside its bounds, signed) and
  /// the gradient J^T c of |c|^2 / 2, without the components that only a variable's bound
  /// stops (fixed variables, and variables at a bound that the descent -J^T c would cross).
  /// A gradient that vanishes against |c| |J| means no small step reduces the violation:
  /// a local minimum or a saddle of it (a symmetric pose, say), not a proof of infeasibility.
  struct ViolationStationarity {
    int rows = 0;               // violated rows
    double violation_norm = 0;  // |c|
    double gradient_norm = 0;   // |J^T c|, projected on the bounds
    double jacobian_norm = 0;   // Frobenius norm of the violated rows of J
    /// |J^T c| / (|J| |c|), in [0, 1]; 0 when nothing is violated.
    double relative_gradient() const {
      const double scale = jacobian_norm * violation_norm;
      return scale > 0 ? gradient_norm / scale : 0;
    }
  };
  ViolationStationarity violation_stationarity(const VectorX<double>& x, double threshold);

  /// What variable `column` of x is, e.g. "q LF_KFE" or "lambda LF_FOOT z".
  std::string variable_name(int column) const;

  // The three reports below evaluate at x beside the current point: they leave set_point's
  // point and what was computed there as they were (safe to call mid-solve).

  /// The largest violation of a constraint or variable bound at x (0 if x is feasible).
  double constraint_violation(const VectorX<double>& x);
  /// The largest absolute value of a dynamics-defect row at x (this transcription's
  /// formulation: configuration and velocity defects, or configuration and torque defects).
  double largest_dynamics_defect(const VectorX<double>& x);

 private:
  struct PlacedConstraint;
  struct PlacedCost;

  void validate(const TrajectoryProblem& problem) const;
  void add_constraints(const TrajectoryProblem& problem);
  void add(std::unique_ptr<ConstraintBlock> block);
  void add(std::unique_ptr<CostBlock> block);
  bool depends_only_on_fixed_variables(const ConstraintBlock& block) const;
  /// Throws InputError if a block over fixed variables only is violated.
  void check_constant_block(ConstraintBlock& block) const;
  void build_sparsity();
  void build_knot_layout();
  /// Splits the constraint blocks into `count` parts by knot (set_threads).
  void build_parts(int count);
  /// Runs `evaluate_block(b)` for every constraint block b, each part on its own thread.
  void for_each_constraint_block(const std::function<void(PlacedConstraint&)>& evaluate_block);
  /// The constraint values at x without moving the current point (the cache when x is it).
  VectorX<double> constraint_values_at(const VectorX<double>& x);

  DynamicsFormulation dynamics_;
  std::unique_ptr<TranscriptionContext> context_;
  std::vector<PlacedConstraint> constraints_;
  std::vector<PlacedCost> costs_;
  int num_constraints_ = 0;
  VectorX<double> variable_lower_, variable_upper_, constraint_lower_, constraint_upper_;
  std::vector<int> jacobian_rows_, jacobian_columns_, hessian_rows_, hessian_columns_;
  KnotLayout knot_layout_;
  std::vector<std::vector<int>> parts_;  // indices into constraints_, one list per thread
  std::unique_ptr<WorkerPool> pool_;     // none when the evaluations run on one thread

  // The evaluation point and what has been computed there.
  VectorX<double> x_;
  bool objective_ready_ = false, gradient_ready_ = false, constraints_ready_ = false,
       jacobian_ready_ = false;
  double objective_ = 0;
  VectorX<double> gradient_, constraint_values_, jacobian_values_, hessian_values_;
};

}  // namespace torq
