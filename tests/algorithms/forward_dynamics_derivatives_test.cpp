#include "torq/algorithms/forward_dynamics_derivatives.hpp"

#include <gtest/gtest.h>

#include "support/finite_differences.hpp"
#include "support/robots.hpp"

namespace torq {
namespace {

class ForwardDynamicsDerivatives : public ::testing::TestWithParam<test::TestRobot> {};

TEST_P(ForwardDynamicsDerivatives, MatchCentralDifferences) {
  const Model<double>& model = GetParam().model;
  Data<double> data(model), fd_data(model);
  std::mt19937 rng(81);
  const int n = static_cast<int>(model.frames.size());
  const std::vector<Contact> contacts = {{n - 1, ContactType::Point}, {n - 2, ContactType::Surface}};
  for (int trial = 0; trial < 3; ++trial) {
    const auto s = test::random_state(model, rng);
    const VectorX<double> lambda = VectorX<double>::Random(contact_dimension(contacts)) * 20;
    forward_dynamics_derivatives(model, data, s.q, s.v, s.tau, contacts, lambda);
    auto fd = [&](const VectorX<double>& q, const VectorX<double>& v, const VectorX<double>& tau,
                  const VectorX<double>& l) -> VectorX<double> {
      return forward_dynamics(model, fd_data, q, v, tau, contacts, l);
    };
    using test::central_differences;
    const MatrixX<double> dq = central_differences([&](const auto& x) { return fd(x, s.v, s.tau, lambda); }, s.q);
    const MatrixX<double> dv = central_differences([&](const auto& x) { return fd(s.q, x, s.tau, lambda); }, s.v);
    const MatrixX<double> dtau = central_differences([&](const auto& x) { return fd(s.q, s.v, x, lambda); }, s.tau);
    const MatrixX<double> dl = central_differences([&](const auto& x) { return fd(s.q, s.v, s.tau, x); }, lambda);
    MatrixX<double> ddq_dlambda(model.nv, lambda.size());
    forward_dynamics_contact_derivative(model, data, contacts, ddq_dlambda);
    EXPECT_TRUE(test::matches(data.ddq_dq, dq, 1e-6)) << "dq";
    EXPECT_TRUE(test::matches(data.ddq_dv, dv, 1e-6)) << "dv";
    EXPECT_TRUE(test::matches(data.ddq_dtau, dtau, 1e-6)) << "dtau";
    EXPECT_TRUE(test::matches(ddq_dlambda, dl, 1e-6)) << "dlambda";
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, ForwardDynamicsDerivatives, ::testing::ValuesIn(test::robots_under_test()),
                         [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace torq
