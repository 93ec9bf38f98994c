// The in-place products with G(q) (configuration.hpp), which skip its identity part, against
// the dense matrix G(q) itself, on robots with both base types.
#include "torq/algorithms/configuration.hpp"

#include <gtest/gtest.h>

#include "support/robots.hpp"

namespace torq {
namespace {

class ConfigurationRate : public ::testing::TestWithParam<test::TestRobot> {};

TEST_P(ConfigurationRate, InPlaceProductsMatchTheDenseMatrix) {
  const Model<double>& model = GetParam().model;
  std::mt19937 rng(17);
  const auto s = test::random_state(model, rng);
  const double h = 0.03, tolerance = 1e-13;
  const MatrixX<double> G = configuration_rate_matrix(model, s.q);

  const MatrixX<double> D = MatrixX<double>::Random(model.nv, 5);
  MatrixX<double> product(model.nq, 5);
  configuration_rate_matrix_product(model, s.q, h, D, product);
  EXPECT_LT((product - h * G * D).norm(), tolerance * (1 + (G * D).norm()));

  const VectorX<double> mu = VectorX<double>::Random(model.nq);
  const VectorX<double> start = VectorX<double>::Random(model.nv);
  VectorX<double> transposed = start;
  add_configuration_rate_transpose_product(model, s.q, h, mu, transposed);
  EXPECT_LT((transposed - (start + h * G.transpose() * mu)).norm(), tolerance * (1 + mu.norm()));

  VectorX<double> next(model.nq);
  integrate_into(model, s.q, s.v, h, next);
  EXPECT_LT((next - (s.q + h * G * s.v)).norm(), tolerance * (1 + s.q.norm()));
  EXPECT_EQ(integrate(model, s.q, s.v, h), next);
  EXPECT_LT((configuration_rate(model, s.q, s.v) - G * s.v).norm(), tolerance * (1 + s.v.norm()));
}

INSTANTIATE_TEST_SUITE_P(Robots, ConfigurationRate, ::testing::ValuesIn(test::robots_under_test()),
                         [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace torq
