// The threshold-pivoted partial LDL^T of a stage's front (src/solvers/kkt/front_ldlt.hpp)
// against dense computations: its factors rebuild the permuted matrix, the inertia of its
// pivots and of the Schur complement add up to the matrix's (Sylvester), a full
// factorization solves the system, and a pivot too small against its column is delayed
// rather than taken.
#include "solvers/kkt/front_ldlt.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <limits>
#include <random>

namespace torq::detail {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// A symmetric indefinite matrix; with `weak_diagonal`, the leading diagonal entries are
// tiny against the couplings (as a TALOS control's curvature against its state coupling),
// so that 1 x 1 pivots there fail the threshold and 2 x 2 ones or delays are needed.
MatrixXd random_symmetric(int n, unsigned seed, bool weak_diagonal) {
  std::mt19937 random(seed);
  std::normal_distribution<double> normal(0, 1);
  MatrixXd a = MatrixXd::NullaryExpr(n, n, [&] { return normal(random); });
  a = (a + a.transpose()).eval();
  if (weak_diagonal)
    for (int i = 0; i < n / 2; ++i) a(i, i) *= 1e-9;
  return a;
}

struct Factors {
  MatrixXd l, d, schur, permutation;  // P^T A P = [L 0; L2 I] [D 0; 0 S] [...]^T
};

// The dense factors from the front's storage.
Factors factors_of(const MatrixXd& front, const FrontFactorization& f) {
  const int n = static_cast<int>(front.rows()), e = f.eliminated;
  Factors factors;
  factors.l = MatrixXd::Identity(n, n);
  factors.d = MatrixXd::Zero(n, n);
  for (int p = 0; p < e;) {
    if (f.size[p] == 1) {
      factors.l.col(p).tail(n - p - 1) = front.col(p).tail(n - p - 1);
      factors.d(p, p) = 1 / f.inverse_diagonal[p];
      ++p;
    } else {
      EXPECT_EQ(f.size[p], 2);
      factors.l.block(p + 2, p, n - p - 2, 2) = front.block(p + 2, p, n - p - 2, 2);
      Eigen::Matrix2d inverse;
      inverse << f.inverse_diagonal[p], f.inverse_off[p], f.inverse_off[p],
          f.inverse_diagonal[p + 1];
      factors.d.block<2, 2>(p, p) = inverse.inverse();
      p += 2;
    }
  }
  factors.schur = front.bottomRightCorner(n - e, n - e);
  factors.d.bottomRightCorner(n - e, n - e) = factors.schur;
  factors.permutation = MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) factors.permutation(f.order[i], i) = 1;
  return factors;
}

struct Inertia {
  int positive = 0, negative = 0;
};

Inertia inertia_of(const MatrixXd& a) {
  Inertia inertia;
  if (a.rows() == 0) return inertia;
  Eigen::SelfAdjointEigenSolver<MatrixXd> eigen(a, Eigen::EigenvaluesOnly);
  for (int i = 0; i < a.rows(); ++i)
    (eigen.eigenvalues()[i] > 0 ? inertia.positive : inertia.negative)++;
  return inertia;
}

void expect_factorization(const MatrixXd& a, int fully_summed, double threshold, bool force,
                          unsigned seed) {
  const int n = static_cast<int>(a.rows());
  MatrixXd front = a;
  FrontFactorization f;
  f.reserve(n);
  partial_ldlt(front, fully_summed, threshold, force, f);
  ASSERT_LE(f.eliminated, fully_summed) << "seed " << seed;
  if (force) {
    EXPECT_EQ(f.eliminated, fully_summed) << "seed " << seed;
  }
  const Factors factors = factors_of(front, f);
  const MatrixXd rebuilt = factors.l * factors.d * factors.l.transpose();
  const MatrixXd permuted = factors.permutation.transpose() * a * factors.permutation;
  EXPECT_LE((rebuilt - permuted).cwiseAbs().maxCoeff(), 1e-10 * a.cwiseAbs().maxCoeff())
      << "seed " << seed;
  // Only fully summed variables are pivots, in their original order of positions.
  for (int i = 0; i < f.eliminated; ++i) EXPECT_LT(f.order[i], fully_summed) << "seed " << seed;
  // Threshold pivoting bounds L's entries: |L| <= 1 / threshold for 1 x 1 pivots (and a
  // like bound for 2 x 2 ones); without force every pivot passed the test.
  if (!force) {
    const MatrixXd pivot_columns = factors.l.leftCols(f.eliminated);
    EXPECT_LE(pivot_columns.cwiseAbs().maxCoeff(), 4 / threshold) << "seed " << seed;
  }
  // Sylvester: the pivots' inertia plus the Schur complement's is the matrix's.
  const Inertia whole = inertia_of(a), rest = inertia_of(factors.schur);
  EXPECT_EQ(f.positive + rest.positive, whole.positive) << "seed " << seed;
  EXPECT_EQ(f.negative + rest.negative, whole.negative) << "seed " << seed;
}

