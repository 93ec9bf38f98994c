#pragma once
// Joint motion helpers shared by the recursive algorithms. For a one-DoF joint the motion
// subspace S is a constant 6-vector in the child frame. For the floating base,
// S(q) = blockdiag(R^T, I): v = [v_B (world), w_B (base)] gives the body twist
// [R^T v_B; w_B] in the base frame.
#include "torq/algorithms/kinematics.hpp"

namespace torq::detail {

/// One past the last coordinate of the subtree of coordinate i (coordinates are numbered
/// depth first, so a subtree is a contiguous range).
template <typename S>
int dof_subtree_end(const Model<S>& model, const Data<S>& data, int i) {
  const int last_body = data.subtree_end[data.dof_body[i]];
  return model.idx_v[last_body] + joint_nv(model.joint_types[last_body]);
}

/// Body twist of the floating base from its six velocity coordinates.
template <typename S, typename Derived>
Motion<S> floating_base_twist(const Matrix3<S>& R, const Eigen::MatrixBase<Derived>& v6) {
  return {R.transpose() * v6.template head<3>(), v6.template tail<3>()};
}

/// S^T f for the floating base: [R f_linear; f_angular].
template <typename S>
Vector6<S> floating_base_project(const Matrix3<S>& R, const Force<S>& f) {
  Vector6<S> out;
  out << R * f.linear, f.angular;
  return out;
}

/// S^T f for a one-DoF joint.
template <typename S>
S one_dof_project(JointType type, const Vector3<S>& axis, const Force<S>& f) {
  return type == JointType::Revolute ? axis.dot(f.angular) : axis.dot(f.linear);
}

/// The 6x6 motion subspace blockdiag(R^T, I) of the floating base.
template <typename S>
Matrix6<S> floating_base_subspace(const Matrix3<S>& R) {
  Matrix6<S> Sm = Matrix6<S>::Zero();
  Sm.template topLeftCorner<3, 3>() = R.transpose();
  Sm.template bottomRightCorner<3, 3>().setIdentity();
  return Sm;
}

/// Forward sweep of velocities: data.liMi, data.oMi, data.v and data.c (velocity-product
/// accelerations) for configuration q and velocity v.

template <typename S>
void propagate_kinematics(const Model<S>& model, Data<S>& data, const ConstVectorRef<S>& q,
                          const ConstVectorRef<S>& v) {
  check_size(q.size(), model.nq, "q");
  check_size(v.size(), model.nv, "v");
  compute_joint_sin_cos(model, data, q);
  for (int i = 1; i < model.num_bodies(); ++i) {
    const int p = model.parents[i];
    place_body(model, data, q, i);
    const int iv = model.idx_v[i];
    Motion<S> joint_twist;
    if (model.joint_types[i] == JointType::FloatingBaseMRP) {
      joint_twist = floating_base_twist(data.oMi[i].rotation, v.template segment<6>(iv));
      // d/dt (R^T v_B) = R^T vdot_B - w x (R^T v_B): the part not proportional to vdot.
      data.c[i] = Motion<S>(-joint_twist.angular.cross(joint_twist.linear), Vector3<S>::Zero());
    } else {
      joint_twist = one_dof_motion_subspace(model.joint_types[i], model.joint_axes[i]) * v[iv];
    }
    if (p > 0) {
      data.v[i] = data.liMi[i].act_inverse(data.v[p]) + joint_twist;
      if (model.joint_types[i] != JointType::FloatingBaseMRP)
        data.c[i] = data.v[i].cross(joint_twist);
    } else {
      data.v[i] = joint_twist;
      if (model.joint_types[i] != JointType::FloatingBaseMRP) data.c[i] = Motion<S>::Zero();
    }
  }
}

}  // namespace torq::detail
