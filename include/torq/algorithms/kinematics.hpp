#pragma once
// Forward kinematics: placements of every body (and, on request, every frame) in the world.
#include "torq/algorithms/check.hpp"
#include "torq/model/data.hpp"

namespace torq {

/// parentMbody of body i at configuration q.
template <typename S>
SE3<S> joint_local_placement(const Model<S>& model, int i, const ConstVectorRef<S>& q) {
  const SE3<S>& P = model.joint_placements[i];
  const int iq = model.idx_q[i];
  switch (model.joint_types[i]) {
    case JointType::Revolute:
      return {P.rotation * rotation_about_axis(model.joint_axes[i], q[iq]), P.translation};
    case JointType::Prismatic:
      return {P.rotation, P.translation + P.rotation * (model.joint_axes[i] * q[iq])};
    case JointType::FloatingBaseMRP:
      return P * floating_base_placement<S>(q.template segment<6>(iq));
  }
  return P;
}

/// Fills data.liMi and data.oMi.
template <typename S>
void forward_kinematics(const Model<S>& model, Data<S>& data, const ConstVectorRef<S>& q) {
  check_size(q.size(), model.nq, "q");
  for (int i = 1; i < model.num_bodies(); ++i) {
    data.liMi[i] = joint_local_placement(model, i, q);
    const int p = model.parents[i];
    data.oMi[i] = p > 0 ? data.oMi[p] * data.liMi[i] : data.liMi[i];
  }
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
