#pragma once
// Joint kinds and their kinematics. Every body of the tree is moved by one joint; the body
// frame coincides with the joint frame (as in URDF, where a child link's frame is its joint's
// frame).
#include <string_view>

#include "torq/spatial/mrp.hpp"
#include "torq/spatial/se3.hpp"

namespace torq {

enum class JointType {
  Revolute,   // one angle about `axis`; URDF revolute and continuous
  Prismatic,  // one displacement along `axis`
  // The floating base of FORMULATION.md: q = [r, psi (MRP)], v = [v_B (world), w_B (base)].
  FloatingBaseMRP,
};

constexpr int joint_nq(JointType type) { return type == JointType::FloatingBaseMRP ? 6 : 1; }
constexpr int joint_nv(JointType type) { return type == JointType::FloatingBaseMRP ? 6 : 1; }

inline std::string_view joint_type_name(JointType type) {
  switch (type) {
    case JointType::Revolute:
      return "revolute";
    case JointType::Prismatic:
      return "prismatic";
    case JointType::FloatingBaseMRP:
      return "floating_base_mrp";
  }
  return "unknown";
}

/// Transform from the joint frame at q = 0 to the moved joint frame, for a one-DoF joint.
template <typename S>
SE3<S> one_dof_joint_transform(JointType type, const Vector3<S>& axis, const S& q) {
  if (type == JointType::Revolute) return {rotation_about_axis(axis, q), Vector3<S>::Zero()};
  return {Matrix3<S>::Identity(), axis * q};
}

/// Motion of the child body (in its own frame) for unit velocity of a one-DoF joint.
template <typename S>
Motion<S> one_dof_motion_subspace(JointType type, const Vector3<S>& axis) {
  if (type == JointType::Revolute) return {Vector3<S>::Zero(), axis};
  return {axis, Vector3<S>::Zero()};
}

/// Placement of the floating base in the world from q_base = [r, psi].
template <typename S, typename Derived>
SE3<S> floating_base_placement(const Eigen::MatrixBase<Derived>& q_base) {
  return {rotation_from_mrp<S>(q_base.template segment<3>(3)), q_base.template head<3>()};
}

}  // namespace torq
