// The compact representation of the limited-memory BFGS Hessian against the BFGS matrix
// built explicitly from the same pairs, one rank-two update at a time.
#include "solvers/interior_point/limited_memory_bfgs.hpp"

#include <gtest/gtest.h>

#include <random>

namespace torq::detail {
namespace {

/// A symmetric positive definite matrix with eigenvalues between 0.01 and 100, so that
/// pairs y = A s have positive curvature and the memory holds very different scales.
MatrixX<double> spread_spd_matrix(int n, std::mt19937& random) {
  std::normal_distribution<double> normal;
  MatrixX<double> q = MatrixX<double>::NullaryExpr(n, n, [&] { return normal(random); });
  q = Eigen::HouseholderQR<MatrixX<double>>(q).householderQ();
  VectorX<double> eigenvalues(n);
  for (int i = 0; i < n; ++i) eigenvalues[i] = std::pow(10.0, -2 + 4.0 * i / (n - 1));
  return q * eigenvalues.asDiagonal() * q.transpose();
}

/// B = sigma I updated by the BFGS formula B+ = B - B s s^T B / s^T B s + y y^T / y^T s with
/// the pairs oldest first (Nocedal and Wright, eq. 6.19).
MatrixX<double> explicit_bfgs(double sigma, const std::vector<VectorX<double>>& steps,
                              const std::vector<VectorX<double>>& changes) {
  const auto n = steps.front().size();
  MatrixX<double> b = sigma * MatrixX<double>::Identity(n, n);
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const VectorX<double> bs = b * steps[i];
    b += -bs * bs.transpose() / steps[i].dot(bs) +
         changes[i] * changes[i].transpose() / changes[i].dot(steps[i]);
  }
  return b;
}

TEST(LimitedMemoryBfgs, CompactRepresentationEqualsTheExplicitBfgsMatrixOfTheSamePairs) {
  std::mt19937 random(7);
  std::normal_distribution<double> normal;
  constexpr int kDimension = 20, kHistory = 5;
  const MatrixX<double> a = spread_spd_matrix(kDimension, random);
  LimitedMemoryBfgs bfgs(kDimension, kHistory);
  EXPECT_EQ(bfgs.size(), 0);
  EXPECT_EQ(bfgs.sigma(), 1);
  std::vector<VectorX<double>> steps, changes;
  // More pairs than the memory holds: the oldest are dropped.
  for (int pair = 0; pair < 9; ++pair) {
    const VectorX<double> s =
        VectorX<double>::NullaryExpr(kDimension, [&] { return normal(random); });
    const VectorX<double> y = a * s;
    ASSERT_TRUE(bfgs.update(s, y));
    steps.push_back(s);
    changes.push_back(y);
    if (static_cast<int>(steps.size()) > kHistory) {
      steps.erase(steps.begin());
      changes.erase(changes.begin());
    }
    ASSERT_EQ(bfgs.size(), static_cast<int>(steps.size()));
    EXPECT_NEAR(bfgs.sigma(), s.dot(y) / s.squaredNorm(), 1e-14 * bfgs.sigma());

    const MatrixX<double> expected = explicit_bfgs(bfgs.sigma(), steps, changes);
    const double scale = expected.lpNorm<Eigen::Infinity>();
    EXPECT_LT((bfgs.dense() - expected).lpNorm<Eigen::Infinity>(), 1e-10 * scale) << pair;
    // The product the Newton system uses: sigma v + (B - sigma I) v.
    const VectorX<double> v =
        VectorX<double>::NullaryExpr(kDimension, [&] { return normal(random); });
    VectorX<double> product = bfgs.sigma() * v;
    bfgs.add_low_rank_product(v.data(), product.data());
    EXPECT_LT((product - expected * v).lpNorm<Eigen::Infinity>(),
              1e-10 * scale * v.lpNorm<Eigen::Infinity>())
        << pair;
    const KktInertia inertia = bfgs.middle_inertia();
    EXPECT_EQ(inertia.positive, bfgs.size());
    EXPECT_EQ(inertia.negative, bfgs.size());
    EXPECT_EQ(inertia.zero, 0);
    // Positive curvature on every pair keeps B positive definite.
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<MatrixX<double>>(expected).eigenvalues().minCoeff(), 0);
  }
}

TEST(LimitedMemoryBfgs, SkipsPairsWithoutPositiveCurvatureAndForgetsAfterThreeInARow) {
  constexpr int kDimension = 4;
  LimitedMemoryBfgs bfgs(kDimension, 3);
  const VectorX<double> s = VectorX<double>::Unit(kDimension, 0);
  ASSERT_TRUE(bfgs.update(s, 2 * s));
  EXPECT_DOUBLE_EQ(bfgs.sigma(), 2);
  // Negative, zero, and round-off-sized curvature.
  EXPECT_FALSE(bfgs.update(s, -s));
  EXPECT_FALSE(bfgs.update(s, VectorX<double>::Unit(kDimension, 1)));
  EXPECT_EQ(bfgs.size(), 1) << "two skips keep the memory";
  EXPECT_FALSE(bfgs.update(s, VectorX<double>::Unit(kDimension, 1) + 1e-12 * s));
  EXPECT_EQ(bfgs.size(), 0) << "the third skip in a row clears it";
  EXPECT_EQ(bfgs.sigma(), 1);
  // A pair taken in between resets the count of skips.
  ASSERT_TRUE(bfgs.update(s, 3 * s));
  EXPECT_FALSE(bfgs.update(s, -s));
  EXPECT_FALSE(bfgs.update(s, -s));
  ASSERT_TRUE(bfgs.update(s, 3 * s));
  EXPECT_FALSE(bfgs.update(s, -s));
  EXPECT_EQ(bfgs.size(), 2);
}

TEST(LimitedMemoryBfgs, LargeAndSmallCurvaturesClampTheInitialMatrix) {
  LimitedMemoryBfgs bfgs(2, 2);
  const VectorX<double> s = VectorX<double>::Unit(2, 0);
  ASSERT_TRUE(bfgs.update(s, 1e12 * s));
  EXPECT_EQ(bfgs.sigma(), 1e8);
  ASSERT_TRUE(bfgs.update(s, 1e-12 * s));
  EXPECT_EQ(bfgs.sigma(), 1e-8);
}

}  // namespace
}  // namespace torq::detail
