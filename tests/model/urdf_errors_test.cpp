// Bad URDF and SRDF input through the library: every problem is a torq::InputError whose
// message names the file and the link or joint at fault (STYLE.md: errors name the file, the
// field and what was expected).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>

#include "torq/common/error.hpp"
#include "torq/model/robot_library.hpp"
#include "torq/model/srdf.hpp"
#include "torq/model/urdf.hpp"

namespace torq {
namespace {

constexpr const char* kSource = "robot.urdf";

/// A link with a diagonal inertia, or none when `mass` is empty.
std::string urdf_link(const std::string& name, const std::string& mass = "1",
                      const std::string& inertial_origin = "0 0 0",
                      const std::string& ixx = "0.1") {
  if (mass.empty()) return "<link name=\"" + name + "\"/>";
  return "<link name=\"" + name + "\"><inertial><origin xyz=\"" + inertial_origin +
         "\"/><mass value=\"" + mass + "\"/><inertia ixx=\"" + ixx +
         "\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"0.1\"/></inertial></link>";
}

struct JointSpec {
  std::string type = "revolute";
  std::string origin = "0 0 0.5";
  std::string axis = "0 1 0";
  std::string limit = R"(<limit lower="-1" upper="1" effort="10" velocity="2"/>)";
};

/// base -> joint `elbow` -> `arm_link` (named "arm").
std::string two_link_urdf(const std::string& arm_link, const JointSpec& joint = {}) {
  return "<robot name=\"two_links\">" + urdf_link("base") + arm_link +
         "<joint name=\"elbow\" type=\"" + joint.type +
         "\"><parent link=\"base\"/><child link=\"arm\"/><origin xyz=\"" + joint.origin +
         "\"/><axis xyz=\"" + joint.axis + "\"/>" + joint.limit + "</joint></robot>";
}

/// The message of the InputError `build` throws; fails the test if it throws nothing or
/// anything else.
template <typename Build>
std::string input_error_of(Build build) {
  try {
    build();
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not an InputError: " << typeid(e).name() << ": " << e.what();
    return "";
  }
  ADD_FAILURE() << "no error";
  return "";
}

std::string urdf_error(const std::string& urdf, const ModelOptions& options = {}) {
  return input_error_of([&] { model_from_urdf_string(urdf, options, kSource); });
}

::testing::AssertionResult Contains(const std::string& text, const std::string& piece) {
  if (text.find(piece) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << piece << "' not found in: " << text;
}

/// Passes if `message` starts with the source and names every piece.
void expect_message(const std::string& message, const std::vector<std::string>& pieces) {
  EXPECT_TRUE(message.starts_with(std::string(kSource) + ": ")) << message;
  for (const std::string& piece : pieces) EXPECT_TRUE(Contains(message, piece));
}

TEST(UrdfErrors, TheTestUrdfIsValid) {
  const Model<double> model = model_from_urdf_string(two_link_urdf(urdf_link("arm")), {}, kSource);
  EXPECT_EQ(model.nv, 1);
}

TEST(UrdfErrors, MalformedXml) {
  expect_message(urdf_error("<robot name=\"r\"><link name=\"base\">"), {"invalid URDF"});
  expect_message(urdf_error(""), {"invalid URDF"});
  expect_message(urdf_error("<model/>"), {"invalid URDF", "robot"});
}

TEST(UrdfErrors, MovingLinkWithoutInertia) {
  expect_message(urdf_error(two_link_urdf(urdf_link("arm", ""))),
                 {"link 'arm'", "joint 'elbow'", "mass"});
  expect_message(urdf_error(two_link_urdf(urdf_link("arm", "0"))), {"link 'arm'", "joint 'elbow'"});
}

TEST(UrdfErrors, UnsupportedJointTypes) {
  expect_message(urdf_error(two_link_urdf(urdf_link("arm"), {.type = "planar"})),
                 {"joint 'elbow'", "planar"});
  expect_message(urdf_error(two_link_urdf(urdf_link("arm"), {.type = "floating"})),
                 {"joint 'elbow'", "floating"});
  expect_message(urdf_error(two_link_urdf(urdf_link("arm"), {.type = "hinge"})),
                 {"[elbow]", "hinge"});
}

TEST(UrdfErrors, NonFiniteNumbers) {
  // urdfdom logs these and returns a model with the inertial dropped or zeroed; torq refuses.
  for (const char* mass : {"nan", "inf", "heavy"})
    expect_message(urdf_error(two_link_urdf(urdf_link("arm", mass))), {"[arm]", mass});
  expect_message(urdf_error(two_link_urdf(urdf_link("arm", "1", "inf 0 0"))), {"[arm]", "inf"});
  expect_message(urdf_error(two_link_urdf(urdf_link("arm", "1", "0 0 0", "nan"))), {"[arm]"});
  expect_message(urdf_error(two_link_urdf(urdf_link("arm"), {.origin = "0 inf 0"})),
                 {"[elbow]", "inf"});
  expect_message(urdf_error(two_link_urdf(urdf_link("arm"), {.axis = "nan 0 1"})),
                 {"[elbow]", "nan"});
  expect_message(urdf_error(two_link_urdf(
                     urdf_link("arm"),
                     {.limit = R"(<limit lower="nan" upper="1" effort="1" velocity="1"/>)"})),
                 {"[elbow]", "nan"});
}

TEST(UrdfErrors, PhysicallyImpossibleValues) {
  expect_message(urdf_error(two_link_urdf(urdf_link("arm", "-2"))), {"link 'arm'", "mass"});
  expect_message(urdf_error(two_link_urdf(urdf_link("arm", "1", "0 0 0", "-0.1"))),
                 {"link 'arm'", "positive semi-definite"});
  expect_message(urdf_error(two_link_urdf(urdf_link("arm"), {.axis = "0 0 0"})),
                 {"joint 'elbow'", "axis"});
  expect_message(
      urdf_error(two_link_urdf(
          urdf_link("arm"), {.limit = R"(<limit lower="1" upper="-1" effort="1" velocity="1"/>)"})),
      {"joint 'elbow'", "lower"});
}

TEST(UrdfErrors, BadLockedJoints) {
  const std::string urdf = two_link_urdf(urdf_link("arm"));
  expect_message(urdf_error(urdf, {.locked_joints = {{"wrist", 0.0}}}), {"'wrist'", "lock"});
  expect_message(urdf_error(urdf, {.locked_joints = {{"elbow", 2.0}}}),
                 {"'elbow'", "outside its limits"});
  expect_message(
      urdf_error(urdf, {.locked_joints = {{"elbow", std::numeric_limits<double>::quiet_NaN()}}}),
      {"'elbow'", "finite"});
}

RobotOptions srdf_option(const std::string& path) {
  RobotOptions options;
  options.srdf_path = path;
  return options;
}

class UrdfFileErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern =
        (std::filesystem::temp_directory_path() / "torq-urdf-test-XXXXXX").string();
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
    dir_ = pattern;
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }

