#pragma once
// Forward kinematics: placements of every body (and, on request, every frame) in the world.
#include <type_traits>

#include "torq/algorithms/check.hpp"
#include "torq/common/sin_cos.hpp"
#include "torq/model/data.hpp"

namespace torq {

/// data.joint_cos[i] and data.joint_sin[i] of every revolute joint i at q, which place_body
/// reads: in doubles all at once (sin_cos, a fraction of libm's time per angle).
template <typename S>
void compute_joint_sin_cos(const Model<S>& model, Data<S>& data, const ConstVectorRef<S>& q) {
  const int count = static_cast<int>(data.revolute_bodies.size());
  if constexpr (std::is_same_v<S, double>) {
    for (int j = 0; j < count; ++j)
      data.revolute_angles[j] = q[model.idx_q[data.revolute_bodies[j]]];
    sin_cos(data.revolute_angles.data(), static_cast<int>(data.revolute_angles.size()),
            data.revolute_sines.data(), data.revolute_cosines.data());
    for (int j = 0; j < count; ++j) {
      const int i = data.revolute_bodies[j];
      data.joint_cos[i] = data.revolute_cosines[j];
      data.joint_sin[i] = data.revolute_sines[j];
    }
  } else {
    using std::cos;
    using std::sin;
    for (int j = 0; j < count; ++j) {
      const int i = data.revolute_bodies[j];
      const S& angle = q[model.idx_q[i]];
      data.joint_cos[i] = cos(angle);
      data.joint_sin[i] = sin(angle);
    }
  }
}

/// Sets out to parentMbody of body i at configuration q, a revolute joint's angle given by
/// data.joint_cos[i] and data.joint_sin[i] (compute_joint_sin_cos). In place: a returned
/// placement is copied through memory, and the next product's loads of it wait for the
/// stores.
template <typename S>
void set_joint_local_placement(const Model<S>& model, const Data<S>& data, int i,
                               const ConstVectorRef<S>& q, SE3<S>& out) {
  const SE3<S>& P = model.joint_placements[i];
  const int iq = model.idx_q[i];
  switch (model.joint_types[i]) {
    case JointType::Revolute:
      multiply_by_rotation_about_axis(P.rotation, model.joint_axes[i], data.joint_cos[i],
                                      data.joint_sin[i], out.rotation);
      out.translation = P.translation;
      return;
    case JointType::Prismatic:
      out.rotation = P.rotation;
      out.translation.noalias() = P.translation + P.rotation * (model.joint_axes[i] * q[iq]);
      return;
    case JointType::FloatingBaseMRP:
      out = P * floating_base_placement<S>(q.template segment<6>(iq));
      return;
  }
}

/// data.liMi[i] and data.oMi[i] at q, the parent's data.oMi already placed and the joint's
/// cos and sin computed (compute_joint_sin_cos); written in place (set_joint_local_placement
/// says why).
template <typename S>
void place_body(const Model<S>& model, Data<S>& data, const ConstVectorRef<S>& q, int i) {
  SE3<S>& liMi = data.liMi[i];
  set_joint_local_placement(model, data, i, q, liMi);
  const int p = model.parents[i];
  SE3<S>& oMi = data.oMi[i];
  if (p > 0) {
    const SE3<S>& oMp = data.oMi[p];
    oMi.rotation.noalias() = oMp.rotation * liMi.rotation;
    oMi.translation.noalias() = oMp.rotation * liMi.translation;
    oMi.translation += oMp.translation;
  } else {
    oMi = liMi;
  }
}

/// Fills data.liMi and data.oMi.
template <typename S>
void forward_kinematics(const Model<S>& model, Data<S>& data, const ConstVectorRef<S>& q) {
  check_size(q.size(), model.nq, "q");
  compute_joint_sin_cos(model, data, q);
  for (int i = 1; i < model.num_bodies(); ++i) place_body(model, data, q, i);
}

/// Fills data.oMf from data.oMi (call forward_kinematics first).
template <typename S>
void update_frame_placements(const Model<S>& model, Data<S>& data) {
  for (std::size_t f = 0; f < model.frames.size(); ++f) {
    const Frame<S>& frame = model.frames[f];
    data.oMf[f] = frame.body > 0 ? data.oMi[frame.body] * frame.placement : frame.placement;
  }
}

/// worldMframe of one frame from data.oMi (call forward_kinematics first).
template <typename S>
SE3<S> frame_placement(const Model<S>& model, const Data<S>& data, int frame) {
  const Frame<S>& fr = model.frames[frame];
  return fr.body > 0 ? data.oMi[fr.body] * fr.placement : fr.placement;
}

extern template void forward_kinematics<double>(const Model<double>&, Data<double>&,
                                                const ConstVectorRef<double>&);
extern template void update_frame_placements<double>(const Model<double>&, Data<double>&);

}  // namespace torq
