#pragma once
// Spatial motion (twist) and force (wrench) vectors, stored as a linear and an angular part.
// Both are expressed in some frame and refer to that frame's origin. Ordering when flattened
// to 6-vectors: [linear; angular] (as in Pinocchio).
#include "torq/spatial/types.hpp"

namespace torq {

template <typename S>
struct Force;

template <typename S>
struct Motion {
  Vector3<S> linear = Vector3<S>::Zero();
  Vector3<S> angular = Vector3<S>::Zero();

  Motion() = default;
  Motion(const Vector3<S>& lin, const Vector3<S>& ang) : linear(lin), angular(ang) {}
  static Motion Zero() { return Motion(); }

  Motion operator+(const Motion& o) const { return {linear + o.linear, angular + o.angular}; }
  Motion operator-(const Motion& o) const { return {linear - o.linear, angular - o.angular}; }
  Motion operator-() const { return {-linear, -angular}; }
  Motion operator*(const S& s) const { return {linear * s, angular * s}; }
  Motion& operator+=(const Motion& o) {
    linear += o.linear;
    angular += o.angular;
    return *this;
  }

  /// Motion cross product (this x m), the derivative of m in a frame moving with `this`.
  Motion cross(const Motion& m) const {
    return {angular.cross(m.linear) + linear.cross(m.angular), angular.cross(m.angular)};
  }
  /// Force cross product (this x* f).
  Force<S> cross(const Force<S>& f) const;

  /// The power of a force along this motion.
  S dot(const Force<S>& f) const;

  Vector6<S> vector() const {
    Vector6<S> v;
    v << linear, angular;
    return v;
  }
  static Motion FromVector(const Vector6<S>& v) {
    return {v.template head<3>(), v.template tail<3>()};
  }
};

template <typename S>
struct Force {
  Vector3<S> linear = Vector3<S>::Zero();   // force
  Vector3<S> angular = Vector3<S>::Zero();  // torque about the frame origin

  Force() = default;
  Force(const Vector3<S>& lin, const Vector3<S>& ang) : linear(lin), angular(ang) {}
  static Force Zero() { return Force(); }

  Force operator+(const Force& o) const { return {linear + o.linear, angular + o.angular}; }
  Force operator-(const Force& o) const { return {linear - o.linear, angular - o.angular}; }
  Force operator-() const { return {-linear, -angular}; }
  Force operator*(const S& s) const { return {linear * s, angular * s}; }
  Force& operator+=(const Force& o) {
    linear += o.linear;
    angular += o.angular;
    return *this;
  }
  Force& operator-=(const Force& o) {
    linear -= o.linear;
    angular -= o.angular;
    return *this;
  }

  Vector6<S> vector() const {
    Vector6<S> v;
    v << linear, angular;
    return v;
  }
  static Force FromVector(const Vector6<S>& v) {
    return {v.template head<3>(), v.template tail<3>()};
  }
};

template <typename S>
Force<S> Motion<S>::cross(const Force<S>& f) const {
  return {angular.cross(f.linear), angular.cross(f.angular) + linear.cross(f.linear)};
}

template <typename S>
S Motion<S>::dot(const Force<S>& f) const {
  return linear.dot(f.linear) + angular.dot(f.angular);
}

}  // namespace torq
