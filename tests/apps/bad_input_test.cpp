// Bad input to the command line: every case must end with a message that names the file and
// the field (or the option), exit code 1 (input) or 2 (usage), never a crash, and must leave
// no output file behind.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "apps/cli_runner.hpp"

namespace torq {
namespace {

using test::Contains;
using test::run_torq;

constexpr int kInputError = 1;
constexpr int kUsageError = 2;

/// A link with a unit inertia, or without <inertial> when `mass` is empty.
std::string urdf_link(const std::string& name, const std::string& mass = "1",
                      const std::string& inertial_origin = "0 0 0") {
  if (mass.empty()) return "<link name=\"" + name + "\"/>";
  return "<link name=\"" + name + "\"><inertial><origin xyz=\"" + inertial_origin +
         "\"/><mass value=\"" + mass +
         "\"/><inertia ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" "
         "izz=\"0.1\"/></inertial></link>";
}

/// A two-link robot: base -> joint `elbow` of `type` -> link `arm`.
std::string two_link_urdf(const std::string& type, const std::string& arm_link,
                          const std::string& joint_origin = "0 0 0.5") {
  return "<robot name=\"two_links\">" + urdf_link("base") + arm_link +
         "<joint name=\"elbow\" type=\"" + type +
         "\"><parent link=\"base\"/><child link=\"arm\"/><origin xyz=\"" + joint_origin +
         "\"/><axis xyz=\"0 1 0\"/><limit lower=\"-1\" upper=\"1\" effort=\"10\" "
         "velocity=\"2\"/></joint></robot>";
}

class BadInput : public ::testing::Test {
 protected:
  /// Runs torq and checks how it failed: `exit_code`, no signal, and every one of `pieces`
  /// in the message.
  void expect_failure(const std::vector<std::string>& arguments, int exit_code,
                      const std::vector<std::string>& pieces) {
    const std::set<std::string> before = dir_.entries();
    const test::CliResult result = run_torq(arguments);
    ASSERT_TRUE(result.exited) << "killed by a signal\n" << result;
    EXPECT_EQ(result.exit_code, exit_code) << result;
    EXPECT_TRUE(result.err.starts_with("torq: error: ")) << result;
    EXPECT_EQ(result.out, "") << result;
    for (const std::string& piece : pieces) EXPECT_TRUE(Contains(result.err, piece));
    EXPECT_EQ(dir_.entries(), before) << "files left behind";
  }

  /// `torq model eval ROBOT --input state.json --output out.json` with `state` as the file.
  void expect_eval_input_failure(const std::string& robot, const std::string& state,
                                 const std::vector<std::string>& pieces) {
    const std::string input = dir_.write("state.json", state);
    expect_failure({"model", "eval", robot, "--input", input, "--output", output()}, kInputError,
                   pieces);
  }

  void expect_urdf_failure(const std::string& urdf, const std::vector<std::string>& pieces) {
    const std::string path = dir_.write("robot.urdf", urdf);
    expect_failure({"model", "info", path}, kInputError, pieces);
    expect_failure({"model", "eval", path, "--random", "1", "--output", output()}, kInputError,
                   pieces);
  }

  std::string output() const { return dir_.file("out.json"); }

