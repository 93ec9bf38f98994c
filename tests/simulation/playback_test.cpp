// torq simulate: plans played back in MuJoCo. Standing still (plans built here from torq's
// statics), a coarse ANYmal jump solved here, the same jump with its torques zeroed (the
// check must be able to fail), the MJCF's contact geometry, and bad input.
#include "torq/simulation/playback.hpp"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/QR>
#include <cmath>
#include <fstream>
#include <regex>

#include "apps/cli_runner.hpp"
#include "torq/algorithms/inverse_dynamics.hpp"
#include "torq/algorithms/kinematics.hpp"
#include "torq/io/solution_file.hpp"
#include "torq/simulation/mujoco_robot.hpp"
#include "torq/simulation/tracking.hpp"

namespace torq {
namespace {

using test::Contains;
using test::run_torq;
using test::ScratchDirectory;

struct StaticContact {
  std::string frame;
  ContactType type;
  std::optional<Eigen::Vector2d> sole;
};

/// A plan that stands still for `duration` seconds: the same configuration at every knot
/// (q lowered so that the lowest contact frame is at z = 0), zero velocity, and the
/// torques and contact forces of statics: the contact forces of least norm that cancel the
/// floating base's rows of inverse dynamics (which are affine in them), and the joint
/// torques those forces leave.
io::Solution standing_plan(const Robot& robot, VectorX<double> q,
                           const std::vector<StaticContact>& contact_list, double duration) {
  const Model<double>& model = robot.model;
  Data<double> data(model);
  std::vector<Contact> contacts;
  if (model.floating_base) {
    forward_kinematics(model, data, q);
    double lowest = 1e9;
    for (const StaticContact& c : contact_list)
      lowest = std::min(lowest,
                        frame_placement(model, data, model.frame_index(c.frame)).translation.z());
    q[2] -= lowest;
  }
  for (const StaticContact& c : contact_list)
    contacts.push_back({model.frame_index(c.frame), c.type});
  const int dimension = contact_dimension(contacts);
  const VectorX<double> zero = VectorX<double>::Zero(model.nv);
  VectorX<double> lambda = VectorX<double>::Zero(dimension);
  if (model.floating_base) {
    const VectorX<double> base0 =
        inverse_dynamics(model, data, q, zero, zero, contacts, lambda).head<6>();
    MatrixX<double> A(6, dimension);
    for (int i = 0; i < dimension; ++i) {
      VectorX<double> unit = VectorX<double>::Zero(dimension);
      unit[i] = 1;
      A.col(i) = inverse_dynamics(model, data, q, zero, zero, contacts, unit).head<6>() - base0;
    }
    lambda = -A.completeOrthogonalDecomposition().solve(base0);
  }
  const VectorX<double> tau =
      inverse_dynamics(model, data, q, zero, zero, contacts, lambda).tail(model.num_actuated());

  io::Solution plan;
  plan.task = model.name + "_standing";
  plan.robot = {robot.source, model.floating_base, model.locked_joints};
  plan.joint_names = model.actuated_joint_names();
  const int M = static_cast<int>(std::lround(duration * 10)) + 1;
  for (const StaticContact& c : contact_list) {
    io::SolutionContact contact;
    contact.frame = c.frame;
    contact.type = c.type;
    contact.sole = c.sole;
    forward_kinematics(model, data, q);
    const SE3<double> placement = frame_placement(model, data, model.frame_index(c.frame));
    contact.stances =
        std::vector<io::SolutionStance>{{0, M - 1, placement.translation, placement.rotation}};
    plan.contacts.push_back(contact);
  }
  plan.time_step = 0.1;
  for (int k = 0; k < M; ++k) {
    plan.times.push_back(0.1 * k);
    plan.q.push_back(q);
    plan.v.push_back(zero);
    if (k + 1 < M) {
      plan.tau.push_back(tau);
      plan.lambda.push_back(lambda);
    }
  }
  return plan;
}

/// The plan written as a solution file and read back, as `torq simulate` reads it.
io::SolutionFile through_a_file(const io::Solution& plan, const ScratchDirectory& scratch,
                                const std::string& name) {
  const std::string path = scratch.file(name);
  io::write_file_atomically(path, io::to_text(io::solution_json(plan)));
  return io::read_solution_file(path);
}

const std::vector<StaticContact> kAnymalFeet = {{"LF_FOOT", ContactType::Point, {}},
                                                {"RF_FOOT", ContactType::Point, {}},
                                                {"LH_FOOT", ContactType::Point, {}},
                                                {"RH_FOOT", ContactType::Point, {}}};
const std::vector<StaticContact> kTalosSoles = {
    {"left_sole_link", ContactType::Surface, Eigen::Vector2d(0.20, 0.10)},
    {"right_sole_link", ContactType::Surface, Eigen::Vector2d(0.20, 0.10)}};

simulation::PlaybackOptions with(simulation::Controller controller, double duration) {
  simulation::PlaybackOptions options;
  options.controller = controller;
  options.duration = duration;
  return options;
}

// A fixed-base arm holding a pose (the iiwa circle's elbow-up posture): its static torques
// alone (open loop) hold it for 2 s, which they do only if MuJoCo's gravity torques are
// torq's at that pose; PD alone holds it too, a little off (it needs an error to push).
TEST(StandingStillArm, HoldsWithFeedforwardAloneAndWithPd) {
  const ScratchDirectory scratch;
  const Robot iiwa = load_robot("iiwa14");
  VectorX<double> pose(7);
  pose << 0.0, 0.0, 0.0, -1.34, 0.0, 0.8, 0.0;
  const io::SolutionFile file =
      through_a_file(standing_plan(iiwa, pose, {}, 1.0), scratch, "iiwa.json");
  for (auto controller : {simulation::Controller::Feedforward, simulation::Controller::Pd}) {
    const simulation::Playback playback = simulation::play_back(file, with(controller, 2.0));
    const simulation::TrackingSummary summary = simulation::evaluate_tracking(file, playback);
    EXPECT_TRUE(summary.followed) << simulation::summary_text(summary);
    const double limit = controller == simulation::Controller::Feedforward ? 1e-3 : 0.05;
    EXPECT_LT(summary.joint_error_end, limit) << simulation::controller_name(controller);
  }
}

// ANYmal and TALOS standing: PD alone and feedforward with PD keep them still for 2 s (the
// base within 3 cm and 3 degrees at worst: PD alone lets TALOS sink 2.5 cm before it pushes back;
// the contacts on the ground, nothing else touching it), and the ground carries the weight, as
// MuJoCo's contact forces read at the contact frames show. Feedforward alone does not: constant
// joint torques give bent legs no stiffness, and the soft contact's first millimetres of sinking
// start the fall (README.md).
class StandingStill : public ::testing::TestWithParam<std::string> {};

TEST_P(StandingStill, LeggedRobotStaysStillWithPd) {
  const ScratchDirectory scratch;
  const bool anymal = GetParam() == "anymal_b";
  const Robot robot = load_robot(GetParam());
  const io::SolutionFile file = through_a_file(
      standing_plan(robot, robot.reference_configurations.at(anymal ? "standing" : "half_sitting"),
                    anymal ? kAnymalFeet : kTalosSoles, 1.0),
      scratch, "standing.json");
  const double weight = robot.model.total_mass() * 9.81;
  for (auto controller : {simulation::Controller::Pd, simulation::Controller::FeedforwardPd}) {
    const simulation::Playback playback = simulation::play_back(file, with(controller, 2.0));
    const simulation::TrackingSummary summary = simulation::evaluate_tracking(file, playback);
    const std::string name = simulation::controller_name(controller);
    EXPECT_TRUE(summary.followed) << name << "\n" << simulation::summary_text(summary);
    EXPECT_LT(summary.base_position_error_worst, 0.03) << name;
    EXPECT_LT(summary.base_orientation_error_worst, 3.0) << name;
    for (const simulation::ContactTracking& contact : summary.contacts)
      EXPECT_TRUE(contact.observed.empty()) << name << ": " << contact.frame << " lost the ground";
    // The last second, settled: the vertical forces add up to the weight.
    double total = 0;
    int samples = 0;
    for (std::size_t i = playback.lambda.size() / 2; i < playback.lambda.size(); ++i, ++samples) {
      const VectorX<double>& lambda = playback.lambda[i];
      for (std::size_t c = 0, offset = 0; c < file.solution.contacts.size(); ++c) {
        total += lambda[offset + 2];  // point: world z; surface: the sole's z, nearly vertical
        offset += file.solution.contacts[c].dimension();
      }
    }
    EXPECT_NEAR(total / samples, weight, 0.02 * weight) << name;
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, StandingStill, ::testing::Values("anymal_b", "talos"),
                         [](const auto& info) { return info.param; });

/// The coarse ANYmal jump (tasks/anymal_jump.yaml at 20 knots per second), solved once by
/// torq solve for every test below.
class CoarseJump : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scratch_ = new ScratchDirectory;
    std::ifstream task_file(std::string(TORQ_SOURCE_DIR) + "/tasks/anymal_jump.yaml");
    std::stringstream text;
    text << task_file.rdbuf();
    const std::string task =
        std::regex_replace(text.str(), std::regex("\nrate: [0-9]+"), "\nrate: 20");
    const std::string task_path = scratch_->write("anymal_jump.yaml", task);
    const test::CliResult solve =
        run_torq({"solve", task_path, "--quiet", "--out", scratch_->file("plan")});
    ASSERT_EQ(solve.exit_code, 0) << solve;
    plan_path_ = scratch_->file("plan/solution.json");
  }
  static void TearDownTestSuite() { delete scratch_; }
  static ScratchDirectory* scratch_;
  static std::string plan_path_;
};
ScratchDirectory* CoarseJump::scratch_ = nullptr;
std::string CoarseJump::plan_path_;

// Feedforward with PD: the robot lifts off, lands on its four feet (each foot's last change
// is a touch-down, in the planned flight's last interval give or take two control periods)
// and ends within the thresholds, nothing but the feet touching the ground.
TEST_F(CoarseJump, LandsOnFourFeetWithFeedforwardPd) {
  const io::SolutionFile plan = io::read_solution_file(plan_path_);
  const simulation::Playback playback = simulation::play_back(plan, {});
  EXPECT_EQ(playback.control_rate, 400);
  const simulation::TrackingSummary summary = simulation::evaluate_tracking(plan, playback);
  const std::string text = simulation::summary_text(summary);
  ASSERT_EQ(summary.contacts.size(), 4u);
  for (const simulation::ContactTracking& contact : summary.contacts) {
    ASSERT_GE(contact.observed.size(), 2u) << contact.frame << "\n" << text;
    EXPECT_FALSE(contact.observed.front().touch_down) << contact.frame << "\n" << text;
    EXPECT_NEAR(contact.observed.front().time, 1.0, 0.05) << contact.frame << "\n" << text;
    EXPECT_TRUE(contact.observed.back().touch_down) << contact.frame << "\n" << text;
    // The flight's last interval, [1.15, 1.2] s, give or take two control periods.
    EXPECT_GE(contact.observed[1].time, 1.15 - 0.005) << contact.frame << "\n" << text;
    EXPECT_LE(contact.observed[1].time, 1.2 + 0.005) << contact.frame << "\n" << text;
  }
  EXPECT_LT(summary.base_position_error_end, summary.thresholds.base_position) << text;
  EXPECT_LT(summary.base_orientation_error_end, summary.thresholds.base_orientation_deg) << text;
  EXPECT_TRUE(summary.other_contacts.empty()) << text;
}

// The same plan with its torques zeroed, played open loop: nothing holds the robot up, it
// falls, and the verdict (exit code 4) says so.
TEST_F(CoarseJump, ZeroedTorquesFallAndTheVerdictSaysSo) {
  io::SolutionFile plan = io::read_solution_file(plan_path_);
  for (VectorX<double>& tau : plan.solution.tau) tau.setZero();
  const simulation::Playback playback =
      simulation::play_back(plan, with(simulation::Controller::Feedforward, 0));
  const simulation::TrackingSummary summary = simulation::evaluate_tracking(plan, playback);
  EXPECT_FALSE(summary.followed);
  EXPECT_GT(summary.base_position_error_end, 0.1) << simulation::summary_text(summary);
  EXPECT_FALSE(summary.other_contacts.empty()) << simulation::summary_text(summary);

  io::Json document = plan.document;
  for (io::Json& row : document["tau"])
    for (io::Json& x : row) x = 0.0;
  const std::string zeroed = scratch_->write("zeroed.json", document.dump());
  const test::CliResult run = run_torq(
      {"simulate", zeroed, "--controller", "feedforward", "--out", scratch_->file("zeroed")});
  EXPECT_EQ(run.exit_code, 4) << run;
  EXPECT_TRUE(Contains(run.out, "verdict: did not follow the plan"));
  EXPECT_TRUE(Contains(run.out, "touched the ground"));
}

// The command writes both files, in the solution file's schema, and they read back.
TEST_F(CoarseJump, CommandWritesSimulationAndTracking) {
  const std::string out = scratch_->file("played");
  const test::CliResult run = run_torq({"simulate", plan_path_, "--out", out});
  ASSERT_TRUE(run.exit_code == 0 || run.exit_code == 4) << run;
  EXPECT_TRUE(Contains(run.out, "feedforward-pd at 400 Hz, MuJoCo at 4000 Hz"));
  EXPECT_TRUE(Contains(run.out, "verdict:"));
  const io::SolutionFile simulated = io::read_solution_file(out + "/simulation.json");
  EXPECT_EQ(simulated.solution.num_knots(), 1001);  // 2.5 s at 400 Hz
  EXPECT_EQ(simulated.solution.contacts.size(), 4u);
  EXPECT_EQ(simulated.document.at("summary").at("followed").get<bool>(), run.exit_code == 0);
  std::ifstream csv(out + "/tracking.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_TRUE(Contains(header, "time_s,base_position_error_m,base_orientation_error_deg"));
  EXPECT_TRUE(Contains(header, "LF_FOOT_normal_force_N"));
  int rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, 1000);
}

// Bad input: exit code 1, a message naming the file and the field, and nothing written.
TEST_F(CoarseJump, BadInputIsAnErrorAndWritesNothing) {
  const io::Json document = io::read_json_file(plan_path_);
  const std::string text = test::read_file(plan_path_);
  io::Json other_robot = document;
  other_robot["robot"]["model"] = "talos";
  io::Json no_torques = document;
  no_torques.erase("tau");
  io::Json short_rows = document;
  short_rows["q"].erase(short_rows["q"].end() - 1);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {scratch_->write("other_robot.json", other_robot.dump()),
       "joint_names: expected the actuated joints of robot"},
      {scratch_->write("truncated.json", text.substr(0, text.size() / 2)), "malformed JSON"},
      {scratch_->write("no_torques.json", no_torques.dump()), "tau: missing"},
      {scratch_->write("short.json", short_rows.dump()), "q: expected 41 rows"},
  };
  for (const auto& [path, message] : cases) {
    const std::string out = scratch_->file("bad_out");
    const test::CliResult run = run_torq({"simulate", path, "--out", out});
    EXPECT_EQ(run.exit_code, 1) << path << "\n" << run;
    EXPECT_TRUE(Contains(run.err, path)) << run;
    EXPECT_TRUE(Contains(run.err, message)) << run;
    EXPECT_FALSE(std::filesystem::exists(out)) << "output written for " << path;
  }
  const std::string gains = scratch_->write("gains.json", R"({"kp": [1, 2], "kd": 1})");
  const test::CliResult bad_gains =
      run_torq({"simulate", plan_path_, "--gains-file", gains, "--out", scratch_->file("g")});
  EXPECT_EQ(bad_gains.exit_code, 1) << bad_gains;
  EXPECT_TRUE(Contains(bad_gains.err, "kp: expected 12 numbers"));
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"simulate", plan_path_, "--controller", "bang-bang", "--out", "x"},
        std::vector<std::string>{"simulate", plan_path_},
        std::vector<std::string>{"simulate", plan_path_, "--gains", "1", "--out", "x"}}) {
    const test::CliResult run = run_torq(args);
    EXPECT_EQ(run.exit_code, 2) << run;
  }
  const test::CliResult rates = run_torq({"simulate", plan_path_, "--control-rate", "300",
                                          "--sim-rate", "1000", "--out", scratch_->file("r")});
  EXPECT_EQ(rates.exit_code, 1) << rates;
  EXPECT_TRUE(Contains(rates.err, "whole multiple of the control rate"));
}

