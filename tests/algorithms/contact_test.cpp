// Contact forces in the dynamics: the inverse- and forward-dynamics contact terms equal
// J^T lambda, computed from the frame Jacobians (a second, independent path).
#include "torq/algorithms/contact.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include "support/robots.hpp"
#include "torq/algorithms/forward_dynamics.hpp"
#include "torq/algorithms/inverse_dynamics.hpp"
#include "torq/algorithms/jacobian.hpp"
#include "torq/algorithms/mass_matrix.hpp"

namespace torq {
namespace {

class ContactForces : public ::testing::TestWithParam<test::TestRobot> {};

// Sum of J_i^T lambda_i with the conventions of FORMULATION.md.
VectorX<double> contact_generalized_force(const Model<double>& model, const VectorX<double>& q,
                                          const std::vector<Contact>& contacts,
                                          const VectorX<double>& lambda) {
  Data<double> data(model);
  compute_joint_jacobians(model, data, q);
  VectorX<double> total = VectorX<double>::Zero(model.nv);
  Matrix6X<double> J(6, model.nv);
  int k = 0;
  for (const Contact& c : contacts) {
    if (c.type == ContactType::Point) {
      frame_jacobian(model, data, c.frame, ReferenceFrame::LocalWorldAligned, J);
      total += J.topRows<3>().transpose() * lambda.segment<3>(k);
    } else {
      frame_jacobian(model, data, c.frame, ReferenceFrame::Local, J);
      total += J.transpose() * lambda.segment<6>(k);
    }
    k += c.dimension();
  }
  return total;
}

TEST_P(ContactForces, EnterTheDynamicsAsJacobianTransposeTimesLambda) {
  const Model<double>& model = GetParam().model;
  Data<double> data(model);
  std::mt19937 rng(31);
  // A point and a surface contact on the last two frames (tips of the tree).
  const int n = static_cast<int>(model.frames.size());
  const std::vector<Contact> contacts = {{n - 1, ContactType::Point},
                                         {n - 2, ContactType::Surface}};
  for (int trial = 0; trial < 5; ++trial) {
    const auto s = test::random_state(model, rng);
    VectorX<double> lambda = VectorX<double>::Random(contact_dimension(contacts)) * 20;
    const VectorX<double> Jt_lambda = contact_generalized_force(model, s.q, contacts, lambda);
    const VectorX<double> free = inverse_dynamics(model, data, s.q, s.v, s.a);
    const VectorX<double> with_contacts =
        inverse_dynamics(model, data, s.q, s.v, s.a, contacts, lambda);
    EXPECT_LT((with_contacts - (free - Jt_lambda)).norm(), 1e-9 * (1 + free.norm()));

    const MatrixX<double> M = mass_matrix(model, data, s.q);
    const VectorX<double> h = nonlinear_effects(model, data, s.q, s.v);
    const VectorX<double> expected = M.ldlt().solve(s.tau + Jt_lambda - h);
    const VectorX<double> ddq = forward_dynamics(model, data, s.q, s.v, s.tau, contacts, lambda);
    EXPECT_LT((ddq - expected).norm(), 1e-8 * (1 + expected.norm()));
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, ContactForces, ::testing::ValuesIn(test::robots_under_test()),
                         [](const auto& info) { return info.param.name; });

TEST(ContactForces, WrongLambdaSizeIsAnError) {
  const Model<double>& model = test::bundled_robots()[1].model;
  Data<double> data(model);
  const std::vector<Contact> contacts = {{model.frame_index("LF_FOOT"), ContactType::Point}};
  const VectorX<double> zero = VectorX<double>::Zero(model.nv);
  EXPECT_THROW(inverse_dynamics(model, data, VectorX<double>::Zero(model.nq), zero, zero, contacts,
                                VectorX<double>::Zero(6)),
               std::invalid_argument);
}

}  // namespace
}  // namespace torq
