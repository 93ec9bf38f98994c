#pragma once
// The linearized friction cone of a point contact at one knot (FORMULATION.md, Caron et al.,
// RSS 2015), for ground with normal world z: |f_x| <= mu f_z and |f_y| <= mu f_z as four
// linear rows +-f_x - mu f_z <= 0, +-f_y - mu f_z <= 0 (f_z >= 0 is a variable bound).
#include "torq/transcription/linear_cone_constraint.hpp"

namespace torq {

class FrictionPyramidConstraint final : public LinearConeConstraint {
 public:
  /// `force` is the contact's 3 entries of lambda_k (world frame).
  FrictionPyramidConstraint(VariableBlock force, double friction_coefficient, std::string frame,
                            int knot);

  /// The rows A of the pyramid A f <= 0.
  static Eigen::Matrix<double, 4, 3> pyramid_rows(double friction_coefficient);
};

}  // namespace torq
