#pragma once
// Dynamics defect at knot k by forward dynamics (FORMULATION.md, paper eq. 5):
//   v* = v_k + h FD(q_k, v_k, S^T tau_k, lambda_k),   q* = q_k + h G(q_k) v*,
//   rows [q* - q_{k+1}; v* - v_{k+1}] = 0.
// q* depends on (q_k, v_k, tau_k, lambda_k) through v* as well, so its derivatives carry
// h G dv*/d(.) terms, and its Hessian the second derivatives of FD weighted by h^2 G^T mu_q.
#include "torq/algorithms/second_order_derivatives.hpp"
#include "torq/transcription/constraint_block.hpp"
#include "torq/transcription/local_hessian.hpp"
#include "torq/transcription/transcription_context.hpp"

namespace torq {

class ForwardDynamicsDefect final : public ConstraintBlock {
 public:
  ForwardDynamicsDefect(TranscriptionContext& context, int knot);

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
  /// Reads the knot's variables from x and sets next_velocity_ = v*; with derivatives, also
  /// next_velocity_derivative_ = dv*/d(q_k, v_k, tau_k, lambda_k) and first_order_. These
  /// are kept from the last call with derivatives at the same point: an interior-point
  /// iteration asks for the Jacobian and then the Hessian at one point, and FD's derivatives
  /// serve both.
  void integrate_velocity(const VectorX<double>& x, bool with_derivatives);
  /// Whether first_order_ was computed at the arguments read last.
  bool first_order_is_current() const;

  TranscriptionContext& context_;
  int knot_;
  VariableBlock q_, v_, tau_, lambda_, next_q_, next_v_;
  std::vector<VariableBlock> arguments_;  // (q_k, v_k, tau_k, lambda_k), the arguments of FD
  LocalHessian hessian_;                  // over the arguments

  VectorX<double> q_value_, v_value_, generalized_force_, lambda_value_;
  VectorX<double> next_velocity_;
  MatrixX<double> next_velocity_derivative_;  // nv x (nq + nv + n_tau + n_lambda)
  // FD's first derivatives at first_order_point_ (q, v, generalized forces, lambda), if
  // has_first_order_.
  ForwardDynamicsFirstOrder first_order_;
  VectorX<double> first_order_point_;
  bool has_first_order_ = false;
  std::vector<int> fd_index_;   // the row of FD's Hessian of each local variable
  VectorX<double> fd_weights_;  // the weights of FD in the Hessian (nv)
};

}  // namespace torq
