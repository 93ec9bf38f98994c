#pragma once
// Base of the constraints on a frame's placement at one knot, 3 rows f(q_k) = 0 with f a
// position or an orientation error. It declares the Jacobian and Hessian over the
// coordinates of q_k that move the frame (the joints from the root to its body) and writes
// them; the derived class provides f, df/dq and the Hessian of mu^T f.
#include "torq/transcription/constraint_block.hpp"
#include "torq/transcription/local_hessian.hpp"
#include "torq/transcription/transcription_context.hpp"

namespace torq {

class FrameConstraint : public ConstraintBlock {
 public:
  std::string name() const override;
  int num_rows() const override { return 3; }
  std::string row_name(int row) const override;
  std::vector<JacobianBlock> jacobian_structure() const override;
  std::vector<HessianBlock> hessian_structure() const override;
  void evaluate(const VectorX<double>& x, Eigen::Ref<VectorX<double>> values,
                JacobianWriter* jacobian) override;
  void add_hessian(const VectorX<double>& x, const ConstVectorRef<double>& multipliers,
                   HessianWriter& hessian) override;

 protected:
  /// `purpose` and `quantity` name the constraint, e.g. "contact" and "position".
  FrameConstraint(TranscriptionContext& context, int knot, int frame, std::string purpose,
                  std::string quantity);

  /// f(q), and df/dq (3 x nq) into `derivative` when given.
  virtual Vector3<double> frame_function(const VectorX<double>& q,
                                         Matrix3X<double>* derivative) = 0;
  /// The Hessian of mu^T f(q) (nq x nq).
  virtual const MatrixX<double>& frame_function_hessian(const VectorX<double>& q,
                                                        const Vector3<double>& mu) = 0;

  TranscriptionContext& context_;
  const int frame_;

 private:
  int knot_;
  std::string purpose_, quantity_;
  VariableBlock q_;
  std::vector<VariableBlock> support_;    // runs of q_k that move the frame
  std::vector<int> support_coordinates_;  // their coordinates, concatenated
  LocalHessian hessian_;                  // over the runs
  VectorX<double> q_value_;
  Matrix3X<double> derivative_;  // 3 x nq
};

}  // namespace torq
