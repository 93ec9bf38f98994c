// The clearance constraint: its candidate points against the shapes they stand for (a box's
// corners, a sphere's centre, a prism that contains a cylinder and is at most 8.3 % of its
// radius lower), its rows against the heights of those points by forward kinematics, and
// how a transcription places its rows (inequalities of one knot each, the last knot implied
// by the one before it, unknown frames named). Its derivatives are checked with every other
// block's (transcription_derivatives_test.cpp, ipopt_adapter_test.cpp).
#include "torq/transcription/clearance_constraint.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "torq/algorithms/kinematics.hpp"
#include "torq/common/error.hpp"
#include "torq/model/robot_library.hpp"
#include "torq/transcription/transcription.hpp"
#include "transcription/test_problems.hpp"

namespace torq {
namespace {

Matrix3<double> random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> normal;
  Eigen::Quaterniond q(normal(rng), normal(rng), normal(rng), normal(rng));
  return q.normalized().toRotationMatrix();
}

TEST(ClearancePoints, AreABoxsCornersAndASpheresCentreWithItsRadius) {
  VisualShape box, sphere;
  box.size = {0.2, 0.4, 0.6};
  box.origin = {Matrix3<double>(Eigen::AngleAxisd(0.3, Vector3<double>::UnitX())),
                Vector3<double>(1, 2, 3)};
  sphere.type = ShapeType::Sphere;
  sphere.radius = 0.05;
  sphere.origin.translation = {0, 0, -0.5};
  const std::vector<ClearancePoint> points = clearance_points({box, sphere, box});
  ASSERT_EQ(points.size(), 9u) << "8 corners, the centre, no repeats of the second box";
  for (int i = 0; i < 8; ++i) {
    const Vector3<double> local = box.origin.act_inverse(points[i].position);
    EXPECT_TRUE(local.cwiseAbs().isApprox(box.size / 2, 1e-12)) << local.transpose();
    EXPECT_EQ(points[i].radius, 0);
  }
  EXPECT_TRUE(points[8].position.isApprox(Vector3<double>(0, 0, -0.5)));
  EXPECT_EQ(points[8].radius, 0.05);

  VisualShape mesh;
  mesh.type = ShapeType::Mesh;
  EXPECT_TRUE(clearance_points({mesh}).empty()) << "a mesh is not read: the frame's origin";
}

TEST(ClearancePoints, OfACylinderAreAPrismThatContainsItAndIsAtMostSlightlyLower) {
  VisualShape cylinder;
  cylinder.type = ShapeType::Cylinder;
  cylinder.radius = 0.05;
  cylinder.length = 0.3;
  std::mt19937 rng(3);
  for (int trial = 0; trial < 200; ++trial) {
    cylinder.origin = {random_rotation(rng), Vector3<double>(0.1, -0.2, 0.4)};
    if (trial == 0) cylinder.origin.rotation.setIdentity();  // level discs
    const std::vector<ClearancePoint> points = clearance_points({cylinder});
    ASSERT_EQ(points.size(), 16u);
    double lowest_vertex = 1e9;
    for (const ClearancePoint& point : points)
      lowest_vertex = std::min(lowest_vertex, point.position.z());
    // The cylinder's lowest point, exactly: the centre, down half the length along the axis
    // and the radius across it.
    const double a_z = cylinder.origin.rotation(2, 2);
    const double lowest = cylinder.origin.translation.z() - cylinder.length / 2 * std::abs(a_z) -
                          cylinder.radius * std::sqrt(std::max(0.0, 1 - a_z * a_z));
    EXPECT_LE(lowest_vertex, lowest + 1e-12) << "trial " << trial;
    EXPECT_GE(lowest_vertex, lowest - 0.083 * cylinder.radius) << "trial " << trial;
  }
}

TEST(ClearancePoints, DropTheVerticesInsideTheHullUpTo128AndKeepEveryOneBeyond) {
  VisualShape outer, inner;
  outer.size = {1, 1, 1};
  inner.size = {0.2, 0.3, 0.4};
  inner.origin = {Matrix3<double>(Eigen::AngleAxisd(0.4, Vector3<double>(1, 2, 3).normalized())),
                  Vector3<double>(0.1, -0.1, 0.05)};
  // A box inside another: its corners are never the lowest point.
  const std::vector<ClearancePoint> filtered = clearance_points({outer, inner});
  ASSERT_EQ(filtered.size(), 8u);
  for (const ClearancePoint& point : filtered)
    EXPECT_TRUE(point.position.cwiseAbs().isApprox(outer.size / 2, 1e-12))
        << point.position.transpose();
  // Past 128 vertices the filter, n^4 / 6 steps, is skipped: the outer box and sixteen
  // inner ones, 136 vertices, all kept.
  std::vector<VisualShape> many = {outer};
  for (int k = 0; k < 16; ++k) {
    inner.origin.translation = Vector3<double>(0.025 * k - 0.2, 0.01 * k, -0.015 * k);
    many.push_back(inner);
  }
  EXPECT_EQ(clearance_points(many).size(), 136u);
}

/// ANYmal standing with the clearance of `links` at knots 1 and 2 of 4.
struct AnymalClearance {
  Robot anymal = load_robot("anymal_b");
  VectorX<double> standing = test::anymal_standing(anymal);
  TrajectoryProblem problem;

