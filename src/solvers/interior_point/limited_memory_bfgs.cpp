#include "limited_memory_bfgs.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "torq/common/error.hpp"

namespace torq::detail {

namespace {

// Ipopt's limited_memory_init_val_min, _init_val_max and limited_memory_max_skipping.
constexpr double kSmallestSigma = 1e-8, kLargestSigma = 1e8;
constexpr int kMostSkipsInARow = 2;
// Eigenvalues of N below this, relative to its largest, count as zero (the pairs' scale is
// one, so N's entries are of the magnitude of sigma and of the curvatures).
constexpr double kZeroEigenvalue = 1e-12;

int checked_history(int history) {
  if (history < 1 || history > kMostLimitedMemoryPairs)
    throw InternalError("LimitedMemoryBfgs: a history of " + std::to_string(history) + " pairs");
  return history;
}

}  // namespace

LimitedMemoryBfgs::LimitedMemoryBfgs(int dimension, int history)
    : steps_(dimension, checked_history(history)),
      changes_(dimension, history),
      columns_(dimension, 2 * history),
      middle_(2 * history, 2 * history),
      middle_eigen_(2 * history),
      small_(2 * history),
      small_product_(2 * history) {}

void LimitedMemoryBfgs::clear() {
  size_ = 0;
  skipped_ = 0;
  sigma_ = 1;  // Ipopt's limited_memory_init_val
}

bool LimitedMemoryBfgs::update(const VectorX<double>& step,
                               const VectorX<double>& gradient_change) {
  const double curvature = step.dot(gradient_change);
  const double step_norm = step.norm(), change_norm = gradient_change.norm();
  if (!(curvature > std::sqrt(std::numeric_limits<double>::epsilon()) * step_norm * change_norm) ||
      !std::isfinite(curvature)) {
    if (++skipped_ > kMostSkipsInARow) clear();
    return false;
  }
  skipped_ = 0;
  if (size_ == history()) drop_oldest();
  // A pair scaled by c gives the same update (B s s^T B / s^T B s and y y^T / y^T s do not
  // change): the pairs are kept with |s| = 1, so that N's entries are of one magnitude
  // whether a step was long (far from the solution) or tiny (near it).
  steps_.col(size_) = step / step_norm;
  changes_.col(size_) = gradient_change / step_norm;
  ++size_;
  sigma_ = std::clamp(curvature / (step_norm * step_norm), kSmallestSigma, kLargestSigma);
  rebuild();
  // Steps that are nearly parallel make N numerically singular, though the BFGS matrix of
  // the same pairs exists: the oldest pairs go until N has its inertia (k, k) again (one
  // pair always has: sigma s^T s > 0 > -s^T y).
  while (size_ > 1) {
    const KktInertia inertia = middle_inertia();
    if (inertia.positive == size_ && inertia.negative == size_ && inertia.zero == 0) break;
    drop_oldest();
    rebuild();
  }
  return true;
}

void LimitedMemoryBfgs::drop_oldest() {
  // The columns stay in chronological order, which L depends on.
  for (int j = 0; j + 1 < size_; ++j) {
    steps_.col(j) = steps_.col(j + 1);
    changes_.col(j) = changes_.col(j + 1);
  }
  --size_;
}

void LimitedMemoryBfgs::rebuild() {
  const int k = size_;
  columns_.leftCols(k) = sigma_ * steps_.leftCols(k);
  columns_.middleCols(k, k) = changes_.leftCols(k);
  // Column by column (dot products), so that no product needs a work space.
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j) {
      const double ss = steps_.col(i).dot(steps_.col(j));
      const double sy = steps_.col(i).dot(changes_.col(j));
      middle_(i, j) = sigma_ * ss;
      middle_(i, k + j) = i > j ? sy : 0;        // L
      middle_(k + j, i) = i > j ? sy : 0;        // L^T
      middle_(k + i, k + j) = i == j ? -sy : 0;  // -D
    }
  middle_eigen_.compute(middle_.topLeftCorner(2 * k, 2 * k));
}

KktInertia eigenvalue_inertia(const Eigen::Ref<const Eigen::VectorXd>& eigenvalues,
                              double relative_zero) {
  KktInertia inertia;
  if (eigenvalues.size() == 0) return inertia;
  const double zero = relative_zero * eigenvalues.cwiseAbs().maxCoeff();
  for (Eigen::Index i = 0; i < eigenvalues.size(); ++i) {
    if (eigenvalues[i] > zero)
      ++inertia.positive;
    else if (eigenvalues[i] < -zero)
      ++inertia.negative;
    else
      ++inertia.zero;
  }
  return inertia;
}

KktInertia LimitedMemoryBfgs::middle_inertia() const {
  if (size_ == 0) return {};
  return eigenvalue_inertia(middle_eigen_.eigenvalues(), kZeroEigenvalue);
}

void LimitedMemoryBfgs::add_low_rank_product(const double* v, double* out) const {
  if (size_ == 0) return;
  const int k2 = 2 * size_;
  const Eigen::Map<const VectorX<double>> input(v, dimension());
  Eigen::Map<VectorX<double>> output(out, dimension());
  small_.resize(k2);  // within the type's capacity: no allocation
  for (int j = 0; j < k2; ++j) small_[j] = columns_.col(j).dot(input);
  // N^-1 through its eigen-decomposition.
  const auto& vectors = middle_eigen_.eigenvectors();
  small_product_.noalias() = vectors.transpose() * small_;
  small_product_.array() /= middle_eigen_.eigenvalues().array();
  small_.noalias() = vectors * small_product_;
  for (int j = 0; j < k2; ++j) output -= small_[j] * columns_.col(j);
}

MatrixX<double> LimitedMemoryBfgs::dense() const {
  const int n = dimension();
  MatrixX<double> matrix = sigma_ * MatrixX<double>::Identity(n, n);
  if (size_ == 0) return matrix;
  matrix -= columns() * middle().inverse() * columns().transpose();
  return matrix;
}

}  // namespace torq::detail
