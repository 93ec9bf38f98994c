#pragma once
// Derivatives of frame placements with respect to q (MRP for a floating base), for
// end-effector targets and contact placements:
// - position p(q) of the frame origin in the world: dp/dq = J_lin G(q)^-1;
// - orientation error e(q) = log(R_ref^T R(q)) (rotation vector, frame axes), zero when the
//   frame has the reference orientation: de/dq = Jlog(e) J_ang,local G(q)^-1, with Jlog
//   the inverse of the right Jacobian of SO(3).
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
