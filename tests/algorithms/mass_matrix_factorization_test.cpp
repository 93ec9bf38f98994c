#include "torq/algorithms/mass_matrix_factorization.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include "support/robots.hpp"
#include "torq/algorithms/mass_matrix.hpp"
#include "torq/model/urdf.hpp"

namespace torq {
namespace {

class MassMatrixFactorization : public ::testing::TestWithParam<test::TestRobot> {};

TEST_P(MassMatrixFactorization, ReproducesTheMassMatrixAndSolvesWithIt) {
  const Model<double>& model = GetParam().model;
  Data<double> data(model);
  std::mt19937 rng(111);
  const auto s = test::random_state(model, rng);
  const MatrixX<double> M = mass_matrix(model, data, s.q);
  factorize_mass_matrix(model, data);
  // L: the lower triangle, nonzero only where a coordinate supports another.
  MatrixX<double> L = MatrixX<double>::Zero(model.nv, model.nv);
  for (int i = 0; i < model.nv; ++i) {
    L(i, i) = data.mass_matrix_ltl(i, i);
    for (int j = data.dof_parent[i]; j >= 0; j = data.dof_parent[j])
      L(i, j) = data.mass_matrix_ltl(i, j);
  }
  EXPECT_LT((L.transpose() * L - M).norm(), 1e-12 * M.norm());
  // M's entries between coordinates on different branches are zero, which L^T L respects.
  MatrixX<double> B = MatrixX<double>::Random(model.nv, 3);
  const MatrixX<double> expected = M.ldlt().solve(B);
  solve_with_mass_matrix(model, data, B);
  EXPECT_LT((B - expected).norm(), 1e-10 * (1 + expected.norm()));
}

// The factorization reads M's upper triangle alone: the factor from
// mass_matrix(q, Upper), the strict lower triangle filled with garbage, is the full one's.
TEST_P(MassMatrixFactorization, FactorizesFromTheUpperTriangleAlone) {
  const Model<double>& model = GetParam().model;
  Data<double> full(model), upper(model);
  std::mt19937 rng(114);
  const auto s = test::random_state(model, rng);
  mass_matrix(model, full, s.q);
  factorize_mass_matrix(model, full);
  upper.mass_matrix.setConstant(1e6);
  mass_matrix(model, upper, s.q, MassMatrixTriangles::Upper);
  factorize_mass_matrix(model, upper);
  for (int i = 0; i < model.nv; ++i)
    for (int j = i; j >= 0; j = full.dof_parent[j])
      EXPECT_EQ(upper.mass_matrix_ltl(i, j), full.mass_matrix_ltl(i, j)) << i << ", " << j;
}

/// The transposed solve, X^T <- X^T M^-1 for several matrices at once, against a dense
/// solve: dense right-hand sides, and ones with rows past each coordinate's subtree zero
/// (random matrices with that pattern, and the identity as such), one matrix a call and
/// several at once.
void expect_transposed_solve_matches(const Model<double>& model, std::mt19937& rng) {
  Data<double> data(model);
  const auto s = test::random_state(model, rng);
  const MatrixX<double> M = mass_matrix(model, data, s.q);
  factorize_mass_matrix(model, data);
  const int nv = model.nv;
  const auto solved_transposed = [&](const MatrixX<double>& Bt) -> MatrixX<double> {
    return M.ldlt().solve(Bt.transpose()).transpose();
  };
  MatrixX<double> dense = MatrixX<double>::Random(nv, nv);
  MatrixX<double> within_subtree = MatrixX<double>::Random(nv, nv);
  for (int i = 0; i < nv; ++i)
    for (int r = detail::dof_subtree_end(model, data, i); r < nv; ++r) within_subtree(r, i) = 0;
  const MatrixX<double> dense_expected = solved_transposed(dense);
  const MatrixX<double> within_expected = solved_transposed(within_subtree);
  MatrixX<double> identity = MatrixX<double>::Identity(nv, nv);
  MatrixX<double> within_subtree_together = within_subtree;
  MatrixX<double> identity_together = identity;
  const MatrixX<double> inverse = M.inverse();
  solve_transposed_with_mass_matrix(model, data, RightHandSides::Dense, dense);
  solve_transposed_with_mass_matrix(model, data, RightHandSides::WithinSubtree, within_subtree);
  solve_transposed_with_mass_matrix(model, data, RightHandSides::Identity, identity);
  // Both at once, as forward_dynamics_derivatives calls it.
  solve_transposed_with_mass_matrix(model, data,
                                    {RightHandSides::WithinSubtree, RightHandSides::Identity},
                                    within_subtree_together, identity_together);
  const double tolerance = 1e-10 * (1 + inverse.norm());
  EXPECT_LT((dense - dense_expected).norm(), tolerance * (1 + dense_expected.norm())) << nv;
  EXPECT_LT((within_subtree - within_expected).norm(), tolerance * (1 + within_expected.norm()))
      << nv;
  EXPECT_LT((identity - inverse).norm(), tolerance) << nv;
  EXPECT_LT((within_subtree_together - within_expected).norm(),
            tolerance * (1 + within_expected.norm()))
      << nv;
  EXPECT_LT((identity_together - inverse).norm(), tolerance) << nv;
}

TEST_P(MassMatrixFactorization, SolvesTransposedRightHandSidesInBlocks) {
  std::mt19937 rng(112);
  expect_transposed_solve_matches(GetParam().model, rng);
}

// Trees of every size from a few coordinates to several blocks of rows, so that each way a
// column splits into blocks and a partial last chunk (or none) is exercised.
TEST(MassMatrixFactorizationSizes, SolvesTransposedRightHandSidesOfEverySize) {
  std::mt19937 rng(113);
  for (int links = 2; links <= 48; ++links) {
    ModelOptions options;
    options.floating_base = links % 2 == 0;
    const Model<double> model =
        model_from_urdf_string(test::random_tree_urdf(links, 500 + links), options);
    expect_transposed_solve_matches(model, rng);
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, MassMatrixFactorization,
                         ::testing::ValuesIn(test::robots_under_test()),
                         [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace torq
