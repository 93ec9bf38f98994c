#pragma once
// The configuration coordinates that move a frame (private to src/transcription): those of
// the joints from the root to the frame's body. A frame constraint's Jacobian and Hessian
// are zero elsewhere, so they are declared over these coordinates only, as runs of
// consecutive entries of q_k.
#include <algorithm>
#include <vector>

#include "torq/model/model.hpp"
#include "torq/transcription/variable_block.hpp"

namespace torq::detail {

inline std::vector<VariableBlock> frame_support(const Model<double>& model, int frame,
                                                VariableBlock configuration) {
  std::vector<int> coordinates;
  for (int body = model.frames[frame].body; body > 0; body = model.parents[body])
    for (int k = 0; k < joint_nq(model.joint_types[body]); ++k)
      coordinates.push_back(model.idx_q[body] + k);
  std::sort(coordinates.begin(), coordinates.end());
  std::vector<VariableBlock> runs;
  for (int c : coordinates) {
    if (!runs.empty() && runs.back().end() == configuration.offset + c)
      ++runs.back().size;
    else
      runs.push_back(configuration.sub(c, 1));
  }
  return runs;
}

/// The columns of a 3 x nq derivative (or rows and columns of an nq x nq Hessian) that the
/// runs cover, concatenated.
inline std::vector<int> local_coordinates(const std::vector<VariableBlock>& runs,
                                          VariableBlock configuration) {
  std::vector<int> indices;
  for (const VariableBlock& run : runs)
    for (int i = 0; i < run.size; ++i) indices.push_back(run.offset - configuration.offset + i);
  return indices;
}

/// The rows and columns `coordinates` (of local_coordinates) of an nq x nq Hessian, as the
/// local matrix a LocalHessian over the runs writes.
inline void gather_local_hessian(const MatrixX<double>& full, const std::vector<int>& coordinates,
                                 Eigen::Ref<MatrixX<double>> local) {
  const int n = static_cast<int>(coordinates.size());
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) local(i, j) = full(coordinates[i], coordinates[j]);
}

}  // namespace torq::detail
