// Physical and algebraic identities that tie the dynamics algorithms to each other, on the
// bundled robots and on random trees with every joint type and both base types.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "support/robots.hpp"
#include "torq/algorithms/configuration.hpp"
#include "torq/algorithms/forward_dynamics.hpp"
#include "torq/algorithms/forward_dynamics_derivatives.hpp"
#include "torq/algorithms/inverse_dynamics.hpp"
#include "torq/algorithms/mass_matrix.hpp"

namespace torq {
namespace {

class DynamicsIdentities : public ::testing::TestWithParam<test::TestRobot> {};

double relative_error(const VectorX<double>& a, const VectorX<double>& b) {
  return (a - b).norm() / std::max(1.0, b.norm());
}

TEST_P(DynamicsIdentities, ForwardDynamicsInvertsInverseDynamics) {
  const Model<double>& model = GetParam().model;
  Data<double> data(model);
  std::mt19937 rng(7);
  for (int trial = 0; trial < 10; ++trial) {
    const auto s = test::random_state(model, rng);
    const VectorX<double> tau = inverse_dynamics(model, data, s.q, s.v, s.a);
    const VectorX<double> a = forward_dynamics(model, data, s.q, s.v, tau);
    EXPECT_LT(relative_error(a, s.a), 1e-9) << "trial " << trial;
  }
}

TEST_P(DynamicsIdentities, MassMatrixAndNonlinearEffectsReproduceInverseDynamics) {
  const Model<double>& model = GetParam().model;
  Data<double> data(model);
  std::mt19937 rng(8);
  for (int trial = 0; trial < 10; ++trial) {
    const auto s = test::random_state(model, rng);
    const MatrixX<double> M = mass_matrix(model, data, s.q);
    const VectorX<double> h = nonlinear_effects(model, data, s.q, s.v);
    const VectorX<double> tau = inverse_dynamics(model, data, s.q, s.v, s.a);
    EXPECT_LT(relative_error(M * s.a + h, tau), 1e-10) << "trial " << trial;
    // Column k of M is ID(q, 0, e_k) - g(q).
    const VectorX<double> g = gravity_terms(model, data, s.q);
    for (int k = 0; k < model.nv; ++k) {
      const VectorX<double> column =
          inverse_dynamics(model, data, s.q, VectorX<double>::Zero(model.nv),
                           VectorX<double>::Unit(model.nv, k)) -
          g;
      EXPECT_LT(relative_error(column, M.col(k)), 1e-10) << "column " << k;
    }
  }
}

TEST_P(DynamicsIdentities, MassMatrixIsSymmetricPositiveDefinite) {
  const Model<double>& model = GetParam().model;
  Data<double> data(model);
  std::mt19937 rng(9);
  for (int trial = 0; trial < 10; ++trial) {
    const auto s = test::random_state(model, rng);
    const MatrixX<double> M = mass_matrix(model, data, s.q);
    EXPECT_LT((M - M.transpose()).norm(), 1e-12 * M.norm());
    const Eigen::SelfAdjointEigenSolver<MatrixX<double>> eig(M);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0) << "trial " << trial;
  }
}

TEST_P(DynamicsIdentities, ForwardDynamicsSolvesTheEquationsOfMotion) {
  const Model<double>& model = GetParam().model;
  Data<double> data(model);
  std::mt19937 rng(10);
  for (int trial = 0; trial < 5; ++trial) {
    const auto s = test::random_state(model, rng);
    const MatrixX<double> M = mass_matrix(model, data, s.q);
    const VectorX<double> h = nonlinear_effects(model, data, s.q, s.v);
    const VectorX<double> expected = M.ldlt().solve(s.tau - h);
    EXPECT_LT(relative_error(forward_dynamics(model, data, s.q, s.v, s.tau), expected), 1e-9);
  }
}

// forward_dynamics_derivatives computes ddq from the factor of M and the bias forces, not
// by the articulated-body algorithm: both agree, with contact forces and without.
TEST_P(DynamicsIdentities, ForwardDynamicsDerivativesReturnForwardDynamics) {
  const Model<double>& model = GetParam().model;
  Data<double> data(model), reference(model);
  std::mt19937 rng(11);
  const int n = static_cast<int>(model.frames.size());
  const std::vector<Contact> contacts = {{n - 1, ContactType::Point},
                                         {n - 2, ContactType::Surface}};
  for (int trial = 0; trial < 5; ++trial) {
    const auto s = test::random_state(model, rng);
    const VectorX<double> lambda = VectorX<double>::Random(contact_dimension(contacts)) * 20;
    forward_dynamics_derivatives(model, data, s.q, s.v, s.tau, {}, VectorX<double>());
    EXPECT_LT(relative_error(data.ddq, forward_dynamics(model, reference, s.q, s.v, s.tau)), 1e-9);
    forward_dynamics_derivatives(model, data, s.q, s.v, s.tau, contacts, lambda);
    EXPECT_LT(relative_error(data.ddq,
                             forward_dynamics(model, reference, s.q, s.v, s.tau, contacts, lambda)),
              1e-9);
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, DynamicsIdentities, ::testing::ValuesIn(test::robots_under_test()),
                         [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace torq