  test::ScratchDirectory dir_;
};

TEST_F(BadInput, MissingUrdfFile) {
  expect_failure({"model", "info", dir_.file("missing.urdf")}, kInputError,
                 {"missing.urdf", "no such URDF file"});
  expect_failure(
      {"model", "eval", dir_.file("missing.urdf"), "--random", "1", "--output", output()},
      kInputError, {"missing.urdf"});
}

TEST_F(BadInput, EmptyRobotName) {
  // The message named nothing (": no such URDF file"); found by the command-line mutation test.
  expect_failure({"model", "info", ""}, kInputError, {"robot ''", "no such URDF file"});
}

TEST_F(BadInput, DirectoryGivenAsUrdf) {
  std::filesystem::create_directory(dir_.file("folder.urdf"));
  expect_failure({"model", "info", dir_.file("folder.urdf")}, kInputError,
                 {"folder.urdf", "is a directory"});
}

TEST_F(BadInput, MalformedXml) {
  expect_urdf_failure("<robot name=\"r\"><link name=\"base\">", {"robot.urdf", "invalid URDF"});
}

TEST_F(BadInput, MovingLinkWithoutInertia) {
  expect_urdf_failure(two_link_urdf("revolute", urdf_link("arm", "")),
                      {"robot.urdf", "link 'arm'", "joint 'elbow'"});
}

TEST_F(BadInput, UnsupportedJointTypes) {
  expect_urdf_failure(two_link_urdf("planar", urdf_link("arm")),
                      {"robot.urdf", "joint 'elbow'", "planar"});
  expect_urdf_failure(two_link_urdf("floating", urdf_link("arm")),
                      {"robot.urdf", "joint 'elbow'", "floating"});
}

TEST_F(BadInput, NonFiniteNumbersInTheUrdf) {
  expect_urdf_failure(two_link_urdf("revolute", urdf_link("arm", "nan")),
                      {"robot.urdf", "[arm]", "nan"});
  expect_urdf_failure(two_link_urdf("revolute", urdf_link("arm", "1", "inf 0 0")),
                      {"robot.urdf", "[arm]"});
  expect_urdf_failure(two_link_urdf("revolute", urdf_link("arm"), "0 inf 0"),
                      {"robot.urdf", "[elbow]", "inf"});
}

TEST_F(BadInput, UnknownLockedJoint) {
  expect_failure({"model", "info", "talos", "--lock", "knee=0.5"}, kInputError,
                 {"knee", "cannot lock"});
  expect_failure(
      {"model", "eval", "anymal_b", "--random", "1", "--lock", "LF_KNEE=0", "--output", output()},
      kInputError, {"LF_KNEE"});
}

TEST_F(BadInput, LockedJointOutsideItsLimits) {
  expect_failure({"model", "info", "iiwa14", "--lock", "iiwa_joint_2=3"}, kInputError,
                 {"iiwa_joint_2", "outside its limits"});
}

TEST_F(BadInput, MalformedLockOption) {
  expect_failure({"model", "info", "talos", "--lock", "head_1_joint"}, kUsageError,
                 {"--lock head_1_joint", "JOINT=VALUE"});
  expect_failure({"model", "info", "talos", "--lock", "head_1_joint=up"}, kUsageError,
                 {"head_1_joint=up", "finite"});
  expect_failure({"model", "info", "talos", "--lock", "head_1_joint=nan"}, kUsageError,
                 {"head_1_joint=nan"});
  expect_failure({"model", "info", "talos", "--lock"}, kUsageError, {"--lock", "needs a value"});
}

TEST_F(BadInput, UnknownFrame) {
  expect_eval_input_failure("iiwa14", R"({"frames": ["iiwa_link_ee", "gripper"]})",
                            {"state.json", "frames[1]", "unknown frame 'gripper'"});
  expect_eval_input_failure(
      "anymal_b", R"({"contacts": [{"frame": "LF_TOE", "type": "point", "force": [0, 0, 1]}]})",
      {"state.json", "contacts[0].frame", "unknown frame 'LF_TOE'"});
  expect_failure(
      {"model", "eval", "iiwa14", "--random", "3", "--frame", "tool0", "--output", output()},
      kInputError, {"--frame tool0", "unknown frame 'tool0'"});
}

TEST_F(BadInput, WrongVectorSizes) {
  expect_eval_input_failure("anymal_b", R"({"q": [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]})",
                            {"state.json", "q: expected 18 numbers, got 12"});
  expect_eval_input_failure("iiwa14", R"({"v": [1, 2]})",
                            {"state.json", "v: expected 7 numbers, got 2"});
  expect_eval_input_failure("iiwa14", R"({"a": 3})",
                            {"state.json", "a: expected 7 numbers, got the number 3"});
  std::string tau_33 = "0";
  for (int k = 1; k < 33; ++k) tau_33 += ", 0";
  expect_eval_input_failure(
      "talos", "{\"tau\": [" + tau_33 + "]}",
      {"state.json", "tau: expected 27 numbers (one per actuated joint), got 33"});
}

TEST_F(BadInput, NonNumbersAndNonFiniteNumbersInTheState) {
  expect_eval_input_failure("iiwa14", R"({"q": [0, 0, 0, "nan", 0, 0, 0]})",
                            {"state.json", "q[3]", "expected a number, got the string \"nan\""});
  expect_eval_input_failure("iiwa14", R"({"q": [0, 0, 0, 0, 0, 0, "inf"]})",
                            {"state.json", "q[6]"});
  expect_eval_input_failure("iiwa14", R"({"v": [0, 0, true, 0, 0, 0, 0]})",
                            {"state.json", "v[2]", "true"});
  expect_eval_input_failure("iiwa14", R"({"a": [0, 0, 0, 0, 0, null, 0]})",
                            {"state.json", "a[5]", "null"});
  expect_eval_input_failure("iiwa14", R"({"a": [0, 0, 0, 0, 0, 1e999, 0]})",
                            {"state.json", "1e999"});
}

TEST_F(BadInput, MalformedJson) {
  expect_eval_input_failure("iiwa14", R"({"q": [0, 0,)",
                            {"state.json", "malformed JSON", "line 1"});
  expect_eval_input_failure("iiwa14", "", {"state.json", "malformed JSON"});
  expect_eval_input_failure("iiwa14", "[1, 2]", {"state.json", "expected a JSON object"});
  expect_eval_input_failure("iiwa14", R"({"q": [0, 0, 0, 0, 0, 0, 0], "q": []})",
                            {"state.json", "'q' appears twice"});
}

TEST_F(BadInput, MissingInputFile) {
  expect_failure(
      {"model", "eval", "iiwa14", "--input", dir_.file("nowhere.json"), "--output", output()},
      kInputError, {"nowhere.json", "cannot open"});
}

TEST_F(BadInput, UnknownInputKey) {
  expect_eval_input_failure("iiwa14", R"({"q": [0, 0, 0, 0, 0, 0, 0], "qdot": []})",
                            {"state.json", "unknown key 'qdot'"});
  expect_eval_input_failure(
      "anymal_b",
      R"({"contacts": [{"frame": "LF_FOOT", "type": "point", "force": [0, 0, 1], "mu": 0.7}]})",
      {"state.json", "contacts[0]", "unknown key 'mu'"});
}

TEST_F(BadInput, BadContacts) {
  expect_eval_input_failure(
      "anymal_b", R"({"contacts": [{"frame": "LF_FOOT", "type": "line", "force": [0, 0, 1]}]})",
      {"state.json", "contacts[0].type", "\"point\" or \"surface\"", "line"});
  expect_eval_input_failure(
      "anymal_b", R"({"contacts": [{"frame": "LF_FOOT", "type": "point", "force": [0, 0, 1]},
                                                         {"frame": "RF_FOOT", "type": "point", "force": [0, 0, 1, 0, 0, 0]}]})",
      {"state.json: contacts[1].force: expected 3 numbers for a point contact, got 6"});
  expect_eval_input_failure(
      "talos",
      R"({"contacts": [{"frame": "left_sole_link", "type": "surface", "force": [0, 0, 1]}]})",
      {"state.json: contacts[0].force: expected 6 numbers for a surface contact, got 3"});
  expect_eval_input_failure("anymal_b", R"({"contacts": [{"frame": "LF_FOOT", "type": "point"}]})",
                            {"state.json", "contacts[0]", "missing key 'force'"});
  expect_eval_input_failure("anymal_b", R"({"contacts": {"frame": "LF_FOOT"}})",
                            {"state.json", "contacts"});
}

