#include "torq/transcription/friction_pyramid_constraint.hpp"

#include <limits>

namespace torq {

FrictionPyramidConstraint::FrictionPyramidConstraint(VariableBlock force,
                                                     double friction_coefficient, std::string frame,
                                                     int knot)
    : force_(force), frame_(std::move(frame)), knot_(knot) {
  const double mu = friction_coefficient;
  rows_ << 1, 0, -mu,  //
      -1, 0, -mu,      //
      0, 1, -mu,       //
      0, -1, -mu;
}

std::string FrictionPyramidConstraint::name() const {
  return "friction pyramid of frame '" + frame_ + "' at knot " + std::to_string(knot_);
}

void FrictionPyramidConstraint::bounds(Eigen::Ref<VectorX<double>> lower,
                                       Eigen::Ref<VectorX<double>> upper) const {
  lower.setConstant(-std::numeric_limits<double>::infinity());
  upper.setZero();
}

std::vector<JacobianBlock> FrictionPyramidConstraint::jacobian_structure() const {
  return {{0, 4, force_}};
}

void FrictionPyramidConstraint::evaluate(const VectorX<double>& x,
                                         Eigen::Ref<VectorX<double>> values,
                                         JacobianWriter* jacobian) {
  const Vector3<double> force = segment(x, force_);
  for (int row = 0; row < 4; ++row) values[row] = rows_.row(row).dot(force);
  if (jacobian) jacobian->dense(rows_);
}

}  // namespace torq
