#pragma once
// Rigid transforms. An SE3 `aMb` maps coordinates in frame b to frame a:
// x_a = rotation * x_b + translation (rotation = orientation of b in a, translation = origin
// of b in a).
#include <cmath>

#include "torq/spatial/motion.hpp"

namespace torq {

template <typename S>
struct SE3 {
  Matrix3<S> rotation = Matrix3<S>::Identity();
  Vector3<S> translation = Vector3<S>::Zero();

  SE3() = default;
  SE3(const Matrix3<S>& R, const Vector3<S>& p) : rotation(R), translation(p) {}
  static SE3 Identity() { return SE3(); }

  SE3 operator*(const SE3& b) const {
    return {rotation * b.rotation, rotation * b.translation + translation};
  }
  SE3 inverse() const {
    Matrix3<S> Rt = rotation.transpose();
    return {Rt, -(Rt * translation)};
  }
  /// this^-1 * b, without forming the inverse.
  SE3 inverse_times(const SE3& b) const {
    Matrix3<S> Rt = rotation.transpose();
    return {Rt * b.rotation, Rt * (b.translation - translation)};
  }

  Vector3<S> act(const Vector3<S>& point) const { return rotation * point + translation; }
  Vector3<S> act_inverse(const Vector3<S>& point) const {
    return rotation.transpose() * (point - translation);
  }

  /// Motion expressed in b -> the same motion expressed in a.
  Motion<S> act(const Motion<S>& m) const {
    Vector3<S> w = rotation * m.angular;
    return {rotation * m.linear + translation.cross(w), w};
  }
  /// Motion expressed in a -> the same motion expressed in b.
  Motion<S> act_inverse(const Motion<S>& m) const {
    return {rotation.transpose() * (m.linear - translation.cross(m.angular)),
            rotation.transpose() * m.angular};
  }
  /// Force expressed in b -> the same force expressed in a.
  Force<S> act(const Force<S>& f) const {
    Vector3<S> lin = rotation * f.linear;
    return {lin, rotation * f.angular + translation.cross(lin)};
  }
  /// Force expressed in a -> the same force expressed in b.
  Force<S> act_inverse(const Force<S>& f) const {
    return {rotation.transpose() * f.linear,
            rotation.transpose() * (f.angular - translation.cross(f.linear))};
  }

  template <typename T>
  SE3<T> cast() const {
    return {rotation.template cast<T>(), translation.template cast<T>()};
  }
};

/// Rotation about the unit vector `axis` by the angle of cosine c and sine s (Rodrigues'
/// formula).
template <typename S>
Matrix3<S> rotation_about_axis(const Vector3<S>& axis, const S& c, const S& s) {
  Matrix3<S> R = (S(1) - c) * axis * axis.transpose();
  R.diagonal().array() += c;
  R(0, 1) -= s * axis.z();
  R(1, 0) += s * axis.z();
  R(0, 2) += s * axis.y();
  R(2, 0) -= s * axis.y();
  R(1, 2) -= s * axis.x();
  R(2, 1) += s * axis.x();
  return R;
}

/// Rotation by `angle` about the unit vector `axis`.
template <typename S>
Matrix3<S> rotation_about_axis(const Vector3<S>& axis, const S& angle) {
  using std::cos;
  using std::sin;
  return rotation_about_axis(axis, S(cos(angle)), S(sin(angle)));
}

/// k if `axis` is +e_k or -e_k, -1 for any other axis.
template <typename S>
int coordinate_axis(const Vector3<S>& axis) {
  const bool zero_x = axis.x() == S(0), zero_y = axis.y() == S(0), zero_z = axis.z() == S(0);
  if (zero_x && zero_y) return 2;
  if (zero_y && zero_z) return 0;
  if (zero_z && zero_x) return 1;
  return -1;
}

/// out = P * rotation_about_axis(axis, c, s), for out another matrix than P. Most URDF
/// joints turn about a coordinate axis e_k of their frame, and a rotation about one only
/// turns P's two other columns into each other: 12 multiplications, where forming the
/// rotation and the general product take 40.
template <typename S>
void multiply_by_rotation_about_axis(const Matrix3<S>& P, const Vector3<S>& axis, const S& c,
                                     const S& sin_angle, Matrix3<S>& out) {
  const int k = coordinate_axis(axis);
  if (k < 0) {
    out.noalias() = P * rotation_about_axis(axis, c, sin_angle);
    return;
  }
  // About -e_k the same rotation turns the other way.
  const S s = axis[k] * sin_angle;
  const int i = (k + 1) % 3, j = (k + 2) % 3;
  out.col(i).noalias() = c * P.col(i) + s * P.col(j);
  out.col(j).noalias() = c * P.col(j) - s * P.col(i);
  out.col(k) = P.col(k);
}

/// out = P * rotation_about_axis(axis, angle), for out another matrix than P.
template <typename S>
void multiply_by_rotation_about_axis(const Matrix3<S>& P, const Vector3<S>& axis, const S& angle,
                                     Matrix3<S>& out) {
  using std::cos;
  using std::sin;
  multiply_by_rotation_about_axis(P, axis, S(cos(angle)), S(sin(angle)), out);
}

/// R * axis, a selected column of R when the axis is a coordinate axis.
template <typename S>
Vector3<S> rotate_axis(const Matrix3<S>& R, const Vector3<S>& axis) {
  const int k = coordinate_axis(axis);
  if (k < 0) return R * axis;
  return axis[k] * R.col(k);
}

/// URDF roll-pitch-yaw: R = Rz(yaw) * Ry(pitch) * Rx(roll).
inline Matrix3<double> rotation_from_rpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

/// The rotation vector (axis * angle, angle in [0, pi]) of a rotation matrix.
template <typename S>
Vector3<S> rotation_log(const Matrix3<S>& R) {
  Eigen::AngleAxis<S> aa(R);
  return aa.axis() * aa.angle();
}

}  // namespace torq
