#include "torq/transcription/local_hessian.hpp"

namespace torq {

LocalHessian::LocalHessian(std::vector<VariableBlock> variables)
    : variables_(std::move(variables)) {
  for (const VariableBlock& block : variables_) {
    offsets_.push_back(size_);
    size_ += block.size;
  }
}

void LocalHessian::add_pair(int i, int j) {
  if (variables_[i].empty() || variables_[j].empty()) return;
  pairs_.emplace_back(i, j);
}

void LocalHessian::add_all_pairs() {
  for (int i = 0; i < static_cast<int>(variables_.size()); ++i)
    for (int j = 0; j <= i; ++j) add_pair(i, j);
}

std::vector<HessianBlock> LocalHessian::structure() const {
  std::vector<HessianBlock> blocks;
  for (const auto& [i, j] : pairs_) blocks.push_back({variables_[i], variables_[j]});
  return blocks;
}

void LocalHessian::write(const Eigen::Ref<const MatrixX<double>>& local, HessianWriter& out) const {
  detail::require(local.rows() == size_ && local.cols() == size_,
                  "local Hessian of the wrong size");
  for (const auto& [i, j] : pairs_)
    out.dense(local.block(offsets_[i], offsets_[j], variables_[i].size, variables_[j].size));
}

}  // namespace torq