// The MJCF: TALOS's soles are boxes of the task's sole size with their bottom on the sole,
// its locked joints are not joints in MuJoCo (welded), ANYmal's feet are the URDF's spheres.
TEST(Mjcf, ContactGeometryAndWeldedJoints) {
  const Robot talos = load_robot("talos");
  simulation::MjcfOptions options;
  options.contacts = {{"left_sole_link", ContactType::Surface, Eigen::Vector2d(0.20, 0.10)}};
  const simulation::MujocoRobot mujoco(talos, options);
  const mjModel* m = mujoco.mujoco_model();
  const int sole = mj_name2id(m, mjOBJ_GEOM, "left_sole_link/contact");
  ASSERT_GE(sole, 0);
  EXPECT_EQ(m->geom_type[sole], mjGEOM_BOX);
  EXPECT_NEAR(m->geom_size[3 * sole], 0.10, 1e-12);
  EXPECT_NEAR(m->geom_size[3 * sole + 1], 0.05, 1e-12);
  EXPECT_NEAR(m->geom_friction[3 * sole], 0.7, 1e-12);
  for (const auto& [joint, value] : talos.model.locked_joints)
    EXPECT_LT(mj_name2id(m, mjOBJ_JOINT, joint.c_str()), 0) << joint << " is locked";
  EXPECT_EQ(m->nu, talos.model.num_actuated());

  const Robot anymal = load_robot("anymal_b");
  simulation::MjcfOptions feet;
  feet.contacts = {{"LF_FOOT", ContactType::Point, {}}};
  const simulation::MujocoRobot quadruped(anymal, feet);
  const int sphere = mj_name2id(quadruped.mujoco_model(), mjOBJ_GEOM, "LF_FOOT/collision0");
  ASSERT_GE(sphere, 0);
  EXPECT_EQ(quadruped.mujoco_model()->geom_type[sphere], mjGEOM_SPHERE);
  EXPECT_NEAR(quadruped.mujoco_model()->geom_size[3 * sphere], 0.031, 1e-12);
}

}  // namespace
}  // namespace torq
