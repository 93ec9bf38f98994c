#include "torq/algorithms/inverse_dynamics_derivatives.hpp"

#include <gtest/gtest.h>

#include "support/robots.hpp"

namespace torq {
namespace {

class InverseDynamicsDerivatives : public ::testing::TestWithParam<test::TestRobot> {};

// Central differences of f along each coordinate of x.
template <typename F>
MatrixX<double> central_differences(const F& f, const VectorX<double>& x, double h = 1e-6) {
  const VectorX<double> f0 = f(x);
  MatrixX<double> J(f0.size(), x.size());
  for (int k = 0; k < x.size(); ++k) {
    VectorX<double> xp = x, xm = x;
    xp[k] += h;
    xm[k] -= h;
    J.col(k) = (f(xp) - f(xm)) / (2 * h);
  }
  return J;
}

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
    const MatrixX<double> dq = central_differences([&](const VectorX<double>& x) { return id(x, s.v, s.a, lambda); }, s.q);
    const MatrixX<double> dv = central_differences([&](const VectorX<double>& x) { return id(s.q, x, s.a, lambda); }, s.v);
    const MatrixX<double> da = central_differences([&](const VectorX<double>& x) { return id(s.q, s.v, x, lambda); }, s.a);
    const MatrixX<double> dl =
        central_differences([&](const VectorX<double>& x) { return id(s.q, s.v, s.a, x); }, lambda);
    MatrixX<double> JT(model.nv, lambda.size());
    contact_jacobian_transpose(model, data, contacts, JT);
    const double scale = 1 + dq.norm();
    EXPECT_LT((data.dtau_dq - dq).norm(), 1e-6 * scale) << "dq\n" << (data.dtau_dq - dq);
    EXPECT_LT((data.dtau_dv - dv).norm(), 1e-6 * (1 + dv.norm())) << "dv\n" << (data.dtau_dv - dv);
    EXPECT_LT((data.mass_matrix - da).norm(), 1e-6 * (1 + da.norm()));
    EXPECT_LT((-JT - dl).norm(), 1e-6 * (1 + dl.norm()));
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, InverseDynamicsDerivatives, ::testing::ValuesIn(test::robots_under_test()),
                         [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace torq