TEST_F(BadInput, FailedEvalLeavesAnExistingOutputFileUntouched) {
  dir_.write("out.json", "previous result\n");
  expect_eval_input_failure("iiwa14", R"({"q": [1]})",
                            {"state.json", "q: expected 7 numbers, got 1"});
  EXPECT_EQ(test::read_file(output()), "previous result\n");
}

TEST_F(BadInput, OutputIntoAMissingDirectory) {
  expect_failure(
      {"model", "eval", "iiwa14", "--random", "1", "--output", dir_.file("no/such/dir/out.json")},
      kInputError, {"out.json", "cannot create"});
}

TEST_F(BadInput, BadSrdf) {
  const std::string missing = dir_.file("missing.srdf");
  expect_failure({"model", "info", "anymal_b", "--srdf", missing}, kInputError, {"missing.srdf"});
  const std::string broken = dir_.write("broken.srdf", "<robot><group_state name=\"x\">");
  expect_failure({"model", "info", "anymal_b", "--srdf", broken}, kInputError,
                 {"broken.srdf", "malformed"});
  const std::string no_pose = dir_.write("no_pose.srdf", "<robot name=\"talos\"/>");
  expect_failure({"model", "info", "talos", "--srdf", no_pose}, kInputError,
                 {"no_pose.srdf", "half_sitting"});
}

TEST_F(BadInput, UnknownOptionsAndCommands) {
  expect_failure({"model", "info", "iiwa14", "--colour"}, kUsageError,
                 {"unknown option '--colour'", "torq model info"});
  expect_failure({"model", "eval", "iiwa14", "--random", "1", "--json"}, kUsageError,
                 {"unknown option '--json'"});
  expect_failure({"--verbose"}, kUsageError, {"unknown option '--verbose'"});
  expect_failure({"simulation"}, kUsageError, {"unknown command 'simulation'"});
  expect_failure({"simulate"}, kUsageError, {"missing the solution file", "torq simulate --help"});
  expect_failure({"model", "show"}, kUsageError, {"unknown subcommand 'show'"});
  expect_failure({}, kUsageError, {"missing command"});
  expect_failure({"model", "info"}, kUsageError, {"missing ROBOT"});
  expect_failure({"model", "info", "iiwa14", "talos"}, kUsageError,
                 {"unexpected argument 'talos'"});
  expect_failure({"model", "eval", "iiwa14"}, kUsageError, {"--input", "--random"});
  expect_failure({"model", "eval", "iiwa14", "--random", "seven"}, kUsageError, {"--random seven"});
  expect_failure({"model", "info", "iiwa14", "--fixed-base", "--floating-base"}, kUsageError,
                 {"exclude each other"});
}

}  // namespace
}  // namespace torq
