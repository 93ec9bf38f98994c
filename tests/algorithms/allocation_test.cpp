// The algorithms allocate nothing per call once the Data exists: counted by replacing the
// global operator new in this test binary.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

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

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace torq {
namespace {

TEST(Allocation, AlgorithmsDoNotAllocatePerCall) {
  for (const auto& robot : test::bundled_robots()) {
    const Model<double>& model = robot.model;
    Data<double> data(model);
    std::mt19937 rng(61);
    const auto s = test::random_state(model, rng);
    const std::vector<Contact> contacts = {
        {static_cast<int>(model.frames.size()) - 1, ContactType::Point}};
    const VectorX<double> lambda = VectorX<double>::Ones(3);
    Matrix6X<double> J(6, model.nv);

    const long before = g_allocations.load();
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
    EXPECT_EQ(g_allocations.load() - before, 0) << robot.name;
  }
}

// The Hessians of mu^T ID and mu^T FD are evaluated at every knot of every solver iteration:
// after a first call has sized their work space they allocate nothing, nor does the gradient
// they are built on. (The FD Hessian without contacts: dFD/dlambda goes through
// contact_jacobian_transpose, which has a Jacobian of its own.)
TEST(Allocation, GradientAndHessiansDoNotAllocatePerCall) {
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
    second_order.inverse_dynamics_hessian(s.q, s.v, s.a, contacts, lambda, s.v);
    second_order.forward_dynamics_hessian(s.q, s.v, s.tau, {}, VectorX<double>(), s.v);

    const long before = g_allocations.load();
    inverse_dynamics_gradient(model, data, s.q, s.v, s.a, contacts, lambda, s.v, gradient);
    second_order.inverse_dynamics_hessian(s.q, s.v, s.a, contacts, lambda, s.v);
    second_order.forward_dynamics_hessian(s.q, s.v, s.tau, {}, VectorX<double>(), s.v);
    EXPECT_EQ(g_allocations.load() - before, 0) << robot.name;
  }
}

}  // namespace
}  // namespace torq
