#include "simulate_command.hpp"

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>

#include "command_line.hpp"
#include "json_io.hpp"
#include "torq/common/error.hpp"
#include "torq/io/solution_file.hpp"
#include "torq/simulation/playback.hpp"
#include "torq/simulation/tracking.hpp"

namespace torq::cli {
namespace {

constexpr const char* kCommand = "torq simulate";
// Exit code of a playback in which the robot did not follow the plan.
constexpr int kNotFollowed = 4;

void print_simulate_help(std::ostream& out) {
  out << R"(usage: torq simulate SOLUTION.json [--controller feedforward|pd|feedforward-pd]
                     [--control-rate HZ] [--sim-rate HZ] [--gains KP,KD | --gains-file F]
                     [--duration S] --out DIR

Plays a plan of torq solve back in MuJoCo: the solution's robot (an MJCF written from torq's
model: free-joint floating base, locked joints welded, the URDF's collision shapes), a
ground plane with the task's friction, and each joint commanded at the control rate with
the planned torque and/or feedback on the planned joint position and velocity (paper, sec.
V-D). Between knots the torques are held and positions and velocities interpolated; after
the last knot the last configuration is held. Writes DIR/simulation.json (the solution
file's schema: times, q, v, the applied tau, MuJoCo's contact forces as lambda) and
DIR/tracking.csv (errors and contacts per control period), and prints a summary.

  --controller NAME      feedforward (planned torques alone: open loop), pd (feedback
                         alone) or feedforward-pd (both; default)
  --control-rate HZ      default: 400 on point feet, 2000 on soles, 1000 without contacts
  --sim-rate HZ          MuJoCo's rate, a whole multiple of the control rate (default 4000)
  --gains KP,KD          the same gains for every joint (N m/rad, N m s/rad)
  --gains-file F         JSON {"kp": ..., "kd": ...}, each a number, a list (one per
                         actuated joint) or an object {joint: value} naming every joint;
                         default: 100,2 on point feet, 3000,30 on soles, 300,20 without
                         contacts, less on light joints (kp <= M_jj w^2, kd <= 2 M_jj w,
                         w = rate / 4) so that the loop stays stable
  --duration S           seconds simulated (default: the plan's duration + 0.5 s)
  --out DIR              where to write the files (created if missing)

The robot followed the plan when the base ends within 5 cm and 5 degrees of the plan's
last configuration, every planned lift-off and touch-down happens (once) within two control
periods of its interval, and no link but the contact frames touches the ground.

exit codes: 0 followed; 4 not followed; 1 bad input (a malformed or truncated file, a
solution of another robot, no torques); 2 bad command line.
)";
}

double positive_number(ArgumentReader& args, const Option& option) {
  const std::string text = args.value_of(option);
  const std::optional<double> value = parse_finite_number(text);
  if (!value || *value <= 0)
    args.fail(option.name + ": expected a positive number, got '" + text + "'");
  return *value;
}

struct SimulateSettings {
  std::optional<std::string> solution_path;
  simulation::PlaybackOptions playback;
  std::optional<std::pair<double, double>> uniform_gains;
  std::optional<std::string> gains_file;
  std::string out;
};

SimulateSettings parse_arguments(std::vector<std::string> arguments, bool& help) {
  ArgumentReader args(std::move(arguments), kCommand);
  SimulateSettings settings;
  while (!args.done()) {
    const std::string argument = args.next();
    if (is_help_flag(argument)) {
      help = true;
      return settings;
    }
    if (!looks_like_option(argument)) {
      if (settings.solution_path) args.fail("more than one solution file: '" + argument + "'");
      settings.solution_path = argument;
      continue;
    }
    const Option option = split_option(argument);
    const std::string& name = option.name;
    if (name == "--controller") {
      const std::string word = args.value_of(option);
      if (word == "feedforward")
        settings.playback.controller = simulation::Controller::Feedforward;
      else if (word == "pd")
        settings.playback.controller = simulation::Controller::Pd;
      else if (word == "feedforward-pd")
        settings.playback.controller = simulation::Controller::FeedforwardPd;
      else
        args.fail("--controller: expected feedforward, pd or feedforward-pd, got '" + word + "'");
    } else if (name == "--control-rate") {
      settings.playback.control_rate = positive_number(args, option);
    } else if (name == "--sim-rate") {
      settings.playback.simulation_rate = positive_number(args, option);
    } else if (name == "--duration") {
      settings.playback.duration = positive_number(args, option);
    } else if (name == "--gains") {
      const std::string text = args.value_of(option);
      const auto comma = text.find(',');
      const std::optional<double> kp =
          comma == std::string::npos ? std::nullopt : parse_finite_number(text.substr(0, comma));
      const std::optional<double> kd =
          comma == std::string::npos ? std::nullopt : parse_finite_number(text.substr(comma + 1));
      if (!kp || !kd || *kp < 0 || *kd < 0)
        args.fail("--gains: expected KP,KD (two numbers >= 0), got '" + text + "'");
      settings.uniform_gains = {*kp, *kd};
    } else if (name == "--gains-file") {
      settings.gains_file = args.value_of(option);
    } else if (name == "--out") {
      settings.out = args.value_of(option);
      if (settings.out.empty()) args.fail("--out needs a directory");
    } else {
      args.fail("unknown option '" + name + "'");
    }
  }
  if (!settings.solution_path) args.fail("missing the solution file");
  if (settings.out.empty()) args.fail("missing --out DIR");
  if (settings.uniform_gains && settings.gains_file)
    args.fail("--gains and --gains-file exclude each other");
  return settings;
}

/// One of kp or kd from a gains file: a number for all joints, a list in v order, or an
/// object naming every actuated joint.
VectorX<double> read_gain(const Json& file, const JsonLocation& root, const char* key,
                          const Model<double>& model) {
  const JsonLocation where = root.key(key);
  if (!file.contains(key)) where.fail("missing (a gains file has kp and kd)");
  const Json& value = file.at(key);
  const int n = model.num_actuated();
  const std::vector<std::string> joints = model.actuated_joint_names();
  VectorX<double> gains(n);
  if (value.is_number()) {
    gains.setConstant(value.get<double>());
  } else if (value.is_array()) {
    gains = read_finite_numbers(value, where, n, "(one per actuated joint)");
  } else if (value.is_object()) {
    for (const auto& [joint, gain] : value.items())
      if (std::find(joints.begin(), joints.end(), joint) == joints.end())
        where.key(joint).fail("not an actuated joint of robot '" + model.name + "'");
    for (int j = 0; j < n; ++j) {
      if (!value.contains(joints[j]))
        where.key(joints[j]).fail("missing (every joint needs a gain)");
      const Json& gain = value.at(joints[j]);
      if (!gain.is_number()) where.key(joints[j]).fail("expected a number");
      gains[j] = gain.get<double>();
    }
  } else {
    where.fail("expected a number, a list or an object of joints, got " +
               describe_json_value(value));
  }
  for (int j = 0; j < n; ++j)
    if (!std::isfinite(gains[j]) || gains[j] < 0)
      where.fail("expected gains >= 0 (joint " + joints[j] + ")");
  return gains;
}

}  // namespace

void print_simulate_command_summary(std::ostream& out) {
  out << "  simulate SOLUTION.json --out DIR [--controller ...]\n"
         "                           play a plan back in MuJoCo and say whether the robot\n"
         "                           followed it\n";
}

int run_simulate_command(std::vector<std::string> arguments) {
  bool help = false;
  SimulateSettings settings = parse_arguments(std::move(arguments), help);
  if (help) {
    print_simulate_help(std::cout);
    return 0;
  }
  const std::string& path = *settings.solution_path;
  const io::SolutionFile plan = io::read_solution_file(path);
  const Model<double>& model = plan.robot.model;
  if (settings.uniform_gains) {
    const int n = model.num_actuated();
    settings.playback.gains =
        simulation::Gains{VectorX<double>::Constant(n, settings.uniform_gains->first),
                          VectorX<double>::Constant(n, settings.uniform_gains->second)};
  } else if (settings.gains_file) {
    const Json file = read_json_file(*settings.gains_file);
    const JsonLocation root(*settings.gains_file);
    if (!file.is_object()) root.fail("expected an object {\"kp\": ..., \"kd\": ...}");
    reject_unknown_keys(file, root, {"kp", "kd"});
    settings.playback.gains =
        simulation::Gains{read_gain(file, root, "kp", model), read_gain(file, root, "kd", model)};
  }

  const simulation::Playback playback = simulation::play_back(plan, settings.playback);
  for (const std::string& warning : playback.warnings)
    std::cerr << "torq: warning: " << path << ": " << warning << "\n";
  const simulation::TrackingSummary summary = simulation::evaluate_tracking(plan, playback);

  // Everything is computed before anything is written: a failure leaves no partial output.
  const std::string simulation_text =
      to_text(simulation::simulation_json(plan, playback, summary, path));
  const std::string csv = simulation::tracking_csv(plan, playback);
  const std::filesystem::path directory = create_output_directory(settings.out);
  const std::string simulation_path = (directory / "simulation.json").string();
  const std::string tracking_path = (directory / "tracking.csv").string();
  write_file_atomically(simulation_path, simulation_text);
  write_file_atomically(tracking_path, csv);

  char line[300];
  std::snprintf(line, sizeof line, "simulated %s (%s, %s): %s at %g Hz, MuJoCo at %g Hz, %.3f s\n",
                plan.solution.task.c_str(), model.name.c_str(),
                plan.solution.dynamics.empty() ? "-" : plan.solution.dynamics.c_str(),
                simulation::controller_name(playback.controller).c_str(), playback.control_rate,
                playback.simulation_rate, playback.times.back());
  std::cout << line;
  if (playback.initial_lift > 0) {
    std::snprintf(line, sizeof line,
                  "  base raised %.4f m at the start (contact geometry below the plan's "
                  "contact frames)\n",
                  playback.initial_lift);
    std::cout << line;
  }
  std::cout << simulation::summary_text(summary);
  std::cout << "  wrote " << simulation_path << " and " << tracking_path << "\n";
  return summary.followed ? 0 : kNotFollowed;
}

}  // namespace torq::cli
