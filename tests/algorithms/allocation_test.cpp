// The algorithms allocate nothing per call once the Data exists: counted by interposing the
// C library's allocator (support/allocation_count.hpp).
#include <gtest/gtest.h>

#include "support/allocation_count.hpp"
#include "support/robots.hpp"
#include "torq/algorithms/center_of_mass.hpp"
#include "torq/algorithms/energy.hpp"
#include "torq/algorithms/forward_dynamics.hpp"
#include "torq/algorithms/forward_dynamics_derivatives.hpp"
#include "torq/algorithms/inverse_dynamics.hpp"
#include "torq/algorithms/inverse_dynamics_gradient.hpp"
#include "torq/algorithms/jacobian.hpp"
#include "torq/algorithms/mass_matrix.hpp"
#include "torq/algorithms/second_order_derivatives.hpp"

namespace torq {
namespace {

TEST(Allocation, AlgorithmsDoNotAllocatePerCall) {
  if (!test::allocations_counted()) GTEST_SKIP() << "malloc is AddressSanitizer's here";
  for (const auto& robot : test::bundled_robots()) {
    const Model<double>& model = robot.model;
    Data<double> data(model);
    std::mt19937 rng(61);
    const auto s = test::random_state(model, rng);
    const std::vector<Contact> contacts = {
        {static_cast<int>(model.frames.size()) - 1, ContactType::Point}};
    const VectorX<double> lambda = VectorX<double>::Ones(3);
    Matrix6X<double> J(6, model.nv);

    const long before = test::allocation_count();
    forward_kinematics(model, data, s.q);
    update_frame_placements(model, data);
    compute_joint_jacobians(model, data, s.q);
    frame_jacobian(model, data, 0, ReferenceFrame::LocalWorldAligned, J);
    inverse_dynamics(model, data, s.q, s.v, s.a);
    inverse_dynamics(model, data, s.q, s.v, s.a, contacts, lambda);
    forward_dynamics(model, data, s.q, s.v, s.tau);
    forward_dynamics(model, data, s.q, s.v, s.tau, contacts, lambda);
    mass_matrix(model, data, s.q);
    nonlinear_effects(model, data, s.q, s.v);
    gravity_terms(model, data, s.q);
    center_of_mass(model, data, s.q);
    kinetic_energy(model, data, s.q, s.v);
    potential_energy(model, data, s.q);
    inverse_dynamics_derivatives(model, data, s.q, s.v, s.a, contacts, lambda);
    forward_dynamics_derivatives(model, data, s.q, s.v, s.tau, contacts, lambda);
    EXPECT_EQ(test::allocation_count() - before, 0) << robot.name;
  }
}

// The Hessians of mu^T ID, mu^T FD, of frame positions and orientation errors and of
// mu^T G(q) v are evaluated at every knot of every solver iteration: after a first call has
// sized their work space they allocate nothing, with contacts or without, nor does the
// gradient they are built on.
TEST(Allocation, GradientAndHessiansDoNotAllocatePerCall) {
  if (!test::allocations_counted()) GTEST_SKIP() << "malloc is AddressSanitizer's here";
  for (const auto& robot : test::bundled_robots()) {
    const Model<double>& model = robot.model;
    Data<double> data(model);
    SecondOrderDerivatives second_order(model);
    std::mt19937 rng(62);
    const auto s = test::random_state(model, rng);
    const std::vector<Contact> contacts = {
        {static_cast<int>(model.frames.size()) - 1, ContactType::Point},
        {static_cast<int>(model.frames.size()) - 2, ContactType::Surface}};
    const VectorX<double> lambda = VectorX<double>::Ones(9);
    VectorX<double> gradient(model.nq + 2 * model.nv + 9);
    const int frame = static_cast<int>(model.frames.size()) - 1;
    const Vector3<double> weights(0.3, -0.4, 1.0);
    const Matrix3<double> reference = Matrix3<double>::Identity();
    const VectorX<double> no_forces;
    SecondOrderDerivatives in_flight(model);  // no contacts: other sizes of work space
    const auto every_hessian = [&] {
      second_order.inverse_dynamics_hessian(s.q, s.v, s.a, contacts, lambda, s.v);
      second_order.forward_dynamics_hessian(s.q, s.v, s.tau, contacts, lambda, s.v);
      second_order.frame_position_hessian(s.q, frame, weights);
      second_order.frame_orientation_error_hessian(s.q, frame, reference, weights);
      second_order.configuration_rate_hessian(s.q, s.v, s.q);
      in_flight.inverse_dynamics_hessian(s.q, s.v, s.a, {}, no_forces, s.v);
      in_flight.forward_dynamics_hessian(s.q, s.v, s.tau, {}, no_forces, s.v);
    };
    every_hessian();

    const long before = test::allocation_count();
    inverse_dynamics_gradient(model, data, s.q, s.v, s.a, contacts, lambda, s.v, gradient);
    every_hessian();
    EXPECT_EQ(test::allocation_count() - before, 0) << robot.name;
  }
}

}  // namespace
}  // namespace torq
