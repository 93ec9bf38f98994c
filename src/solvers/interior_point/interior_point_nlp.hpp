#pragma once
// The transcription as the interior-point method sees it (internal to the solver): its free
// variables (those whose bounds are equal are removed, as Ipopt does), its rows as one
// vector g(x) whose first rows are the equalities c(x) = 0 and the rest the inequalities
// d_L <= d(x) <= d_U, scaled by Ipopt's gradient-based rule at the initial guess (objective
// and rows, so that no gradient exceeds 100), with the inequality and variable bounds
// relaxed by 1e-8 relative (Ipopt's bound_relax_factor), so that the interior is never
// empty. With physical scaling the variables are first divided by their typical magnitudes
// (Transcription::typical_variable_magnitudes), as Ipopt's user-scaling does with the same
// magnitudes, and the gradient rule then applies to the scaled variables.
#include <vector>

#include "torq/transcription/transcription.hpp"

namespace torq::detail {

class InteriorPointNlp {
 public:
  InteriorPointNlp(Transcription& transcription, const VectorX<double>& initial_guess,
                   bool physical_scaling = false);

  Transcription& transcription() { return transcription_; }
  const KnotLayout& knot_layout() const { return transcription_.knot_layout(); }
  /// The threads the transcription evaluates on, which the KKT solver's per-knot work
  /// shares.
  int threads() const { return transcription_.threads(); }
  int num_variables() const { return static_cast<int>(free_variables_.size()); }
  int num_equalities() const { return num_equalities_; }
  int num_rows() const { return static_cast<int>(rows_.size()); }
  int num_inequalities() const { return num_rows() - num_equalities_; }

  /// The transcription's index of each free variable, and its row of each row of g.
  const std::vector<int>& free_variables() const { return free_variables_; }
  const std::vector<int>& rows() const { return rows_; }

  /// Bounds of the free variables and of the inequality rows (scaled), relaxed; infinite
  /// where there is none.
  const VectorX<double>& variable_lower() const { return variable_lower_; }
  const VectorX<double>& variable_upper() const { return variable_upper_; }
  const VectorX<double>& inequality_lower() const { return inequality_lower_; }
  const VectorX<double>& inequality_upper() const { return inequality_upper_; }

  /// Moves each bound that lies closer than `smallest` to the point (x, s) out, to
  /// `move` max(1, |bound|) from it (Ipopt's slack_move): the step to the boundary's
  /// fraction tau = 1 - mu leaves a distance that rounding can make zero once mu is small,
  /// and the barrier's terms infinite. Returns how many bounds moved.
  int move_bounds_away(const VectorX<double>& x, const VectorX<double>& s, double smallest,
                       double move);

  double objective_scale() const { return objective_scale_; }
  /// The scale of each row of g.
  const VectorX<double>& row_scales() const { return row_scales_; }
  /// The magnitude m of each free variable: the method's variable is x / m (1 without
  /// physical scaling). A bound multiplier or dual residual of x is the method's divided by
  /// m (and by the objective scale).
  const VectorX<double>& variable_magnitudes() const { return variable_magnitudes_; }

  /// The free part of a full point (scaled), and the full point of free values.
  VectorX<double> free_part(const VectorX<double>& full) const;
  VectorX<double> full_point(const VectorX<double>& free) const;

  /// Sets the point (free variables) of the evaluations below; each is computed once per
  /// point, scaled.
  void set_point(const VectorX<double>& x);
  double objective();
  const VectorX<double>& gradient();
  /// g(x) with the equalities' right-hand sides subtracted: the first num_equalities() rows
  /// are c(x), the rest d(x).
  const VectorX<double>& constraints();

  /// The Jacobian of g over the free variables: entries (row of g, free variable).
  const std::vector<int>& jacobian_rows() const { return jacobian_rows_; }
  const std::vector<int>& jacobian_columns() const { return jacobian_columns_; }
  const VectorX<double>& jacobian_values();

  /// The lower triangle of the Hessian of objective_factor f + y^T g over the free variables,
  /// y in the order of g.
  const std::vector<int>& hessian_rows() const { return hessian_rows_; }
  const std::vector<int>& hessian_columns() const { return hessian_columns_; }
  const VectorX<double>& hessian_values(double objective_factor, const VectorX<double>& y);

  /// The multipliers of the transcription's rows (unscaled, zero for rows not in g) of
  /// multipliers y of g.
  VectorX<double> transcription_multipliers(const VectorX<double>& y) const;

 private:
  Transcription& transcription_;
  std::vector<int> free_variables_, rows_;
  int num_equalities_ = 0;
  VectorX<double> full_;  // the current point, with the fixed variables' values
  VectorX<double> variable_lower_, variable_upper_, inequality_lower_, inequality_upper_;
  VectorX<double> equality_values_;  // the right-hand sides of c, scaled
  double objective_scale_ = 1;
  VectorX<double> row_scales_;
  VectorX<double> variable_magnitudes_;
  // Entries of the transcription's Jacobian and Hessian that are kept, and where they go.
  std::vector<int> jacobian_source_, hessian_source_;
  std::vector<int> jacobian_rows_, jacobian_columns_, hessian_rows_, hessian_columns_;
  std::vector<int> position_in_g_;  // per transcription row: its row of g
  VectorX<double> gradient_, constraints_, jacobian_values_, hessian_values_, multipliers_;
};

}  // namespace torq::detail
