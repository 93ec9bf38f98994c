#include "torq/transcription/friction_pyramid_constraint.hpp"

namespace torq {

FrictionPyramidConstraint::FrictionPyramidConstraint(VariableBlock force,
                                                     double friction_coefficient, std::string frame,
                                                     int knot)
    : LinearConeConstraint(force, pyramid_rows(friction_coefficient), "friction pyramid",
                           std::move(frame), knot) {}

Eigen::Matrix<double, 4, 3> FrictionPyramidConstraint::pyramid_rows(double mu) {
  Eigen::Matrix<double, 4, 3> A;
  A << 1, 0, -mu,  //
      -1, 0, -mu,  //
      0, 1, -mu,   //
      0, -1, -mu;
  return A;
}

}  // namespace torq
