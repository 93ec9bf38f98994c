#pragma once
// What the blocks of one transcription share: the model, the contacts in the order of
// lambda, the variable layout, the time step, and the dynamics work spaces, one per thread
// of an evaluation: a block takes the calling thread's (`work()`), and one thread evaluates
// one block at a time.
#include <algorithm>
#include <memory>
#include <vector>

#include "torq/algorithms/contact.hpp"
#include "torq/algorithms/second_order_derivatives.hpp"
#include "torq/model/data.hpp"
#include "torq/transcription/trajectory_variables.hpp"

namespace torq {

/// The dynamics work space of the thread that evaluates a block (each thread of a parallel
/// evaluation has its own). It holds nothing between calls.
struct EvaluationWorkspace {
  explicit EvaluationWorkspace(const Model<double>& model);

  Data<double> data;
  SecondOrderDerivatives second_order;
  Matrix6X<double> frame_jacobian;  // 6 x nv
  // Work space of add_hessian: the local Hessian matrices (LocalHessian), and the dynamics
  // Hessian with its columns mapped to the local variables. Taken through work_block.
  MatrixX<double> local_hessian, mapped_columns;
  // Work space of evaluate: G-shaped nq x nq matrices (write_configuration_map) and the
  // derivative of the configuration update. Taken through work_block.
  MatrixX<double> configuration_map, configuration_derivative;
};

struct TranscriptionContext {
  TranscriptionContext(const Model<double>& model, std::vector<Contact> contacts, int num_knots,
                       double time_step);

  const Model<double>& model;
  std::vector<Contact> contacts;
  std::vector<int> contact_offsets;  // of each contact in lambda
  int contact_dimension;
  TrajectoryVariables variables;
  double time_step;

  /// The calling thread's work space: the one `ScopedWorkspace` chose on this thread, else
  /// the first.
  EvaluationWorkspace& work() { return *workspaces[current_workspace]; }
  /// At least `count` work spaces (never fewer).
  void ensure_workspaces(int count);

  /// Makes `work()` return work space `index` on this thread while it lives.
  class ScopedWorkspace {
   public:
    explicit ScopedWorkspace(int index) : previous_(current_workspace) {
      current_workspace = index;
    }
    ~ScopedWorkspace() { current_workspace = previous_; }
    ScopedWorkspace(const ScopedWorkspace&) = delete;
    ScopedWorkspace& operator=(const ScopedWorkspace&) = delete;

   private:
    int previous_;
  };

  /// The top-left rows x cols block of `work`, which grows to the largest block asked for
  /// and never shrinks, so blocks of different sizes share one allocation.
  static Eigen::Block<MatrixX<double>> work_block(MatrixX<double>& work, int rows, int cols) {
    if (work.rows() < rows || work.cols() < cols)
      work.resize(std::max<Eigen::Index>(work.rows(), rows),
                  std::max<Eigen::Index>(work.cols(), cols));
    return work.topLeftCorner(rows, cols);
  }

 private:
  std::vector<std::unique_ptr<EvaluationWorkspace>> workspaces;
  static thread_local int current_workspace;
};

}  // namespace torq
