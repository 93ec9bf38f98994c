#pragma once
// Shared fixtures for the tests: the bundled robots and random kinematic trees.
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include "torq/model/robot_library.hpp"

namespace torq::test {

/// A robot under test: a name for messages and its model.
struct TestRobot {
  std::string name;
  Model<double> model;
};

/// GoogleTest prints a robot parameter by its name.
inline void PrintTo(const TestRobot& robot, std::ostream* out) { *out << robot.name; }

/// The three bundled robots with their default options.
const std::vector<TestRobot>& bundled_robots();

/// URDF text of a random tree with `links` links and every joint type (revolute,
/// continuous, prismatic, fixed), random axes, placements and inertias.
std::string random_tree_urdf(int links, unsigned seed);

/// The bundled robots plus random trees with fixed and floating bases.
std::vector<TestRobot> robots_under_test();

/// Random state (q, v, a, tau of size nv) within the model's limits.
struct RandomState {
  VectorX<double> q, v, a, tau;
};
RandomState random_state(const Model<double>& model, std::mt19937& rng);

}  // namespace torq::test
