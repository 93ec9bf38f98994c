#include "torq/transcription/frame_orientation_constraint.hpp"

#include "torq/algorithms/frame_derivatives.hpp"

namespace torq {

FrameOrientationConstraint::FrameOrientationConstraint(TranscriptionContext& context, int knot,
                                                       int frame, const Matrix3<double>& target,
                                                       std::string purpose)
    : FrameConstraint(context, knot, frame, std::move(purpose), "orientation"), target_(target) {}

Vector3<double> FrameOrientationConstraint::frame_function(const VectorX<double>& q,
                                                           Matrix3X<double>* derivative) {
  const Model<double>& model = context_.model;
  Data<double>& data = context_.work().data;
  if (!derivative) {
    forward_kinematics(model, data, q);
    return rotation_log_vector<double>(target_.transpose() *
                                       frame_placement(model, data, frame_).rotation);
  }
  compute_joint_jacobians(model, data, q);
  return frame_orientation_error_derivative(model, data, q, frame_, target_,
                                            context_.work().frame_jacobian, *derivative);
}

const MatrixX<double>& FrameOrientationConstraint::frame_function_hessian(
    const VectorX<double>& q, const Vector3<double>& mu) {
  return context_.work().second_order.frame_orientation_error_hessian(q, frame_, target_, mu);
}

}  // namespace torq
