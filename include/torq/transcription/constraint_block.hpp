#pragma once
// A block of constraint rows written once for one knot ("at knot k") and stacked by the
// transcription. It declares its rows, bounds and sparsity once, then, at each point,
// fills values and Jacobian values in the declared order and adds its share of the Hessian
// of the Lagrangian.
#include <string>
#include <vector>

#include "torq/transcription/block_writers.hpp"

namespace torq {

class ConstraintBlock {
 public:
  virtual ~ConstraintBlock() = default;

  /// For messages and tests, e.g. "forward dynamics defect at knot 3".
  virtual std::string name() const = 0;
  virtual int num_rows() const = 0;
  /// What row `row` (0 <= row < num_rows()) measures, for messages and reports: "z",
  /// "generalized force LF_KFE", "facet 2". "row N" unless overridden.
  virtual std::string row_name(int row) const { return "row " + std::to_string(row); }
  /// Lower and upper bounds of the rows; equalities g = 0 unless overridden.
  virtual void bounds(Eigen::Ref<VectorX<double>> lower, Eigen::Ref<VectorX<double>> upper) const;

  virtual std::vector<JacobianBlock> jacobian_structure() const = 0;
  /// The blocks of the Hessian of the Lagrangian this block adds to; none if it is linear.
  virtual std::vector<HessianBlock> hessian_structure() const { return {}; }

  /// Row values at x; with a writer, also the Jacobian values in the order of
  /// jacobian_structure() (one pass, so the dynamics are evaluated once for both).
  virtual void evaluate(const VectorX<double>& x, Eigen::Ref<VectorX<double>> values,
                        JacobianWriter* jacobian) = 0;
  /// Adds sum_i multipliers_i * d2 g_i / dx2 in the order of hessian_structure().
  virtual void add_hessian(const VectorX<double>& x, const ConstVectorRef<double>& multipliers,
                           HessianWriter& hessian);
};

inline void ConstraintBlock::bounds(Eigen::Ref<VectorX<double>> lower,
                                    Eigen::Ref<VectorX<double>> upper) const {
  lower.setZero();
  upper.setZero();
}

inline void ConstraintBlock::add_hessian(const VectorX<double>&, const ConstVectorRef<double>&,
                                         HessianWriter&) {}

}  // namespace torq
