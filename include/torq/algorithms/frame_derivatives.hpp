#pragma once
// Derivatives of frame placements with respect to q (MRP for a floating base), for
// end-effector targets and contact placements:
// - position p(q) of the frame origin in the world: dp/dq = J_lin G(q)^-1;
// - orientation error e(q) = log(R_ref^T R(q)) (rotation vector, frame axes), zero when the
//   frame has the reference orientation: de/dq = Jlog(e) J_ang,local G(q)^-1, with Jlog
//   the inverse of the right Jacobian of SO(3);
// - a weighted point P(q) = w p_b(q) + R_b(q) c of a body b (c in body axes): w = 1 is the
//   world position of the body point c, and a weighted sum of body points is one such
//   point (sum_i mu_i (p_b + R_b c_i) = m p_b + R_b sum_i mu_i c_i, m = sum_i mu_i), which
//   lets the clearance constraint take the Hessian of its rows' weighted sum in one pass.
#include <Eigen/LU>

#include "torq/algorithms/jacobian.hpp"

namespace torq {

/// Right-multiplies the floating-base orientation columns of a derivative with respect to
/// tangent increments (base-frame rotation) by E(psi)^-1, turning it into a derivative with
/// respect to the MRP coordinates (chain rule through psi_dot = E(psi) w).
template <typename S, typename Derived>
void tangent_to_configuration_derivative(const Model<S>& model, const ConstVectorRef<S>& q,
                                         const Eigen::MatrixBase<Derived>& derivative_out) {
  if (!model.floating_base) return;
  auto& D = const_cast<Eigen::MatrixBase<Derived>&>(derivative_out);
  const int iv = model.idx_v[1];
  const Matrix3<S> E_inv = mrp_rate_matrix<S>(q.template segment<3>(model.idx_q[1] + 3)).inverse();
  for (int r = 0; r < D.rows(); ++r) {  // a row at a time: no heap temporary
    const Eigen::Matrix<S, 1, 3> row = D.template block<1, 3>(r, iv + 3);
    D.template block<1, 3>(r, iv + 3) = row * E_inv;
  }
}

/// tangent_to_configuration_derivative for a derivative stored transposed (its rows are
/// the coordinates): the base orientation rows are left-multiplied by E(psi)^-T.
template <typename S>
void tangent_to_configuration_derivative_transposed(const Model<S>& model,
                                                    const ConstVectorRef<S>& q,
                                                    MatrixX<S>& derivative_transposed) {
  if (!model.floating_base) return;
  const int iv = model.idx_v[1];
  const Matrix3<S> E_inv_T =
      mrp_rate_matrix<S>(q.template segment<3>(model.idx_q[1] + 3)).inverse().transpose();
  for (Eigen::Index c = 0; c < derivative_transposed.cols(); ++c) {  // no heap temporary
    const Vector3<S> column = derivative_transposed.template block<3, 1>(iv + 3, c);
    derivative_transposed.template block<3, 1>(iv + 3, c) = E_inv_T * column;
  }
}

/// log of a rotation matrix, numerically safe near the identity (angle < pi).
template <typename S>
Vector3<S> rotation_log_vector(const Matrix3<S>& R) {
  using std::acos;
  using std::sin;
  const Vector3<S> axis_sin(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0),
                            R(1, 0) - R(0, 1));  // 2 sin(theta) e
  const S cos_theta = (R.trace() - S(1)) / S(2);
  if (cos_theta > S(1) - S(1e-10))
    return axis_sin / S(2) * (S(1) + (S(1) - cos_theta) / S(3));  // theta -> 0
  const S theta = acos(cos_theta < S(-1) ? S(-1) : cos_theta);
  return axis_sin * (theta / (S(2) * sin(theta)));
}

/// Inverse of the right Jacobian of SO(3) at the rotation vector e: log(Exp(e) Exp(d)) =
/// e + Jlog(e) d + O(|d|^2).
template <typename S>
Matrix3<S> rotation_log_jacobian(const Vector3<S>& e) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const S theta2 = e.squaredNorm();
  const Matrix3<S> K = skew(e);
  S coefficient;
  if (theta2 < S(1e-8)) {
    coefficient = S(1) / S(12) + theta2 / S(720);  // series of the term below
  } else {
    const S theta = sqrt(theta2);
    coefficient = S(1) / theta2 - (S(1) + cos(theta)) / (S(2) * theta * sin(theta));
  }
  return Matrix3<S>::Identity() + S(0.5) * K + coefficient * K * K;
}

