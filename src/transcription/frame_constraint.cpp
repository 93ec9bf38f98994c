#include "torq/transcription/frame_constraint.hpp"

#include "frame_support.hpp"

namespace torq {

FrameConstraint::FrameConstraint(TranscriptionContext& context, int knot, int frame,
                                 std::string purpose, std::string quantity)
    : context_(context),
      frame_(frame),
      knot_(knot),
      purpose_(std::move(purpose)),
      quantity_(std::move(quantity)),
      q_(context.variables.configuration(knot)),
      support_(detail::frame_support(context.model, frame, q_)),
      support_coordinates_(detail::local_coordinates(support_, q_)),
      hessian_(support_),
      derivative_(Matrix3X<double>::Zero(3, context.model.nq)) {
  hessian_.add_all_pairs();
}

std::string FrameConstraint::name() const {
  return purpose_ + " " + quantity_ + " of frame '" + context_.model.frames[frame_].name +
         "' at knot " + std::to_string(knot_);
}

std::string FrameConstraint::row_name(int row) const {
  static const char* const axes[] = {"x", "y", "z"};
  return quantity_ == "position" ? std::string(axes[row])
                                 : std::string("rotation about ") + axes[row];
}

std::vector<JacobianBlock> FrameConstraint::jacobian_structure() const {
  std::vector<JacobianBlock> structure;
  for (const VariableBlock& run : support_) structure.push_back({0, 3, run});
  return structure;
}

std::vector<HessianBlock> FrameConstraint::hessian_structure() const {
  return hessian_.structure();
}

void FrameConstraint::evaluate(const VectorX<double>& x, Eigen::Ref<VectorX<double>> values,
                               JacobianWriter* jacobian) {
  q_value_ = segment(x, q_);
  const Vector3<double> value = frame_function(q_value_, jacobian ? &derivative_ : nullptr);
  for (int row = 0; row < 3; ++row) values[row] = value[row];
  if (!jacobian) return;
  for (const VariableBlock& run : support_)
    jacobian->dense(derivative_.middleCols(run.offset - q_.offset, run.size));
}

void FrameConstraint::add_hessian(const VectorX<double>& x,
                                  const ConstVectorRef<double>& multipliers,
                                  HessianWriter& hessian) {
  q_value_ = segment(x, q_);
  const MatrixX<double>& full = frame_function_hessian(q_value_, multipliers.head<3>());
  const int n = static_cast<int>(support_coordinates_.size());
  auto local = TranscriptionContext::work_block(context_.work().local_hessian, n, n);
  detail::gather_local_hessian(full, support_coordinates_, local);
  hessian_.write(local, hessian);
}

}  // namespace torq
