#pragma once
// The linearized friction cone of a point contact at one knot (FORMULATION.md, Caron et al.,
// RSS 2015), for ground with normal world z: |f_x| <= mu f_z and |f_y| <= mu f_z as four
// linear rows +-f_x - mu f_z <= 0, +-f_y - mu f_z <= 0 (f_z >= 0 is a variable bound).
#include "torq/transcription/constraint_block.hpp"

namespace torq {

class FrictionPyramidConstraint final : public ConstraintBlock {
 public:
  /// `force` is the contact's 3 entries of lambda_k (world frame).
  FrictionPyramidConstraint(VariableBlock force, double friction_coefficient, std::string frame,
                            int knot);

  std::string name() const override;
  int num_rows() const override { return 4; }
  void bounds(Eigen::Ref<VectorX<double>> lower, Eigen::Ref<VectorX<double>> upper) const override;
  std::vector<JacobianBlock> jacobian_structure() const override;
  void evaluate(const VectorX<double>& x, Eigen::Ref<VectorX<double>> values,
                JacobianWriter* jacobian) override;

 private:
  VariableBlock force_;
  Eigen::Matrix<double, 4, 3> rows_;  // the rows times f
  std::string frame_;
  int knot_;
};

}  // namespace torq