TEST(FrontLdlt, PartialFactorsRebuildTheMatrixAndKeepItsInertia) {
  for (unsigned seed = 0; seed < 30; ++seed) {
    expect_factorization(random_symmetric(14, seed, false), 9, 0.1, false, seed);
    expect_factorization(random_symmetric(14, seed, true), 9, 0.1, false, seed);
    expect_factorization(random_symmetric(14, seed, true), 9, 1e-6, false, seed);
  }
}

TEST(FrontLdlt, ForcedFactorizationEliminatesEveryFullySummedVariable) {
  for (unsigned seed = 0; seed < 30; ++seed) {
    expect_factorization(random_symmetric(12, seed, true), 12, 0.1, true, seed);
    expect_factorization(random_symmetric(12, seed, false), 7, 0.1, true, seed);
  }
}

// Fronts of several blocks of pivots (front_ldlt.cpp's kBlock is 16): the columns updated
// once per block and each candidate's brought up to date when examined give the same
// factorization as updates after every pivot would, delays and 2 x 2 pivots included.
TEST(FrontLdlt, FrontsOfManyBlocksRebuildTheMatrixAndKeepItsInertia) {
  for (unsigned seed = 0; seed < 6; ++seed) {
    expect_factorization(random_symmetric(150, seed, false), 110, 0.1, false, seed);
    expect_factorization(random_symmetric(150, seed, true), 110, 0.1, false, seed);
    expect_factorization(random_symmetric(150, seed, true), 150, 0.1, true, seed);
    expect_factorization(random_symmetric(120, seed, false), 75, 0.1, true, seed);
  }
}

TEST(FrontLdlt, FullFactorizationSolvesTheSystem) {
  for (unsigned seed = 0; seed < 20; ++seed) {
    const int n = seed < 10 ? 16 : 100;  // one block of pivots, and several
    const MatrixXd a = random_symmetric(n, seed, seed % 2 == 1);
    MatrixXd front = a;
    FrontFactorization f;
    f.reserve(n);
    partial_ldlt(front, n, 0.1, true, f);
    ASSERT_EQ(f.eliminated, n);
    std::mt19937 random(seed + 100);
    std::normal_distribution<double> normal(0, 1);
    const VectorXd b = VectorXd::NullaryExpr(n, [&] { return normal(random); });
    VectorXd y(n);
    for (int i = 0; i < n; ++i) y[i] = b[f.order[i]];  // permuted order
    front_forward(front, f, y);
    front_backward(front, f, y);
    VectorXd x(n);
    for (int i = 0; i < n; ++i) x[f.order[i]] = y[i];
    const VectorXd reference = a.fullPivLu().solve(b);
    EXPECT_LE((x - reference).cwiseAbs().maxCoeff(),
              1e-9 * std::max(1.0, reference.cwiseAbs().maxCoeff()))
        << "seed " << seed;
  }
}

TEST(FrontLdlt, ANaNStopsTheForcedFactorizationInsideTheFront) {
  // Every comparison with a NaN is false: no pivot passes, and the forced search finds no
  // largest entry. It stops there (the front is singular) rather than swap position -1.
  MatrixXd a = random_symmetric(6, 1, true);
  a(2, 3) = a(3, 2) = std::numeric_limits<double>::quiet_NaN();
  FrontFactorization f;
  f.reserve(6);
  partial_ldlt(a, 6, 0.1, true, f);
  EXPECT_LT(f.eliminated, 6);
  for (int i = 0; i < 6; ++i) EXPECT_TRUE(f.order[i] >= 0 && f.order[i] < 6);
}

TEST(FrontLdlt, APivotSmallAgainstItsColumnIsDelayed) {
  // [eps 1; 1 0] with the first variable alone fully summed: eps fails the threshold
  // against the coupling, so it is left to the next front; forced, it is taken.
  MatrixXd a(2, 2);
  a << 1e-8, 1, 1, 0;
  MatrixXd front = a;
  FrontFactorization f;
  f.reserve(2);
  partial_ldlt(front, 1, 0.1, false, f);
  EXPECT_EQ(f.eliminated, 0);
  EXPECT_EQ(front, a) << "a delayed front is left as it was";
  front = a;
  partial_ldlt(front, 1, 0.1, true, f);
  EXPECT_EQ(f.eliminated, 1);
  EXPECT_EQ(f.positive, 1);
  // Both fully summed: one 2 x 2 pivot, one positive and one negative eigenvalue.
  front = a;
  partial_ldlt(front, 2, 0.1, false, f);
  EXPECT_EQ(f.eliminated, 2);
  EXPECT_EQ(f.size[0], 2);
  EXPECT_EQ(f.positive, 1);
  EXPECT_EQ(f.negative, 1);
}

}  // namespace
}  // namespace torq::detail
