#pragma once
// Rigid-body spatial inertia, stored compactly: mass, centre of mass (in the body frame) and
// rotational inertia about the centre of mass (in body axes).
#include "torq/spatial/se3.hpp"

namespace torq {

template <typename S>
struct Inertia {
  S mass = S(0);
  Vector3<S> com = Vector3<S>::Zero();
  Matrix3<S> inertia_about_com = Matrix3<S>::Zero();

  Inertia() = default;
  Inertia(const S& m, const Vector3<S>& c, const Matrix3<S>& Ic)
      : mass(m), com(c), inertia_about_com(Ic) {}
  static Inertia Zero() { return Inertia(); }

  /// Momentum of the body moving with spatial velocity v (both in the body frame).
  Force<S> operator*(const Motion<S>& v) const {
    Vector3<S> lin = mass * (v.linear - com.cross(v.angular));
    return {lin, inertia_about_com * v.angular + com.cross(lin)};
  }

  /// The inertia of two bodies rigidly joined (both expressed in the same frame).
  Inertia operator+(const Inertia& o) const {
    const S m = mass + o.mass;
    if (m == S(0)) return Inertia();
    const Vector3<S> c = (mass * com + o.mass * o.com) / m;
    const Vector3<S> d1 = com - c, d2 = o.com - c;
    // Parallel-axis theorem: I_c = I_com - m [d]x^2.
    Matrix3<S> Ic = inertia_about_com + o.inertia_about_com - mass * skew(d1) * skew(d1) -
                    o.mass * skew(d2) * skew(d2);
    return {m, c, Ic};
  }
  Inertia& operator+=(const Inertia& o) { return *this = *this + o; }

  /// This inertia (expressed in frame b) expressed in frame a, given aMb.
  Inertia transformed_by(const SE3<S>& aMb) const {
    return {mass, aMb.act(com), aMb.rotation * inertia_about_com * aMb.rotation.transpose()};
  }

  /// The 6x6 matrix acting on [linear; angular] motion vectors.
  Matrix6<S> matrix() const {
    Matrix6<S> M;
    const Matrix3<S> C = skew(com);
    M.template topLeftCorner<3, 3>() = mass * Matrix3<S>::Identity();
    M.template topRightCorner<3, 3>() = -mass * C;
    M.template bottomLeftCorner<3, 3>() = mass * C;
    M.template bottomRightCorner<3, 3>() = inertia_about_com - mass * C * C;
    return M;
  }

  /// Kinetic energy of the body moving with spatial velocity v.
  S kinetic_energy(const Motion<S>& v) const { return S(0.5) * v.dot((*this) * v); }

  template <typename T>
  Inertia<T> cast() const {
    return {T(mass), com.template cast<T>(), inertia_about_com.template cast<T>()};
  }
};

/// A 6x6 inertia-like matrix (acting on motions, giving forces) expressed in frame b,
/// re-expressed in frame a given aMb: I_a = X* I_b X^-1 with X* the force transform.
template <typename S>
Matrix6<S> transform_inertia_matrix(const SE3<S>& aMb, const Matrix6<S>& Ib) {
  const Matrix3<S>& R = aMb.rotation;
  // Rotate the four blocks, then apply the shear of the translation p:
  // X* = [I 0; P I] diag(R, R) with P = [p]x.
  const Matrix3<S> A = R * Ib.template topLeftCorner<3, 3>() * R.transpose();
  const Matrix3<S> B = R * Ib.template topRightCorner<3, 3>() * R.transpose();
  const Matrix3<S> C = R * Ib.template bottomRightCorner<3, 3>() * R.transpose();
  const Matrix3<S> P = skew(aMb.translation);
  const Matrix3<S> PA = P * A;
  const Matrix3<S> PB = P * B;
  Matrix6<S> Ia;
  Ia.template topLeftCorner<3, 3>() = A;
  Ia.template topRightCorner<3, 3>() = B - A * P;  // A P^T + B with P^T = -P
  Ia.template bottomLeftCorner<3, 3>() = PA + B.transpose();
  Ia.template bottomRightCorner<3, 3>() = C - PA * P + PB + PB.transpose();
  return Ia;
}

}  // namespace torq
