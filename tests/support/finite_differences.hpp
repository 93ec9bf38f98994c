#pragma once
// Central finite differences, the independent reference of every derivative test.
#include <gtest/gtest.h>

#include "torq/spatial/types.hpp"

namespace torq::test {

/// d f / d x by central differences along each coordinate of x.
template <typename F>
MatrixX<double> central_differences(const F& f, const VectorX<double>& x, double h = 1e-6) {
  const VectorX<double> f0 = f(x);
  MatrixX<double> J(f0.size(), x.size());
  for (int k = 0; k < x.size(); ++k) {
    VectorX<double> xp = x, xm = x;
    xp[k] += h;
    xm[k] -= h;
    J.col(k) = (f(xp) - f(xm)) / (2 * h);
  }
  return J;
}

/// |analytic - reference| <= tolerance (1 + |reference|) (Frobenius norms), with both
/// matrices printed on failure.
inline ::testing::AssertionResult matches(const MatrixX<double>& analytic,
                                          const MatrixX<double>& reference, double tolerance) {
  if (analytic.rows() != reference.rows() || analytic.cols() != reference.cols())
    return ::testing::AssertionFailure()
           << "sizes differ: " << analytic.rows() << "x" << analytic.cols() << " vs "
           << reference.rows() << "x" << reference.cols();
  const double error = (analytic - reference).norm(), scale = 1 + reference.norm();
  if (error <= tolerance * scale) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "error " << error << " > " << tolerance << " * " << scale << "\nanalytic - reference:\n"
         << (analytic - reference);
}

}  // namespace torq::test
