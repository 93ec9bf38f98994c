#pragma once
// Gradient of the weighted inverse dynamics phi = mu^T ID(q, v, a, lambda) with respect to
// z = (q, v, a, lambda), q with MRP for a floating base, in O(n): no nv x nv matrix is formed.
// Dual numbers over this gradient give the Hessian of phi (second_order_derivatives.hpp) at
// a cost proportional to n per direction, instead of n^2 for dual numbers over the full
// first-order Jacobians.
//
// Derivation: the same world-frame analysis as inverse_dynamics_derivatives.hpp (Carpentier
// and Mansard, RSS 2018), contracted with mu before the sums over coordinates are taken.
// - With f_k the world force of body k and Psi_k = J_k mu = sum over the coordinates i that
//   move body k of mu_i S_i (a "velocity" of the body for the joint rates mu),
//     phi = sum_k Psi_k . f_k     (tau_i = S_i . sum over the subtree of f_k).
// - A tangent change of q_j transports the subtree of its body b (bodies, their motion
//   columns and forces); a pairing of a transported motion with a transported force does
//   not change, so only the deviations df_k of the forces and the columns of the ancestors
//   (their part Psi_par of Psi_k, which does not move) contribute:
//     dphi/dq_j = sum_{k in subtree(b)} Psi_k . df_k + Psi_par . (S_j x* F_b),
//   F_b the subtree force of b, df_k = -I_k w_j - B_k u_j + C_k S_j with u_j, w_j, B_k, C_k
//   as in inverse_dynamics_derivatives.hpp. The sums become subtree sums of three
//   force-like vectors, I_k Psi_k, B_k^T Psi_k and C_k^T Psi_k, so each coordinate costs a
//   few 6-vector dot products.
// - Likewise dphi/dv_j = sum_k Psi_k . (B_k S_j + I_k c_j) and dphi/da_j = sum_k Psi_k . I_k
//   S_j (= (M mu)_j), over the subtree of b; dphi/dlambda = -J_c mu, the contact points'
//   (point contact, world axes) or contact frames' (surface contact, frame axes) velocity
//   under the twist Psi.
// - The base orientation entries are mapped from base-frame rotation increments to MRP by
//   the chain rule, dphi/dpsi = E(psi)^-T dphi/dtheta.
#include "torq/algorithms/inverse_dynamics_derivatives.hpp"

