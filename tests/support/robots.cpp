#include "support/robots.hpp"

#include <sstream>

#include "torq/algorithms/configuration.hpp"

namespace torq::test {

const std::vector<TestRobot>& bundled_robots() {
  static const std::vector<TestRobot> robots = [] {
    std::vector<TestRobot> out;
    for (const auto& name : builtin_robot_names()) out.push_back({name, load_robot(name).model});
    return out;
  }();
  return robots;
}

std::string random_tree_urdf(int links, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), positive(0.1, 1.0);
  std::ostringstream urdf;
  urdf.precision(17);
  auto inertial = [&](std::ostream& out) {
    // A random positive-definite inertia satisfying the triangle inequality: a box of random
    // sides, rotated by a random rpy, offset by a random centre of mass.
    const double m = positive(rng) * 2, a = positive(rng), b = positive(rng), c = positive(rng);
    out << "<inertial><origin xyz=\"" << 0.1 * unit(rng) << " " << 0.1 * unit(rng) << " "
        << 0.1 * unit(rng) << "\" rpy=\"" << unit(rng) << " " << unit(rng) << " " << unit(rng)
        << "\"/><mass value=\"" << m << "\"/><inertia ixx=\"" << m * (b * b + c * c) / 12
        << "\" ixy=\"0\" ixz=\"0\" iyy=\"" << m * (a * a + c * c) / 12 << "\" iyz=\"0\" izz=\""
        << m * (a * a + b * b) / 12 << "\"/></inertial>";
  };
  urdf << "<robot name=\"random_tree_" << seed << "\">\n<link name=\"link0\">";
  inertial(urdf);
  urdf << "</link>\n";
  const char* types[] = {"revolute", "continuous", "prismatic", "fixed"};
  for (int i = 1; i < links; ++i) {
    const int parent = std::uniform_int_distribution<int>(0, i - 1)(rng);
    // Every type appears in the first four joints; after that types are random.
    const char* type = types[i <= 4 ? i - 1 : std::uniform_int_distribution<int>(0, 3)(rng)];
    urdf << "<link name=\"link" << i << "\">";
    inertial(urdf);
    urdf << "</link>\n<joint name=\"joint" << i << "\" type=\"" << type << "\"><parent link=\"link"
         << parent << "\"/><child link=\"link" << i << "\"/><origin xyz=\"" << 0.3 * unit(rng)
         << " " << 0.3 * unit(rng) << " " << 0.3 * unit(rng) << "\" rpy=\"" << unit(rng) << " "
         << unit(rng) << " " << unit(rng) << "\"/><axis xyz=\"" << unit(rng) << " " << unit(rng)
         << " " << unit(rng) << "\"/>"
         << "<limit lower=\"-2\" upper=\"2\" effort=\"50\" velocity=\"5\"/></joint>\n";
    if (i % 3 == 0) {
      // A frame-only link (no inertial) on a fixed joint, as URDFs use for tool frames.
      urdf << "<link name=\"tip" << i << "\"/><joint name=\"tip_joint" << i
           << "\" type=\"fixed\"><parent link=\"link" << i << "\"/><child link=\"tip" << i
           << "\"/><origin xyz=\"0.1 0.05 -0.02\" rpy=\"0.3 0.2 0.1\"/></joint>\n";
    }
  }
  urdf << "</robot>\n";
  return urdf.str();
}

std::vector<TestRobot> robots_under_test() {
  std::vector<TestRobot> robots = bundled_robots();
  for (unsigned seed : {1u, 2u}) {
    for (bool floating : {false, true}) {
      ModelOptions options;
      options.floating_base = floating;
      robots.push_back({"random_tree_" + std::to_string(seed) + (floating ? "_floating" : "_fixed"),
                        model_from_urdf_string(random_tree_urdf(9, seed), options)});
    }
  }
  return robots;
}

RandomState random_state(const Model<double>& model, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  auto random_vector = [&](int n) {
    VectorX<double> x(n);
    for (int k = 0; k < n; ++k) x[k] = unit(rng);
    return x;
  };
  return {random_configuration(model, rng), random_vector(model.nv), random_vector(model.nv),
          random_vector(model.nv) * 10.0};
}

}  // namespace torq::test
