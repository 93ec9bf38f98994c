#pragma once
// Configuration-space helpers: the floating-base map qdot = G(q) v of FORMULATION.md,
// G = blockdiag(I3, E(psi), I), and the semi-implicit Euler position update q + h G(q) v.
#include <random>

#include "torq/algorithms/check.hpp"
#include "torq/model/model.hpp"

namespace torq {

/// qdot = G(q) v.
template <typename S>
VectorX<S> configuration_rate(const Model<S>& model, const ConstVectorRef<S>& q,
                              const ConstVectorRef<S>& v) {
  check_size(q.size(), model.nq, "q");
  check_size(v.size(), model.nv, "v");
  VectorX<S> qdot = v;
  if (model.floating_base)
    qdot.template segment<3>(3) =
        mrp_rate_matrix<S>(q.template segment<3>(3)) * v.template segment<3>(3);
  return qdot;
}

/// G(q), nq x nv.
template <typename S>
MatrixX<S> configuration_rate_matrix(const Model<S>& model, const ConstVectorRef<S>& q) {
  check_size(q.size(), model.nq, "q");
  MatrixX<S> G = MatrixX<S>::Identity(model.nq, model.nv);
  if (model.floating_base)
    G.template block<3, 3>(3, 3) = mrp_rate_matrix<S>(q.template segment<3>(3));
  return G;
}

/// d(G(q) v)/dq (nq x nq): nonzero only in the MRP block, d(E(psi) w)/dpsi
/// (mrp_rate_derivative). d(G(q) v)/dv = G(q).
template <typename S>
MatrixX<S> configuration_rate_derivative(const Model<S>& model, const ConstVectorRef<S>& q,
                                         const ConstVectorRef<S>& v) {
  check_size(q.size(), model.nq, "q");
  check_size(v.size(), model.nv, "v");
  MatrixX<S> D = MatrixX<S>::Zero(model.nq, model.nq);
  if (model.floating_base)
    D.template block<3, 3>(3, 3) =
        mrp_rate_derivative<S>(q.template segment<3>(3), v.template segment<3>(3));
  return D;
}

/// q + h G(q) v.
template <typename S>
VectorX<S> integrate(const Model<S>& model, const ConstVectorRef<S>& q, const ConstVectorRef<S>& v,
                     const S& h) {
  return q + h * configuration_rate(model, q, v);
}

/// Generalized forces from actuated joint torques: S^T tau (zeros on the floating base).
template <typename S>
VectorX<S> generalized_force_from_actuation(const Model<S>& model,
                                            const ConstVectorRef<S>& tau_actuated) {
  check_size(tau_actuated.size(), model.num_actuated(), "tau (actuated joints)");
  VectorX<S> tau = VectorX<S>::Zero(model.nv);
  tau.tail(model.num_actuated()) = tau_actuated;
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
