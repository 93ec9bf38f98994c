#pragma once
// A frame's origin at a world position at one knot: p(q_k) - p_target = 0. Used for
// end-effector position targets and for contacts in stance.
#include "torq/transcription/frame_constraint.hpp"

namespace torq {

class FramePositionConstraint final : public FrameConstraint {
 public:
  /// `purpose` names the constraint in messages, e.g. "target" or "contact".
  FramePositionConstraint(TranscriptionContext& context, int knot, int frame,
                          const Vector3<double>& target, std::string purpose);

 private:
  Vector3<double> frame_function(const VectorX<double>& q, Matrix3X<double>* derivative) override;
  const MatrixX<double>& frame_function_hessian(const VectorX<double>& q,
                                                const Vector3<double>& mu) override;

  Vector3<double> target_;
};

}  // namespace torq