  explicit AnymalClearance(const std::vector<std::string>& links, std::vector<int> knots = {1, 2}) {
    problem.num_knots = 4;
    problem.time_step = 0.05;
    for (const std::string& link : links) {
      LinkClearance clearance{link, {}, knots, 0.03};
      for (const LinkVisual& shapes : anymal.collisions)
        if (shapes.link == link) clearance.points = clearance_points(shapes.shapes);
      problem.clearances.push_back(clearance);
    }
  }
};

TEST(ClearanceConstraint, RowsAreTheHeightsOfThePointsAboveTheMarginByForwardKinematics) {
  AnymalClearance setup({"RF_SHANK", "LF_ADAPTER", "LH_FOOT", "base_inertia"});
  Transcription transcription(setup.anymal.model, setup.problem);
  const Model<double>& model = setup.anymal.model;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> noise(-0.3, 0.3);
  VectorX<double> q = setup.standing;
  for (int i = 0; i < model.nq; ++i) q[i] += noise(rng);
  VectorX<double> x = transcription.initial_guess(q);
  transcription.set_point(x);
  const VectorX<double>& values = transcription.constraint_values();
  Data<double> data(model);
  forward_kinematics(model, data, q);
  int checked = 0;
  for (const Transcription::BlockRows& block : transcription.constraint_blocks()) {
    if (block.name.rfind("clearance of link '", 0) != 0) continue;
    const std::string link = block.name.substr(19, block.name.find('\'', 19) - 19);
    const LinkClearance* clearance = nullptr;
    for (const LinkClearance& c : setup.problem.clearances)
      if (c.frame == link) clearance = &c;
    ASSERT_NE(clearance, nullptr) << block.name;
    const SE3<double> placement = frame_placement(model, data, model.frame_index(link));
    const int expected_rows = std::max<int>(1, static_cast<int>(clearance->points.size()));
    ASSERT_EQ(block.num_rows, expected_rows) << block.name;
    for (int i = 0; i < block.num_rows; ++i) {
      const double height =
          clearance->points.empty()
              ? placement.translation.z()
              : placement.act(clearance->points[i].position).z() - clearance->points[i].radius;
      EXPECT_NEAR(values[block.first_row + i], height, 1e-12) << block.name << " row " << i;
      EXPECT_EQ(transcription.constraint_lower_bounds()[block.first_row + i], 0.03);
      EXPECT_EQ(transcription.constraint_upper_bounds()[block.first_row + i],
                std::numeric_limits<double>::infinity());
      ++checked;
    }
  }
  EXPECT_EQ(checked, 2 * (8 + 16 + 1 + 1)) << "a box, a cylinder, a sphere, an origin; 2 knots";
}

TEST(ClearanceConstraint, RowsBelongToTheirKnotAloneAndTheLastKnotIsImpliedByTheOneBefore) {
  AnymalClearance setup({"RF_SHANK"}, {1, 2, 3});
  Transcription transcription(setup.anymal.model, setup.problem);
  std::vector<std::string> names;
  for (const Transcription::BlockRows& block : transcription.constraint_blocks()) {
    if (block.name.rfind("clearance", 0) != 0) continue;
    names.push_back(block.name);
    const int knot = block.name.back() - '0';
    for (int row = block.first_row; row < block.first_row + block.num_rows; ++row) {
      EXPECT_EQ(transcription.knot_layout().row_knot[row], knot) << block.name;
      EXPECT_FALSE(transcription.knot_layout().row_couples_next_knot[row]) << block.name;
    }
  }
  EXPECT_EQ(names, (std::vector<std::string>{"clearance of link 'RF_SHANK' at knot 1",
                                             "clearance of link 'RF_SHANK' at knot 2"}))
      << "q_3 = q_2 (v_3 = 0): the rows at knot 3 would repeat those at knot 2";
}

TEST(ClearanceConstraint, AViolatedClearanceOfFixedVariablesAndBadFieldsAreInputErrorsNamingThem) {
  const auto message = [](const Robot& robot, const TrajectoryProblem& problem) -> std::string {
    try {
      Transcription transcription(robot.model, problem);
    } catch (const InputError& error) {
      return error.what();
    }
    return "no error";
  };
  {
    AnymalClearance setup({"no_such_link"});
    EXPECT_NE(message(setup.anymal, setup.problem)
                  .find("clearances[0].frame: unknown frame 'no_such_link'"),
              std::string::npos)
        << message(setup.anymal, setup.problem);
  }
  {
    AnymalClearance setup({"base"}, {4});
    EXPECT_NE(message(setup.anymal, setup.problem).find("clearances[0].knots: knot 4"),
              std::string::npos)
        << message(setup.anymal, setup.problem);
  }
  {
    // Knot 0 fixed at the standing pose with the feet on the ground: a foot's sphere reaches
    // 7.75 mm below its contact point, so it cannot be above the ground there.
    AnymalClearance setup({"LF_FOOT"}, {0});
    setup.problem.initial_configuration = setup.standing;
    setup.problem.clearances[0].margin = 0;
    const std::string text = message(setup.anymal, setup.problem);
    EXPECT_NE(text.find("clearance of link 'LF_FOOT' at knot 0 depends only on fixed variables"),
              std::string::npos)
        << text;
  }
}

}  // namespace
}  // namespace torq
