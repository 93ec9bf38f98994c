#pragma once
// A rigid-body inertia by the ten coefficients it is linear in (Featherstone, "Rigid Body
// Dynamics Algorithms", 2008, sec. 2.13): mass m, first moment h = m c and the rotational
// inertia I_o about the frame's origin. Bodies expressed in one frame add coefficient by
// coefficient, with no parallel-axis shift per sum, which is what summing a subtree in
// world coordinates needs.
#include "torq/spatial/inertia.hpp"

namespace torq {

template <typename S>
struct InertialParameters {
  S mass = S(0);
  Vector3<S> first_moment = Vector3<S>::Zero();
  Matrix3<S> rotational = Matrix3<S>::Zero();  // about the frame's origin, symmetric

  /// Sets these to the inertia I (expressed in frame b) expressed in frame a, given aMb.
  /// In place: a returned copy of these 13 numbers would go through memory, the reload
  /// waiting for the stores of the fields.
  void set_expressed_in(const SE3<S>& aMb, const Inertia<S>& I) {
    const Vector3<S> c = aMb.act(I.com);
    mass = I.mass;
    first_moment = I.mass * c;
    // Parallel-axis theorem: I_o = R I_com R^T + m (|c|^2 1 - c c^T).
    const Matrix3<S> RI = aMb.rotation * I.inertia_about_com;
    rotational.noalias() = RI * aMb.rotation.transpose();
    rotational.noalias() -= first_moment * c.transpose();
    rotational.diagonal().array() += first_moment.dot(c);
  }

  InertialParameters& operator+=(const InertialParameters& o) {
    mass += o.mass;
    first_moment += o.first_moment;
    rotational += o.rotational;
    return *this;
  }

  /// Momentum of motion v: the 6x6 inertia [m 1, -[h]x; [h]x, I_o] applied to v.
  Force<S> operator*(const Motion<S>& v) const {
    return {mass * v.linear - first_moment.cross(v.angular),
            first_moment.cross(v.linear) + rotational * v.angular};
  }
};

}  // namespace torq
