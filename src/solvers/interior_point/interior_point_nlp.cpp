#include "interior_point_nlp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "torq/algorithms/check.hpp"

namespace torq::detail {

namespace {

// Ipopt's nlp_scaling_max_gradient, nlp_scaling_min_value and bound_relax_factor.
constexpr double kLargestScaledGradient = 100;
constexpr double kSmallestScale = 1e-8;
constexpr double kBoundRelaxation = 1e-8;

double gradient_scale(double largest_gradient) {
  if (largest_gradient <= kLargestScaledGradient) return 1;
  return std::max(kSmallestScale, kLargestScaledGradient / largest_gradient);
}

double relaxed_lower(double bound) {
  return std::isfinite(bound) ? bound - kBoundRelaxation * std::max(1.0, std::abs(bound)) : bound;
}
double relaxed_upper(double bound) {
  return std::isfinite(bound) ? bound + kBoundRelaxation * std::max(1.0, std::abs(bound)) : bound;
}

}  // namespace

InteriorPointNlp::InteriorPointNlp(Transcription& transcription,
                                   const VectorX<double>& initial_guess, bool physical_scaling)
    : transcription_(transcription), full_(initial_guess) {
  check_size(initial_guess.size(), transcription.num_variables(), "initial guess");
  const VectorX<double> magnitudes = physical_scaling
                                         ? transcription.typical_variable_magnitudes()
                                         : VectorX<double>::Ones(transcription.num_variables());
  const VectorX<double>& lower = transcription.variable_lower_bounds();
  const VectorX<double>& upper = transcription.variable_upper_bounds();
  std::vector<int> free_index(transcription.num_variables(), -1);
  for (int j = 0; j < transcription.num_variables(); ++j) {
    if (lower[j] == upper[j]) {
      full_[j] = lower[j];
      continue;
    }
    free_index[j] = static_cast<int>(free_variables_.size());
    free_variables_.push_back(j);
  }
  const int n = num_variables();
  variable_lower_.resize(n);
  variable_upper_.resize(n);
  variable_magnitudes_.resize(n);
  for (int i = 0; i < n; ++i) {
    const int j = free_variables_[i];
    variable_magnitudes_[i] = magnitudes[j];
    variable_lower_[i] = relaxed_lower(lower[j] / magnitudes[j]);
    variable_upper_[i] = relaxed_upper(upper[j] / magnitudes[j]);
  }

  const VectorX<double>& row_lower = transcription.constraint_lower_bounds();
  const VectorX<double>& row_upper = transcription.constraint_upper_bounds();
  for (int row = 0; row < transcription.num_constraints(); ++row)
    if (row_lower[row] == row_upper[row]) rows_.push_back(row);
  num_equalities_ = static_cast<int>(rows_.size());
  for (int row = 0; row < transcription.num_constraints(); ++row)
    if (row_lower[row] != row_upper[row]) rows_.push_back(row);
  position_in_g_.assign(transcription.num_constraints(), -1);
  for (int r = 0; r < num_rows(); ++r) position_in_g_[rows_[r]] = r;

  // The scales, from the gradients in the scaled variables at the initial guess.
  transcription.set_point(full_);
  const VectorX<double>& objective_gradient = transcription.objective_gradient();
  objective_scale_ =
      gradient_scale(objective_gradient.size() == 0
                         ? 0
                         : objective_gradient.cwiseAbs().cwiseProduct(magnitudes).maxCoeff());
  VectorX<double> largest = VectorX<double>::Zero(num_rows());
  const VectorX<double>& jacobian = transcription.jacobian_values();
  for (Eigen::Index e = 0; e < jacobian.size(); ++e) {
    const int column = free_index[transcription.jacobian_columns()[e]];
    const int r = position_in_g_[transcription.jacobian_rows()[e]];
    if (column < 0) continue;
    jacobian_source_.push_back(static_cast<int>(e));
    jacobian_rows_.push_back(r);
    jacobian_columns_.push_back(column);
    largest[r] = std::max(largest[r], std::abs(jacobian[e]) * variable_magnitudes_[column]);
  }
  row_scales_.resize(num_rows());
  for (int r = 0; r < num_rows(); ++r) row_scales_[r] = gradient_scale(largest[r]);

  equality_values_.resize(num_equalities_);
  for (int r = 0; r < num_equalities_; ++r)
    equality_values_[r] = row_scales_[r] * row_lower[rows_[r]];
  inequality_lower_.resize(num_inequalities());
  inequality_upper_.resize(num_inequalities());
  for (int i = 0; i < num_inequalities(); ++i) {
    const int r = num_equalities_ + i;
    inequality_lower_[i] = relaxed_lower(row_scales_[r] * row_lower[rows_[r]]);
    inequality_upper_[i] = relaxed_upper(row_scales_[r] * row_upper[rows_[r]]);
  }

  for (std::size_t e = 0; e < transcription.hessian_rows().size(); ++e) {
    const int row = free_index[transcription.hessian_rows()[e]];
    const int column = free_index[transcription.hessian_columns()[e]];
    if (row < 0 || column < 0) continue;
    hessian_source_.push_back(static_cast<int>(e));
    hessian_rows_.push_back(std::max(row, column));
    hessian_columns_.push_back(std::min(row, column));
  }
  gradient_.resize(n);
  constraints_.resize(num_rows());
  jacobian_values_.resize(static_cast<Eigen::Index>(jacobian_source_.size()));
  hessian_values_.resize(static_cast<Eigen::Index>(hessian_source_.size()));
  multipliers_.setZero(transcription.num_constraints());
}

VectorX<double> InteriorPointNlp::free_part(const VectorX<double>& full) const {
  VectorX<double> free(num_variables());
  for (int i = 0; i < num_variables(); ++i)
    free[i] = full[free_variables_[i]] / variable_magnitudes_[i];
  return free;
}

int InteriorPointNlp::move_bounds_away(const VectorX<double>& x, const VectorX<double>& s,
                                       double smallest, double move) {
  int moved = 0;
  auto away = [&](VectorX<double>& bounds, const VectorX<double>& point, double side) {
    for (Eigen::Index i = 0; i < bounds.size(); ++i) {
      if (!std::isfinite(bounds[i]) || side * (point[i] - bounds[i]) >= smallest) continue;
      bounds[i] = point[i] - side * move * std::max(1.0, std::abs(bounds[i]));
      ++moved;
    }
  };
  away(variable_lower_, x, 1);
  away(variable_upper_, x, -1);
  away(inequality_lower_, s, 1);
  away(inequality_upper_, s, -1);
  return moved;
}

VectorX<double> InteriorPointNlp::full_point(const VectorX<double>& free) const {
  VectorX<double> full = full_;
  for (int i = 0; i < num_variables(); ++i)
    full[free_variables_[i]] = free[i] * variable_magnitudes_[i];
  return full;
}

void InteriorPointNlp::set_point(const VectorX<double>& x) {
  for (int i = 0; i < num_variables(); ++i)
    full_[free_variables_[i]] = x[i] * variable_magnitudes_[i];
  transcription_.set_point(full_);
}

double InteriorPointNlp::objective() { return objective_scale_ * transcription_.objective(); }

const VectorX<double>& InteriorPointNlp::gradient() {
  const VectorX<double>& full = transcription_.objective_gradient();
  for (int i = 0; i < num_variables(); ++i)
    gradient_[i] = objective_scale_ * full[free_variables_[i]] * variable_magnitudes_[i];
  return gradient_;
}

const VectorX<double>& InteriorPointNlp::constraints() {
  const VectorX<double>& values = transcription_.constraint_values();
  for (int r = 0; r < num_rows(); ++r) constraints_[r] = row_scales_[r] * values[rows_[r]];
  constraints_.head(num_equalities_) -= equality_values_;
  return constraints_;
}

const VectorX<double>& InteriorPointNlp::jacobian_values() {
  const VectorX<double>& values = transcription_.jacobian_values();
  for (std::size_t e = 0; e < jacobian_source_.size(); ++e)
    jacobian_values_[static_cast<Eigen::Index>(e)] = row_scales_[jacobian_rows_[e]] *
                                                     values[jacobian_source_[e]] *
                                                     variable_magnitudes_[jacobian_columns_[e]];
  return jacobian_values_;
}

const VectorX<double>& InteriorPointNlp::hessian_values(double objective_factor,
                                                        const VectorX<double>& y) {
  for (int r = 0; r < num_rows(); ++r) multipliers_[rows_[r]] = row_scales_[r] * y[r];
  const VectorX<double>& values =
      transcription_.hessian_values(objective_factor * objective_scale_, multipliers_);
  for (std::size_t e = 0; e < hessian_source_.size(); ++e)
    hessian_values_[static_cast<Eigen::Index>(e)] = values[hessian_source_[e]] *
                                                    variable_magnitudes_[hessian_rows_[e]] *
                                                    variable_magnitudes_[hessian_columns_[e]];
  return hessian_values_;
}

VectorX<double> InteriorPointNlp::transcription_multipliers(const VectorX<double>& y) const {
  VectorX<double> multipliers = VectorX<double>::Zero(transcription_.num_constraints());
  for (int r = 0; r < num_rows(); ++r)
    multipliers[rows_[r]] = row_scales_[r] * y[r] / objective_scale_;
  return multipliers;
}

}  // namespace torq::detail
