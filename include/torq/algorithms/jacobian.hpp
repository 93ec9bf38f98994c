#pragma once
// Frame Jacobians: J(q) maps v to the spatial velocity [linear; angular] of a frame.
#include "torq/algorithms/detail/joint_motion.hpp"

namespace torq {

enum class ReferenceFrame {
  Local,              // velocity of the frame origin, in frame axes
  LocalWorldAligned,  // velocity of the frame origin, in world axes
};

namespace detail {

/// The six joint Jacobian columns of a floating base i, from data.oMi[i].
template <typename S>
void floating_base_jacobian_columns(const Model<S>& model, Data<S>& data, int i) {
  const SE3<S>& oMi = data.oMi[i];
  // v_B moves the base origin along world axes; w_B rotates it about its own axes.
  auto J = data.joint_jacobian_world.template middleCols<6>(model.idx_v[i]);
  J.setZero();
  J.template topLeftCorner<3, 3>().setIdentity();
  for (int k = 0; k < 3; ++k) {
    const Vector3<S> w = oMi.rotation.col(k);
    J.col(3 + k) << oMi.translation.cross(w), w;
  }
}

/// The joint Jacobian columns of body i, from data.oMi[i]. The floating base, once per
/// tree, is a call of its own, so that the one-DoF case stays small enough to inline.
template <typename S>
void joint_jacobian_columns(const Model<S>& model, Data<S>& data, int i) {
  if (model.joint_types[i] == JointType::FloatingBaseMRP) {
    floating_base_jacobian_columns(model, data, i);
    return;
  }
  // oMi.act(S) for S = [0; axis] (revolute) or [axis; 0] (prismatic), written in place.
  const SE3<S>& oMi = data.oMi[i];
  const Vector3<S> axis = rotate_axis(oMi.rotation, model.joint_axes[i]);
  auto column = data.joint_jacobian_world.col(model.idx_v[i]);
  if (model.joint_types[i] == JointType::Revolute) {
    column.template head<3>() = oMi.translation.cross(axis);
    column.template tail<3>() = axis;
  } else {
    column.template head<3>() = axis;
    column.template tail<3>().setZero();
  }
}

}  // namespace detail

/// Fills data.oMi and data.joint_jacobian_world (the columns of every joint, as twists at
/// the world origin in world axes).
template <typename S>
void compute_joint_jacobians(const Model<S>& model, Data<S>& data, const ConstVectorRef<S>& q) {
  forward_kinematics(model, data, q);
  for (int i = 1; i < model.num_bodies(); ++i) detail::joint_jacobian_columns(model, data, i);
}

/// compute_joint_jacobians for the bodies that support `body` (the path from the root to
/// it) alone, which is all frame_jacobian and frame_placement read for a frame on `body`:
/// the cost of its depth instead of the whole tree. Other bodies' entries are left as they
/// were.
template <typename S>
void compute_supporting_joint_jacobians(const Model<S>& model, Data<S>& data,
                                        const ConstVectorRef<S>& q, int body) {
  check_size(q.size(), model.nq, "q");
  // Bodies are numbered depth first: i supports body when body is in [i, subtree_end[i]].
  using std::cos;
  using std::sin;
  for (int i = 1; i <= body; ++i) {
    if (body > data.subtree_end[i]) continue;
    // The path's joints alone, one by one (compute_joint_sin_cos would take every joint).
    if (model.joint_types[i] == JointType::Revolute) {
      data.joint_cos[i] = cos(q[model.idx_q[i]]);
      data.joint_sin[i] = sin(q[model.idx_q[i]]);
    }
    place_body(model, data, q, i);
    detail::joint_jacobian_columns(model, data, i);
  }
}

/// The 6 x nv Jacobian of a frame (call compute_joint_jacobians first). J must be 6 x nv; the
/// columns of joints that do not move the frame are set to zero.
template <typename S, typename Derived>
void frame_jacobian(const Model<S>& model, const Data<S>& data, int frame, ReferenceFrame reference,
                    const Eigen::MatrixBase<Derived>& J_out) {
  auto& J = const_cast<Eigen::MatrixBase<Derived>&>(J_out);
  check_size(J.cols(), model.nv, "frame Jacobian columns");
  J.setZero();
  const Frame<S>& fr = model.frames[frame];
  const SE3<S> oMf = frame_placement(model, data, frame);
  for (int i = fr.body; i > 0; i = model.parents[i]) {
    const int iv = model.idx_v[i];
    for (int k = 0; k < joint_nv(model.joint_types[i]); ++k) {
      const auto col = data.joint_jacobian_world.col(iv + k);
      // Velocity of the point at the frame origin: v_O + w x p.
      Vector3<S> linear = col.template head<3>() + col.template tail<3>().cross(oMf.translation);
      Vector3<S> angular = col.template tail<3>();
      if (reference == ReferenceFrame::Local) {
        linear = oMf.rotation.transpose() * linear;
        angular = oMf.rotation.transpose() * angular;
      }
      J.col(iv + k) << linear, angular;
    }
  }
}

extern template void compute_joint_jacobians<double>(const Model<double>&, Data<double>&,
                                                     const ConstVectorRef<double>&);
extern template void compute_supporting_joint_jacobians<double>(const Model<double>&, Data<double>&,
                                                                const ConstVectorRef<double>&, int);

}  // namespace torq
