#include "torq/transcription/frame_position_constraint.hpp"

#include "torq/algorithms/frame_derivatives.hpp"

namespace torq {

FramePositionConstraint::FramePositionConstraint(TranscriptionContext& context, int knot, int frame,
                                                 const Vector3<double>& target, std::string purpose)
    : FrameConstraint(context, knot, frame, std::move(purpose), "position"), target_(target) {}

Vector3<double> FramePositionConstraint::frame_function(const VectorX<double>& q,
                                                        Matrix3X<double>* derivative) {
  const Model<double>& model = context_.model;
  Data<double>& data = context_.work().data;
  if (!derivative) {
    forward_kinematics(model, data, q);
    return frame_placement(model, data, frame_).translation - target_;
  }
  compute_joint_jacobians(model, data, q);
  return frame_position_derivative(model, data, q, frame_, context_.work().frame_jacobian, *derivative) -
         target_;
}

const MatrixX<double>& FramePositionConstraint::frame_function_hessian(const VectorX<double>& q,
                                                                       const Vector3<double>& mu) {
  return context_.work().second_order.frame_position_hessian(q, frame_, mu);
}

}  // namespace torq
