#pragma once
// Work space and results of the algorithms for one model. Sized once from the model; the
// algorithms write into it and allocate nothing.
#include <vector>

#include "torq/model/model.hpp"

namespace torq {

template <typename S>
struct Data {
  explicit Data(const Model<S>& model);

  // Kinematics (per body; index 0 = world).
  std::vector<SE3<S>> liMi;  // parentMbody at the current q
  std::vector<SE3<S>> oMi;   // worldMbody
  std::vector<SE3<S>> oMf;   // worldMframe, per frame

  // Velocities and accelerations of the bodies, each in its own frame.
  std::vector<Motion<S>> v;
  std::vector<Motion<S>> a;
  std::vector<Motion<S>> c;  // velocity-product acceleration of the joint: v x (S qdot)

  // Forces: net body force (inverse dynamics), external forces applied to each body
  // (contacts), both in the body frame.
  std::vector<Force<S>> f;
  std::vector<Force<S>> f_ext;

  // Forward dynamics (articulated-body algorithm) work space.
  std::vector<Matrix6<S>> articulated_inertia;
  std::vector<Force<S>> articulated_bias;
  std::vector<Vector6<S>> U;
  std::vector<S> D_inv;
  std::vector<S> u;

  // Mass matrix (composite-rigid-body algorithm) work space.
  std::vector<Inertia<S>> composite_inertia;

  // Joint Jacobian columns: the motion of each joint's child body for unit velocity,
  // as a spatial velocity in world coordinates at the world origin.
  Matrix6X<S> joint_jacobian_world;

  // Results.
  VectorX<S> tau;                // inverse dynamics (generalized forces, nv)
  VectorX<S> ddq;                // forward dynamics (vdot, nv)
  MatrixX<S> mass_matrix;        // nv x nv, both triangles filled
  VectorX<S> nonlinear_effects;  // h(q, v)
  VectorX<S> gravity_torque;     // g(q)
  Vector3<S> center_of_mass = Vector3<S>::Zero();
  S kinetic_energy = S(0);
  S potential_energy = S(0);

  /// nv zeros, so that h(q, v) and g(q) call inverse dynamics without allocating.
  VectorX<S> zeros;
};

template <typename S>
Data<S>::Data(const Model<S>& model)
    : liMi(model.num_bodies()),
      oMi(model.num_bodies()),
      oMf(model.frames.size()),
      v(model.num_bodies()),
      a(model.num_bodies()),
      c(model.num_bodies()),
      f(model.num_bodies()),
      f_ext(model.num_bodies()),
      articulated_inertia(model.num_bodies(), Matrix6<S>::Zero()),
      articulated_bias(model.num_bodies()),
      U(model.num_bodies(), Vector6<S>::Zero()),
      D_inv(model.num_bodies(), S(0)),
      u(model.num_bodies(), S(0)),
      composite_inertia(model.num_bodies()),
      joint_jacobian_world(Matrix6X<S>::Zero(6, model.nv)),
      tau(VectorX<S>::Zero(model.nv)),
      ddq(VectorX<S>::Zero(model.nv)),
      mass_matrix(MatrixX<S>::Zero(model.nv, model.nv)),
      nonlinear_effects(VectorX<S>::Zero(model.nv)),
      gravity_torque(VectorX<S>::Zero(model.nv)),
      zeros(VectorX<S>::Zero(model.nv)) {}

extern template struct Data<double>;

}  // namespace torq
