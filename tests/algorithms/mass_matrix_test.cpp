#include "torq/algorithms/mass_matrix.hpp"

#include <gtest/gtest.h>

#include "support/robots.hpp"
#include "torq/algorithms/forward_dynamics.hpp"

namespace torq {
namespace {

class MassMatrix : public ::testing::TestWithParam<test::TestRobot> {};

/// Whether coordinates i and j lie on one branch of the tree (one supports the other).
bool on_one_branch(const Data<double>& data, int i, int j) {
  if (i > j) std::swap(i, j);
  for (int k = j; k >= 0; k = data.dof_parent[k])
    if (k == i) return true;
  return false;
}

// The upper triangle alone: the same entries as the full matrix, and nothing written below
// the diagonal or between branches (entries a caller may keep for itself).
TEST_P(MassMatrix, UpperTriangleMatchesTheFullMatrixAndWritesNothingElse) {
  const Model<double>& model = GetParam().model;
  Data<double> full_data(model), data(model);
  std::mt19937 rng(121);
  for (int trial = 0; trial < 3; ++trial) {
    const auto s = test::random_state(model, rng);
    const MatrixX<double> full = mass_matrix(model, full_data, s.q);
    constexpr double kUntouched = 12345.0;
    data.mass_matrix.setConstant(kUntouched);
    const MatrixX<double>& upper = mass_matrix(model, data, s.q, MassMatrixTriangles::Upper);
    for (int j = 0; j < model.nv; ++j)
      for (int i = 0; i < model.nv; ++i) {
        const double expected = i <= j && on_one_branch(data, i, j) ? full(i, j) : kUntouched;
        EXPECT_EQ(upper(i, j), expected) << i << ", " << j;
        if (!on_one_branch(data, i, j)) {
          EXPECT_EQ(full(i, j), 0.0) << i << ", " << j;
        }
      }
  }
}

// The composite-inertia pass alone, on the placements another algorithm computed (here
// forward dynamics), gives the same matrix as mass_matrix(q).
TEST_P(MassMatrix, CompositeInertiaPassReusesTheKinematicsInData) {
  const Model<double>& model = GetParam().model;
  Data<double> reference(model), data(model);
  std::mt19937 rng(122);
  const auto s = test::random_state(model, rng);
  const MatrixX<double> expected = mass_matrix(model, reference, s.q);
  forward_dynamics(model, data, s.q, s.v, s.tau);
  const MatrixX<double>& M = mass_matrix_from_kinematics(model, data, MassMatrixTriangles::Both);
  EXPECT_LT((M - expected).norm(), 1e-13 * expected.norm());
}

INSTANTIATE_TEST_SUITE_P(Robots, MassMatrix, ::testing::ValuesIn(test::robots_under_test()),
                         [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace torq
