// Second derivatives against central differences of the analytical first derivatives.
#include "torq/algorithms/second_order_derivatives.hpp"

#include <gtest/gtest.h>

#include "support/finite_differences.hpp"
#include "support/robots.hpp"
#include "torq/algorithms/configuration.hpp"
#include "torq/algorithms/forward_dynamics_derivatives.hpp"

namespace torq {
namespace {

class SecondOrder : public ::testing::TestWithParam<test::TestRobot> {};

std::vector<Contact> tip_contacts(const Model<double>& model) {
  const int n = static_cast<int>(model.frames.size());
  return {{n - 1, ContactType::Point}, {n - 2, ContactType::Surface}};
}

// Splits z = (q, v, x, lambda) into its parts.
struct Arguments {
  VectorX<double> q, v, x, lambda;
};
Arguments split(const Model<double>& model, const VectorX<double>& z) {
  const int nq = model.nq, nv = model.nv;
  return {z.head(nq), z.segment(nq, nv), z.segment(nq + nv, nv), z.tail(z.size() - nq - 2 * nv)};
}
VectorX<double> join(const VectorX<double>& q, const VectorX<double>& v, const VectorX<double>& x,
                     const VectorX<double>& lambda) {
  VectorX<double> z(q.size() + v.size() + x.size() + lambda.size());
  z << q, v, x, lambda;
  return z;
}

TEST_P(SecondOrder, InverseDynamicsHessianMatchesDifferencesOfTheGradient) {
  const Model<double>& model = GetParam().model;
  const auto contacts = tip_contacts(model);
  Data<double> data(model);
  SecondOrderDerivatives second_order(model);
  std::mt19937 rng(101);
  const auto s = test::random_state(model, rng);
  const VectorX<double> lambda = VectorX<double>::Random(contact_dimension(contacts)) * 20;
  const VectorX<double> mu = VectorX<double>::Random(model.nv);
  // Gradient of mu^T ID with respect to z, from the analytical first derivatives.
  auto gradient = [&](const VectorX<double>& z) -> VectorX<double> {
    const Arguments x = split(model, z);
    inverse_dynamics_derivatives(model, data, x.q, x.v, x.x, contacts, x.lambda);
    MatrixX<double> JT(model.nv, x.lambda.size());
    contact_jacobian_transpose(model, data, contacts, JT);
    return join(data.dtau_dq.transpose() * mu, data.dtau_dv.transpose() * mu, data.mass_matrix * mu, -JT.transpose() * mu);
  };
  const VectorX<double> z = join(s.q, s.v, s.a, lambda);
  const MatrixX<double> expected = test::central_differences(gradient, z);
  const MatrixX<double>& H = second_order.inverse_dynamics_hessian(s.q, s.v, s.a, contacts, lambda, mu);
  EXPECT_TRUE(test::matches(H, expected, 1e-6));
  EXPECT_LT((H - H.transpose()).norm(), 1e-9 * (1 + H.norm()));
}

TEST_P(SecondOrder, ForwardDynamicsHessianMatchesDifferencesOfTheGradient) {
  const Model<double>& model = GetParam().model;
  const auto contacts = tip_contacts(model);
  Data<double> data(model);
  SecondOrderDerivatives second_order(model);
  std::mt19937 rng(102);
  const auto s = test::random_state(model, rng);
  const VectorX<double> lambda = VectorX<double>::Random(contact_dimension(contacts)) * 20;
  const VectorX<double> mu = VectorX<double>::Random(model.nv);
  auto gradient = [&](const VectorX<double>& z) -> VectorX<double> {
    const Arguments x = split(model, z);
    forward_dynamics_derivatives(model, data, x.q, x.v, x.x, contacts, x.lambda);
    MatrixX<double> ddq_dlambda(model.nv, x.lambda.size());
    forward_dynamics_contact_derivative(model, data, contacts, ddq_dlambda);
    return join(data.ddq_dq.transpose() * mu, data.ddq_dv.transpose() * mu, data.ddq_dtau.transpose() * mu,
                ddq_dlambda.transpose() * mu);
  };
  const VectorX<double> z = join(s.q, s.v, s.tau, lambda);
  const MatrixX<double> expected = test::central_differences(gradient, z);
  const MatrixX<double>& H = second_order.forward_dynamics_hessian(s.q, s.v, s.tau, contacts, lambda, mu);
  EXPECT_TRUE(test::matches(H, expected, 1e-6));
  EXPECT_LT((H - H.transpose()).norm(), 1e-9 * (1 + H.norm()));
}

TEST_P(SecondOrder, FrameHessiansMatchDifferencesOfTheGradient) {
  const Model<double>& model = GetParam().model;
  Data<double> data(model);
  SecondOrderDerivatives second_order(model);
  std::mt19937 rng(103);
  const auto s = test::random_state(model, rng);
  const Vector3<double> mu(0.3, -1.2, 0.7);
  Matrix6X<double> J6(6, model.nv);
  Matrix3X<double> D(3, model.nq);
  for (int f : {static_cast<int>(model.frames.size()) - 1, static_cast<int>(model.frames.size()) / 2}) {
    forward_kinematics(model, data, s.q);
    const Matrix3<double> reference =
        frame_placement(model, data, f).rotation * rotation_about_axis<double>(Vector3<double>(0, 0.6, 0.8), 0.5);
    auto position_gradient = [&](const VectorX<double>& q) -> VectorX<double> {
      compute_joint_jacobians(model, data, q);
      frame_position_derivative(model, data, q, f, J6, D);
      return D.transpose() * mu;
    };
    auto orientation_gradient = [&](const VectorX<double>& q) -> VectorX<double> {
      compute_joint_jacobians(model, data, q);
      frame_orientation_error_derivative(model, data, q, f, reference, J6, D);
      return D.transpose() * mu;
    };
    EXPECT_TRUE(test::matches(second_order.frame_position_hessian(s.q, f, mu),
                              test::central_differences(position_gradient, s.q), 1e-6));
    EXPECT_TRUE(test::matches(second_order.frame_orientation_error_hessian(s.q, f, reference, mu),
                              test::central_differences(orientation_gradient, s.q), 1e-6));
  }
}

TEST_P(SecondOrder, ConfigurationRateHessianMatchesDifferencesOfTheGradient) {
  const Model<double>& model = GetParam().model;
  SecondOrderDerivatives second_order(model);
  std::mt19937 rng(104);
  const auto s = test::random_state(model, rng);
  const VectorX<double> mu = VectorX<double>::Random(model.nq);
  auto gradient = [&](const VectorX<double>& z) -> VectorX<double> {
    const VectorX<double> q = z.head(model.nq), v = z.tail(model.nv);
    VectorX<double> g(model.nq + model.nv);
    g << configuration_rate_derivative(model, q, v).transpose() * mu, configuration_rate_matrix(model, q).transpose() * mu;
    return g;
  };
  VectorX<double> z(model.nq + model.nv);
  z << s.q, s.v;
  EXPECT_TRUE(test::matches(second_order.configuration_rate_hessian(s.q, s.v, mu), test::central_differences(gradient, z),
                            1e-6));
}

INSTANTIATE_TEST_SUITE_P(Robots, SecondOrder, ::testing::ValuesIn(test::robots_under_test()),
                         [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace torq
