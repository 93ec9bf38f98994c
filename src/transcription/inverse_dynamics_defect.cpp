#include "torq/transcription/inverse_dynamics_defect.hpp"

#include "dynamics_defect_support.hpp"
#include "torq/algorithms/configuration.hpp"
#include "torq/algorithms/inverse_dynamics_derivatives.hpp"
#include "torq/model/coordinate_names.hpp"

namespace torq {

namespace {
// The local variables of the Hessian, in this order.
enum Argument { kQ, kV, kNextV, kLambda };
}  // namespace

InverseDynamicsDefect::InverseDynamicsDefect(TranscriptionContext& context, int knot)
    : context_(context), knot_(knot), hessian_({}) {
  const detail::DefectVariables variables = detail::defect_variables(context.variables, knot);
  q_ = variables.q;
  v_ = variables.v;
  tau_ = variables.tau;
  lambda_ = variables.lambda;
  next_q_ = variables.next_q;
  next_v_ = variables.next_v;
  // ID = M(q) a + h(q, v) - J(q)^T lambda: a = (v_{k+1} - v_k) / h and lambda enter linearly
  // with coefficients that depend on q alone, v_k enters h(q, v) nonlinearly; the tau_k term
  // is linear. G(q_k) v_{k+1} couples q_k with v_{k+1} only.
  hessian_ = LocalHessian({q_, v_, next_v_, lambda_});
  hessian_.add_pair(kQ, kQ);
  hessian_.add_pair(kV, kQ);
  hessian_.add_pair(kV, kV);
  hessian_.add_pair(kNextV, kQ);
  hessian_.add_pair(kLambda, kQ);
  contact_jacobian_transpose_.setZero(context.model.nv, lambda_.size);
}

std::string InverseDynamicsDefect::name() const {
  return "inverse dynamics defect at knot " + std::to_string(knot_);
}

std::string InverseDynamicsDefect::row_name(int row) const {
  const int nq = context_.model.nq;
  return row < nq ? "configuration " + configuration_coordinate_name(context_.model, row)
                  : "generalized force " + velocity_coordinate_name(context_.model, row - nq);
}

int InverseDynamicsDefect::num_rows() const { return context_.model.nq + context_.model.nv; }

std::vector<JacobianBlock> InverseDynamicsDefect::jacobian_structure() const {
  const Model<double>& model = context_.model;
  const int nq = model.nq, nv = model.nv;
  std::vector<JacobianBlock> structure;
  // Configuration rows: I + h d(G(q) v)/dq for q_k, h G(q_k) for v_{k+1}, -I for q_{k+1}.
  detail::append_configuration_map_structure(model, 0, q_, structure);
  detail::append_configuration_map_structure(model, 0, next_v_, structure);
  structure.push_back({0, nq, next_q_, BlockPattern::Diagonal});
  // Torque rows.
  structure.push_back({nq, nv, q_});
  structure.push_back({nq, nv, v_});
  structure.push_back({nq, nv, next_v_});
  structure.push_back({nq + model.first_actuated_dof(), tau_.size, tau_, BlockPattern::Diagonal});
  structure.push_back({nq, nv, lambda_});
  return structure;
}

std::vector<HessianBlock> InverseDynamicsDefect::hessian_structure() const {
  return hessian_.structure();
}

void InverseDynamicsDefect::read_arguments(const VectorX<double>& x) {
  q_value_ = segment(x, q_);
  v_value_ = segment(x, v_);
  next_v_value_ = segment(x, next_v_);
  acceleration_ = (next_v_value_ - v_value_) / context_.time_step;
  lambda_value_ = segment(x, lambda_);
}

void InverseDynamicsDefect::evaluate(const VectorX<double>& x, Eigen::Ref<VectorX<double>> values,
                                     JacobianWriter* jacobian) {
  const Model<double>& model = context_.model;
  Data<double>& data = context_.work().data;
  const int nq = model.nq, nv = model.nv;
  const double h = context_.time_step;
  read_arguments(x);
  if (jacobian)
    inverse_dynamics_derivatives(model, data, q_value_, v_value_, acceleration_, context_.contacts,
                                 lambda_value_);
  else
    inverse_dynamics(model, data, q_value_, v_value_, acceleration_, context_.contacts,
                     lambda_value_);
  integrate_into(model, q_value_, next_v_value_, h, values.head(nq));
  values.head(nq) -= segment(x, next_q_);
  values.tail(nv) = data.tau;
  values.tail(model.num_actuated()) -= segment(x, tau_);
  if (!jacobian) return;

  auto map = TranscriptionContext::work_block(context_.work().configuration_map, nq, nq);
  configuration_rate_derivative_into(model, q_value_, next_v_value_, map);
  map *= h;
  map.diagonal().array() += 1.0;
  detail::write_configuration_map(model, map, *jacobian);  // I + h d(G(q) v_{k+1})/dq
  configuration_rate_matrix_into(model, q_value_, map);
  map *= h;
  detail::write_configuration_map(model, map, *jacobian);  // h G(q)
  jacobian->diagonal(-1.0);
  // data.mass_matrix is dID/da; a = (v_{k+1} - v_k) / h.
  jacobian->dense(data.dtau_dq);
  jacobian->dense(data.dtau_dv - data.mass_matrix / h);
  jacobian->dense(data.mass_matrix / h);
  jacobian->diagonal(-1.0);
  contact_jacobian_transpose(model, data, context_.contacts, contact_jacobian_transpose_);
  jacobian->dense(-contact_jacobian_transpose_);
}

void InverseDynamicsDefect::add_hessian(const VectorX<double>& x,
                                        const ConstVectorRef<double>& multipliers,
                                        HessianWriter& hessian) {
  const Model<double>& model = context_.model;
  const int nq = model.nq, nv = model.nv, nl = lambda_.size;
  const double h = context_.time_step;
  read_arguments(x);
  const auto mu_q = multipliers.head(nq);
  const auto mu_tau = multipliers.tail(nv);
  const MatrixX<double>& id_hessian = context_.work().second_order.inverse_dynamics_hessian(
      q_value_, v_value_, acceleration_, context_.contacts, lambda_value_, mu_tau);

  // ID's arguments (q, v, a, lambda) = T (q_k, v_k, v_{k+1}, lambda_k), a = (v_{k+1} - v_k)
  // / h, so the local Hessian is T^T H T. T is an identity but for the -1/h and 1/h of a:
  // each product is taken block by block, columns (H T) then rows (T^T (H T)).
  const int n = hessian_.size(), nz = nq + 2 * nv + nl;
  const int in_q = 0, in_v = nq, in_a = nq + nv, in_lambda = nq + 2 * nv;  // rows of H
  const int lq = hessian_.offset(kQ), lv = hessian_.offset(kV), lnext = hessian_.offset(kNextV),
            ll = hessian_.offset(kLambda);
  auto HT = TranscriptionContext::work_block(context_.work().mapped_columns, nz, n);
  HT.middleCols(lq, nq) = id_hessian.middleCols(in_q, nq);
  HT.middleCols(lv, nv) = id_hessian.middleCols(in_v, nv) - id_hessian.middleCols(in_a, nv) / h;
  HT.middleCols(lnext, nv) = id_hessian.middleCols(in_a, nv) / h;
  HT.middleCols(ll, nl) = id_hessian.middleCols(in_lambda, nl);
  auto local = TranscriptionContext::work_block(context_.work().local_hessian, n, n);
  local.middleRows(lq, nq) = HT.middleRows(in_q, nq);
  local.middleRows(lv, nv) = HT.middleRows(in_v, nv) - HT.middleRows(in_a, nv) / h;
  local.middleRows(lnext, nv) = HT.middleRows(in_a, nv) / h;
  local.middleRows(ll, nl) = HT.middleRows(in_lambda, nl);

  if (model.floating_base) {
    // h mu_q^T G(q_k) v_{k+1}, over (q_k, v_{k+1}).
    const MatrixX<double>& rate_hessian =
        context_.work().second_order.configuration_rate_hessian(q_value_, next_v_value_, mu_q);
    local.block(lq, lq, nq, nq) += h * rate_hessian.topLeftCorner(nq, nq);
    local.block(lnext, lq, nv, nq) += h * rate_hessian.bottomLeftCorner(nv, nq);
    local.block(lq, lnext, nq, nv) += h * rate_hessian.topRightCorner(nq, nv);
  }
  hessian_.write(local, hessian);
}

}  // namespace torq
