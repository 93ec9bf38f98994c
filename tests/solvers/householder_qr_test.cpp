// The KKT solver's Householder QR (src/solvers/kkt/householder_qr.hpp) against dense
// identities: Q is orthogonal and Q R rebuilds the matrix; a column already zero below its
// diagonal (the link blocks' -I columns) takes no reflector and keeps its entry in R; the
// vector form of a reflector's application gives what the matrix form gives.
#include "solvers/kkt/householder_qr.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>
#include <vector>

namespace torq::detail {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

MatrixXd random_matrix(int rows, int cols, std::mt19937& random) {
  std::normal_distribution<double> normal;
  MatrixXd a(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) a(i, j) = normal(random);
  return a;
}

/// Q (rows x rows) of a factorized matrix, as Q I.
MatrixXd orthogonal_factor(MatrixXd& factored, const std::vector<double>& tau, int reflectors) {
  MatrixXd q = MatrixXd::Identity(factored.rows(), factored.rows());
  std::vector<double> work(q.cols());
  apply_qr(MatrixRef(factored), tau.data(), reflectors, q, work.data());
  return q;
}

// The structure of the inverse-dynamics link block [-I, h G; 0, M / h] with a diagonal of
// either sign: the first columns need no reflector, the others a full one.
TEST(HouseholderQr, ColumnsZeroBelowTheDiagonalTakeNoReflector) {
  std::mt19937 random(7);
  const int m = 11, n = 9, diagonal = 4;
  MatrixXd a = random_matrix(m, n, random);
  a.topLeftCorner(diagonal, diagonal) = VectorXd::LinSpaced(diagonal, -2, 1.5).asDiagonal();
  a.block(diagonal, 0, m - diagonal, diagonal).setZero();
  MatrixXd factored = a;
  std::vector<double> tau(n), norms(n);
  std::vector<int> permutation(n);
  ASSERT_EQ(
      householder_qr(MatrixRef(factored), tau.data(), permutation.data(), norms.data(), false, 0),
      n);
  for (int k = 0; k < diagonal; ++k) {
    EXPECT_EQ(tau[k], 0) << "column " << k;
    EXPECT_EQ(factored(k, k), a(k, k)) << "R keeps the entry, sign and all";
  }
  for (int k = diagonal; k < n; ++k) EXPECT_NE(tau[k], 0) << "column " << k;
  const MatrixXd q = orthogonal_factor(factored, tau, n);
  const MatrixXd r = factored.triangularView<Eigen::Upper>();
  EXPECT_LT((q.transpose() * q - MatrixXd::Identity(m, m)).norm(), 1e-14);
  EXPECT_LT((q * r - a).norm(), 1e-13 * a.norm());
}

// A dense matrix with column pivoting, as the Riccati elimination's rank-revealing QR: the
// permuted matrix is Q R, and a rank-deficient one stops at its rank.
TEST(HouseholderQr, PivotedFactorsRebuildThePermutedMatrixAndStopAtTheRank) {
  std::mt19937 random(11);
  const int m = 8, n = 10, rank = 5;
  const MatrixXd a = random_matrix(m, rank, random) * random_matrix(rank, n, random);
  MatrixXd factored = a;
  std::vector<double> tau(n), norms(n);
  std::vector<int> permutation(n);
  const int found = householder_qr(MatrixRef(factored), tau.data(), permutation.data(),
                                   norms.data(), true, 1e-10 * a.norm());
  ASSERT_EQ(found, rank);
  const MatrixXd q = orthogonal_factor(factored, tau, found);
  MatrixXd r = MatrixXd::Zero(m, n);
  r.topRows(found) = factored.topRows(found).triangularView<Eigen::Upper>();
  MatrixXd permuted(m, n);
  for (int j = 0; j < n; ++j) permuted.col(j) = a.col(permutation[j]);
  EXPECT_LT((q * r - permuted).norm(), 1e-12 * a.norm());
}

// The solves apply the reflectors to vectors by their own loop: the same as the matrix form
// applied to a one-column matrix, both ways (Q^T, then Q back).
TEST(HouseholderQr, VectorApplicationMatchesTheMatrixOne) {
  std::mt19937 random(3);
  const int m = 12, n = 7;
  MatrixXd factored = random_matrix(m, n, random);
  factored.col(0).tail(m - 1).setZero();  // one reflector skipped as well
  std::vector<double> tau(n), norms(n);
  std::vector<int> permutation(n);
  householder_qr(MatrixRef(factored), tau.data(), permutation.data(), norms.data(), false, 0);
  const VectorXd b = random_matrix(m, 1, random);
  VectorXd vector = b;
  MatrixXd matrix = b;
  std::vector<double> work(1);
  auto vector_block = vector.head(m);
  apply_qr_transpose(MatrixRef(factored), tau.data(), n, vector_block, work.data());
  apply_qr_transpose(MatrixRef(factored), tau.data(), n, matrix, work.data());
  EXPECT_LT((vector - matrix.col(0)).norm(), 1e-14 * b.norm());
  EXPECT_GT((vector - b).norm(), 0.1 * b.norm()) << "Q^T moved the vector";
  apply_qr(MatrixRef(factored), tau.data(), n, vector_block, work.data());
  EXPECT_LT((vector - b).norm(), 1e-14 * b.norm());
}

}  // namespace
}  // namespace torq::detail
