#include "torq/algorithms/inverse_dynamics_derivatives.hpp"

#include <gtest/gtest.h>

#include "support/finite_differences.hpp"
#include "support/robots.hpp"

namespace torq {
namespace {

class InverseDynamicsDerivatives : public ::testing::TestWithParam<test::TestRobot> {};

TEST_P(InverseDynamicsDerivatives, MatchCentralDifferences) {
  const Model<double>& model = GetParam().model;
  Data<double> data(model), fd_data(model);
  std::mt19937 rng(71);
  const int n = static_cast<int>(model.frames.size());
  const std::vector<Contact> contacts = {{n - 1, ContactType::Point}, {n - 2, ContactType::Surface}};
  for (int trial = 0; trial < 3; ++trial) {
    const auto s = test::random_state(model, rng);
    const VectorX<double> lambda = VectorX<double>::Random(contact_dimension(contacts)) * 20;
    inverse_dynamics_derivatives(model, data, s.q, s.v, s.a, contacts, lambda);
    auto id = [&](const VectorX<double>& q, const VectorX<double>& v, const VectorX<double>& a,
                  const VectorX<double>& l) -> VectorX<double> {
      return inverse_dynamics(model, fd_data, q, v, a, contacts, l);
    };
    using test::central_differences;
    const MatrixX<double> dq = central_differences([&](const VectorX<double>& x) { return id(x, s.v, s.a, lambda); }, s.q);
    const MatrixX<double> dv = central_differences([&](const VectorX<double>& x) { return id(s.q, x, s.a, lambda); }, s.v);
    const MatrixX<double> da = central_differences([&](const VectorX<double>& x) { return id(s.q, s.v, x, lambda); }, s.a);
    const MatrixX<double> dl =
        central_differences([&](const VectorX<double>& x) { return id(s.q, s.v, s.a, x); }, lambda);
    MatrixX<double> JT(model.nv, lambda.size());
    contact_jacobian_transpose(model, data, contacts, JT);
    EXPECT_TRUE(test::matches(data.dtau_dq, dq, 1e-6)) << "dq";
    EXPECT_TRUE(test::matches(data.dtau_dv, dv, 1e-6)) << "dv";
    EXPECT_TRUE(test::matches(data.mass_matrix, da, 1e-6)) << "da";
    EXPECT_TRUE(test::matches(-JT, dl, 1e-6)) << "dlambda";
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, InverseDynamicsDerivatives, ::testing::ValuesIn(test::robots_under_test()),
                         [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace torq
