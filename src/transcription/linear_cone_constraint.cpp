#include "torq/transcription/linear_cone_constraint.hpp"

#include <limits>

#include "torq/transcription/sparse_blocks.hpp"

namespace torq {

LinearConeConstraint::LinearConeConstraint(VariableBlock force, MatrixX<double> rows,
                                           std::string cone, std::string frame, int knot)
    : force_(force),
      rows_(std::move(rows)),
      cone_(std::move(cone)),
      frame_(std::move(frame)),
      knot_(knot) {
  detail::require(rows_.cols() == force_.size, "cone rows do not match the force block");
}

std::string LinearConeConstraint::name() const {
  return cone_ + " of frame '" + frame_ + "' at knot " + std::to_string(knot_);
}

std::string LinearConeConstraint::row_name(int row) const { return "facet " + std::to_string(row); }

void LinearConeConstraint::bounds(Eigen::Ref<VectorX<double>> lower,
                                  Eigen::Ref<VectorX<double>> upper) const {
  lower.setConstant(-std::numeric_limits<double>::infinity());
  upper.setZero();
}

std::vector<JacobianBlock> LinearConeConstraint::jacobian_structure() const {
  return {{0, num_rows(), force_}};
}

void LinearConeConstraint::evaluate(const VectorX<double>& x, Eigen::Ref<VectorX<double>> values,
                                    JacobianWriter* jacobian) {
  values.noalias() = rows_ * segment(x, force_);
  if (jacobian) jacobian->dense(rows_);
}

}  // namespace torq
