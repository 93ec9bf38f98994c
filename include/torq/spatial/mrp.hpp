#pragma once
// Modified Rodrigues parameters (MRP), the floating-base orientation coordinates of
// FORMULATION.md: psi = e tan(theta / 4) for a rotation by theta about the unit axis e.
#include <cmath>

#include "torq/spatial/types.hpp"

namespace torq {

/// R(psi) = I + (8 [psi]x^2 + 4 (1 - |psi|^2) [psi]x) / (1 + |psi|^2)^2 (base to world).
template <typename S>
Matrix3<S> rotation_from_mrp(const Vector3<S>& psi) {
  const S n2 = psi.squaredNorm();
  const S d = S(1) + n2;
  const Matrix3<S> P = skew(psi);
  Matrix3<S> R = (S(8) * (P * P) + S(4) * (S(1) - n2) * P) / (d * d);
  R.diagonal().array() += S(1);
  return R;
}

/// E(psi) = 1/4 ((1 - |psi|^2) I + 2 [psi]x + 2 psi psi^T): psi_dot = E(psi) w, with w the
/// angular velocity in the rotated (base) frame.
template <typename S>
Matrix3<S> mrp_rate_matrix(const Vector3<S>& psi) {
  Matrix3<S> E = S(2) * skew(psi) + S(2) * psi * psi.transpose();
  E.diagonal().array() += S(1) - psi.squaredNorm();
  return E * S(0.25);
}

/// d(E(psi) w)/dpsi = 1/2 (-w psi^T - [w]x + (psi . w) I + psi w^T), for a fixed w.
template <typename S>
Matrix3<S> mrp_rate_derivative(const Vector3<S>& psi, const Vector3<S>& w) {
  Matrix3<S> D = -w * psi.transpose() - skew(w) + psi * w.transpose();
  D.diagonal().array() += psi.dot(w);
  return D * S(0.5);
}

/// The MRP of a rotation matrix, the one with |psi| <= 1 (rotation angle <= pi).
inline Vector3<double> mrp_from_rotation(const Matrix3<double>& R) {
  Eigen::Quaterniond quat(R);
  if (quat.w() < 0) quat.coeffs() = -quat.coeffs();
  // psi = q_vec / (1 + q_w) = e sin(theta/2) / (1 + cos(theta/2)) = e tan(theta/4).
  return quat.vec() / (1.0 + quat.w());
}

/// The unit quaternion (w, x, y, z) of an MRP, for exchange with other libraries.
inline Eigen::Quaterniond quaternion_from_mrp(const Vector3<double>& psi) {
  const double n2 = psi.squaredNorm();
  const double w = (1.0 - n2) / (1.0 + n2);
  const Eigen::Vector3d xyz = 2.0 * psi / (1.0 + n2);
  return Eigen::Quaterniond(w, xyz.x(), xyz.y(), xyz.z());
}

}  // namespace torq
