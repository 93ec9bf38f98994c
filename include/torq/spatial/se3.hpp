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

/// Rotation by `angle` about the unit vector `axis` (Rodrigues' formula).
template <typename S>
Matrix3<S> rotation_about_axis(const Vector3<S>& axis, const S& angle) {
  using std::cos;
  using std::sin;
  const S c = cos(angle), s = sin(angle);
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
