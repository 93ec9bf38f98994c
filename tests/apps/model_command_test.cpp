// `torq model info` and `torq model eval` run as a user would: the real binary, its JSON parsed
// back and checked against the equations of motion and against the library.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "apps/cli_runner.hpp"
#include "support/finite_differences.hpp"
#include "torq/algorithms/configuration.hpp"
#include "torq/algorithms/forward_dynamics.hpp"
#include "torq/algorithms/inverse_dynamics.hpp"
#include "torq/algorithms/jacobian.hpp"
#include "torq/algorithms/kinematics.hpp"
#include "torq/model/robot_library.hpp"

namespace torq {
namespace {

using nlohmann::json;
using test::Contains;
using test::run_torq;

/// Runs torq, expects success and returns the JSON it printed.
json run_for_json(const std::vector<std::string>& arguments) {
  const test::CliResult result = run_torq(arguments);
  EXPECT_TRUE(result.exited && result.exit_code == 0) << result;
  EXPECT_EQ(result.err, "");
  try {
    return json::parse(result.out);
  } catch (const json::exception& e) {
    ADD_FAILURE() << "not JSON: " << e.what() << "\n" << result;
    return json::object();
  }
}

VectorX<double> to_vector(const json& array) {
  const auto values = array.get<std::vector<double>>();
  return Eigen::Map<const VectorX<double>>(values.data(), static_cast<Eigen::Index>(values.size()));
}

/// A matrix from an array of rows; `columns` fixes the shape of an empty one.
MatrixX<double> to_matrix(const json& rows, int columns) {
  MatrixX<double> m(static_cast<Eigen::Index>(rows.size()), columns);
  for (std::size_t i = 0; i < rows.size(); ++i)
    m.row(static_cast<Eigen::Index>(i)) = to_vector(rows[i]).transpose();
  return m;
}

json to_json_array(const VectorX<double>& x) { return std::vector<double>(x.begin(), x.end()); }

double relative_error(const VectorX<double>& a, const VectorX<double>& b) {
  return (a - b).norm() / std::max(1.0, b.norm());
}

/// A reproducible state within the limits of `model`, as an input file's JSON.
json random_state_json(const Model<double>& model, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const auto random_vector = [&](int n, double scale) {
    VectorX<double> x(n);
    for (double& value : x) value = scale * unit(rng);
    return to_json_array(x);
  };
  return {{"q", to_json_array(random_configuration(model, rng))},
          {"v", random_vector(model.nv, 1.0)},
          {"a", random_vector(model.nv, 1.0)},
          {"tau", random_vector(model.num_actuated(), 20.0)}};
}

struct ExpectedSizes {
  std::string robot;
  int nq, nv, actuated;
  bool floating_base;
  std::size_t locked;
};

// Names the robot in test output instead of a byte dump.
void PrintTo(const ExpectedSizes& sizes, std::ostream* os) { *os << sizes.robot; }

class ModelInfo : public ::testing::TestWithParam<ExpectedSizes> {};

TEST_P(ModelInfo, JsonHasTheKeysAndSizes) {
  const ExpectedSizes& expected = GetParam();
  const json info = run_for_json({"model", "info", expected.robot, "--json"});
  for (const char* key : {"nq", "nv", "floating_base", "joint_names", "frames", "locked_joints",
                          "mass", "limits", "reference_poses"})
    EXPECT_TRUE(info.contains(key)) << key;
  EXPECT_EQ(info["nq"], expected.nq);
  EXPECT_EQ(info["nv"], expected.nv);
  EXPECT_EQ(info["floating_base"], expected.floating_base);
  EXPECT_EQ(info["joint_names"].size(), static_cast<std::size_t>(expected.actuated));
  EXPECT_EQ(info["locked_joints"].size(), expected.locked);
  for (const char* limit : {"lower_position", "upper_position", "velocity", "effort"})
    EXPECT_EQ(info["limits"][limit].size(), info["joint_names"].size()) << limit;
  for (const auto& [name, q] : info["reference_poses"].items())
    EXPECT_EQ(q.size(), static_cast<std::size_t>(expected.nq)) << name;
  EXPECT_GT(info["mass"].get<double>(), 0.0);

  const Robot robot = load_robot(expected.robot);
  EXPECT_EQ(info["joint_names"].get<std::vector<std::string>>(),
            robot.model.actuated_joint_names());
  ASSERT_EQ(info["frames"].size(), robot.model.frames.size());
  for (std::size_t f = 0; f < robot.model.frames.size(); ++f)
    EXPECT_EQ(info["frames"][f], robot.model.frames[f].name);
  EXPECT_NEAR(info["mass"].get<double>(), robot.model.total_mass(), 1e-12);
}

TEST_P(ModelInfo, TextListsTheModel) {
  const ExpectedSizes& expected = GetParam();
  const test::CliResult result = run_torq({"model", "info", expected.robot});
  ASSERT_TRUE(result.exited && result.exit_code == 0) << result;
  EXPECT_TRUE(Contains(result.out, "nq           " + std::to_string(expected.nq)));
  EXPECT_TRUE(Contains(result.out, "nv           " + std::to_string(expected.nv)));
  EXPECT_TRUE(
      Contains(result.out, expected.floating_base ? "floating (MRP)" : "base         fixed"));
  EXPECT_TRUE(Contains(result.out, "joints (" + std::to_string(expected.actuated)));
  EXPECT_TRUE(Contains(result.out, "locked joints (" + std::to_string(expected.locked) + ")"));
  EXPECT_TRUE(Contains(result.out, "total mass"));
  EXPECT_TRUE(Contains(result.out, "reference poses:"));
  for (const std::string& joint : load_robot(expected.robot).model.actuated_joint_names())
    EXPECT_TRUE(Contains(result.out, joint));
}

INSTANTIATE_TEST_SUITE_P(BundledRobots, ModelInfo,
                         ::testing::Values(ExpectedSizes{"iiwa14", 7, 7, 7, false, 0},
                                           ExpectedSizes{"anymal_b", 18, 18, 12, true, 0},
                                           ExpectedSizes{"talos", 33, 33, 27, true, 5}),
                         [](const auto& info) { return info.param.robot; });

TEST(ModelInfoOptions, LockAndBaseOptionsChangeTheModel) {
  const json info =
      run_for_json({"model", "info", "anymal_b", "--fixed-base", "--lock", "LF_HAA=0.1", "--json"});
  EXPECT_EQ(info["floating_base"], false);
  EXPECT_EQ(info["nq"], 11);
  EXPECT_EQ(info["locked_joints"], json({{"LF_HAA", 0.1}}));
  const json floating = run_for_json(
      {"model", "info", "iiwa14", "--floating-base", "--lock=iiwa_joint_7=-0.5", "--json"});
  EXPECT_EQ(floating["nv"], 12);
  EXPECT_EQ(floating["locked_joints"]["iiwa_joint_7"], -0.5);
  // The bundled talos locks five joints at half_sitting; --lock changes a value.
  const json talos =
      run_for_json({"model", "info", "talos", "--lock", "head_1_joint=0.2", "--json"});
  EXPECT_EQ(talos["locked_joints"].size(), 5u);
  EXPECT_EQ(talos["locked_joints"]["head_1_joint"], 0.2);
}

TEST(ModelInfoOptions, UnboundedLimitsAreInfInTextAndNullInJson) {
  const test::ScratchDirectory dir;
  const std::string urdf = dir.write("wheel.urdf", R"(<robot name="wheel">
  <link name="base"><inertial><mass value="2"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="wheel"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="spin" type="continuous"><parent link="base"/><child link="wheel"/><axis xyz="0 0 1"/></joint>
</robot>)");
  const test::CliResult text = run_torq({"model", "info", urdf});
  ASSERT_TRUE(text.exited && text.exit_code == 0) << text;
  EXPECT_TRUE(Contains(text.out, "inf"));
  EXPECT_TRUE(Contains(text.out, "(URDF file)"));
  const json info = run_for_json({"model", "info", urdf, "--json"});
  EXPECT_EQ(info["floating_base"], false);
  EXPECT_EQ(info["joint_names"], json({"spin"}));
  EXPECT_TRUE(info["limits"]["lower_position"][0].is_null());
  EXPECT_TRUE(info["limits"]["upper_position"][0].is_null());
  EXPECT_TRUE(info["limits"]["velocity"][0].is_null());
  EXPECT_TRUE(info["limits"]["effort"][0].is_null());
}

/// A run of eval with the matrices parsed.
struct Evaluation {
  json output;
  VectorX<double> q, v, a, tau, lambda;
  VectorX<double> inverse_dynamics, forward_dynamics, nonlinear_effects, gravity;
  MatrixX<double> mass_matrix, contact_jacobian;
};

Evaluation evaluate(const std::string& robot, const json& input) {
  const test::ScratchDirectory dir;
  const std::string path = dir.write("state.json", input.dump());
  Evaluation e;
  e.output = run_for_json({"model", "eval", robot, "--input", path});
  const json& state = e.output["state"];
  e.q = to_vector(state["q"]);
  e.v = to_vector(state["v"]);
  e.a = to_vector(state["a"]);
  e.tau = to_vector(state["tau"]);
  std::vector<double> lambda;
  for (const json& contact : state["contacts"])
    for (double f : contact["force"].get<std::vector<double>>()) lambda.push_back(f);
  e.lambda = Eigen::Map<VectorX<double>>(lambda.data(), static_cast<Eigen::Index>(lambda.size()));
  const int nv = static_cast<int>(e.v.size());
  e.inverse_dynamics = to_vector(e.output["inverse_dynamics"]);
  e.forward_dynamics = to_vector(e.output["forward_dynamics"]);
  e.nonlinear_effects = to_vector(e.output["nonlinear_effects"]);
  e.gravity = to_vector(e.output["gravity"]);
  e.mass_matrix = to_matrix(e.output["mass_matrix"], nv);
  e.contact_jacobian = to_matrix(e.output["contact_jacobian"], nv);
  return e;
}

/// S^T tau: zeros on the six base coordinates of a floating base.
VectorX<double> generalized_forces(const Evaluation& e) {
  VectorX<double> tau = VectorX<double>::Zero(e.v.size());
  tau.tail(e.tau.size()) = e.tau;
  return tau;
}

/// The checks that tie the printed numbers to M vdot + h = S^T tau + J^T lambda.
void expect_equations_of_motion_hold(const Evaluation& e) {
  const MatrixX<double>& M = e.mass_matrix;
  const MatrixX<double> Jt = e.contact_jacobian.transpose();
  EXPECT_LT((M - M.transpose()).norm(), 1e-9 * M.norm());
  EXPECT_LT(relative_error(e.inverse_dynamics, M * e.a + e.nonlinear_effects - Jt * e.lambda),
            1e-9);
  EXPECT_LT(relative_error(M * e.forward_dynamics + e.nonlinear_effects - Jt * e.lambda,
                           generalized_forces(e)),
            1e-9);
}

/// The printed contact Jacobian is the one FORMULATION.md defines, as the library computes it.
void expect_contact_jacobian_matches_library(const std::string& robot_name, const Evaluation& e) {
  const Robot robot = load_robot(robot_name);
  Data<double> data(robot.model);
  compute_joint_jacobians(robot.model, data, e.q);
  int row = 0;
  for (const json& contact : e.output["state"]["contacts"]) {
    const bool point = contact["type"] == "point";
    Matrix6X<double> J(6, robot.model.nv);
    frame_jacobian(robot.model, data, robot.model.frame_index(contact["frame"]),
                   point ? ReferenceFrame::LocalWorldAligned : ReferenceFrame::Local, J);
    const int rows = point ? 3 : 6;
    EXPECT_LT((e.contact_jacobian.middleRows(row, rows) - J.topRows(rows)).norm(), 1e-9)
        << contact.dump();
    row += rows;
  }
  EXPECT_EQ(row, e.contact_jacobian.rows());
}

TEST(ModelEval, PointContactOnAnymalSatisfiesTheEquationsOfMotion) {
  const Robot robot = load_robot("anymal_b");
  json input = random_state_json(robot.model, 1);
  input["contacts"] = {{{"frame", "LF_FOOT"}, {"type", "point"}, {"force", {10.0, -20.0, 150.0}}}};
  const Evaluation e = evaluate("anymal_b", input);
  ASSERT_EQ(e.inverse_dynamics.size(), 18);
  ASSERT_EQ(e.contact_jacobian.rows(), 3);
  EXPECT_GT(e.lambda.norm(), 0.0);
  expect_equations_of_motion_hold(e);
  expect_contact_jacobian_matches_library("anymal_b", e);
}

TEST(ModelEval, SurfaceContactOnTalosSatisfiesTheEquationsOfMotion) {
  const Robot robot = load_robot("talos");
  json input = random_state_json(robot.model, 2);
  input["contacts"] = {
      {{"frame", "left_sole_link"},
       {"type", "surface"},
       {"force", {5.0, -3.0, 400.0, 2.0, -1.5, 0.7}}},
      {{"frame", "right_sole_link"}, {"type", "point"}, {"force", {0.0, 1.0, 200.0}}}};
  const Evaluation e = evaluate("talos", input);
  ASSERT_EQ(e.inverse_dynamics.size(), 33);
  ASSERT_EQ(e.tau.size(), 27);
  ASSERT_EQ(e.contact_jacobian.rows(), 9);
  expect_equations_of_motion_hold(e);
  expect_contact_jacobian_matches_library("talos", e);
}

TEST(ModelEval, ForwardDynamicsInvertsInverseDynamics) {
  // With a := forward_dynamics(tau), inverse_dynamics must give back S^T tau, contacts included.
  const Robot robot = load_robot("anymal_b");
  json input = random_state_json(robot.model, 3);
  input["contacts"] = {{{"frame", "RH_FOOT"}, {"type", "point"}, {"force", {-5.0, 5.0, 80.0}}}};
  const Evaluation first = evaluate("anymal_b", input);
  input["a"] = to_json_array(first.forward_dynamics);
  const Evaluation second = evaluate("anymal_b", input);
  EXPECT_LT(relative_error(second.inverse_dynamics, generalized_forces(first)), 1e-8);

  // And the other way round on the fixed-base iiwa: tau := inverse_dynamics(a) gives back a.
  const Robot iiwa = load_robot("iiwa14");
  json iiwa_input = random_state_json(iiwa.model, 4);
  const Evaluation iiwa_first = evaluate("iiwa14", iiwa_input);
  iiwa_input["tau"] = to_json_array(iiwa_first.inverse_dynamics);
  const Evaluation iiwa_second = evaluate("iiwa14", iiwa_input);
  EXPECT_LT(relative_error(iiwa_second.forward_dynamics, iiwa_first.a), 1e-8);
  expect_equations_of_motion_hold(iiwa_second);
}

TEST(ModelEval, MissingFieldsAreZerosAndFramesAreReported) {
  const json zero_input = {{"frames", {"iiwa_link_ee", "iiwa_link_0"}}};
  const Evaluation e = evaluate("iiwa14", zero_input);
  for (const VectorX<double>* x : {&e.q, &e.v, &e.a, &e.tau}) {
    EXPECT_EQ(x->size(), 7);
    EXPECT_TRUE(x->isZero(0.0)) << x->transpose();
  }
  EXPECT_LT(relative_error(e.inverse_dynamics, e.gravity), 1e-12);  // at rest: tau = g(q)
  EXPECT_EQ(e.output["center_of_mass"].size(), 3u);
  const json& frames = e.output["frames"];
  ASSERT_EQ(frames.size(), 2u);
  const Robot robot = load_robot("iiwa14");
  Data<double> data(robot.model);
  forward_kinematics(robot.model, data, e.q);
  for (const char* name : {"iiwa_link_ee", "iiwa_link_0"}) {
    const SE3<double> expected = frame_placement(robot.model, data, robot.model.frame_index(name));
    EXPECT_LT((to_vector(frames[name]["position"]) - expected.translation).norm(), 1e-12) << name;
    EXPECT_LT((to_matrix(frames[name]["rotation"], 3) - expected.rotation).norm(), 1e-12) << name;
  }
}

TEST(ModelEval, RandomIsReproducibleAndItsStateReplaysTheSameNumbers) {
  const std::pair<std::string, std::string> robots_and_frames[] = {
      {"iiwa14", "iiwa_link_ee"}, {"anymal_b", "LF_FOOT"}, {"talos", "left_sole_link"}};
  for (const auto& [robot, frame] : robots_and_frames) {
    SCOPED_TRACE(robot);
    const std::vector<std::string> arguments{"model", "eval",    robot, "--random",
                                             "42",    "--frame", frame};
    const test::CliResult first = run_torq(arguments);
    const test::CliResult again = run_torq(arguments);
    ASSERT_TRUE(first.exited && first.exit_code == 0) << first;
    EXPECT_EQ(first.out, again.out);
    const json random = json::parse(first.out);
    EXPECT_EQ(random["random_seed"], 42);
    EXPECT_NE(random["state"], run_for_json({"model", "eval", robot, "--random", "43"})["state"]);

    const Evaluation replay = evaluate(robot, random["state"]);
    for (const char* key :
         {"state", "inverse_dynamics", "forward_dynamics", "mass_matrix", "nonlinear_effects",
          "gravity", "center_of_mass", "contact_jacobian", "frames"})
      EXPECT_EQ(replay.output[key], random[key]) << key;
  }
}

TEST(ModelEval, OutputFileHoldsWhatStandardOutputWouldShow) {
  const test::ScratchDirectory dir;
  const std::string output = dir.file("result.json");
  const test::CliResult written =
      run_torq({"model", "eval", "talos", "--random", "7", "--output", output});
  ASSERT_TRUE(written.exited && written.exit_code == 0) << written;
  EXPECT_EQ(written.out, "");
  EXPECT_EQ(dir.entries(), std::set<std::string>{"result.json"});
  EXPECT_EQ(json::parse(test::read_file(output)),
            run_for_json({"model", "eval", "talos", "--random", "7"}));
}

TEST(CommandLine, HelpAndVersion) {
  const test::CliResult help = run_torq({"--help"});
  EXPECT_EQ(help.exit_code, 0) << help;
  EXPECT_TRUE(Contains(help.out, "model info"));
  EXPECT_TRUE(Contains(help.out, "model eval"));
  const test::CliResult model_help = run_torq({"model", "--help"});
  EXPECT_EQ(model_help.exit_code, 0) << model_help;
  EXPECT_TRUE(Contains(model_help.out, "--lock JOINT=VALUE"));
  const test::CliResult eval_help = run_torq({"model", "eval", "--help"});
  EXPECT_EQ(eval_help.exit_code, 0) << eval_help;
  EXPECT_TRUE(Contains(eval_help.out, "Missing q, v, a and tau are zeros"));
  const test::CliResult info_help = run_torq({"model", "info", "-h"});
  EXPECT_EQ(info_help.exit_code, 0) << info_help;
  EXPECT_TRUE(Contains(info_help.out, "--json"));
  const test::CliResult version = run_torq({"--version"});
  EXPECT_EQ(version.exit_code, 0) << version;
  EXPECT_TRUE(Contains(version.out, "torq 0."));
}

}  // namespace
}  // namespace torq

