#pragma once
// Exact first derivatives of inverse dynamics, tau = ID(q, v, a, lambda), with respect to q
// (MRP for a floating base, not a tangent increment) and v. The derivation follows the
// world-frame analysis of Carpentier and Mansard ("Analytical derivatives of rigid body
// dynamics algorithms", RSS 2018), adapted to torq's coordinates:
//
// - Every velocity coordinate j has a world-frame motion column S_j (the joint Jacobian
//   column at the world origin). The floating base counts as three world-axis translations
//   (v_B) followed by a spherical joint with base-frame angular velocity (w_B).
// - A tangent perturbation of coordinate j moves every body of its subtree rigidly with the
//   twist S_j, so each world quantity X of the subtree changes by S_j x X ("transport"),
//   plus deviations that only involve the velocity v_p and acceleration a_p of the body the
//   joint is attached to: dv = -u, da = -(S_j x a_p) + u x v_p - u x v with u = S_j x v_p.
// - Summed over a subtree, the deviations of the body forces are linear in those per-column
//   vectors, with per-body matrices summed once (composite inertia I, velocity coupling B,
//   point-contact term C), so each derivative entry is a few 6-vector dot products.
// - The base orientation derivative is mapped from the base-frame rotation increment theta
//   to MRP by the chain rule: d/dpsi = d/dtheta E(psi)^-1.
//
// Contact forces lambda are held fixed: point forces keep their world direction, surface
// wrenches turn with their frame (FORMULATION.md).
#include "torq/algorithms/frame_derivatives.hpp"
#include "torq/algorithms/inverse_dynamics.hpp"

