#pragma once
// Shared by the two dynamics defects (private to src/transcription): the variables a defect
// at knot k reads, and the sparsity of matrices shaped like G(q) (identity but for the 3 x 3
// MRP block of a floating base), such as d(q + h G(q) v)/dq and d(h G(q) v)/dv.
#include <array>
#include <vector>

#include "torq/transcription/sparse_blocks.hpp"
#include "torq/transcription/transcription_context.hpp"

namespace torq::detail {

/// q_k, v_k, tau_k, lambda_k, q_{k+1}, v_{k+1}.
struct DefectVariables {
  VariableBlock q, v, tau, lambda, next_q, next_v;
};

inline DefectVariables defect_variables(const TrajectoryVariables& variables, int knot) {
  return {variables.configuration(knot),
          variables.velocity(knot),
          variables.torque(knot),
          variables.contact_force(knot),
          variables.configuration(knot + 1),
          variables.velocity(knot + 1)};
}

/// Row ranges [first, first + size) of the configuration rows that a G-shaped matrix couples
/// only to themselves (diagonal) and the MRP rows coupled among themselves (dense).
struct ConfigurationMapPart {
  int first, size;
  BlockPattern pattern;
};

/// One or three parts, in a fixed-size array: they are listed at every evaluation.
struct ConfigurationMapParts {
  std::array<ConfigurationMapPart, 3> parts;
  int count;
  const ConfigurationMapPart* begin() const { return parts.data(); }
  const ConfigurationMapPart* end() const { return parts.data() + count; }
};

inline ConfigurationMapParts configuration_map_parts(const Model<double>& model) {
  if (!model.floating_base) return {{{{0, model.nq, BlockPattern::Diagonal}}}, 1};
  // The floating base is body 1, its coordinates come first: r, psi, then the joints.
  return {{{{0, 3, BlockPattern::Diagonal},
            {3, 3, BlockPattern::Dense},
            {6, model.nq - 6, BlockPattern::Diagonal}}},
          3};
}

/// Appends the blocks of a G-shaped matrix in rows [first_row, first_row + nq) of a
/// constraint block times the variable block `columns` (nq or nv wide; nq = nv).
inline void append_configuration_map_structure(const Model<double>& model, int first_row,
                                               VariableBlock columns,
                                               std::vector<JacobianBlock>& structure) {
  for (const ConfigurationMapPart& part : configuration_map_parts(model))
    structure.push_back(
        {first_row + part.first, part.size, columns.sub(part.first, part.size), part.pattern});
}

/// Writes a G-shaped nq x nq matrix in the order of append_configuration_map_structure.
template <typename Derived>
void write_configuration_map(const Model<double>& model, const Eigen::MatrixBase<Derived>& matrix,
                             JacobianWriter& jacobian) {
  for (const ConfigurationMapPart& part : configuration_map_parts(model)) {
    const auto block = matrix.block(part.first, part.first, part.size, part.size);
    if (part.pattern == BlockPattern::Dense)
      jacobian.dense(block);
    else
      jacobian.diagonal(block.diagonal());
  }
}

}  // namespace torq::detail
