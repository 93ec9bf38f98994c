#pragma once
// The effort term of knot k (paper sec. V-C): (tau_k^T tau_k + lambda_k^T lambda_k) / (M - 1).
#include "torq/transcription/cost_block.hpp"

namespace torq {

class EffortCost final : public CostBlock {
 public:
  EffortCost(VariableBlock torque, VariableBlock contact_force, int knot, int num_knots);

  std::string name() const override;
  double evaluate(const VectorX<double>& x, VectorX<double>* gradient) const override;
  std::vector<HessianBlock> hessian_structure() const override;
  void add_hessian(const VectorX<double>& x, double factor, HessianWriter& hessian) const override;

 private:
  VariableBlock torque_, contact_force_;
  int knot_;
  double weight_;  // 1 / (M - 1)
};

}  // namespace torq
