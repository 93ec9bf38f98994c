#pragma once
// Work space and results of the algorithms for one model. Sized once from the model; the
// algorithms write into it and allocate nothing.
#include <algorithm>
#include <vector>

#include "torq/common/sin_cos.hpp"
#include "torq/model/model.hpp"
#include "torq/spatial/inertial_parameters.hpp"

namespace torq {

template <typename S>
struct Data {
  explicit Data(const Model<S>& model);

  // Kinematics (per body; index 0 = world).
  // cos and sin of each revolute joint's angle at the current q (compute_joint_sin_cos),
  // which place_body reads.
  std::vector<S> joint_cos, joint_sin;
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

  // Mass matrix (composite-rigid-body algorithm) work space: world-frame inertias, then
  // their sums over each subtree; the inverse-dynamics derivatives use (or write) them too.
  std::vector<InertialParameters<S>> composite_inertia;

  // Joint Jacobian columns: the motion of each joint's child body for unit velocity,
  // as a spatial velocity in world coordinates at the world origin.
  Matrix6X<S> joint_jacobian_world;

  // Results.
  VectorX<S> tau;                // inverse dynamics (generalized forces, nv)
  VectorX<S> ddq;                // forward dynamics (vdot, nv)
  MatrixX<S> mass_matrix;        // nv x nv; both triangles but where a routine says upper
  VectorX<S> nonlinear_effects;  // h(q, v)
  VectorX<S> gravity_torque;     // g(q)
  Vector3<S> center_of_mass = Vector3<S>::Zero();
  S kinetic_energy = S(0);
  S potential_energy = S(0);

  /// nv zeros, so that h(q, v) and g(q) call inverse dynamics without allocating.
  VectorX<S> zeros;

  // Tree structure, derived once from the model. Bodies are numbered depth first, so the
  // subtree of body i is the range [i, subtree_end[i]].
  std::vector<int> subtree_end;
  std::vector<int> dof_body;    // the body each velocity coordinate moves
  std::vector<int> dof_parent;  // the coordinate that supports it directly, or -1
  // The bodies of the revolute joints, and their angles' work space for sin_cos (zero
  // padded to whole blocks of its vector width).
  std::vector<int> revolute_bodies;
  std::vector<S> revolute_angles, revolute_sines, revolute_cosines;

  // Inverse-dynamics derivatives (inverse_dynamics_derivatives.hpp): world-frame work space
  // and results with respect to (q, v), q with MRP for a floating base.
  std::vector<Motion<S>> ov, oa;   // body velocities and accelerations, world
  std::vector<Force<S>> of;        // body forces, then subtree sums, world
  std::vector<Matrix6<S>> oB, oC;  // velocity-coupling, contact terms; then subtree sums
  Matrix6X<S> column_work[8];      // per-dof work vectors
  Matrix6X<S> contact_jacobian;    // one contact frame's Jacobian (contact_jacobian_transpose)
  MatrixX<S> dtau_dq, dtau_dv;

  // Gradient of mu^T ID (inverse_dynamics_gradient.hpp): per body the world twist
  // Psi_k = J_k mu and the subtree sums of I_k Psi_k, B_k^T Psi_k and C_k^T Psi_k.
  std::vector<Motion<S>> weight_twist;
  std::vector<Force<S>> weighted_inertia, weighted_coupling, weighted_contact;

  // Forward-dynamics derivatives (forward_dynamics_derivatives.hpp).
  MatrixX<S> mass_matrix_ltl;           // M = L^T L, tree-sparse (mass_matrix_factorization.hpp)
  MatrixX<S> ddq_dq, ddq_dv, ddq_dtau;  // ddq_dtau = M^-1
};

template <typename S>
Data<S>::Data(const Model<S>& model)
    : joint_cos(model.num_bodies(), S(1)),
      joint_sin(model.num_bodies(), S(0)),
      liMi(model.num_bodies()),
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
      zeros(VectorX<S>::Zero(model.nv)),
      subtree_end(model.num_bodies()),
      dof_body(model.nv),
      dof_parent(model.nv, -1),
      ov(model.num_bodies()),
      oa(model.num_bodies()),
      of(model.num_bodies()),
      oB(model.num_bodies(), Matrix6<S>::Zero()),
      oC(model.num_bodies(), Matrix6<S>::Zero()),
      dtau_dq(MatrixX<S>::Zero(model.nv, model.nv)),
      dtau_dv(MatrixX<S>::Zero(model.nv, model.nv)),
      weight_twist(model.num_bodies()),
      weighted_inertia(model.num_bodies()),
      weighted_coupling(model.num_bodies()),
      weighted_contact(model.num_bodies()),
      mass_matrix_ltl(MatrixX<S>::Zero(model.nv, model.nv)),
      ddq_dq(MatrixX<S>::Zero(model.nv, model.nv)),
      ddq_dv(MatrixX<S>::Zero(model.nv, model.nv)),
      ddq_dtau(MatrixX<S>::Zero(model.nv, model.nv)) {
  for (int i = model.num_bodies() - 1; i >= 0; --i) {
    subtree_end[i] = std::max(subtree_end[i], i);
    if (i > 0)
      subtree_end[model.parents[i]] = std::max(subtree_end[model.parents[i]], subtree_end[i]);
  }
  for (int i = 1; i < model.num_bodies(); ++i) {
    const int first = model.idx_v[i], p = model.parents[i];
    for (int k = 0; k < joint_nv(model.joint_types[i]); ++k) {
      dof_body[first + k] = i;
      // Within a joint each coordinate supports the next; the first hangs off the last
      // coordinate of the parent joint.
      dof_parent[first + k] =
          k > 0 ? first + k - 1
                : (p > 0 ? model.idx_v[p] + joint_nv(model.joint_types[p]) - 1 : -1);
    }
  }
  for (auto& work : column_work) work = Matrix6X<S>::Zero(6, model.nv);
  contact_jacobian = Matrix6X<S>::Zero(6, model.nv);
  for (int i = 1; i < model.num_bodies(); ++i)
    if (model.joint_types[i] == JointType::Revolute) revolute_bodies.push_back(i);
  const std::size_t padded =
      (revolute_bodies.size() + kSinCosBlock - 1) / kSinCosBlock * kSinCosBlock;
  revolute_angles.assign(padded, S(0));
  revolute_sines.assign(padded, S(0));
  revolute_cosines.assign(padded, S(0));
}

extern template struct Data<double>;

}  // namespace torq