  std::filesystem::path dir_;
};

TEST_F(UrdfFileErrors, MissingFileAndDirectory) {
  const std::string missing = (dir_ / "missing.urdf").string();
  EXPECT_TRUE(Contains(input_error_of([&] { model_from_urdf_file(missing, {}); }), missing));
  EXPECT_TRUE(Contains(input_error_of([&] { load_robot(missing); }), missing));
  EXPECT_TRUE(Contains(input_error_of([&] { load_robot(dir_.string()); }), "is a directory"));
  EXPECT_TRUE(
      Contains(input_error_of([&] { model_from_urdf_file(dir_.string(), {}); }), "is a directory"));
  EXPECT_TRUE(Contains(input_error_of([&] { load_robot("anymal_c"); }), "not a bundled robot"));
}

TEST_F(UrdfFileErrors, ErrorsInAFileNameTheFile) {
  const std::string path = write("arm.urdf", two_link_urdf(urdf_link("arm", "nan")));
  const std::string from_file = input_error_of([&] { model_from_urdf_file(path, {}); });
  EXPECT_TRUE(from_file.starts_with(path + ": ")) << from_file;
  EXPECT_TRUE(Contains(from_file, "[arm]"));
  const std::string from_library = input_error_of([&] { load_robot(path); });
  EXPECT_TRUE(from_library.starts_with(path + ": ")) << from_library;
}

TEST_F(UrdfFileErrors, LoadRobotReadsTheSrdfBesideTheUrdf) {
  const std::string path = write("arm.urdf", two_link_urdf(urdf_link("arm")));
  write(
      "arm.srdf",
      R"(<robot name="two_links"><group_state name="bent" group="all"><joint name="elbow" value="0.5"/></group_state></robot>)");
  const Robot robot = load_robot(path);
  ASSERT_TRUE(robot.reference_configurations.contains("bent"));
  EXPECT_EQ(robot.reference_configurations.at("bent")[0], 0.5);

  write(
      "arm.srdf",
      R"(<robot name="two_links"><group_state name="bent"><joint name="elbow" value="half"/></group_state></robot>)");
  const std::string message = input_error_of([&] { load_robot(path); });
  EXPECT_TRUE(Contains(message, "arm.srdf"));
  EXPECT_TRUE(Contains(message, "joint 'elbow'"));
}

TEST_F(UrdfFileErrors, UserSrdfWithoutTheLockingPose) {
  // talos locks joints at its half_sitting pose; an SRDF without it is an input error, not a
  // std::out_of_range from deep inside.
  const std::string srdf =
      write("other.srdf", R"(<robot name="talos"><group_state name="crouch"/></robot>)");
  const std::string message = input_error_of([&] { load_robot("talos", srdf_option(srdf)); });
  EXPECT_TRUE(Contains(message, "other.srdf"));
  EXPECT_TRUE(Contains(message, "half_sitting"));
  EXPECT_TRUE(Contains(
      input_error_of([&] { load_robot("anymal_b", srdf_option((dir_ / "none.srdf").string())); }),
      "none.srdf"));
}

TEST(UrdfErrors, BundledRobotsStillLoad) {
  // The strict checks (urdfdom errors, inertias, limits) must not reject the bundled models.
  for (const std::string& name : builtin_robot_names()) EXPECT_NO_THROW(load_robot(name)) << name;
}

std::string srdf_error(const std::string& srdf) {
  return input_error_of([&] { read_srdf_poses(srdf, "robot.srdf"); });
}

TEST(SrdfErrors, MalformedDocuments) {
  EXPECT_TRUE(
      Contains(srdf_error("<robot><group_state name=\"a\">"), "robot.srdf: malformed SRDF XML"));
  EXPECT_TRUE(Contains(srdf_error("<model/>"), "robot.srdf: an SRDF must have a <robot>"));
  EXPECT_TRUE(Contains(srdf_error("<robot><group_state/></robot>"),
                       "robot.srdf: <group_state> without a 'name'"));
}

TEST(SrdfErrors, BadJointValuesNameThePoseAndTheJoint) {
  const auto pose = [](const std::string& joints) {
    return "<robot><group_state name=\"stand\">" + joints + "</group_state></robot>";
  };
  for (const char* value : {"nan", "inf", "1abc", "", "1e999"}) {
    const std::string message =
        srdf_error(pose("<joint name=\"knee\" value=\"" + std::string(value) + "\"/>"));
    EXPECT_TRUE(Contains(message, "robot.srdf: <group_state name=\"stand\">, joint 'knee'"))
        << value;
    EXPECT_TRUE(Contains(message, "not a finite number")) << value;
  }
  EXPECT_TRUE(Contains(srdf_error(pose("<joint name=\"knee\"/>")), "joint 'knee': no 'value'"));
  EXPECT_TRUE(Contains(srdf_error(pose("<joint value=\"1\"/>")), "without a 'name'"));
  EXPECT_TRUE(Contains(
      srdf_error(pose("<joint name=\"knee\" value=\"1\"/><joint name=\"knee\" value=\"2\"/>")),
      "joint 'knee': given twice"));
  EXPECT_TRUE(
      Contains(srdf_error("<robot><group_state name=\"a\"/><group_state name=\"a\"/></robot>"),
               "<group_state name=\"a\">: a pose of that name is already defined"));
}

TEST(SrdfErrors, ValidValuesAreRead) {
  const auto poses = read_srdf_poses(
      "<robot><group_state name=\"stand\"><joint name=\"knee\" value=\" -1.5e-1 "
      "\"/></group_state></robot>",
      "s");
  EXPECT_EQ(poses.at("stand").joints.at("knee"), -0.15);
}

}  // namespace
}  // namespace torq