/// World position of a frame and its derivative with respect to q (3 x nq). Call
/// compute_joint_jacobians(model, data, q) first; J6 is 6 x nv work space.
template <typename S, typename DerivedJ, typename DerivedOut>
Vector3<S> frame_position_derivative(const Model<S>& model, const Data<S>& data,
                                     const ConstVectorRef<S>& q, int frame,
                                     const Eigen::MatrixBase<DerivedJ>& J6_work,
                                     const Eigen::MatrixBase<DerivedOut>& dp_dq_out) {
  auto& J6 = const_cast<Eigen::MatrixBase<DerivedJ>&>(J6_work);
  auto& dp_dq = const_cast<Eigen::MatrixBase<DerivedOut>&>(dp_dq_out);
  frame_jacobian(model, data, frame, ReferenceFrame::LocalWorldAligned, J6);
  dp_dq = J6.template topRows<3>();
  tangent_to_configuration_derivative(model, q, dp_dq);
  return frame_placement(model, data, frame).translation;
}

/// P = weight * p_b + R_b offset for body `body` (see above) and its derivative with
/// respect to q (3 x nq): a world twist (v_O, w) of a supporting joint moves it by
/// weight * v_O + w x P. Reads data.oMi and data.joint_jacobian_world of the bodies that
/// support `body` (compute_supporting_joint_jacobians(model, data, q, body) first).
template <typename S, typename DerivedOut>
Vector3<S> body_point_derivative(const Model<S>& model, const Data<S>& data,
                                 const ConstVectorRef<S>& q, int body, const S& weight,
                                 const Vector3<S>& offset,
                                 const Eigen::MatrixBase<DerivedOut>& dP_dq_out) {
  auto& dP_dq = const_cast<Eigen::MatrixBase<DerivedOut>&>(dP_dq_out);
  check_size(dP_dq.cols(), model.nq, "body point derivative columns");
  dP_dq.setZero();
  if (body == 0) return offset;  // a point of the world: fixed
  const SE3<S>& oMb = data.oMi[body];
  const Vector3<S> P = weight * oMb.translation + oMb.rotation * offset;
  for (int i = body; i > 0; i = model.parents[i]) {
    const int iv = model.idx_v[i];
    for (int k = 0; k < joint_nv(model.joint_types[i]); ++k) {
      const auto col = data.joint_jacobian_world.col(iv + k);
      const Vector3<S> motion = weight * col.template head<3>() + col.template tail<3>().cross(P);
      dP_dq.col(iv + k) = motion;
    }
  }
  tangent_to_configuration_derivative(model, q, dP_dq);
  return P;
}

/// Orientation error e = log(R_ref^T R(q)) of a frame and its derivative with respect to q
/// (3 x nq). Call compute_joint_jacobians(model, data, q) first; J6 is 6 x nv work space.
template <typename S, typename DerivedJ, typename DerivedOut>
Vector3<S> frame_orientation_error_derivative(const Model<S>& model, const Data<S>& data,
                                              const ConstVectorRef<S>& q, int frame,
                                              const Matrix3<S>& reference_rotation,
                                              const Eigen::MatrixBase<DerivedJ>& J6_work,
                                              const Eigen::MatrixBase<DerivedOut>& de_dq_out) {
  auto& J6 = const_cast<Eigen::MatrixBase<DerivedJ>&>(J6_work);
  auto& de_dq = const_cast<Eigen::MatrixBase<DerivedOut>&>(de_dq_out);
  frame_jacobian(model, data, frame, ReferenceFrame::Local, J6);
  const Vector3<S> e = rotation_log_vector<S>(reference_rotation.transpose() *
                                              frame_placement(model, data, frame).rotation);
  const Matrix3<S> log_jacobian = rotation_log_jacobian(e);
  de_dq.noalias() = log_jacobian * J6.template bottomRows<3>();
  tangent_to_configuration_derivative(model, q, de_dq);
  return e;
}

}  // namespace torq
