#include "torq/transcription/effort_cost.hpp"

namespace torq {

EffortCost::EffortCost(VariableBlock torque, VariableBlock contact_force, int knot, int num_knots)
    : torque_(torque), contact_force_(contact_force), knot_(knot), weight_(1.0 / (num_knots - 1)) {}

std::string EffortCost::name() const { return "effort at knot " + std::to_string(knot_); }

double EffortCost::evaluate(const VectorX<double>& x, VectorX<double>* gradient) const {
  const auto tau = segment(x, torque_);
  const auto lambda = segment(x, contact_force_);
  if (gradient) {
    gradient->segment(torque_.offset, torque_.size) += 2 * weight_ * tau;
    gradient->segment(contact_force_.offset, contact_force_.size) += 2 * weight_ * lambda;
  }
  return weight_ * (tau.squaredNorm() + lambda.squaredNorm());
}

std::vector<HessianBlock> EffortCost::hessian_structure() const {
  std::vector<HessianBlock> structure;
  for (const VariableBlock& block : {torque_, contact_force_})
    if (!block.empty()) structure.push_back({block, block, BlockPattern::Diagonal});
  return structure;
}

void EffortCost::add_hessian(const VectorX<double>&, double factor, HessianWriter& hessian) const {
  for (const VariableBlock& block : {torque_, contact_force_})
    if (!block.empty()) hessian.diagonal(2 * weight_ * factor);
}

}  // namespace torq