namespace torq {
namespace {

TEST(ModelEval, DerivativesMatchCentralDifferencesOfTheDynamics) {
  const Robot robot = load_robot("anymal_b");
  const Model<double>& model = robot.model;
  nlohmann::json input = random_state_json(model, 5);
  input["contacts"] = {{{"frame", "LF_FOOT"}, {"type", "point"}, {"force", {10.0, -5.0, 80.0}}}};
  const test::ScratchDirectory dir;
  const std::string path = dir.file("state.json");
  {
    std::ofstream file(path);
    file << input.dump();
  }
  const nlohmann::json out =
      run_for_json({"model", "eval", "anymal_b", "--input", path, "--derivatives"});
  ASSERT_TRUE(out.contains("d_inverse_dynamics") && out.contains("d_forward_dynamics"))
      << out.dump();
  const int nv = model.nv;
  const VectorX<double> q = to_vector(out["state"]["q"]), v = to_vector(out["state"]["v"]);
  const VectorX<double> a = to_vector(out["state"]["a"]);
  const VectorX<double> tau =
      generalized_force_from_actuation(model, to_vector(out["state"]["tau"]));
  const std::vector<Contact> contacts = {{model.frame_index("LF_FOOT"), ContactType::Point}};
  const VectorX<double> lambda = Vector3<double>(10.0, -5.0, 80.0);
  Data<double> data(model);
  const auto id_of_q = [&](const VectorX<double>& x) -> VectorX<double> {
    return inverse_dynamics(model, data, x, v, a, contacts, lambda);
  };
  const auto fd_of_v = [&](const VectorX<double>& x) -> VectorX<double> {
    return forward_dynamics(model, data, q, x, tau, contacts, lambda);
  };
  EXPECT_TRUE(test::matches(to_matrix(out["d_inverse_dynamics"]["dq"], nv),
                            test::central_differences(id_of_q, q), 1e-6));
  EXPECT_TRUE(test::matches(to_matrix(out["d_forward_dynamics"]["dv"], nv),
                            test::central_differences(fd_of_v, v), 1e-6));
  const MatrixX<double> M = to_matrix(out["mass_matrix"], nv);
  EXPECT_LT((to_matrix(out["d_inverse_dynamics"]["da"], nv) - M).norm(), 1e-12 * M.norm());
  EXPECT_LT(
      (to_matrix(out["d_forward_dynamics"]["dtau"], nv) * M - MatrixX<double>::Identity(nv, nv))
          .norm(),
      1e-9);
  for (const char* block : {"dq", "dv"})
    EXPECT_EQ(out["d_forward_dynamics"][block].size(), static_cast<std::size_t>(nv));
}

}  // namespace
}  // namespace torq
