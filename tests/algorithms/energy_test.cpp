// Energy identities: T = 1/2 v^T M v, dV/dt = g(q)^T v, and the power balance
// d/dt (T + V) = v^T (tau + J^T lambda) along a simulated motion.
#include "torq/algorithms/energy.hpp"

#include <gtest/gtest.h>

#include "support/robots.hpp"
#include "torq/algorithms/center_of_mass.hpp"
#include "torq/algorithms/configuration.hpp"
#include "torq/algorithms/forward_dynamics.hpp"
#include "torq/algorithms/inverse_dynamics.hpp"
#include "torq/algorithms/jacobian.hpp"
#include "torq/algorithms/mass_matrix.hpp"

namespace torq {
namespace {

class Energy : public ::testing::TestWithParam<test::TestRobot> {};

TEST_P(Energy, KineticEnergyIsHalfVTransposeMV) {
  const Model<double>& model = GetParam().model;
  Data<double> data(model);
  std::mt19937 rng(41);
  for (int trial = 0; trial < 5; ++trial) {
    const auto s = test::random_state(model, rng);
    const double expected = 0.5 * s.v.dot(mass_matrix(model, data, s.q) * s.v);
    EXPECT_NEAR(kinetic_energy(model, data, s.q, s.v), expected, 1e-12 * (1 + expected));
  }
}

TEST_P(Energy, GravityTermsAreTheGradientOfPotentialEnergy) {
  const Model<double>& model = GetParam().model;
  Data<double> data(model);
  std::mt19937 rng(42);
  const double h = 1e-6;
  for (int trial = 0; trial < 5; ++trial) {
    const auto s = test::random_state(model, rng);
    const VectorX<double> qdot = configuration_rate(model, s.q, s.v);
    const double V_plus = potential_energy(model, data, VectorX<double>(s.q + h * qdot));
    const double V_minus = potential_energy(model, data, VectorX<double>(s.q - h * qdot));
    const double expected = gravity_terms(model, data, s.q).dot(s.v);
    EXPECT_NEAR((V_plus - V_minus) / (2 * h), expected, 1e-6 * (1 + std::abs(expected)));
  }
}

TEST_P(Energy, PotentialEnergyIsWeightTimesCentreOfMassHeight) {
  const Model<double>& model = GetParam().model;
  Data<double> data(model);
  std::mt19937 rng(43);
  const auto s = test::random_state(model, rng);
  const double mass = model.total_mass() - model.inertias[0].mass;
  const double height = center_of_mass(model, data, s.q).z();
  EXPECT_NEAR(potential_energy(model, data, s.q), mass * 9.81 * height, 1e-10 * (1 + mass));
}

// State of the simulated motion: q, v and the work W done by tau and the contact forces.
struct State {
  VectorX<double> q, v;
  double work;
};

TEST_P(Energy, PowerBalanceHoldsAlongASimulatedMotion) {
  const Model<double>& model = GetParam().model;
  Data<double> data(model);
  std::mt19937 rng(44);
  const auto s = test::random_state(model, rng);
  const int n = static_cast<int>(model.frames.size());
  const std::vector<Contact> contacts = {{n - 1, ContactType::Point},
                                         {n - 2, ContactType::Surface}};
  const VectorX<double> lambda = VectorX<double>::Random(contact_dimension(contacts)) * 5;
  const VectorX<double> tau = s.tau * 0.2;
  Matrix6X<double> J(6, model.nv);

  // Time derivative of the state.
  auto derivative = [&](const State& x) {
    const VectorX<double> vdot = forward_dynamics(model, data, x.q, x.v, tau, contacts, lambda);
    compute_joint_jacobians(model, data, x.q);
    double power = x.v.dot(tau);
    int k = 0;
    for (const Contact& c : contacts) {
      const bool point = c.type == ContactType::Point;
      frame_jacobian(model, data, c.frame,
                     point ? ReferenceFrame::LocalWorldAligned : ReferenceFrame::Local, J);
      power += point ? lambda.segment<3>(k).dot(J.topRows<3>() * x.v)
                     : lambda.segment<6>(k).dot(J * x.v);
      k += c.dimension();
    }
    return State{configuration_rate(model, x.q, x.v), vdot, power};
  };
  auto step = [](const State& x, const State& dx, double h) {
    return State{x.q + h * dx.q, x.v + h * dx.v, x.work + h * dx.work};
  };
  auto energy = [&](const State& x) {
    return kinetic_energy(model, data, x.q, x.v) + potential_energy(model, data, x.q);
  };

  State x{s.q, s.v * 0.5, 0.0};
  const double E0 = energy(x);
  const double h = 1e-3;
  for (int i = 0; i < 300; ++i) {  // classical Runge-Kutta 4
    const State k1 = derivative(x);
    const State k2 = derivative(step(x, k1, h / 2));
    const State k3 = derivative(step(x, k2, h / 2));
    const State k4 = derivative(step(x, k3, h));
    x = State{x.q + h / 6 * (k1.q + 2 * k2.q + 2 * k3.q + k4.q),
              x.v + h / 6 * (k1.v + 2 * k2.v + 2 * k3.v + k4.v),
              x.work + h / 6 * (k1.work + 2 * k2.work + 2 * k3.work + k4.work)};
  }
  const double energy_change = energy(x) - E0;
  EXPECT_GT(std::abs(energy_change), 1e-3) << "the motion should exchange energy";
  EXPECT_NEAR(energy_change, x.work, 1e-6 * (1 + std::abs(x.work)));
}

INSTANTIATE_TEST_SUITE_P(Robots, Energy, ::testing::ValuesIn(test::robots_under_test()),
                         [](const auto& info) { return info.param.name; });

TEST(FloatingBase, BaseBlockOfTheMassMatrixHoldsTheTotalMass) {
  for (const auto& robot : test::robots_under_test()) {
    if (!robot.model.floating_base) continue;
    Data<double> data(robot.model);
    std::mt19937 rng(45);
    const auto s = test::random_state(robot.model, rng);
    const double mass = robot.model.total_mass();
    const MatrixX<double> M = mass_matrix(robot.model, data, s.q);
    EXPECT_LT((M.topLeftCorner<3, 3>() - mass * Matrix3<double>::Identity()).norm(), 1e-10 * mass)
        << robot.name;
    // Gravity on the base: the weight, along world z (v_B is in world axes).
    const VectorX<double> g = gravity_terms(robot.model, data, s.q);
    EXPECT_LT((g.head<3>() - Vector3<double>(0, 0, 9.81 * mass)).norm(), 1e-10 * mass)
        << robot.name;
  }
}

}  // namespace
}  // namespace torq
