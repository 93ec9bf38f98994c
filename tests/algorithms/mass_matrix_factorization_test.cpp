#include "torq/algorithms/mass_matrix_factorization.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include "support/robots.hpp"
#include "torq/algorithms/mass_matrix.hpp"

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
    for (int j = data.dof_parent[i]; j >= 0; j = data.dof_parent[j]) L(i, j) = data.mass_matrix_ltl(i, j);
  }
  EXPECT_LT((L.transpose() * L - M).norm(), 1e-12 * M.norm());
  // M's entries between coordinates on different branches are zero, which L^T L respects.
  MatrixX<double> B = MatrixX<double>::Random(model.nv, 3);
  const MatrixX<double> expected = M.ldlt().solve(B);
  solve_with_mass_matrix(model, data, B);
  EXPECT_LT((B - expected).norm(), 1e-10 * (1 + expected.norm()));
}

INSTANTIATE_TEST_SUITE_P(Robots, MassMatrixFactorization, ::testing::ValuesIn(test::robots_under_test()),
                         [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace torq
