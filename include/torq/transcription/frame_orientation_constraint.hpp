#pragma once
// A frame at a world orientation at one knot: log(R_target^T R(q_k)) = 0, the rotation
// vector of the orientation error in frame axes (frame_derivatives.hpp). Used for surface
// contacts in stance.
#include "torq/transcription/frame_constraint.hpp"

namespace torq {

class FrameOrientationConstraint final : public FrameConstraint {
 public:
  /// `purpose` names the constraint in messages, e.g. "contact".
  FrameOrientationConstraint(TranscriptionContext& context, int knot, int frame,
                             const Matrix3<double>& target, std::string purpose);

 private:
  Vector3<double> frame_function(const VectorX<double>& q, Matrix3X<double>* derivative) override;
  const MatrixX<double>& frame_function_hessian(const VectorX<double>& q,
                                                const Vector3<double>& mu) override;

  Matrix3<double> target_;
};

}  // namespace torq
