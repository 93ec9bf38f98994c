// Task files (YAML) -> Task: every section lands in the TrajectoryProblem and the solver
// options as the schema says, the shipped tasks load with the sizes of FORMULATION.md, and
// every kind of bad input fails with an InputError that names the file, the line and the
// field.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "torq/algorithms/kinematics.hpp"
#include "torq/common/error.hpp"
#include "torq/common/text_file.hpp"
#include "torq/model/data.hpp"
#include "torq/spatial/mrp.hpp"
#include "torq/tasks/task.hpp"
#include "transcription/test_problems.hpp"

namespace torq {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr const char* kSource = "task.yaml";

// A fixed-base arm over 0.1 s at 50 Hz: 6 knots, h = 0.02 s.
constexpr const char* kIiwaHeader = "robot: {model: iiwa14}\nduration: 0.1\nrate: 50\n";
// ANYmal over the same horizon.
constexpr const char* kAnymalHeader = "robot: {model: anymal_b}\nduration: 0.1\nrate: 50\n";

Task parse(const std::string& yaml) { return parse_task(yaml, kSource, ""); }

/// The message of the InputError that parsing `yaml` throws (a test failure if it loads).
std::string error_of(const std::string& yaml) {
  try {
    parse(yaml);
  } catch (const InputError& error) {
    return error.what();
  }
  ADD_FAILURE() << "the task loaded:\n" << yaml;
  return "";
}

::testing::AssertionResult StartsWith(const std::string& text, const std::string& prefix) {
  if (text.starts_with(prefix)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << text << "' does not start with '" << prefix << "'";
}

::testing::AssertionResult Contains(const std::string& text, const std::string& piece) {
  if (text.find(piece) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << piece << "' not found in '" << text << "'";
}

/// Expects parsing to fail with a message that starts with "task.yaml:LINE: FIELD: " and
/// contains `expected`.
void expect_error(const std::string& yaml, int line, const std::string& field,
                  const std::string& expected) {
  SCOPED_TRACE(yaml);
  const std::string message = error_of(yaml);
  EXPECT_TRUE(StartsWith(message, std::string(kSource) + ":" + std::to_string(line) + ": " +
                                      (field.empty() ? "" : field + ": ")));
  EXPECT_TRUE(Contains(message, expected));
}

std::string yaml_list(const VectorX<double>& values) {
  std::ostringstream out;
  out.precision(17);
  out << "[";
  for (Eigen::Index i = 0; i < values.size(); ++i) out << (i ? ", " : "") << values[i];
  out << "]";
  return out.str();
}

SE3<double> placement_of(const Model<double>& model, const VectorX<double>& q,
                         const std::string& frame) {
  Data<double> data(model);
  forward_kinematics(model, data, q);
  return frame_placement(model, data, model.frame_index(frame));
}

std::vector<int> range(int first, int last) {
  std::vector<int> knots;
  for (int k = first; k <= last; ++k) knots.push_back(k);
  return knots;
}

std::vector<int> knots_of(const std::vector<FrameTarget>& targets) {
  std::vector<int> knots;
  for (const FrameTarget& target : targets) knots.push_back(target.knot);
  return knots;
}

// --- horizon, robot, nominal ---------------------------------------------------------------

TEST(TaskFile, HorizonGivesKnotsAndTimeStep) {
  const Task task = parse(std::string(kIiwaHeader) + "name: short_arm\n");
  EXPECT_EQ(task.name, "short_arm");
  EXPECT_EQ(task.path, kSource);
  EXPECT_EQ(task.robot_model, "iiwa14");
  EXPECT_EQ(task.model().nv, 7);
  EXPECT_DOUBLE_EQ(task.duration, 0.1);
  EXPECT_DOUBLE_EQ(task.rate, 50);
  EXPECT_EQ(task.problem.num_knots, 6);
  EXPECT_DOUBLE_EQ(task.problem.time_step, 0.02);
  EXPECT_DOUBLE_EQ(task.time_of_knot(5), 0.1);
  // Defaults: the name is the file's stem, inverse dynamics, no fixed ends, no cost.
  const Task unnamed = parse_task(kIiwaHeader, "some/dir/reach.yaml", "");
  EXPECT_EQ(unnamed.name, "reach");
  EXPECT_EQ(unnamed.problem.dynamics, DynamicsFormulation::Inverse);
  EXPECT_FALSE(unnamed.problem.initial_configuration);
  EXPECT_FALSE(unnamed.problem.final_configuration);
  EXPECT_FALSE(unnamed.problem.minimize_effort);
  EXPECT_TRUE(unnamed.problem.contacts.empty());
  EXPECT_TRUE(unnamed.problem.frame_targets.empty());
  EXPECT_TRUE(unnamed.nominal_configuration.isZero());
  // A non-integer rate whose product with the duration is whole.
  EXPECT_EQ(parse("robot: {model: iiwa14}\nduration: 1.2\nrate: 12.5\n").problem.num_knots, 16);
}

TEST(TaskFile, NominalConfigurationJointsAndBoundaryConfigurations) {
  const Task task = parse(std::string(kIiwaHeader) + R"(nominal:
  configuration: [0.1, 0.2, 0.3, -1.0, 0.5, 0.6, 0.7]
  joints: {iiwa_joint_2: -0.25}
initial_configuration: nominal
final_configuration: [0, 0, 0, -1.5, 0, 1, 0]
)");
  VectorX<double> nominal(7);
  nominal << 0.1, -0.25, 0.3, -1.0, 0.5, 0.6, 0.7;
  EXPECT_TRUE(task.nominal_configuration.isApprox(nominal)) << task.nominal_configuration;
  ASSERT_TRUE(task.problem.initial_configuration);
  EXPECT_TRUE(task.problem.initial_configuration->isApprox(nominal));
  ASSERT_TRUE(task.problem.final_configuration);
  VectorX<double> final_q(7);
  final_q << 0, 0, 0, -1.5, 0, 1, 0;
  EXPECT_TRUE(task.problem.final_configuration->isApprox(final_q));
}

TEST(TaskFile, ReferencePoseAndLockedJoints) {
  const Task task = parse(R"(robot:
  model: talos
  locked_joints: {arm_left_1_joint: 0.3}
duration: 0.1
rate: 50
nominal: {pose: half_sitting, on_ground: false}
)");
  EXPECT_TRUE(task.model().floating_base);
  EXPECT_EQ(task.robot_options.locked_joints.at("arm_left_1_joint"), 0.3);
  EXPECT_EQ(task.model().locked_joints.count("arm_left_1_joint"), 1u);
  EXPECT_EQ(task.model().nv, 33 - 1);
  // on_ground: false keeps the SRDF pose as it is.
  EXPECT_TRUE(
      task.nominal_configuration.isApprox(task.robot.reference_configurations.at("half_sitting")));
}

TEST(TaskFile, FixedBaseOverride) {
  const Task task =
      parse("robot: {model: anymal_b, floating_base: false}\nduration: 0.1\nrate: 50\n");
  EXPECT_FALSE(task.model().floating_base);
  EXPECT_EQ(task.model().nv, 12);
}

TEST(TaskFile, UrdfPathIsResolvedAgainstTheTaskFile) {
  const std::filesystem::path directory =
      std::filesystem::temp_directory_path() / ("torq-task-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(directory / "robots");
  std::ofstream(directory / "robots" / "pendulum.urdf") << test::pendulum_urdf(1);
  std::ofstream(directory / "swing.yaml")
      << "robot: {model: robots/pendulum.urdf}\nduration: 0.1\nrate: 50\n";
  const Task task = load_task((directory / "swing.yaml").string());
  std::filesystem::remove_all(directory);
  EXPECT_EQ(task.robot_model, (directory / "robots" / "pendulum.urdf").string());
  EXPECT_EQ(task.model().nv, 1);
  EXPECT_EQ(task.name, "swing");
}

TEST(TaskFile, OnGroundPutsTheLowestContactFrameOnTheGround) {
  // Default for a floating base with contacts: on the ground.
  const Task task = parse(std::string(kAnymalHeader) + R"(nominal: {pose: standing}
contacts:
  - {frame: LF_FOOT, stance: [[0, 0.1]]}
  - {frame: RH_FOOT, stance: [[0, 0.1]]}
)");
  const VectorX<double>& standing = task.robot.reference_configurations.at("standing");
  // Only the base height moves.
  EXPECT_TRUE(task.nominal_configuration.head(2).isApprox(standing.head(2)));
  EXPECT_TRUE(task.nominal_configuration.tail(task.model().nq - 3)
                  .isApprox(standing.tail(task.model().nq - 3)));
  EXPECT_NE(task.nominal_configuration[2], standing[2]);
  const double lf =
      placement_of(task.model(), task.nominal_configuration, "LF_FOOT").translation.z();
  const double rh =
      placement_of(task.model(), task.nominal_configuration, "RH_FOOT").translation.z();
  EXPECT_NEAR(std::min(lf, rh), 0.0, 1e-12);
  EXPECT_GE(std::max(lf, rh), -1e-12);

  // Lift one foot with a joint: the other one is now the lowest and goes to z = 0.
  const Task lifted = parse(std::string(kAnymalHeader) + R"(nominal:
  pose: standing
  joints: {LF_KFE: -1.4}
contacts:
  - {frame: LF_FOOT, stance: [[0, 0.1]]}
  - {frame: RH_FOOT, stance: [[0, 0.1]]}
)");
  const double lf_lifted =
      placement_of(lifted.model(), lifted.nominal_configuration, "LF_FOOT").translation.z();
  const double rh_lifted =
      placement_of(lifted.model(), lifted.nominal_configuration, "RH_FOOT").translation.z();
  EXPECT_NEAR(std::min(lf_lifted, rh_lifted), 0.0, 1e-12);
  EXPECT_GT(std::abs(lf_lifted - rh_lifted), 1e-3) << "the knee did not lift the foot";

  // on_ground: false leaves the pose.
  const Task floating =
      parse(std::string(kAnymalHeader) + R"(nominal: {pose: standing, on_ground: false}
contacts: [{frame: LF_FOOT, stance: [[0, 0.1]]}]
)");
  EXPECT_TRUE(floating.nominal_configuration.isApprox(standing));
}

// --- contacts --------------------------------------------------------------------------------

TEST(TaskFile, StanceIntervalsInSecondsBecomeKnotsIncludingTheirEnds) {
  const Task task = parse(std::string(kAnymalHeader) + R"(nominal: {pose: standing}
contacts:
  - {frame: LF_FOOT, type: point, friction: 0.4, stance: [[0.0, 0.04], [0.06, 0.1]]}
  - {frame: RF_FOOT, stance: [[0.02, 0.02], [0.03, 0.09]]}
)");
  ASSERT_EQ(task.problem.contacts.size(), 2u);
  const ContactSchedule& lf = task.problem.contacts[0];
  EXPECT_EQ(lf.frame, "LF_FOOT");
  EXPECT_EQ(lf.type, ContactType::Point);
  EXPECT_DOUBLE_EQ(lf.friction_coefficient, 0.4);
  ASSERT_EQ(lf.stances.size(), 2u);
  EXPECT_EQ(lf.stances[0].knots, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(lf.stances[1].knots, (std::vector<int>{3, 4, 5}));
  const ContactSchedule& rf = task.problem.contacts[1];
  EXPECT_DOUBLE_EQ(rf.friction_coefficient, 0.7) << "FORMULATION.md's default";
  ASSERT_EQ(rf.stances.size(), 2u);
  EXPECT_EQ(rf.stances[0].knots, (std::vector<int>{1}));        // a single instant
  EXPECT_EQ(rf.stances[1].knots, (std::vector<int>{2, 3, 4}));  // interior knots only
  EXPECT_EQ(rf.stance_at(0), nullptr);
  EXPECT_EQ(rf.stance_at(5), nullptr);
}

TEST(TaskFile, DefaultPlacementIsTheExactNominalPlacement) {
  // A base turned about z, tilted about x and held up (on_ground: false): the default
  // placement is the foot's placement in the nominal configuration as it is, neither
  // projected onto the ground nor levelled (commit ccdbc89: a task that starts from the
  // nominal configuration starts in contact).
  const Robot anymal = load_robot("anymal_b");
  VectorX<double> q = anymal.reference_configurations.at("standing");
  q[2] += 0.3;
  const Matrix3<double> base_rotation = (Eigen::AngleAxisd(0.4, Vector3<double>::UnitZ()) *
                                         Eigen::AngleAxisd(0.2, Vector3<double>::UnitX()))
                                            .toRotationMatrix();
  q.segment<3>(3) = mrp_from_rotation(base_rotation);
  const Task task = parse(std::string(kAnymalHeader) + "nominal: {configuration: " + yaml_list(q) +
                          ", on_ground: false}\n" +
                          "contacts: [{frame: LH_FOOT, stance: [[0, 0.04], {from: 0.06, to: 0.1, "
                          "shift: [0.1, 0, -0.05]}]}]\n");
  EXPECT_TRUE(task.nominal_configuration.isApprox(q));
  ASSERT_EQ(task.problem.contacts.size(), 1u);
  ASSERT_EQ(task.problem.contacts[0].stances.size(), 2u);
  const ContactStance& stance = task.problem.contacts[0].stances[0];
  const SE3<double> foot = placement_of(task.model(), q, "LH_FOOT");
  EXPECT_GT(foot.translation.z(), 0.1) << "the foot was not above the ground";
  EXPECT_FALSE(foot.rotation.isApprox(Matrix3<double>::Identity(), 1e-2)) << "a level foot";
  EXPECT_LT((stance.position - foot.translation).norm(), 1e-12) << stance.position.transpose();
  EXPECT_LT((stance.rotation - foot.rotation).norm(), 1e-12) << stance.rotation;
  // A shift moves the default placement and keeps its orientation.
  const ContactStance& shifted = task.problem.contacts[0].stances[1];
  EXPECT_LT((shifted.position - foot.translation - Vector3<double>(0.1, 0, -0.05)).norm(), 1e-12);
  EXPECT_LT((shifted.rotation - foot.rotation).norm(), 1e-12);
}

TEST(TaskFile, SurfaceStancePlacementsByShiftPositionAndRotation) {
  const Task task = parse(R"(robot: {model: talos}
duration: 0.1
rate: 50
nominal: {pose: half_sitting}
contacts:
  - frame: left_sole_link
    type: surface
    sole: [0.2, 0.1]
    friction: 0.5
    stance:
      - {from: 0.0, to: 0.02}
      - {from: 0.04, to: 0.06, shift: [0.2, -0.1, 0.05]}
      - {from: 0.08, to: 0.1, position: [1, 2, 0.5], rotation: {rpy: [0, 0, 1.5707963267948966]}}
  - frame: right_sole_link
    type: surface
    sole: [0.3, 0.16]
    stance: [{from: 0, to: 0.1, rotation: {quaternion: [0, 0, 0.7071067811865476, 0.7071067811865476]}}]
)");
  ASSERT_EQ(task.problem.contacts.size(), 2u);
  const ContactSchedule& left = task.problem.contacts[0];
  EXPECT_EQ(left.type, ContactType::Surface);
  EXPECT_DOUBLE_EQ(left.sole_half_length_x, 0.1);
  EXPECT_DOUBLE_EQ(left.sole_half_length_y, 0.05);
  EXPECT_DOUBLE_EQ(left.friction_coefficient, 0.5);
  ASSERT_EQ(left.stances.size(), 3u);
  EXPECT_EQ(left.stances[0].knots, (std::vector<int>{0, 1}));
  EXPECT_EQ(left.stances[1].knots, (std::vector<int>{2, 3}));
  EXPECT_EQ(left.stances[2].knots, (std::vector<int>{4, 5}));

  // The soles of half_sitting put on the ground: the default placement is where they are.
  const SE3<double> sole = placement_of(task.model(), task.nominal_configuration, "left_sole_link");
  const Vector3<double> nominal = sole.translation;
  EXPECT_NEAR(sole.translation.z(), 0.0, 1e-4) << "on the ground by default";
  EXPECT_LT((left.stances[0].position - nominal).norm(), 1e-12) << left.stances[0].position;
  EXPECT_LT((left.stances[0].rotation - sole.rotation).norm(), 1e-12);
  // shift: relative to the default placement, with its rotation.
  EXPECT_TRUE(left.stances[1].position.isApprox(nominal + Vector3<double>(0.2, -0.1, 0.05), 1e-12));
  EXPECT_TRUE(left.stances[1].rotation.isApprox(left.stances[0].rotation));
  // position and rotation: absolute; yaw pi/2 turns x into y.
  EXPECT_TRUE(left.stances[2].position.isApprox(Vector3<double>(1, 2, 0.5)));
  EXPECT_TRUE((left.stances[2].rotation * Vector3<double>::UnitX())
                  .isApprox(Vector3<double>::UnitY(), 1e-12));
  EXPECT_TRUE((left.stances[2].rotation * Vector3<double>::UnitZ())
                  .isApprox(Vector3<double>::UnitZ(), 1e-12));

  const ContactSchedule& right = task.problem.contacts[1];
  EXPECT_DOUBLE_EQ(right.sole_half_length_x, 0.15);
  EXPECT_DOUBLE_EQ(right.sole_half_length_y, 0.08);
  EXPECT_DOUBLE_EQ(right.friction_coefficient, 0.7);
  // Quaternion [x, y, z, w] of a quarter turn about z.
  EXPECT_TRUE((right.stances[0].rotation * Vector3<double>::UnitX())
                  .isApprox(Vector3<double>::UnitY(), 1e-12));
  const SE3<double> right_sole =
      placement_of(task.model(), task.nominal_configuration, "right_sole_link");
  EXPECT_LT((right.stances[0].position - right_sole.translation).norm(), 1e-12);
}

// --- targets ---------------------------------------------------------------------------------

TEST(TaskFile, TargetKnotsFromAllStartEndAndTimes) {
  const Task task = parse(std::string(kIiwaHeader) + R"(targets:
  - {frame: iiwa_link_ee, at: all, position: [0.5, 0, 0.8]}
  - {frame: iiwa_link_ee, at: start, position: [0.1, 0.2, 0.3]}
  - {frame: iiwa_link_ee, at: end, position: [0.1, 0.2, 0.3]}
  - {frame: iiwa_link_7, at: 0.04, position: [0.1, 0.2, 0.3]}
  - {frame: iiwa_link_7, at: [0.02, 0.06], position: [0.1, 0.2, 0.3]}
  - {frame: iiwa_link_7, at: 0, position: [0.1, 0.2, 0.3]}
)");
  const std::vector<FrameTarget>& targets = task.problem.frame_targets;
  ASSERT_EQ(targets.size(), 6u + 1 + 1 + 1 + 2 + 1);
  EXPECT_EQ(knots_of({targets.begin(), targets.begin() + 6}), range(0, 5));
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(targets[i].frame, "iiwa_link_ee");
    ASSERT_TRUE(targets[i].position);
    EXPECT_TRUE(targets[i].position->isApprox(Vector3<double>(0.5, 0, 0.8)));
    EXPECT_FALSE(targets[i].rotation);
  }
  EXPECT_EQ(targets[6].knot, 0);
  EXPECT_EQ(targets[7].knot, 5);
  EXPECT_EQ(targets[8].knot, 2);
  EXPECT_EQ(targets[8].frame, "iiwa_link_7");
  EXPECT_EQ(targets[9].knot, 1);
  EXPECT_EQ(targets[10].knot, 3);
  EXPECT_EQ(targets[11].knot, 0);
}

TEST(TaskFile, CircleOverAllKnotsEndsAtTheSecondToLastKnot) {
  const Task task = parse(std::string(kIiwaHeader) + R"(targets:
  - frame: iiwa_link_ee
    at: all
    circle: {center: [0.5, 0, 0.8], radius: 0.2}
)");
  const std::vector<FrameTarget>& targets = task.problem.frame_targets;
  ASSERT_EQ(targets.size(), 6u);
  EXPECT_EQ(knots_of(targets), range(0, 5));
  const Vector3<double> center(0.5, 0, 0.8);
  // Default axes y and z; theta = 2 pi k / 4 over knots 0..4, knot 5 held where knot 4 is.
  const std::vector<Vector3<double>> expected = {
      center + Vector3<double>(0, 0.2, 0),  center + Vector3<double>(0, 0, 0.2),
      center + Vector3<double>(0, -0.2, 0), center + Vector3<double>(0, 0, -0.2),
      center + Vector3<double>(0, 0.2, 0),  center + Vector3<double>(0, 0.2, 0)};
  for (int k = 0; k < 6; ++k) {
    ASSERT_TRUE(targets[k].position);
    EXPECT_LT((*targets[k].position - expected[k]).norm(), 1e-12)
        << "knot " << k << ": " << targets[k].position->transpose();
  }
}

TEST(TaskFile, CircleOverSomeKnotsWithAxesAndTurns) {
  // Times that do not end with the last two knots: the circle ends at its last knot.
  const Task task = parse(std::string(kIiwaHeader) + R"(targets:
  - frame: iiwa_link_ee
    at: [0.0, 0.02, 0.04]
    circle: {center: [0, 0, 1], radius: 0.5, axes: [[1, 0, 0], [0, 1, 0]], turns: 0.5}
  - frame: iiwa_link_ee
    at: [0.06, 0.08, 0.1]
    circle: {center: [0, 0, 1], radius: 0.1}
)");
  const std::vector<FrameTarget>& targets = task.problem.frame_targets;
  ASSERT_EQ(targets.size(), 6u);
  EXPECT_EQ(knots_of(targets), range(0, 5));
  // Half a turn over knots 0..2 in the x-y plane: theta = 0, pi/2, pi.
  EXPECT_LT((*targets[0].position - Vector3<double>(0.5, 0, 1)).norm(), 1e-12);
  EXPECT_LT((*targets[1].position - Vector3<double>(0, 0.5, 1)).norm(), 1e-12);
  EXPECT_LT((*targets[2].position - Vector3<double>(-0.5, 0, 1)).norm(), 1e-12);
  // Knots 3, 4, 5 end with the last two of the horizon: the circle closes at knot 4.
  EXPECT_LT((*targets[3].position - Vector3<double>(0, 0.1, 1)).norm(), 1e-12);
  EXPECT_LT((*targets[4].position - Vector3<double>(0, 0.1, 1)).norm(), 1e-12);
  EXPECT_LT((*targets[5].position - Vector3<double>(0, 0.1, 1)).norm(), 1e-12);
}

TEST(TaskFile, RotationTargetsByRpyAndQuaternion) {
  const Task task = parse(std::string(kIiwaHeader) + R"(targets:
  - {frame: iiwa_link_ee, at: end, rotation: {rpy: [1.5707963267948966, 0, 1.5707963267948966]}}
  - {frame: iiwa_link_ee, at: start, rotation: {quaternion: [1, 0, 0, 0]}}
  - {frame: iiwa_link_ee, at: 0.04, position: [0.4, 0, 0.6], rotation: {rpy: [0, 0.3, 0]}}
)");
  const std::vector<FrameTarget>& targets = task.problem.frame_targets;
  ASSERT_EQ(targets.size(), 3u);
  // rpy: R = Rz(yaw) Ry(pitch) Rx(roll), so with roll = yaw = pi/2: x -> y, y -> z, z -> x.
  ASSERT_TRUE(targets[0].rotation);
  EXPECT_FALSE(targets[0].position);
  Matrix3<double> expected;
  expected << 0, 0, 1, 1, 0, 0, 0, 1, 0;
  EXPECT_TRUE(targets[0].rotation->isApprox(expected, 1e-12)) << *targets[0].rotation;
  // Quaternion x y z w = 1 0 0 0: half a turn about x.
  ASSERT_TRUE(targets[1].rotation);
  EXPECT_TRUE(
      targets[1].rotation->isApprox(Vector3<double>(1, -1, -1).asDiagonal().toDenseMatrix(), 1e-12))
      << *targets[1].rotation;
  // A pose: both.
  ASSERT_TRUE(targets[2].rotation && targets[2].position);
  EXPECT_EQ(targets[2].knot, 2);
  EXPECT_TRUE(targets[2].rotation->isApprox(
      Eigen::AngleAxisd(0.3, Vector3<double>::UnitY()).toRotationMatrix(), 1e-12));
}

// --- bounds, cost, solver --------------------------------------------------------------------

TEST(TaskFile, BoundsAsScalarsAndLists) {
  const Task task = parse(std::string(kIiwaHeader) + R"(bounds:
  lower_configuration: [-1, -2, -3, -4, -5, -6, -7]
  upper_configuration: [1, 2, 3, 4, 5, 6, 7]
  velocity_limit: 2.5
  torque_limit: [10, 20, 30, 40, 50, 60, 70]
)");
  const BoundOverrides& bounds = task.problem.bounds;
  ASSERT_TRUE(bounds.lower_configuration && bounds.upper_configuration && bounds.velocity_limit &&
              bounds.torque_limit);
  VectorX<double> upper(7);
  upper << 1, 2, 3, 4, 5, 6, 7;
  EXPECT_TRUE(bounds.lower_configuration->isApprox(-upper));
  EXPECT_TRUE(bounds.upper_configuration->isApprox(upper));
  EXPECT_TRUE(bounds.velocity_limit->isApprox(VectorX<double>::Constant(7, 2.5)));
  EXPECT_TRUE(bounds.torque_limit->isApprox(10 * upper));
  // A floating base: velocity limits cover nv, torque limits the actuated joints.
  const Task anymal =
      parse(std::string(kAnymalHeader) + "bounds: {velocity_limit: 3, torque_limit: 40}\n");
  ASSERT_TRUE(anymal.problem.bounds.velocity_limit && anymal.problem.bounds.torque_limit);
  EXPECT_EQ(anymal.problem.bounds.velocity_limit->size(), 18);
  EXPECT_EQ(anymal.problem.bounds.torque_limit->size(), 12);
  EXPECT_FALSE(anymal.problem.bounds.lower_configuration);
}

/// The clearance of `link` in a task, or null.
const LinkClearance* clearance_of(const Task& task, const std::string& link) {
  for (const LinkClearance& clearance : task.problem.clearances)
    if (clearance.frame == link) return &clearance;
  return nullptr;
}

TEST(TaskFile, ClearanceOfEveryLinkButThoseRestingWithAContactInStance) {
  const Task task = parse(std::string(kAnymalHeader) +
                          "contacts:\n  - {frame: LF_FOOT, stance: [[0, 0.04]]}\n"
                          "clearance: {links: all, margin: 0.01, at: all}\n");
  const Model<double>& model = task.model();
  int links = 0;
  for (const Frame<double>& frame : model.frames)
    if (frame.type == FrameType::Body || frame.type == FrameType::Link) ++links;
  EXPECT_EQ(task.problem.clearances.size(), static_cast<std::size_t>(links));
  for (const LinkClearance& clearance : task.problem.clearances) EXPECT_EQ(clearance.margin, 0.01);
  // The foot, and the shank's rod that ends at it, rest with the contact: free in flight only.
  for (const char* link : {"LF_FOOT", "LF_ADAPTER"}) {
    ASSERT_NE(clearance_of(task, link), nullptr) << link;
    EXPECT_EQ(clearance_of(task, link)->knots, range(3, 5)) << link;
  }
  for (const char* link : {"LF_SHANK", "RF_FOOT", "base", "base_inertia"}) {
    ASSERT_NE(clearance_of(task, link), nullptr) << link;
    EXPECT_EQ(clearance_of(task, link)->knots, range(0, 5)) << link;
  }
  EXPECT_EQ(clearance_of(task, "LF_SHANK")->points.size(), 8u);     // a box
  EXPECT_EQ(clearance_of(task, "LF_ADAPTER")->points.size(), 16u);  // a cylinder
  EXPECT_EQ(clearance_of(task, "LF_FOOT")->points.size(), 1u);      // a sphere
  EXPECT_NEAR(clearance_of(task, "LF_FOOT")->points[0].radius, 0.031, 1e-12);
  EXPECT_TRUE(clearance_of(task, "base_inertia")->points.empty()) << "no shape: its origin";
}

TEST(TaskFile, ClearanceOfChosenLinksAtChosenTimesAndNone) {
  const Task chosen =
      parse(std::string(kAnymalHeader) +
            "clearance: {links: [RF_SHANK, base, LH_THIGH], except: [base], at: [0.02, 0.04]}\n");
  ASSERT_EQ(chosen.problem.clearances.size(), 2u);
  EXPECT_EQ(chosen.problem.clearances[0].frame, "RF_SHANK");
  EXPECT_EQ(chosen.problem.clearances[1].frame, "LH_THIGH");
  EXPECT_EQ(chosen.problem.clearances[0].knots, (std::vector<int>{1, 2}));
  EXPECT_EQ(chosen.problem.clearances[0].margin, 0.0);
  EXPECT_TRUE(parse(std::string(kAnymalHeader) + "clearance: none\n").problem.clearances.empty());
  EXPECT_TRUE(parse(kAnymalHeader).problem.clearances.empty()) << "no key: the paper's problem";
  // A fixed-base arm: its base link is welded to the world and is left out of `all`.
  const Task arm = parse(std::string(kIiwaHeader) + "clearance: {links: all}\n");
  EXPECT_FALSE(arm.problem.clearances.empty());
  for (const LinkClearance& clearance : arm.problem.clearances)
    EXPECT_GT(arm.model().frames[arm.model().frame_index(clearance.frame)].body, 0)
        << clearance.frame;
}

TEST(TaskFile, Cost) {
  EXPECT_TRUE(parse(std::string(kIiwaHeader) + "cost: effort\n").problem.minimize_effort);
  EXPECT_FALSE(parse(std::string(kIiwaHeader) + "cost: none\n").problem.minimize_effort);
}

TEST(TaskFile, SolverOptionsAndTypedPassThrough) {
  const Task task = parse(std::string(kIiwaHeader) + R"(solver:
  dynamics: forward
  hessian: limited-memory
  tolerance: 1.0e-5
  max_iterations: 77
  max_time: 12.5
  max_cpu_time: 30
  mu_strategy: adaptive
  mu_oracle: probing
  corrector: affine
  linear_solver: mumps
  print_level: 3
  threads: 2
  options:
    acceptable_iter: 7
    bound_push: 1.0e-3
    mu_init: 0.5
    bound_frac: 1.0
    nlp_scaling_method: none
    derivative_test_print_all: "yes"
)");
  EXPECT_EQ(task.problem.dynamics, DynamicsFormulation::Forward);
  const SolverSettings& options = task.solver;
  EXPECT_EQ(options.hessian, HessianApproximation::LimitedMemory);
  EXPECT_DOUBLE_EQ(options.tolerance, 1e-5);
  EXPECT_EQ(options.max_iterations, 77);
  EXPECT_DOUBLE_EQ(options.max_wall_time_s, 12.5);  // max_time is wall time
  EXPECT_DOUBLE_EQ(options.max_cpu_time_s, 30);
  EXPECT_EQ(options.mu_strategy, MuStrategy::Adaptive);
  ASSERT_TRUE(options.ipopt.mu_oracle);
  EXPECT_EQ(*options.ipopt.mu_oracle, MuOracle::Probing);
  EXPECT_EQ(options.corrector, Corrector::Affine);
  EXPECT_EQ(options.linear_solver, "mumps");
  EXPECT_EQ(options.print_level, 3);
  EXPECT_EQ(task.threads, 2);
  EXPECT_EQ(options.ipopt.integer_options, (std::map<std::string, int>{{"acceptable_iter", 7}}));
  EXPECT_EQ(
      options.ipopt.numeric_options,
      (std::map<std::string, double>{{"bound_push", 1e-3}, {"mu_init", 0.5}, {"bound_frac", 1.0}}));
  EXPECT_EQ(options.ipopt.string_options,
            (std::map<std::string, std::string>{{"nlp_scaling_method", "none"},
                                                {"derivative_test_print_all", "yes"}}));
  // The other enum values.
  const Task other = parse(std::string(kIiwaHeader) + R"(solver:
  dynamics: inverse
  hessian: exact
  mu_strategy: monotone
  mu_oracle: loqo
  corrector: none
)");
  EXPECT_EQ(other.problem.dynamics, DynamicsFormulation::Inverse);
  EXPECT_EQ(other.solver.hessian, HessianApproximation::Exact);
  EXPECT_EQ(other.solver.mu_strategy, MuStrategy::Monotone);
  EXPECT_EQ(*other.solver.ipopt.mu_oracle, MuOracle::Loqo);
  EXPECT_EQ(other.solver.corrector, Corrector::None);
  // Unset: each solver's own default.
  EXPECT_FALSE(parse(kIiwaHeader).solver.corrector);
  EXPECT_FALSE(parse(kIiwaHeader).solver.linear_solver);
}

// --- the shipped tasks -----------------------------------------------------------------------

Task load_shipped(const std::string& name) {
  return load_task(std::string(TORQ_SOURCE_DIR) + "/tasks/" + name + ".yaml");
}

TEST(ShippedTasks, IiwaCircle) {
  const Task task = load_shipped("iiwa_circle");
  EXPECT_EQ(task.name, "iiwa_circle");
  EXPECT_EQ(task.problem.num_knots, 301);
  EXPECT_NEAR(task.problem.time_step, 1.0 / 150, 1e-15);
  EXPECT_EQ(task.model().nv, 7);
  EXPECT_FALSE(task.model().floating_base);
  ASSERT_EQ(task.problem.frame_targets.size(), 301u);
  // FORMULATION.md: [0.5, 0.2 cos(theta), 0.8 + 0.2 sin(theta)], theta = 2 pi (k-1)/(M-1),
  // closed at the second-to-last knot (the last is held there by v_M = 0).
  for (int k : {0, 75, 150, 299}) {
    const double theta = 2 * kPi * k / 299;
    const Vector3<double> expected(0.5, 0.2 * std::cos(theta), 0.8 + 0.2 * std::sin(theta));
    EXPECT_LT((*task.problem.frame_targets[k].position - expected).norm(), 1e-12) << "knot " << k;
  }
  EXPECT_TRUE(task.problem.frame_targets[300].position->isApprox(
      *task.problem.frame_targets[299].position));
}

TEST(ShippedTasks, AnymalJump) {
  const Task task = load_shipped("anymal_jump");
  EXPECT_EQ(task.problem.num_knots, 201);
  EXPECT_EQ(task.model().nv, 18);
  ASSERT_EQ(task.problem.contacts.size(), 4u);
  for (const ContactSchedule& foot : task.problem.contacts) {
    EXPECT_EQ(foot.type, ContactType::Point);
    ASSERT_EQ(foot.stances.size(), 2u);
    EXPECT_EQ(foot.stances[0].knots, range(0, 100));
    EXPECT_EQ(foot.stances[1].knots, range(120, 200));
    EXPECT_EQ(foot.stance_at(110), nullptr);
    EXPECT_NEAR(foot.stances[0].position.z(), 0.0, 1e-12);  // the standing feet are level
  }
  ASSERT_TRUE(task.problem.initial_configuration);
  EXPECT_TRUE(task.problem.initial_configuration->isApprox(task.nominal_configuration));
  // Every link above the ground, the feet (and the rods that end at them) in flight only.
  ASSERT_NE(clearance_of(task, "RF_SHANK"), nullptr);
  EXPECT_EQ(clearance_of(task, "RF_SHANK")->knots, range(0, 200));
  ASSERT_NE(clearance_of(task, "RF_FOOT"), nullptr);
  EXPECT_EQ(clearance_of(task, "RF_FOOT")->knots, range(101, 119));
  EXPECT_EQ(clearance_of(task, "RF_ADAPTER")->knots, range(101, 119));
}

TEST(ShippedTasks, TalosJump) {
  const Task task = load_shipped("talos_jump");
  EXPECT_EQ(task.problem.num_knots, 151);
  EXPECT_EQ(task.model().num_actuated(), 27);
  EXPECT_EQ(task.model().nv, 33);
  ASSERT_EQ(task.problem.contacts.size(), 2u);
  for (const ContactSchedule& sole : task.problem.contacts) {
    EXPECT_EQ(sole.type, ContactType::Surface);
    EXPECT_DOUBLE_EQ(sole.sole_half_length_x, 0.10);
    EXPECT_DOUBLE_EQ(sole.sole_half_length_y, 0.05);
    ASSERT_EQ(sole.stances.size(), 2u);
    EXPECT_EQ(sole.stances[0].knots, range(0, 62));  // 0.5 s = knot 62.5: up to 62
    EXPECT_EQ(sole.stances[1].knots, range(100, 150));
    // Landing 0.20 m ahead of the start.
    EXPECT_TRUE((sole.stances[1].position - sole.stances[0].position)
                    .isApprox(Vector3<double>(0.2, 0, 0), 1e-12));
  }
  // Every link above the ground: the pelvis, thighs, knees, arms at every knot; the ankles
  // that end at the soles in flight only, and so the ankle-roll link, whose box reaches
  // below the sole beside it in the nominal stance.
  ASSERT_NE(clearance_of(task, "leg_left_4_link"), nullptr);
  EXPECT_EQ(clearance_of(task, "leg_left_4_link")->knots, range(0, 150));
  for (const char* link : {"leg_left_6_link", "leg_right_5_link"}) {
    ASSERT_NE(clearance_of(task, link), nullptr) << link;
    EXPECT_EQ(clearance_of(task, link)->knots, range(63, 99)) << link;
  }
  ASSERT_NE(clearance_of(task, "arm_left_7_link"), nullptr);
  EXPECT_EQ(clearance_of(task, "arm_left_7_link")->knots, range(0, 150));
  // Solved by torq's method with the physical scaling (Ipopt takes minutes there: README).
  EXPECT_EQ(task.solver.backend, SolverBackend::Torq);
  EXPECT_TRUE(task.solver.physical_scaling);
}

// --- bad task files ---------------------------------------------------------------------------

TEST(BadTaskFile, UnknownKeys) {
  expect_error(std::string(kIiwaHeader) + "durations: 2\n", 4, "durations",
               "unknown key 'durations'");
  expect_error("robot: {model: iiwa14, base: fixed}\nduration: 0.1\nrate: 50\n", 1, "robot.base",
               "unknown key 'base' (expected one of: model, floating_base, locked_joints, srdf)");
  expect_error(std::string(kAnymalHeader) + "contacts:\n  - frame: LF_FOOT\n    mu: 0.5\n", 6,
               "contacts[0].mu", "unknown key 'mu'");
  expect_error(std::string(kIiwaHeader) + "solver:\n  tolerance: 1e-6\n  max_iter: 5\n", 6,
               "solver.max_iter", "unknown key 'max_iter'");
  expect_error(std::string(kIiwaHeader) +
                   "targets:\n  - {frame: iiwa_link_ee, at: end, rotation: {euler: [0, 0, 0]}}\n",
               5, "targets[0].rotation.euler", "unknown key 'euler'");
}

TEST(BadTaskFile, MissingRequiredFields) {
  expect_error("duration: 0.1\nrate: 50\n", 1, "robot", "required field is missing");
  expect_error("robot: {model: iiwa14}\nrate: 50\n", 1, "duration", "required field is missing");
  expect_error("robot: {model: iiwa14}\nduration: 0.1\n", 1, "rate", "required field is missing");
  expect_error("robot: {floating_base: true}\nduration: 0.1\nrate: 50\n", 1, "robot.model",
               "required field is missing");
  expect_error(std::string(kAnymalHeader) + "contacts:\n  - {frame: LF_FOOT}\n", 5,
               "contacts[0].stance", "required field is missing");
}

TEST(BadTaskFile, UnknownRobotFrameJointAndPose) {
  expect_error("robot: {model: r2d2}\nduration: 0.1\nrate: 50\n", 1, "robot.model", "r2d2");
  expect_error(
      std::string(kIiwaHeader) + "targets:\n  - {frame: gripper, at: end, position: [0, 0, 1]}\n",
      5, "targets[0].frame", "unknown frame 'gripper' in robot");
  expect_error(std::string(kAnymalHeader) + "contacts:\n  - {frame: LF_TOE, stance: [[0, 0.1]]}\n",
               5, "contacts[0].frame", "unknown frame 'LF_TOE'");
  expect_error(std::string(kIiwaHeader) + "nominal:\n  joints: {elbow: 0.5}\n", 5,
               "nominal.joints.elbow", "unknown joint 'elbow'");
  expect_error(
      "robot: {model: talos}\nduration: 0.1\nrate: 50\nnominal:\n  joints: {head_1_joint: 0.1}\n",
      5, "nominal.joints.head_1_joint", "(it is locked)");
  expect_error(std::string(kAnymalHeader) + "nominal: {pose: sitting}\n", 4, "nominal.pose",
               "unknown reference pose 'sitting' (the robot's SRDF has: standing)");
}

TEST(BadTaskFile, ClearanceLinksAndValues) {
  const std::string header = kAnymalHeader;
  expect_error(header + "clearance: {links: [base, RF_KNEE]}\n", 4, "clearance.links[1]",
               "unknown link 'RF_KNEE' in robot 'anymal'");
  expect_error(header + "clearance: {links: [RF_KFE]}\n", 4, "clearance.links[0]",
               "(it is a joint's frame, not a link)");
  expect_error(header + "clearance: {except: [LF_TOE]}\n", 4, "clearance.except[0]",
               "unknown link 'LF_TOE'");
  expect_error(header + "clearance: some\n", 4, "clearance", "expected 'none' or a map");
  expect_error(header + "clearance: {links: every}\n", 4, "clearance.links",
               "expected 'all' or a list of link names");
  expect_error(header + "clearance: {margin: high}\n", 4, "clearance.margin", "");
  expect_error(header + "clearance: {at: [0.03]}\n", 4, "clearance.at[0]", "not a knot time");
  expect_error(header + "clearance: {link: [base]}\n", 4, "clearance.link", "unknown key 'link'");
}

TEST(BadTaskFile, WrongVectorSizes) {
  expect_error(std::string(kIiwaHeader) + "nominal: {configuration: [0, 0, 0, 0, 0, 0]}\n", 4,
               "nominal.configuration", "expected 7 numbers, got 6");
  expect_error(std::string(kIiwaHeader) + "final_configuration: [0, 0]\n", 4, "final_configuration",
               "expected 7 numbers, got 2");
  expect_error(
      std::string(kIiwaHeader) + "targets:\n  - {frame: iiwa_link_ee, at: end, position: [0, 1]}\n",
      5, "targets[0].position", "expected 3 numbers, got 2");
  expect_error(std::string(kIiwaHeader) + "bounds:\n  torque_limit: [1, 2, 3]\n", 5,
               "bounds.torque_limit", "expected 7 numbers, got 3");
  expect_error(std::string(kAnymalHeader) +
                   "bounds:\n  velocity_limit: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12]\n",
               5, "bounds.velocity_limit", "expected 18 numbers, got 12");
  expect_error(
      "robot: {model: talos}\nduration: 0.1\nrate: 50\ncontacts:\n"
      "  - {frame: left_sole_link, type: surface, sole: [0.2], stance: [[0, 0.1]]}\n",
      5, "contacts[0].sole", "expected 2 numbers, got 1");
}

TEST(BadTaskFile, NonNumbers) {
  expect_error("robot: {model: iiwa14}\nduration: two\nrate: 50\n", 2, "duration",
               "expected a number, got 'two'");
  expect_error(std::string(kIiwaHeader) +
                   "targets:\n  - {frame: iiwa_link_ee, at: end, position: [0, x, 1]}\n",
               5, "targets[0].position[1]", "expected a number, got 'x'");
  expect_error(std::string(kIiwaHeader) + "solver: {max_iterations: 2.5}\n", 4,
               "solver.max_iterations", "expected an integer, got '2.5'");
  expect_error(std::string(kIiwaHeader) + "solver: {threads: -2}\n", 4, "solver.threads",
               "expected 0 (one per core) or a count of threads up to 256");
  expect_error(std::string(kIiwaHeader) + "nominal: {configuration: [0, 0, .nan, 0, 0, 0, 0]}\n", 4,
               "nominal.configuration[2]", "expected a finite number");
  expect_error("robot: {model: iiwa14}\nduration: -1\nrate: 50\n", 2, "duration",
               "expected a positive number of seconds");
}

TEST(BadTaskFile, HorizonNotAWholeNumberOfSteps) {
  expect_error("robot: {model: iiwa14}\nduration: 0.1\nrate: 33\n", 3, "rate",
               "duration * rate must be a whole number of time steps");
}

TEST(BadTaskFile, StanceTimes) {
  const std::string anymal = std::string(kAnymalHeader) + "contacts:\n";
  expect_error(anymal + "  - {frame: LF_FOOT, stance: [[0, 0.2]]}\n", 5, "contacts[0].stance[0]",
               "stance [0, 0.2] s is outside the horizon [0, 0.1] s");
  expect_error(anymal + "  - {frame: LF_FOOT, stance: [[-0.02, 0.04]]}\n", 5,
               "contacts[0].stance[0]", "outside the horizon");
  expect_error(anymal + "  - {frame: LF_FOOT, stance: [[0, 0.04], [0.04, 0.1]]}\n", 5,
               "contacts[0].stance[1]", "overlaps stance 0 at t = 0.04 s");
  expect_error(anymal + "  - {frame: LF_FOOT, stance: [[0.01, 0.015]]}\n", 5,
               "contacts[0].stance[0]", "no knot falls in [0.01, 0.015] s");
  expect_error(anymal + "  - {frame: LF_FOOT, stance: [[0.06, 0.02]]}\n", 5,
               "contacts[0].stance[0]", "expected start <= end");
  expect_error(anymal + "  - {frame: LF_FOOT, stance: [[0, 0.02, 0.04]]}\n", 5,
               "contacts[0].stance[0]", "expected [start, end] in seconds");
  // A stance on its own line: the line is that of the stance.
  expect_error(
      anymal +
          "  - frame: LF_FOOT\n    stance:\n      - [0, 0.04]\n      - {from: 0.02, to: 0.1}\n",
      8, "contacts[0].stance[1]", "overlaps stance 0 at t = 0.02 s");
}

TEST(BadTaskFile, TargetTimes) {
  const std::string iiwa = std::string(kIiwaHeader) + "targets:\n";
  expect_error(iiwa + "  - {frame: iiwa_link_ee, at: 0.03, position: [0, 0, 1]}\n", 5,
               "targets[0].at", "time 0.03 s is not a knot time (the step is 0.02 s)");
  expect_error(iiwa + "  - {frame: iiwa_link_ee, at: 0.5, position: [0, 0, 1]}\n", 5,
               "targets[0].at", "time 0.5 s is outside the horizon [0, 0.1] s");
  expect_error(iiwa + "  - {frame: iiwa_link_ee, at: [0.02, -0.02], position: [0, 0, 1]}\n", 5,
               "targets[0].at[1]", "outside the horizon");
  expect_error(iiwa + "  - {frame: iiwa_link_ee, at: middle, position: [0, 0, 1]}\n", 5,
               "targets[0].at", "expected all, start, end, a time in seconds or a list of times");
  expect_error(iiwa + "  - {frame: iiwa_link_ee, at: end}\n", 5, "targets[0]",
               "expected a position, a circle or a rotation");
  expect_error(
      iiwa +
          "  - {frame: iiwa_link_ee, at: [0.04, 0.02], circle: {center: [0, 0, 1], radius: 0.1}}\n",
      5, "targets[0].circle", "increasing order");
}

TEST(BadTaskFile, BadEnumValues) {
  expect_error(std::string(kIiwaHeader) + "solver:\n  dynamics: sideways\n", 5, "solver.dynamics",
               "expected 'forward' or 'inverse', got 'sideways'");
  expect_error(std::string(kIiwaHeader) + "solver:\n  hessian: bfgs\n", 5, "solver.hessian",
               "expected 'exact' or 'limited-memory', got 'bfgs'");
  expect_error(std::string(kIiwaHeader) + "solver:\n  mu_strategy: fast\n", 5, "solver.mu_strategy",
               "expected 'monotone' or 'adaptive', got 'fast'");
  expect_error(std::string(kIiwaHeader) + "solver:\n  mu_oracle: guess\n", 5, "solver.mu_oracle",
               "got 'guess'");
  expect_error(std::string(kIiwaHeader) + "solver:\n  corrector: mehrotra\n", 5, "solver.corrector",
               "expected 'none' or 'affine', got 'mehrotra'");
  expect_error(std::string(kIiwaHeader) + "cost: time\n", 4, "cost",
               "expected 'none' or 'effort', got 'time'");
  expect_error(std::string(kAnymalHeader) +
                   "contacts:\n  - {frame: LF_FOOT, type: line, stance: [[0, 0.1]]}\n",
               5, "contacts[0].type", "expected 'point' or 'surface', got 'line'");
  expect_error(std::string(kIiwaHeader) + "initial_configuration: home\n", 4,
               "initial_configuration", "expected 'nominal' or a list of 7 numbers");
}

TEST(BadTaskFile, SoleAndContactType) {
  expect_error(
      "robot: {model: talos}\nduration: 0.1\nrate: 50\ncontacts:\n"
      "  - {frame: left_sole_link, type: surface, stance: [[0, 0.1]]}\n",
      5, "contacts[0].sole", "required field is missing");
  expect_error(
      std::string(kAnymalHeader) +
          "contacts:\n  - {frame: LF_FOOT, type: point, sole: [0.1, 0.1], stance: [[0, 0.1]]}\n",
      5, "contacts[0].sole", "only a surface contact has a sole");
  expect_error(
      "robot: {model: talos}\nduration: 0.1\nrate: 50\ncontacts:\n"
      "  - {frame: left_sole_link, type: surface, sole: [0.2, 0], stance: [[0, 0.1]]}\n",
      5, "contacts[0].sole", "both positive");
}

TEST(BadTaskFile, InvalidYaml) {
  const std::string message = error_of("robot: {model: iiwa14}\nduration: [0.1, 2\nrate: 50\n");
  EXPECT_TRUE(StartsWith(message, "task.yaml:")) << message;
  EXPECT_TRUE(Contains(message, "not valid YAML"));
  const std::string tabs = error_of("robot:\n\tmodel: iiwa14\n");
  EXPECT_TRUE(StartsWith(tabs, "task.yaml:2: not valid YAML")) << tabs;
  expect_error("- robot\n- duration\n", 1, "", "expected a map of task fields");
  // An empty file has no line to name.
  EXPECT_EQ(error_of(""),
            "task.yaml: the task file is empty (expected robot, duration, rate, ...)");
}

TEST(BadTaskFile, UnreadableFile) {
  const std::string missing = "/nonexistent/torq/missing_task.yaml";
  try {
    load_task(missing);
    ADD_FAILURE() << "loaded a missing file";
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()), missing + ": cannot read the task file");
  }
  try {
    load_task(TORQ_SOURCE_DIR "/tasks");
    ADD_FAILURE() << "loaded a directory";
  } catch (const InputError& error) {
    EXPECT_TRUE(Contains(error.what(), "tasks: is a directory, expected a task file"))
        << error.what();
  }
}

}  // namespace
}  // namespace torq
