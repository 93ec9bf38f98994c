#pragma once
// A term of the objective, written once for one knot and summed by the transcription.
#include <string>
#include <vector>

#include "torq/transcription/block_writers.hpp"

namespace torq {

class CostBlock {
 public:
  virtual ~CostBlock() = default;

  virtual std::string name() const = 0;
  /// The value at x; adds its gradient into `gradient` (size of x) when given.
  virtual double evaluate(const VectorX<double>& x, VectorX<double>* gradient) const = 0;
  virtual std::vector<HessianBlock> hessian_structure() const = 0;
  /// Adds factor * d2 f / dx2 in the order of hessian_structure().
  virtual void add_hessian(const VectorX<double>& x, double factor,
                           HessianWriter& hessian) const = 0;
};

}  // namespace torq
