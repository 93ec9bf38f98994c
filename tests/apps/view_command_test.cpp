// `torq view`: the page's embedded data is torq's forward kinematics of the solution, and bad
// solution files give a message naming the file and the field, exit code 1 and no page.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "apps/cli_runner.hpp"
#include "torq/algorithms/kinematics.hpp"
#include "torq/model/robot_library.hpp"

namespace torq {
namespace {

using nlohmann::json;
using test::Contains;
using test::run_torq;

constexpr int kKnots = 11;
const std::vector<std::string> kFeet = {"LF_FOOT", "RF_FOOT", "LH_FOOT", "RH_FOOT"};

/// A made-up ANYmal motion in the format of solution.json: the base rises and falls, one knee
/// bends, and the feet push on the ground at the first three and the last two knots.
json anymal_solution() {
  const Robot robot = load_robot("anymal_b");
  const Model<double>& model = robot.model;
  const VectorX<double> standing = robot.reference_configurations.at("standing");
  json solution = {
      {"task", "made_up_hop"},
      {"robot",
       {{"model", "anymal_b"}, {"floating_base", true}, {"locked_joints", json::object()}}},
      {"joint_names", model.actuated_joint_names()},
      {"dynamics", "inverse"},
      {"hessian", "exact"},
      {"time_step", 0.1},
      {"status", "solved"},
      {"iterations", 3},
      {"solve_time_s", 0.5},
      {"objective", 0.0},
      {"constraint_violation", 1e-9}};
  json contacts = json::array();
  for (const std::string& foot : kFeet)
    contacts.push_back({{"frame", foot}, {"type", "point"}, {"dim", 3}});
  solution["contacts"] = contacts;
  json times = json::array(), q = json::array(), v = json::array(), tau = json::array(),
       lambda = json::array();
  const int knee = model.idx_q[model.find_joint("LF_KFE")];
  for (int k = 0; k < kKnots; ++k) {
    times.push_back(0.1 * k);
    VectorX<double> qk = standing;
    qk[2] += 0.2 * std::sin(M_PI * k / (kKnots - 1));
    qk[5] = 0.05 * k / (kKnots - 1);  // a yaw, through the MRP
    qk[knee] += 0.3 * k / (kKnots - 1);
    q.push_back(std::vector<double>(qk.data(), qk.data() + qk.size()));
    v.push_back(std::vector<double>(model.nv, 0.0));
    if (k == kKnots - 1) continue;
    tau.push_back(std::vector<double>(model.num_actuated(), 1.0));
    const bool stance = k < 3 || k > 7;
    std::vector<double> forces;
    for (std::size_t f = 0; f < kFeet.size(); ++f)
      for (double x : {10.0, -5.0, stance ? 100.0 : 0.0}) forces.push_back(stance ? x : 0.0);
    lambda.push_back(forces);
  }
  solution["times"] = times;
  solution["q"] = q;
  solution["v"] = v;
  solution["tau"] = tau;
  solution["lambda"] = lambda;
  solution["log"] = json::array({{{"iter", 0}, {"objective", 0.0}, {"infeasibility", 1.0}},
                                 {{"iter", 1}, {"objective", 0.0}, {"infeasibility", 1e-3}}});
  return solution;
}

/// The JSON the page embeds for its script.
json embedded_data(const std::string& html) {
  const std::string opening = R"(<script type="application/json" id="torq-data">)";
  const std::size_t begin = html.find(opening);
  const std::size_t end = html.find("</script>", begin);
  if (begin == std::string::npos || end == std::string::npos) return nullptr;
  return json::parse(html.substr(begin + opening.size(), end - begin - opening.size()));
}

class ViewCommand : public ::testing::Test {
 protected:
  test::ScratchDirectory dir_;
};

TEST_F(ViewCommand, EmbedsTorqsForwardKinematicsOfEveryLinkAtEveryKnot) {
  const json solution = anymal_solution();
  const std::string path = dir_.write("solution.json", solution.dump());
  const test::CliResult result = run_torq({"view", path});
  ASSERT_EQ(result.exit_code, 0) << result;
  const std::string html_path = dir_.file("view.html");  // the default: beside the file
  EXPECT_TRUE(Contains(result.out, html_path));
  const json data = embedded_data(test::read_file(html_path));
  ASSERT_TRUE(data.is_object());
  ASSERT_EQ(data["solutions"].size(), 1u);
  const json& page = data["solutions"][0];

  const Robot robot = load_robot("anymal_b");
  const Model<double>& model = robot.model;
  Data<double> kinematics(model);
  ASSERT_EQ(page["links"].size(), robot.visuals.size());
  ASSERT_EQ(page["poses"].size(), static_cast<std::size_t>(kKnots));
  for (int k = 0; k < kKnots; ++k) {
    const std::vector<double> qk = solution["q"][k];
    forward_kinematics(model, kinematics, Eigen::Map<const VectorX<double>>(qk.data(), qk.size()));
    update_frame_placements(model, kinematics);
    const json& row = page["poses"][k];
    ASSERT_EQ(row.size(), 7 * page["links"].size());
    for (std::size_t i = 0; i < page["links"].size(); ++i) {
      const SE3<double>& expected =
          kinematics.oMf[model.frame_index(page["links"][i]["name"].get<std::string>())];
      const Vector3<double> position(row[7 * i], row[7 * i + 1], row[7 * i + 2]);
      const Eigen::Quaterniond rotation(row[7 * i + 6], row[7 * i + 3], row[7 * i + 4],
                                        row[7 * i + 5]);
      EXPECT_LT((position - expected.translation).norm(), 2e-5) << "knot " << k << ", link " << i;
      EXPECT_LT((rotation.toRotationMatrix() - expected.rotation).norm(), 1e-5)
          << "knot " << k << ", link " << i;
    }
    // Contact points too, at the feet's frames.
    for (std::size_t c = 0; c < kFeet.size(); ++c) {
      const Vector3<double> foot = kinematics.oMf[model.frame_index(kFeet[c])].translation;
      const std::vector<double> drawn = page["contacts"][c]["positions"][k];
      EXPECT_LT((Vector3<double>(drawn[0], drawn[1], drawn[2]) - foot).norm(), 2e-5);
    }
  }
  // No stances in the file: they are the runs of loaded knots, where the foot then stood.
  const json& stances = page["contacts"][0]["stances"];
  ASSERT_EQ(stances.size(), 2u);
  EXPECT_EQ(stances[0]["first_knot"], 0);
  EXPECT_EQ(stances[0]["last_knot"], 2);
  EXPECT_EQ(stances[1]["first_knot"], 8);
  EXPECT_EQ(stances[1]["last_knot"], 9);
  EXPECT_EQ(stances[0]["quaternion"], json::array({0.0, 0.0, 0.0, 1.0}))
      << "a point contact's pyramid stands on the ground, whatever the foot frame's turn";
  EXPECT_EQ(page["contacts"][0]["forces"][0], json::array({10.0, -5.0, 100.0}));
  EXPECT_EQ(page["series"]["q"]["values"].size(), static_cast<std::size_t>(kKnots));
  EXPECT_EQ(page["series"]["tau"]["values"].size(), static_cast<std::size_t>(kKnots - 1));
  EXPECT_EQ(page["series"]["q"]["labels"].size(), static_cast<std::size_t>(model.nq));
  EXPECT_EQ(page["log"]["infeasibility"], json::array({1.0, 1e-3}));
  // Plotted together: each foot's force components, and the base's six coordinates.
  EXPECT_EQ(page["series"]["lambda"]["groups"][1],
            json({{"label", "RF_FOOT"}, {"channels", {3, 4, 5}}}));
  EXPECT_EQ(page["series"]["q"]["groups"][0]["channels"], json({0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(page["task"], "made_up_hop");
}

TEST_F(ViewCommand, SeveralSolutionsInOnePageAndOutWhereAsked) {
  const std::string first = dir_.write("a.json", anymal_solution().dump());
  json other = anymal_solution();
  other["dynamics"] = "forward";
  const std::string second = dir_.write("b.json", other.dump());
  const std::string out = dir_.file("both.html");
  const test::CliResult result = run_torq({"view", first, second, "--out", out});
  ASSERT_EQ(result.exit_code, 0) << result;
  const json data = embedded_data(test::read_file(out));
  ASSERT_EQ(data["solutions"].size(), 2u);
  EXPECT_EQ(data["solutions"][1]["dynamics"], "forward");
}

TEST_F(ViewCommand, NamesFromFilesStayText) {
  json solution = anymal_solution();
  const std::string hostile = "</script><script>alert(1)</script><img src=x onerror=alert(2)>";
  solution["task"] = hostile;
  const std::string path = dir_.write("solution.json", solution.dump());
  const std::string out = dir_.file("page.html");
  ASSERT_EQ(run_torq({"view", path, "--out", out}).exit_code, 0);
  const std::string html = test::read_file(out);
  EXPECT_EQ(html.find("<script>alert"), std::string::npos);
  EXPECT_EQ(html.find("<img"), std::string::npos);
  EXPECT_EQ(embedded_data(html)["solutions"][0]["task"], hostile);
}

/// A one-joint arm of a URDF in a package folder, its link drawn from an STL file found
/// through package://, and a solution file of three knots for it.
class MeshRobot : public ViewCommand {
 protected:
  std::string write_robot(const std::string& mesh_filename) {
    std::filesystem::create_directories(dir_.file("arm_pkg/urdf"));
    std::filesystem::create_directories(dir_.file("arm_pkg/meshes"));
    // Bytes of every value, a NUL among them: the file is embedded as it is.
    std::ofstream(dir_.file("arm_pkg/meshes/arm.stl"), std::ios::binary)
        << std::string("solid x\0\xff\x80", 10);
    const std::string urdf = dir_.write("arm_pkg/urdf/arm.urdf",
                                        R"(<robot name="arm"><link name="base"/>
  <link name="arm"><inertial><mass value="1"/>
    <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <visual><geometry><mesh filename=")" + mesh_filename +
                                            R"(" scale="2 2 2"/></geometry></visual></link>
  <joint name="elbow" type="revolute"><parent link="base"/><child link="arm"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>)");
    const json solution = {{"robot", {{"model", urdf}, {"floating_base", false}}},
                           {"contacts", json::array()},
                           {"times", {0.0, 0.1, 0.2}},
                           {"q", {{0.0}, {0.1}, {0.2}}},
                           {"v", {{0.0}, {1.0}, {0.0}}},
                           {"tau", {{0.5}, {0.5}}},
                           {"lambda", {json::array(), json::array()}}};
    return dir_.write("solution.json", solution.dump());
  }
};

TEST_F(MeshRobot, EmbedsAMeshFoundThroughItsPackage) {
  const std::string path = write_robot("package://arm_pkg/meshes/arm.stl");
  const test::CliResult result = run_torq({"view", path});
  ASSERT_EQ(result.exit_code, 0) << result;
  EXPECT_EQ(result.err, "");
  const json shape = embedded_data(
      test::read_file(dir_.file("view.html")))["solutions"][0]["links"][0]["shapes"][0];
  EXPECT_EQ(shape["type"], "mesh");
  EXPECT_EQ(shape["format"], "stl");
  EXPECT_EQ(shape["data"], "c29saWQgeAD/gA==");  // base64 of the file's ten bytes
  EXPECT_EQ(shape["scale"], json::array({2.0, 2.0, 2.0}));
}

TEST_F(MeshRobot, AMissingMeshIsAWarningAndTheRestIsDrawn) {
  const std::string path = write_robot("package://arm_pkg/meshes/elbow.stl");
  const test::CliResult result = run_torq({"view", path});
  ASSERT_EQ(result.exit_code, 0) << result;
  EXPECT_TRUE(Contains(result.err, "warning: " + path +
                                       ": link 'arm': mesh "
                                       "'package://arm_pkg/meshes/elbow.stl' not found"));
  const json page = embedded_data(test::read_file(dir_.file("view.html")))["solutions"][0];
  EXPECT_FALSE(page["links"][0]["shapes"][0].contains("data"));
  EXPECT_EQ(page["poses"].size(), 3u);
}

/// Bad solution files: exit code 1, the file and the field named, no page written.
class BadSolution : public ViewCommand {
 protected:
  void expect_failure(const std::string& text, const std::vector<std::string>& pieces) {
    const std::string path = dir_.write("solution.json", text);
    const std::string good = dir_.write("good.json", anymal_solution().dump());
    const std::set<std::string> before = dir_.entries();
    // The bad file second: nothing is written even though the first one is fine.
    const test::CliResult result = run_torq({"view", good, path, "--out", dir_.file("page.html")});
    ASSERT_TRUE(result.exited) << result;
    EXPECT_EQ(result.exit_code, 1) << result;
    EXPECT_TRUE(result.err.starts_with("torq: error: " + path + ": ")) << result;
    for (const std::string& piece : pieces) EXPECT_TRUE(Contains(result.err, piece));
    EXPECT_EQ(dir_.entries(), before) << "a page or a temporary file was left behind";
  }
};

TEST_F(BadSolution, UnknownRobot) {
  json solution = anymal_solution();
  solution["robot"]["model"] = "no_such_robot";
  expect_failure(solution.dump(), {"robot.model: ", "no_such_robot", "not a bundled robot"});
}

TEST_F(BadSolution, TruncatedFile) {
  const std::string text = anymal_solution().dump();
  expect_failure(text.substr(0, text.size() / 2), {});
}

TEST_F(BadSolution, MismatchedLengths) {
  json solution = anymal_solution();
  solution["q"].erase(3);
  expect_failure(solution.dump(), {"q: expected 11 rows", "got 10 rows"});
  solution = anymal_solution();
  solution["lambda"][4].erase(0);
  expect_failure(solution.dump(), {"lambda[4]: expected 12"});
  solution = anymal_solution();
  solution["tau"].push_back(solution["tau"][0]);
  expect_failure(solution.dump(), {"tau: expected 10 rows"});
}

TEST_F(BadSolution, MissingOrWrongFields) {
  json solution = anymal_solution();
  solution.erase("times");
  expect_failure(solution.dump(), {"times: missing"});
  solution = anymal_solution();
  solution["contacts"][2]["frame"] = "NO_FOOT";
  expect_failure(solution.dump(), {"contacts[2].frame: unknown frame 'NO_FOOT'"});
  solution = anymal_solution();
  solution["q"][0][0] = "x";
  expect_failure(solution.dump(), {"q[0]"});
  solution = anymal_solution();
  solution["joint_names"][0] = "elbow";
  expect_failure(solution.dump(), {"joint_names: expected the actuated joints"});
  expect_failure("[1, 2]", {"expected a solution object"});
}

TEST_F(ViewCommand, UsageErrors) {
  EXPECT_EQ(run_torq({"view"}).exit_code, 2);
  EXPECT_EQ(run_torq({"view", "a.json", "--colour", "red"}).exit_code, 2);
  const test::CliResult help = run_torq({"view", "--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_TRUE(Contains(help.out, "usage: torq view"));
}

}  // namespace
}  // namespace torq
