#pragma once
// Dynamics defect at knot k by inverse dynamics (FORMULATION.md, paper eq. 7):
//   tau* = ID(q_k, v_k, (v_{k+1} - v_k) / h, lambda_k),   q* = q_k + h G(q_k) v_{k+1},
//   rows [q* - q_{k+1}; tau* - S^T tau_k] = 0
// (the first six torque rows of a floating base say that the base receives no torque).
#include "torq/transcription/constraint_block.hpp"
#include "torq/transcription/local_hessian.hpp"
#include "torq/transcription/transcription_context.hpp"

namespace torq {

class InverseDynamicsDefect final : public ConstraintBlock {
 public:
  InverseDynamicsDefect(TranscriptionContext& context, int knot);

  std::string name() const override;
  std::string row_name(int row) const override;
  int num_rows() const override;
  std::vector<JacobianBlock> jacobian_structure() const override;
  std::vector<HessianBlock> hessian_structure() const override;
  void evaluate(const VectorX<double>& x, Eigen::Ref<VectorX<double>> values,
                JacobianWriter* jacobian) override;
  void add_hessian(const VectorX<double>& x, const ConstVectorRef<double>& multipliers,
                   HessianWriter& hessian) override;

 private:
  /// Reads the knot's variables from x, including the finite-difference acceleration.
  void read_arguments(const VectorX<double>& x);

  TranscriptionContext& context_;
  int knot_;
  VariableBlock q_, v_, tau_, lambda_, next_q_, next_v_;
  LocalHessian hessian_;  // over (q_k, v_k, v_{k+1}, lambda_k)

  VectorX<double> q_value_, v_value_, next_v_value_, acceleration_, lambda_value_;
  MatrixX<double> contact_jacobian_transpose_;  // nv x n_lambda
};

}  // namespace torq
