#pragma once
// Configuration-space helpers: the floating-base map qdot = G(q) v of FORMULATION.md,
// G = blockdiag(I3, E(psi), I), and the semi-implicit Euler position update q + h G(q) v.
#include <random>

#include "torq/algorithms/check.hpp"
#include "torq/model/model.hpp"

namespace torq {

namespace detail {
/// out += scale G(q) x, or scale G(q)^T x: G is the identity but for the MRP block E(psi) of
/// a floating base, whose coordinates come first (r, psi, then the joints; nq = nv).
template <typename S, typename Derived>
void add_configuration_rate_matrix_product(const Model<S>& model, const ConstVectorRef<S>& q,
                                           const S& scale, const ConstVectorRef<S>& x,
                                           bool transposed, Eigen::MatrixBase<Derived>& out) {
  check_size(q.size(), model.nq, "q");
  check_size(x.size(), model.nv, "configuration rate product argument");
  check_size(out.size(), model.nq, "configuration rate product");
  if (!model.floating_base) {
    out += scale * x;  // G = I
    return;
  }
  const int joints = model.nq - 6;
  const Matrix3<S> E = mrp_rate_matrix<S>(q.template segment<3>(3));
  out.template head<3>() += scale * x.template head<3>();
  if (transposed)
    out.template segment<3>(3) += scale * (E.transpose() * x.template segment<3>(3));
  else
    out.template segment<3>(3) += scale * (E * x.template segment<3>(3));
  out.tail(joints) += scale * x.tail(joints);
}
}  // namespace detail

/// out += scale G(q) v, in place (out: nq).
template <typename S, typename Derived>
void add_configuration_rate(const Model<S>& model, const ConstVectorRef<S>& q,
                            const ConstVectorRef<S>& v, const S& scale,
                            const Eigen::MatrixBase<Derived>& out) {
  detail::add_configuration_rate_matrix_product(model, q, scale, v, false,
                                                const_cast<Eigen::MatrixBase<Derived>&>(out));
}

/// qdot = G(q) v.
template <typename S>
VectorX<S> configuration_rate(const Model<S>& model, const ConstVectorRef<S>& q,
                              const ConstVectorRef<S>& v) {
  VectorX<S> qdot = VectorX<S>::Zero(model.nq);
  add_configuration_rate(model, q, v, S(1), qdot);
  return qdot;
}

/// Writes G(q) (nq x nv) into out.
template <typename S, typename Derived>
void configuration_rate_matrix_into(const Model<S>& model, const ConstVectorRef<S>& q,
                                    const Eigen::MatrixBase<Derived>& out_) {
  auto& G = const_cast<Eigen::MatrixBase<Derived>&>(out_);
  check_size(q.size(), model.nq, "q");
  G.setIdentity();
  if (model.floating_base)
    G.template block<3, 3>(3, 3) = mrp_rate_matrix<S>(q.template segment<3>(3));
}

/// G(q), nq x nv.
template <typename S>
MatrixX<S> configuration_rate_matrix(const Model<S>& model, const ConstVectorRef<S>& q) {
  MatrixX<S> G(model.nq, model.nv);
  configuration_rate_matrix_into(model, q, G);
  return G;
}

/// Writes d(G(q) v)/dq (nq x nq) into out: nonzero only in the MRP block, d(E(psi) w)/dpsi
/// (mrp_rate_derivative). d(G(q) v)/dv = G(q).
template <typename S, typename Derived>
void configuration_rate_derivative_into(const Model<S>& model, const ConstVectorRef<S>& q,
                                        const ConstVectorRef<S>& v,
                                        const Eigen::MatrixBase<Derived>& out_) {
  auto& D = const_cast<Eigen::MatrixBase<Derived>&>(out_);
  check_size(q.size(), model.nq, "q");
  check_size(v.size(), model.nv, "v");
  D.setZero();
  if (model.floating_base)
    D.template block<3, 3>(3, 3) =
        mrp_rate_derivative<S>(q.template segment<3>(3), v.template segment<3>(3));
}

/// d(G(q) v)/dq (nq x nq).
template <typename S>
MatrixX<S> configuration_rate_derivative(const Model<S>& model, const ConstVectorRef<S>& q,
                                         const ConstVectorRef<S>& v) {
  MatrixX<S> D(model.nq, model.nq);
  configuration_rate_derivative_into(model, q, v, D);
  return D;
}

/// out = scale G(q) in, for any number of columns of `in` (nv rows; out: nq rows), without
/// forming G: it is the identity but for the MRP block E(psi) of a floating base.
template <typename S, typename DerivedIn, typename DerivedOut>
void configuration_rate_matrix_product(const Model<S>& model, const ConstVectorRef<S>& q,
                                       const S& scale, const Eigen::MatrixBase<DerivedIn>& in,
                                       const Eigen::MatrixBase<DerivedOut>& out_) {
  auto& out = const_cast<Eigen::MatrixBase<DerivedOut>&>(out_);
  check_size(q.size(), model.nq, "q");
  check_size(in.rows(), model.nv, "configuration rate product rows");
  out = scale * in;
  if (model.floating_base)
    out.template middleRows<3>(3).noalias() =
        (scale * mrp_rate_matrix<S>(q.template segment<3>(3))) * in.template middleRows<3>(3);
}

/// out += scale G(q)^T mu, in place (mu: nq, out: nv), without forming G.
template <typename S, typename Derived>
void add_configuration_rate_transpose_product(const Model<S>& model, const ConstVectorRef<S>& q,
                                              const S& scale, const ConstVectorRef<S>& mu,
                                              const Eigen::MatrixBase<Derived>& out) {
  detail::add_configuration_rate_matrix_product(model, q, scale, mu, true,
                                                const_cast<Eigen::MatrixBase<Derived>&>(out));
}

/// out = q + h G(q) v, the semi-implicit Euler position update, in place (out: nq).
template <typename S, typename Derived>
void integrate_into(const Model<S>& model, const ConstVectorRef<S>& q, const ConstVectorRef<S>& v,
                    const S& h, const Eigen::MatrixBase<Derived>& out_) {
  auto& out = const_cast<Eigen::MatrixBase<Derived>&>(out_);
  out = q;
  add_configuration_rate(model, q, v, h, out);
}

/// q + h G(q) v.
template <typename S>
VectorX<S> integrate(const Model<S>& model, const ConstVectorRef<S>& q, const ConstVectorRef<S>& v,
                     const S& h) {
  VectorX<S> next(model.nq);
  integrate_into(model, q, v, h, next);
  return next;
}

/// Writes the generalized forces of actuated joint torques, S^T tau (zeros on the floating
/// base), into out (nv).
template <typename S, typename Derived>
void generalized_force_from_actuation_into(const Model<S>& model,
                                           const ConstVectorRef<S>& tau_actuated,
                                           const Eigen::MatrixBase<Derived>& out_) {
  auto& tau = const_cast<Eigen::MatrixBase<Derived>&>(out_);
  check_size(tau_actuated.size(), model.num_actuated(), "tau (actuated joints)");
  check_size(tau.size(), model.nv, "generalized forces");
  tau.setZero();
  tau.tail(model.num_actuated()) = tau_actuated;
}

/// Generalized forces from actuated joint torques: S^T tau (zeros on the floating base).
template <typename S>
VectorX<S> generalized_force_from_actuation(const Model<S>& model,
                                            const ConstVectorRef<S>& tau_actuated) {
  VectorX<S> tau(model.nv);
  generalized_force_from_actuation_into(model, tau_actuated, tau);
  return tau;
}

/// The configuration with every coordinate zero (base at the origin, identity orientation).
template <typename S>
VectorX<S> neutral_configuration(const Model<S>& model) {
  return VectorX<S>::Zero(model.nq);
}

/// A configuration drawn uniformly within the position limits, clamped to [-pi, pi] for
/// unbounded or very wide joints; the base within a 1 m cube and any orientation.
inline VectorX<double> random_configuration(const Model<double>& model, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  VectorX<double> q(model.nq);
  for (int k = 0; k < model.nq; ++k) {
    const double lo = std::max(model.lower_position_limit[k], -M_PI);
    const double hi = std::min(model.upper_position_limit[k], M_PI);
    q[k] = 0.5 * (lo + hi) + 0.5 * (hi - lo) * unit(rng);
  }
  if (model.floating_base) {
    for (int k = 0; k < 3; ++k) q[k] = unit(rng);
    // |psi| < 1 covers every rotation once (tan(theta/4) <= 1 for theta <= pi).
    Vector3<double> psi(unit(rng), unit(rng), unit(rng));
    q.segment<3>(3) = psi / std::sqrt(3.0);
  }
  return q;
}

}  // namespace torq