namespace torq {

namespace detail {

/// Matrix of m -> v x m (motion cross product) for v = [linear; angular].
template <typename S>
Matrix6<S> motion_cross_matrix(const Motion<S>& v) {
  Matrix6<S> X = Matrix6<S>::Zero();
  X.template topLeftCorner<3, 3>() = skew(v.angular);
  X.template topRightCorner<3, 3>() = skew(v.linear);
  X.template bottomRightCorner<3, 3>() = skew(v.angular);
  return X;
}

/// Matrix of u -> u x* h (force cross product, as a function of the motion u).
template <typename S>
Matrix6<S> force_cross_matrix_of_motion(const Force<S>& h) {
  Matrix6<S> X = Matrix6<S>::Zero();
  X.template topRightCorner<3, 3>() = -skew(h.linear);
  X.template bottomLeftCorner<3, 3>() = -skew(h.linear);
  X.template bottomRightCorner<3, 3>() = -skew(h.angular);
  return X;
}

/// How a velocity coordinate enters the kinematics.
enum class DofKind { OneDof, BaseTranslation, BaseRotation };

template <typename S>
DofKind dof_kind(const Model<S>& model, const Data<S>& data, int dof) {
  const int body = data.dof_body[dof];
  if (model.joint_types[body] != JointType::FloatingBaseMRP) return DofKind::OneDof;
  return dof - model.idx_v[body] < 3 ? DofKind::BaseTranslation : DofKind::BaseRotation;
}

}  // namespace detail

namespace detail {

/// What detail::inverse_dynamics_derivatives takes from data instead of computing it, and
/// where it leaves dID/dq and dID/dv.
enum class DerivativeInputs {
  None,
  /// The kinematics at (q, v), the contact wrenches, M and the world composite inertias
  /// of mass_matrix_from_kinematics (forward_dynamics_derivatives computed them):
  /// data.mass_matrix is not written, and the results are left as
  /// -dID/dq^T in data.ddq_dq and -dID/dv^T in data.ddq_dv (data.dtau_dq and data.dtau_dv
  /// are not written), the right-hand sides of forward_dynamics_derivatives' transposed
  /// solve with M.
  KinematicsAndMassMatrix,
};

/// Writes entry (i, j) of dID/dq and dID/dv: as it is, or negated at (j, i).
template <bool kNegatedTransposed, typename S>
struct DerivativeStore {
  MatrixX<S>& dq;
  MatrixX<S>& dv;
  void operator()(int i, int j, S dq_ij, S dv_ij) const {
    if constexpr (kNegatedTransposed) {
      dq(j, i) = -dq_ij;
      dv(j, i) = -dv_ij;
    } else {
      dq(i, j) = dq_ij;
      dv(i, j) = dv_ij;
    }
  }
};

/// The entries of dID/dq, dID/dv (and M unless reused) from the per-coordinate vectors of
/// inverse_dynamics_derivatives, in data.column_work. Coordinate i is on j's body or in its
/// subtree (its column is transported by a change of q_j) or on a strict ancestor (its
/// column does not change); other pairs are on different branches and zero, so only the
/// pairs on one branch are visited, a contiguous range and the ancestors' coordinates.
template <bool kNegatedTransposed, typename S>
void assemble_inverse_dynamics_derivatives(const Model<S>& model, Data<S>& data, bool with_contacts,
                                           bool write_mass_matrix,
                                           const DerivativeStore<kNegatedTransposed, S>& store) {
  const auto& IcS = data.column_work[0];
  const auto& BcTS = data.column_work[1];
  const auto& CcTS = data.column_work[2];
  const auto& Gq = data.column_work[3];
  const auto& Gv = data.column_work[4];
  const auto& U = data.column_work[5];
  const auto& W = data.column_work[6];
  const auto& Cv = data.column_work[7];
  const Matrix6X<S>& Sw = data.joint_jacobian_world;
  store.dq.setZero();
  store.dv.setZero();
  for (int j = 0; j < model.nv; ++j) {
    const int bj = data.dof_body[j];
    const bool base_rotation_j = dof_kind(model, data, j) == DofKind::BaseRotation;
    const int subtree_end = dof_subtree_end(model, data, j);
    for (int i = model.idx_v[bj]; i < subtree_end; ++i) {
      // A base rotation does not move the base translation columns.
      const bool transported =
          !(base_rotation_j && dof_kind(model, data, i) == DofKind::BaseTranslation);
      // B_c^T S_i has a zero top half (the left column of B is zero).
      const auto BcTS_i = BcTS.col(i).template tail<3>();
      S dq_ij;
      if (transported)
        dq_ij = -IcS.col(i).dot(W.col(j)) - BcTS_i.dot(U.col(j).template tail<3>()) +
                (with_contacts ? CcTS.col(i).dot(Sw.col(j)) : S(0));
      else
        dq_ij = Sw.col(i).dot(Gq.col(j));
      store(i, j, dq_ij, BcTS_i.dot(Sw.col(j).template tail<3>()) + IcS.col(i).dot(Cv.col(j)));
      // M_ij = S_i . I_c S_j over the deeper of the two subtrees.
      if (write_mass_matrix) data.mass_matrix(i, j) = IcS.col(i).dot(Sw.col(j));
    }
    for (int p = model.parents[bj]; p > 0; p = model.parents[p]) {
      const int first = model.idx_v[p];
      for (int i = first; i < first + joint_nv(model.joint_types[p]); ++i) {
        store(i, j, Sw.col(i).dot(Gq.col(j)), Sw.col(i).dot(Gv.col(j)));
        if (write_mass_matrix) data.mass_matrix(i, j) = Sw.col(i).dot(IcS.col(j));
      }
    }
  }
}

/// Body k's world-frame terms for inverse_dynamics_derivatives: velocity, acceleration (with
/// gravity), force (inverse dynamics already summed data.f over each subtree), inertia (into
/// data.composite_inertia[k] if `write_inertia`, for the subtree sums) and the
/// velocity-coupling matrix B (B u = I (u x v) + u x* (I v) + v x* (I u)). Flattened (every
/// call in it inlined), as coordinate_vectors.
template <typename S>
[[gnu::flatten]] void world_body_terms(const Model<S>& model, Data<S>& data, int k,
                                       bool write_inertia, bool with_contacts) {
  const SE3<S>& oMi = data.oMi[k];
  data.ov[k] = oMi.act(data.v[k]);
  data.oa[k] = oMi.act(data.a[k]);
  data.of[k] = oMi.act(data.f[k]);
  InertialParameters<S> I;
  I.set_expressed_in(oMi, model.inertias[k]);
  if (write_inertia) data.composite_inertia[k] = I;
  const Force<S> momentum = I * data.ov[k];
  // B = [I v]x*-of-motion - I [v]x - (I [v]x)^T, with I = [m 1, -m [c]x; m [c]x, J]
  // (J about the world origin) and [v]x = [[w]x, [v_lin]x; 0, [w]x], block by block:
  // the left column is zero (a translation u has u x v = [u x w; 0], whose terms cancel
  // by the Jacobi identity), the top right block is -2 [h_lin]x (h = I v the momentum)
  // and the bottom right one -[h_ang]x - (m[c]x [v_lin]x + [v_lin]x m[c]x) + [w]x J -
  // J [w]x. Three 3x3 products instead of a 6x6 one, and the subtree sums and the
  // products with B skip the zero column.
  const Matrix3<S> w_cross = skew(data.ov[k].angular), v_cross = skew(data.ov[k].linear);
  const Matrix3<S> mass_com_cross = skew(I.first_moment);
  const Matrix3<S>& J = I.rotational;
  Matrix6<S>& B = data.oB[k];
  B.template leftCols<3>().setZero();
  B.template topRightCorner<3, 3>() = S(-2) * skew(momentum.linear);
  B.template bottomRightCorner<3, 3>().noalias() =
      w_cross * J - J * w_cross - mass_com_cross * v_cross - v_cross * mass_com_cross;
  B.template bottomRightCorner<3, 3>() -= skew(momentum.angular);
  // The contact terms C are zero without contacts, and then never read.
  if (with_contacts) data.oC[k].setZero();
}

/// The per-coordinate vectors of inverse_dynamics_derivatives for coordinate j, into
/// data.column_work, from the subtree sums of the world body terms. Flattened (every call
/// in it inlined): as part of the long caller, the compiler left the small spatial products
/// (Motion::cross, InertialParameters' product, 3x3 products) out of line, their results
/// going through memory (about 16 % of the ANYmal ABA derivatives, perf).
template <typename S>
[[gnu::flatten]] void coordinate_vectors(const Model<S>& model, Data<S>& data,
                                         const ConstVectorRef<S>& v, const ConstVectorRef<S>& a,
                                         bool with_contacts, int j) {
  auto& IcS = data.column_work[0];   // I_c S_i
  auto& BcTS = data.column_work[1];  // B_c^T S_i
  auto& CcTS = data.column_work[2];  // C_c^T S_i
  auto& Gq = data.column_work[3];    // change of the subtree force of j's body, per unit q_j
  auto& Gv = data.column_work[4];    // the same per unit v_j
  auto& U = data.column_work[5];     // u_j = S_j x v_p
  auto& W = data.column_work[6];     // S_j x a_p - u_j x v_p
  auto& Cv = data.column_work[7];    // acceleration offset of a unit v_j
  const Matrix6X<S>& Sw = data.joint_jacobian_world;
  const Motion<S> world_acceleration = -model.gravity;
  const int b = data.dof_body[j];
  const Motion<S> Sj = Motion<S>::FromVector(Sw.col(j));
  const InertialParameters<S>& Ic = data.composite_inertia[b];
  const Force<S> IcS_j = Ic * Sj;
  IcS.col(j).template head<3>() = IcS_j.linear;
  IcS.col(j).template tail<3>() = IcS_j.angular;
  // B's left column is zero (world_body_terms): B^T S has a zero top half, B x uses x's
  // bottom half.
  const auto B_right = data.oB[b].template rightCols<3>();
  BcTS.col(j).template head<3>().setZero();
  BcTS.col(j).template tail<3>().noalias() = B_right.transpose() * Sw.col(j);
  if (with_contacts) CcTS.col(j).noalias() = data.oC[b].transpose() * Sw.col(j);
  // u = S_j x v_p, and the acceleration offset c of a unit v_j, which reuses it.
  Motion<S> vp, ap, u, c;
  switch (detail::dof_kind(model, data, j)) {
    case DofKind::OneDof: {
      const int p = model.parents[b];
      vp = p > 0 ? data.ov[p] : Motion<S>::Zero();
      ap = p > 0 ? data.oa[p] : world_acceleration;
      u = Sj.cross(vp);
      c = u * S(-2);
      break;
    }
    case DofKind::BaseTranslation:
      vp = Motion<S>::Zero();
      ap = world_acceleration;
      u = Motion<S>::Zero();
      c = Motion<S>::Zero();
      break;
    case DofKind::BaseRotation: {
      const int iv = model.idx_v[b];
      vp = Motion<S>(v.template segment<3>(iv), Vector3<S>::Zero());
      ap = world_acceleration + Motion<S>(a.template segment<3>(iv), Vector3<S>::Zero());
      u = Sj.cross(vp);
      c = -u - Sj.cross(data.ov[b]);
      break;
    }
  }
  const Motion<S> w = Sj.cross(ap) - u.cross(vp);
  U.col(j) = u.vector();
  W.col(j) = w.vector();
  Cv.col(j) = c.vector();
  Gq.col(j) = (Sj.cross(data.of[b]) - Ic * w).vector() - B_right * u.angular;
  if (with_contacts) Gq.col(j).noalias() += data.oC[b] * Sw.col(j);
  Gv.col(j) = (Ic * c).vector() + B_right * Sj.angular;
}

/// inverse_dynamics_derivatives, reusing what `inputs` says data already holds.
template <typename S>
void inverse_dynamics_derivatives(const Model<S>& model, Data<S>& data, const ConstVectorRef<S>& q,
                                  const ConstVectorRef<S>& v, const ConstVectorRef<S>& a,
                                  ContactList contacts, const ConstVectorRef<S>& lambda,
                                  DerivativeInputs inputs) {
  using detail::DofKind;
  const bool reuse = inputs == DerivativeInputs::KinematicsAndMassMatrix;
  if (reuse) {
    check_size(a.size(), model.nv, "a");
    inverse_dynamics_after_kinematics(model, data, a, !contacts.empty());
  } else {
    inverse_dynamics(model, data, q, v, a, contacts, lambda);
  }
  const int nb = model.num_bodies();
  // Inverse dynamics placed the bodies (data.oMi): the joint Jacobian columns follow (the
  // mass-matrix pass of a reusing caller computed them already).
  if (!reuse)
    for (int k = 1; k < nb; ++k) detail::joint_jacobian_columns(model, data, k);
  const int nv = model.nv;
  const bool with_contacts = !contacts.empty();

  // World-frame body quantities. The inertias are the ten coefficients of the mass-matrix
  // pass (data.composite_inertia, summed over subtrees below): a reusing caller's pass
  // summed them already, and their products with motions cost less than 6x6 ones.
  for (int k = 1; k < nb; ++k) world_body_terms(model, data, k, !reuse, with_contacts);
  // Point contacts: the force keeps its world direction while its point moves, which is
  // not a transport of the wrench. Deviation for a twist S = [s; w]: [w x f; p x (w x f)].
  int offset = 0;
  for (const Contact& contact : contacts) {
    if (contact.type == ContactType::Point) {
      const int body = model.frames[contact.frame].body;
      const Vector3<S> f = lambda.template segment<3>(offset);
      const Vector3<S> p = frame_placement(model, data, contact.frame).translation;
      if (body > 0) {
        data.oC[body].template topRightCorner<3, 3>() -= skew(f);
        data.oC[body].template bottomRightCorner<3, 3>() -= skew(p) * skew(f);
      }
    }
    offset += contact.dimension();
  }
  // Subtree sums, leaves first.
  for (int k = nb - 1; k >= 1; --k) {
    const int p = model.parents[k];
    if (p > 0) {
      if (!reuse) data.composite_inertia[p] += data.composite_inertia[k];
      data.oB[p].template rightCols<3>() += data.oB[k].template rightCols<3>();
      if (with_contacts) data.oC[p] += data.oC[k];
    }
  }

  for (int j = 0; j < nv; ++j) coordinate_vectors(model, data, v, a, with_contacts, j);

  if (reuse) {
    assemble_inverse_dynamics_derivatives(model, data, with_contacts, false,
                                          DerivativeStore<true, S>{data.ddq_dq, data.ddq_dv});
    tangent_to_configuration_derivative_transposed(model, q, data.ddq_dq);
  } else {
    assemble_inverse_dynamics_derivatives(model, data, with_contacts, true,
                                          DerivativeStore<false, S>{data.dtau_dq, data.dtau_dv});
    // The base orientation columns: from base-frame rotation increments to MRP.
    tangent_to_configuration_derivative(model, q, data.dtau_dq);
  }
}

}  // namespace detail

/// Computes tau = ID(q, v, a, lambda) (data.tau), dtau/dq (data.dtau_dq, nv x nq), dtau/dv
/// (data.dtau_dv) and dtau/da = M(q) (data.mass_matrix). dtau/dlambda is -J_c^T
/// (contact_jacobian_transpose below).
template <typename S>
void inverse_dynamics_derivatives(const Model<S>& model, Data<S>& data, const ConstVectorRef<S>& q,
                                  const ConstVectorRef<S>& v, const ConstVectorRef<S>& a,
                                  ContactList contacts, const ConstVectorRef<S>& lambda) {
  detail::inverse_dynamics_derivatives(model, data, q, v, a, contacts, lambda,
                                       detail::DerivativeInputs::None);
}

/// J_c^T (nv x dim lambda), so that dtau/dlambda = -J_c^T: the point-contact rows of the
/// world-aligned frame Jacobians, the surface-contact rows of the local ones. Call
/// compute_joint_jacobians first.
template <typename S, typename Derived>
void contact_jacobian_transpose(const Model<S>& model, Data<S>& data, ContactList contacts,
                                const Eigen::MatrixBase<Derived>& out) {
  auto& JT = const_cast<Eigen::MatrixBase<Derived>&>(out);
  check_size(JT.cols(), contact_dimension(contacts), "contact Jacobian transpose columns");
  Matrix6X<S>& J = data.contact_jacobian;
  int offset = 0;
  for (const Contact& contact : contacts) {
    if (contact.type == ContactType::Point) {
      frame_jacobian(model, data, contact.frame, ReferenceFrame::LocalWorldAligned, J);
      JT.middleCols(offset, 3) = J.template topRows<3>().transpose();
    } else {
      frame_jacobian(model, data, contact.frame, ReferenceFrame::Local, J);
      JT.middleCols(offset, 6) = J.transpose();
    }
    offset += contact.dimension();
  }
}

extern template void inverse_dynamics_derivatives<double>(const Model<double>&, Data<double>&,
                                                          const ConstVectorRef<double>&,
                                                          const ConstVectorRef<double>&,
                                                          const ConstVectorRef<double>&,
                                                          ContactList,
                                                          const ConstVectorRef<double>&);

}  // namespace torq
