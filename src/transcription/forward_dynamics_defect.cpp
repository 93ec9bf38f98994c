#include "torq/transcription/forward_dynamics_defect.hpp"

#include "dynamics_defect_support.hpp"
#include "torq/algorithms/configuration.hpp"
#include "torq/algorithms/forward_dynamics_derivatives.hpp"
#include "torq/model/coordinate_names.hpp"

namespace torq {

namespace {
// The arguments of FD, in the order of the local matrices (dv*/d(.) and the Hessian).
enum Argument { kQ, kV, kTau, kLambda, kNumArguments };
}  // namespace

ForwardDynamicsDefect::ForwardDynamicsDefect(TranscriptionContext& context, int knot)
    : context_(context), knot_(knot), hessian_({}) {
  const detail::DefectVariables variables = detail::defect_variables(context.variables, knot);
  q_ = variables.q;
  v_ = variables.v;
  tau_ = variables.tau;
  lambda_ = variables.lambda;
  next_q_ = variables.next_q;
  next_v_ = variables.next_v;
  arguments_ = {q_, v_, tau_, lambda_};
  // FD = M(q)^-1 (S^T tau + J(q)^T lambda - h(q, v)) is linear in tau and lambda without a
  // cross term, and v enters through h(q, v) alone; G(q) v* only adds terms in rows of q.
  hessian_ = LocalHessian(arguments_);
  hessian_.add_pair(kQ, kQ);
  hessian_.add_pair(kV, kQ);
  hessian_.add_pair(kV, kV);
  hessian_.add_pair(kTau, kQ);
  hessian_.add_pair(kLambda, kQ);
  next_velocity_derivative_.setZero(context.model.nv, hessian_.size());
  // Rows of FD's Hessian, over (q, v, generalized forces, lambda), for the local variables.
  const int nq = context.model.nq, nv = context.model.nv;
  for (int i = 0; i < nq + nv; ++i) fd_index_.push_back(i);
  for (int i = 0; i < tau_.size; ++i)
    fd_index_.push_back(nq + nv + context.model.first_actuated_dof() + i);
  for (int i = 0; i < lambda_.size; ++i) fd_index_.push_back(nq + 2 * nv + i);
  fd_weights_.setZero(nv);
  first_order_.ddq_dlambda.setZero(nv, lambda_.size);
  first_order_point_.setZero(nq + 2 * nv + lambda_.size);
}

std::string ForwardDynamicsDefect::name() const {
  return "forward dynamics defect at knot " + std::to_string(knot_);
}

std::string ForwardDynamicsDefect::row_name(int row) const {
  const int nq = context_.model.nq;
  return row < nq ? "configuration " + configuration_coordinate_name(context_.model, row)
                  : "velocity " + velocity_coordinate_name(context_.model, row - nq);
}

int ForwardDynamicsDefect::num_rows() const { return context_.model.nq + context_.model.nv; }

std::vector<JacobianBlock> ForwardDynamicsDefect::jacobian_structure() const {
  const int nq = context_.model.nq, nv = context_.model.nv;
  std::vector<JacobianBlock> structure;
  for (const VariableBlock& argument : arguments_) structure.push_back({0, nq, argument});
  structure.push_back({0, nq, next_q_, BlockPattern::Diagonal});
  for (const VariableBlock& argument : arguments_) structure.push_back({nq, nv, argument});
  structure.push_back({nq, nv, next_v_, BlockPattern::Diagonal});
  return structure;
}

std::vector<HessianBlock> ForwardDynamicsDefect::hessian_structure() const {
  return hessian_.structure();
}

void ForwardDynamicsDefect::integrate_velocity(const VectorX<double>& x, bool with_derivatives) {
  const Model<double>& model = context_.model;
  Data<double>& data = context_.work().data;
  const double h = context_.time_step;
  q_value_ = segment(x, q_);
  v_value_ = segment(x, v_);
  generalized_force_.resize(model.nv);
  generalized_force_from_actuation_into(model, segment(x, tau_), generalized_force_);
  lambda_value_ = segment(x, lambda_);
  if (with_derivatives && first_order_is_current()) {
    next_velocity_ = v_value_ + h * first_order_.ddq;  // and D is the one of this point
    return;
  }
  if (!with_derivatives) {
    forward_dynamics(model, data, q_value_, v_value_, generalized_force_, context_.contacts,
                     lambda_value_);
    next_velocity_ = v_value_ + h * data.ddq;
    return;
  }
  ForwardDynamicsFirstOrder& first = first_order_;
  forward_dynamics_first_order(model, data, q_value_, v_value_, generalized_force_,
                               context_.contacts, lambda_value_, first);
  first_order_point_ << q_value_, v_value_, generalized_force_, lambda_value_;
  has_first_order_ = true;
  next_velocity_ = v_value_ + h * first.ddq;
  MatrixX<double>& D = next_velocity_derivative_;
  D.middleCols(hessian_.offset(kQ), model.nq) = h * first.ddq_dq;
  D.middleCols(hessian_.offset(kV), model.nv) = h * first.ddq_dv;
  D.middleCols(hessian_.offset(kV), model.nv).diagonal().array() += 1.0;
  // S^T tau puts the actuated torques in the last entries of the generalized forces.
  D.middleCols(hessian_.offset(kTau), tau_.size) = h * first.ddq_dtau.rightCols(tau_.size);
  if (!lambda_.empty())
    D.middleCols(hessian_.offset(kLambda), lambda_.size) = h * first.ddq_dlambda;
}

bool ForwardDynamicsDefect::first_order_is_current() const {
  if (!has_first_order_) return false;
  const int nq = context_.model.nq, nv = context_.model.nv;
  // Exact comparison: the same x gives the same values, and any other point, however close,
  // needs its own derivatives.
  return first_order_point_.head(nq) == q_value_ &&
         first_order_point_.segment(nq, nv) == v_value_ &&
         first_order_point_.segment(nq + nv, nv) == generalized_force_ &&
         first_order_point_.tail(lambda_value_.size()) == lambda_value_;
}

void ForwardDynamicsDefect::evaluate(const VectorX<double>& x, Eigen::Ref<VectorX<double>> values,
                                     JacobianWriter* jacobian) {
  const Model<double>& model = context_.model;
  const int nq = model.nq, nv = model.nv;
  const double h = context_.time_step;
  integrate_velocity(x, jacobian != nullptr);
  integrate_into(model, q_value_, next_velocity_, h, values.head(nq));
  values.head(nq) -= segment(x, next_q_);
  values.tail(nv) = next_velocity_ - segment(x, next_v_);
  if (!jacobian) return;

  // dq*/d(.) = h G(q_k) dv*/d(.), plus I + h d(G(q) v*)/dq at fixed v* for q_k.
  const MatrixX<double>& D = next_velocity_derivative_;
  auto configuration_derivative =
      TranscriptionContext::work_block(context_.work().configuration_derivative, nq, D.cols());
  configuration_rate_matrix_product(model, q_value_, h, D, configuration_derivative);
  auto rate_derivative =
      TranscriptionContext::work_block(context_.work().configuration_map, nq, nq);
  configuration_rate_derivative_into(model, q_value_, next_velocity_, rate_derivative);
  auto by_q = configuration_derivative.middleCols(hessian_.offset(kQ), nq);
  by_q += h * rate_derivative;
  by_q.diagonal().array() += 1.0;

  for (int a = 0; a < kNumArguments; ++a)
    jacobian->dense(configuration_derivative.middleCols(hessian_.offset(a), arguments_[a].size));
  jacobian->diagonal(-1.0);
  for (int a = 0; a < kNumArguments; ++a)
    jacobian->dense(next_velocity_derivative_.middleCols(hessian_.offset(a), arguments_[a].size));
  jacobian->diagonal(-1.0);
}

void ForwardDynamicsDefect::add_hessian(const VectorX<double>& x,
                                        const ConstVectorRef<double>& multipliers,
                                        HessianWriter& hessian) {
  const Model<double>& model = context_.model;
  const int nq = model.nq, nv = model.nv;
  const double h = context_.time_step;
  integrate_velocity(x, true);
  const auto mu_q = multipliers.head(nq);
  const auto mu_v = multipliers.tail(nv);

  // mu_q^T q* + mu_v^T v* = mu_q^T q_k + h mu_q^T G(q_k) v* + mu_v^T v*. Through v*, FD
  // enters with the weights h mu_v + h^2 G^T mu_q; G(q_k) v* adds h d2(mu_q^T G(q) w)/dq2 and
  // the cross terms h d2(mu_q^T G(q) w)/dq dw dv*/d(.).
  fd_weights_ = h * mu_v;
  add_configuration_rate_transpose_product(model, q_value_, h * h, mu_q, fd_weights_);
  const MatrixX<double>& fd_hessian = context_.work().second_order.forward_dynamics_hessian(
      q_value_, v_value_, context_.contacts, lambda_value_, first_order_, fd_weights_);

  // From FD's arguments (q, v, generalized forces, lambda) to (q_k, v_k, tau_k, lambda_k).
  const int n = hessian_.size();
  auto local = TranscriptionContext::work_block(context_.work().local_hessian, n, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) local(i, j) = fd_hessian(fd_index_[i], fd_index_[j]);

  if (model.floating_base) {
    const MatrixX<double>& rate_hessian =
        context_.work().second_order.configuration_rate_hessian(q_value_, next_velocity_, mu_q);
    local.topLeftCorner(nq, nq) += h * rate_hessian.topLeftCorner(nq, nq);
    auto cross = TranscriptionContext::work_block(context_.work().mapped_columns, nq, n);
    cross.noalias() = h * rate_hessian.topRightCorner(nq, nv) * next_velocity_derivative_;
    local.topRows(nq) += cross;
    local.leftCols(nq) += cross.transpose();
  }
  hessian_.write(local, hessian);
}

}  // namespace torq
