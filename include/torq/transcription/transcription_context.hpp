#pragma once
// What the blocks of one transcription share: the model, the contacts in the order of
// lambda, the variable layout, the time step, and the dynamics work space. The work space
// is used by one block at a time (evaluation is sequential) and holds nothing between calls.
#include <algorithm>
#include <vector>

#include "torq/algorithms/contact.hpp"
#include "torq/algorithms/second_order_derivatives.hpp"
#include "torq/model/data.hpp"
#include "torq/transcription/trajectory_variables.hpp"

namespace torq {

struct TranscriptionContext {
  TranscriptionContext(const Model<double>& model, std::vector<Contact> contacts, int num_knots,
                       double time_step);

  const Model<double>& model;
  std::vector<Contact> contacts;
  std::vector<int> contact_offsets;  // of each contact in lambda
  int contact_dimension;
  TrajectoryVariables variables;
  double time_step;

  Data<double> data;
  SecondOrderDerivatives second_order;
  Matrix6X<double> frame_jacobian;  // 6 x nv
  // Work space of add_hessian: the local Hessian matrices (LocalHessian), and the dynamics
  // Hessian with its columns mapped to the local variables. Taken through work_block.
  MatrixX<double> local_hessian, mapped_columns;
  // Work space of evaluate: G-shaped nq x nq matrices (write_configuration_map) and the
  // derivative of the configuration update. Taken through work_block.
  MatrixX<double> configuration_map, configuration_derivative;

  /// The top-left rows x cols block of `work`, which grows to the largest block asked for
  /// and never shrinks, so blocks of different sizes share one allocation.
  static Eigen::Block<MatrixX<double>> work_block(MatrixX<double>& work, int rows, int cols) {
    if (work.rows() < rows || work.cols() < cols)
      work.resize(std::max<Eigen::Index>(work.rows(), rows),
                  std::max<Eigen::Index>(work.cols(), cols));
    return work.topLeftCorner(rows, cols);
  }
};

}  // namespace torq