namespace torq {

/// Writes d(mu^T ID)/dz, z = (q, v, a, lambda), into gradient (size nq + 2 nv + dim lambda).
/// Also leaves data.tau = ID(q, v, a, lambda).
template <typename S>
void inverse_dynamics_gradient(const Model<S>& model, Data<S>& data, const ConstVectorRef<S>& q,
                               const ConstVectorRef<S>& v, const ConstVectorRef<S>& a,
                               ContactList contacts, const ConstVectorRef<S>& lambda,
                               const ConstVectorRef<S>& mu,
                               Eigen::Ref<VectorX<std::type_identity_t<S>>> gradient) {
  const int nb = model.num_bodies();
  const int nq = model.nq, nv = model.nv;
  check_size(mu.size(), nv, "mu (inverse dynamics weights)");
  check_size(gradient.size(), nq + 2 * nv + contact_dimension(contacts),
             "inverse dynamics gradient");
  inverse_dynamics(model, data, q, v, a, contacts, lambda);  // data.f: subtree sums

  // World-frame quantities per body (as in inverse_dynamics_derivatives), the twist Psi_k of
  // the body for the joint rates mu, and the weighted force deviations I Psi and B^T Psi,
  // with B u = I (u x v) + u x* (I v) + v x* (I u), so that
  // B^T Psi = v x* (I Psi) - Psi x* (I v) - I (v x Psi).
  for (int k = 1; k < nb; ++k) {
    const SE3<S>& oMi = data.oMi[k];
    const int p = model.parents[k];
    const int iv = model.idx_v[k];
    data.ov[k] = oMi.act(data.v[k]);
    data.oa[k] = oMi.act(data.a[k]);
    data.of[k] = oMi.act(data.f[k]);
    Motion<S> psi = p > 0 ? data.weight_twist[p] : Motion<S>::Zero();
    if (model.joint_types[k] == JointType::FloatingBaseMRP) {
      // Columns [e_i; 0] for v_B and [r x R e_i; R e_i] for w_B (compute_joint_jacobians).
      const Vector3<S> w = oMi.rotation * mu.template segment<3>(iv + 3);
      psi.linear += mu.template segment<3>(iv) + oMi.translation.cross(w);
      psi.angular += w;
    } else {
      psi += oMi.act(one_dof_motion_subspace(model.joint_types[k], model.joint_axes[k])) * mu[iv];
    }
    data.weight_twist[k] = psi;
    const Inertia<S> I = model.inertias[k].transformed_by(oMi);
    const Force<S> I_psi = I * psi;
    data.weighted_inertia[k] = I_psi;
    data.weighted_coupling[k] =
        data.ov[k].cross(I_psi) - psi.cross(I * data.ov[k]) - I * data.ov[k].cross(psi);
    data.weighted_contact[k] = Force<S>::Zero();
  }
  // Point contacts: the force f keeps its world direction while its point p moves, the
  // deviation C S = [w x f; p x (w x f)] for a twist S = [s; w]; C^T Psi = [0; f x (Psi_lin +
  // Psi_ang x p)], f crossed with the velocity of the point under Psi.
  int offset = 0;
  for (const Contact& contact : contacts) {
    const int body = model.frames[contact.frame].body;
    if (contact.type == ContactType::Point && body > 0) {
      const Vector3<S> f = lambda.template segment<3>(offset);
      const Vector3<S> p = frame_placement(model, data, contact.frame).translation;
      const Motion<S>& psi = data.weight_twist[body];
      data.weighted_contact[body].angular += f.cross(Vector3<S>(psi.linear + psi.angular.cross(p)));
    }
    offset += contact.dimension();
  }
  // Subtree sums, leaves first.
  for (int k = nb - 1; k >= 1; --k) {
    const int p = model.parents[k];
    if (p > 0) {
      data.weighted_inertia[p] += data.weighted_inertia[k];
      data.weighted_coupling[p] += data.weighted_coupling[k];
      data.weighted_contact[p] += data.weighted_contact[k];
    }
  }

  // Per coordinate: the motion column S_j, the parent velocity v_p and acceleration a_p that
  // the deviations involve, the acceleration offset c_j of a unit v_j and the part Psi_par of
  // Psi that the change of q_j does not transport (inverse_dynamics_derivatives.hpp).
  auto grad_q = gradient.head(nq);
  auto grad_v = gradient.segment(nq, nv);
  auto grad_a = gradient.segment(nq + nv, nv);
  const Motion<S> world_acceleration = -model.gravity;
  for (int k = 1; k < nb; ++k) {
    const int p = model.parents[k];
    const int iv = model.idx_v[k];
    const Force<S>& X = data.weighted_inertia[k];
    const Force<S>& Y = data.weighted_coupling[k];
    const Force<S>& Z = data.weighted_contact[k];
    const Force<S>& F = data.of[k];
    const SE3<S>& oMi = data.oMi[k];
    if (model.joint_types[k] == JointType::FloatingBaseMRP) {
      const Motion<S> vp(v.template segment<3>(iv), Vector3<S>::Zero());
      const Motion<S> ap =
          world_acceleration + Motion<S>(a.template segment<3>(iv), Vector3<S>::Zero());
      const Motion<S> psi_par(mu.template segment<3>(iv), Vector3<S>::Zero());
      for (int t = 0; t < 3; ++t) {
        // Translation, S_j = [e_t; 0]: v_p = 0 and a_p is the world's (pure linear), so
        // u = w = 0, c = 0, and nothing is above it.
        grad_q[iv + t] = Z.linear[t];
        grad_v[iv + t] = Y.linear[t];
        grad_a[iv + t] = X.linear[t];
      }
      for (int r = 0; r < 3; ++r) {
        const Vector3<S> axis = oMi.rotation.col(r);
        const Motion<S> Sj(oMi.translation.cross(axis), axis);
        const Motion<S> u = Sj.cross(vp);
        const Motion<S> w = Sj.cross(ap) - u.cross(vp);
        const Motion<S> c = -u - Sj.cross(data.ov[k]);
        const int j = iv + 3 + r;
        grad_q[j] = -w.dot(X) - u.dot(Y) + Sj.dot(Z) + psi_par.dot(Sj.cross(F));
        grad_v[j] = Sj.dot(Y) + c.dot(X);
        grad_a[j] = Sj.dot(X);
      }
    } else {
      const Motion<S> Sj =
          oMi.act(one_dof_motion_subspace(model.joint_types[k], model.joint_axes[k]));
      const Motion<S> vp = p > 0 ? data.ov[p] : Motion<S>::Zero();
      const Motion<S> ap = p > 0 ? data.oa[p] : world_acceleration;
      const Motion<S> u = Sj.cross(vp);
      const Motion<S> w = Sj.cross(ap) - u.cross(vp);
      const Motion<S> c = u * S(-2);
      grad_q[iv] = -w.dot(X) - u.dot(Y) + Sj.dot(Z);
      if (p > 0) grad_q[iv] += data.weight_twist[p].dot(Sj.cross(F));
      grad_v[iv] = Sj.dot(Y) + c.dot(X);
      grad_a[iv] = Sj.dot(X);
    }
  }
  // The base orientation entries: from base-frame rotation increments to MRP.
  if (model.floating_base) {
    const int iq = model.idx_q[1] + 3;
    const Matrix3<S> E_inv = mrp_rate_matrix<S>(q.template segment<3>(iq)).inverse();
    const Vector3<S> g_theta = grad_q.template segment<3>(iq);
    grad_q.template segment<3>(iq) = E_inv.transpose() * g_theta;
  }

  // dphi/dlambda = -J_c mu.
  offset = nq + 2 * nv;
  for (const Contact& contact : contacts) {
    const int body = model.frames[contact.frame].body;
    const Motion<S> psi = body > 0 ? data.weight_twist[body] : Motion<S>::Zero();
    const SE3<S> oMf = frame_placement(model, data, contact.frame);
    const Vector3<S> point_velocity = psi.linear + psi.angular.cross(oMf.translation);
    if (contact.type == ContactType::Point) {
      gradient.template segment<3>(offset) = -point_velocity;
    } else {
      gradient.template segment<3>(offset) = -(oMf.rotation.transpose() * point_velocity);
      gradient.template segment<3>(offset + 3) = -(oMf.rotation.transpose() * psi.angular);
    }
    offset += contact.dimension();
  }
}

/// Writes d2(mu^T ID)/dv2 (nv x nv) into H_vv. Call inverse_dynamics_gradient first, with
/// the same data: this reads its per-body quantities, fills data.joint_jacobian_world at its
/// configuration (compute_joint_jacobians), and uses data.oB and data.column_work as work
/// space.
///
/// The v-gradient above is linear in v, dphi/dv_j = Y_b . S_j + X_b . c_j with Y_b =
/// sum_k B_k^T Psi_k, so its derivative is a constant of q: with v_k changing by S_i over the
/// subtree of b_i, dY_b/dv_i = sum over k in subtree(b) and subtree(b_i) of L_k S_i, where
/// L_k x = x x* (I_k Psi_k) + [Psi_k x]^T I_k x + I_k (Psi_k x x) (B^T Psi with v replaced by
/// x). Summed over a subtree, L_b = [. x* X_b] + P_b + P_b^T with P_b = sum_k [Psi_k x]^T I_k,
/// and only the deeper of b_i, b_j matters. c_j changes by -2 S_j x S_i for a coordinate i
/// above j (one-dof joint), as in inverse_dynamics_derivatives.hpp.
template <typename S>
void inverse_dynamics_velocity_hessian(const Model<S>& model, Data<S>& data,
                                       Eigen::Ref<MatrixX<std::type_identity_t<S>>> H_vv) {
  using detail::DofKind;
  const int nb = model.num_bodies();
  const int nv = model.nv;
  check_size(H_vv.rows(), nv, "velocity Hessian rows");
  check_size(H_vv.cols(), nv, "velocity Hessian columns");
  for (int k = 1; k < nb; ++k)
    data.oB[k].noalias() = detail::motion_cross_matrix(data.weight_twist[k]).transpose() *
                           model.inertias[k].transformed_by(data.oMi[k]).matrix();
  for (int k = nb - 1; k >= 1; --k) {
    const int p = model.parents[k];
    if (p > 0) data.oB[p] += data.oB[k];
  }
  for (int k = 1; k < nb; ++k) {
    const Matrix6<S> P = data.oB[k];
    data.oB[k] = detail::force_cross_matrix_of_motion(data.weighted_inertia[k]) + P + P.transpose();
  }
  const auto& Sw = data.joint_jacobian_world;  // S_j, world
  auto& LS = data.column_work[1];              // L_b S_j
  auto& LTS = data.column_work[2];             // L_b^T S_j
  auto& Q = data.column_work[3];               // S_j x* X_b
  for (int k = 1; k < nb; ++k) {
    const int iv = model.idx_v[k];
    detail::joint_jacobian_columns(model, data, k);
    for (int j = iv; j < iv + joint_nv(model.joint_types[k]); ++j) {
      LS.col(j).noalias() = data.oB[k] * Sw.col(j);
      LTS.col(j).noalias() = data.oB[k].transpose() * Sw.col(j);
      Q.col(j) = Motion<S>::FromVector(Sw.col(j)).cross(data.weighted_inertia[k]).vector();
    }
  }
  // H_vv(i, j) = d(dphi/dv_j)/dv_i.
  for (int j = 0; j < nv; ++j) {
    const int bj = data.dof_body[j];
    const DofKind kind_j = detail::dof_kind(model, data, j);
    for (int i = 0; i < nv; ++i) {
      const int bi = data.dof_body[i];
      const bool i_below = bi >= bj && bi <= data.subtree_end[bj];  // in the subtree of bj
      const bool i_above = bj > bi && bj <= data.subtree_end[bi];   // a strict ancestor
      if (!i_below && !i_above) {
        H_vv(i, j) = S(0);
        continue;
      }
      S h = i_below ? Sw.col(j).dot(LS.col(i)) : LTS.col(j).dot(Sw.col(i));
      if (kind_j == DofKind::OneDof && i_above) {
        h += S(2) * Q.col(j).dot(Sw.col(i));
      } else if (kind_j == DofKind::BaseRotation && bi == bj) {
        // c_j = -S_j x [v_B; 0] - S_j x v_base.
        const bool translation = detail::dof_kind(model, data, i) == DofKind::BaseTranslation;
        h += (translation ? S(2) : S(1)) * Q.col(j).dot(Sw.col(i));
      }
      H_vv(i, j) = h;
    }
  }
}

extern template void inverse_dynamics_gradient<double>(
    const Model<double>&, Data<double>&, const ConstVectorRef<double>&,
    const ConstVectorRef<double>&, const ConstVectorRef<double>&, ContactList,
    const ConstVectorRef<double>&, const ConstVectorRef<double>&, Eigen::Ref<VectorX<double>>);
extern template void inverse_dynamics_velocity_hessian<double>(const Model<double>&, Data<double>&,
                                                               Eigen::Ref<MatrixX<double>>);

}  // namespace torq
