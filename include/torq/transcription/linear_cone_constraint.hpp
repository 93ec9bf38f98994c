#pragma once
// A polyhedral cone on one contact's force or wrench at one knot, A f <= 0 with a constant
// A: the base of the friction pyramid and of the contact wrench cone. Linear, so it adds
// nothing to the Hessian.
#include <string>

#include "torq/transcription/constraint_block.hpp"

namespace torq {

class LinearConeConstraint : public ConstraintBlock {
 public:
  std::string name() const override;
  std::string row_name(int row) const override;
  int num_rows() const override { return static_cast<int>(rows_.rows()); }
  void bounds(Eigen::Ref<VectorX<double>> lower, Eigen::Ref<VectorX<double>> upper) const override;
  std::vector<JacobianBlock> jacobian_structure() const override;
  void evaluate(const VectorX<double>& x, Eigen::Ref<VectorX<double>> values,
                JacobianWriter* jacobian) override;

 protected:
  /// `force` is the contact's entries of lambda_k; `rows` has as many columns. `cone`
  /// names it in messages, e.g. "friction pyramid".
  LinearConeConstraint(VariableBlock force, MatrixX<double> rows, std::string cone,
                       std::string frame, int knot);

 private:
  VariableBlock force_;
  MatrixX<double> rows_;
  std::string cone_, frame_;
  int knot_;
};

}  // namespace torq
