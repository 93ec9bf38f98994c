#include "model_command.hpp"

#include <iostream>
#include <optional>

#include "command_line.hpp"
#include "eval_state.hpp"
#include "json_io.hpp"
#include "model_eval.hpp"
#include "model_info.hpp"
#include "torq/model/robot_library.hpp"

namespace torq::cli {
namespace {

constexpr const char* kModelOptionsHelp = R"(model options:
  ROBOT                   a bundled robot (iiwa14, anymal_b, talos) or a URDF file
  --floating-base         put a floating base (MRP orientation) under the root link
  --fixed-base            fix the root link to the world
                          (default: the robot's own choice; fixed for a URDF file)
  --lock JOINT=VALUE      hold a movable joint at VALUE (rad or m); repeatable. Bundled
                          talos already locks torso_2, head and grippers at half_sitting.
  --srdf FILE             reference poses from FILE (default: the bundled SRDF, or
                          ROBOT.srdf beside a URDF file)
)";

void print_model_help(std::ostream& out) {
  out << R"(usage: torq model info ROBOT [model options] [--json]
       torq model eval ROBOT (--input STATE.json | --random SEED) [model options]
                       [--frame NAME]... [--derivatives] [--output FILE]

  info   what the model contains: sizes, base, joints and limits, frames, locked joints,
         reference poses, mass
  eval   the dynamics at one state, as JSON

Run 'torq model info --help' or 'torq model eval --help' for details.

)" << kModelOptionsHelp;
}

void print_info_help(std::ostream& out) {
  out << R"(usage: torq model info ROBOT [model options] [--json]

Prints the model: robot and source, nq, nv, base type, the joints in v order with their
position, velocity and effort limits (inf = unbounded), the frames with their type and
body, the locked joints, the reference poses and the total mass.

  --json                  print JSON instead: robot, builtin, name, nq, nv, floating_base,
                          joint_names (the joints of v after the base), limits (arrays
                          aligned with joint_names; null = unbounded), frames (names),
                          frame_details, locked_joints, reference_poses (name -> q), mass

)" << kModelOptionsHelp;
}

void print_eval_help(std::ostream& out) {
  out << R"(usage: torq model eval ROBOT (--input STATE.json | --random SEED) [model options]
                       [--frame NAME]... [--derivatives] [--output FILE]

Evaluates the dynamics M(q) vdot + h(q, v) = S^T tau + J^T lambda at one state and prints
JSON with: inverse_dynamics (nv: M a + h - J^T lambda), forward_dynamics (nv: vdot under
S^T tau and the contact forces), mass_matrix (rows), nonlinear_effects (h), gravity (g),
center_of_mass, contact_jacobian (J, rows in the order of the contacts), frames
({NAME: {position, rotation (rows)}}, world frame) and state (the state used, in the
input format, so that it can be fed back with --input).

  --input FILE            the state, a JSON object with the keys
                            q         nq numbers (floating base: [r, psi (MRP), q_j])
                            v         nv numbers
                            a         nv numbers (the acceleration for inverse_dynamics)
                            tau       one number per actuated joint (nv - 6 for a
                                      floating base), for forward_dynamics
                            contacts  [{"frame": NAME, "type": "point" | "surface",
                                        "force": [...]}]: point = 3 numbers, a force in
                                      world axes at the frame origin; surface = 6 numbers,
                                      [f; m] in the contact frame
                            frames    [NAME, ...]: frames whose placement to report
                          Missing q, v, a and tau are zeros; contacts and frames default
                          to none. Any other key is an error.
  --random SEED           a random state instead: q within the joint limits (any base
                          orientation), v and a uniform in [-1, 1], tau uniform in
                          [-10, 10], no contacts. SEED is an integer in [0, 2^32); the
                          state drawn is printed under "state".
  --frame NAME            also report the placement of frame NAME; repeatable
  --derivatives           also report d_inverse_dynamics {dq, dv, da} and
                          d_forward_dynamics {dq, dv, dtau}, each nv x nv (rows), with
                          respect to q (MRP for a floating base), v, a and the generalized
                          forces tau, with the contact forces of the state held fixed
  --output FILE           write the JSON to FILE (atomically: complete or untouched)
                          instead of standard output

)" << kModelOptionsHelp;
}

/// The options `info` and `eval` share: which robot and how to build its model.
struct ModelSelection {
  std::optional<std::string> robot;
  RobotOptions options;
};

/// --floating-base or --fixed-base; giving both is a contradiction, not "last one wins".
void choose_base(const Option& option, const ArgumentReader& args, RobotOptions& options) {
  args.expect_no_value(option);
  const bool floating = option.name == "--floating-base";
  if (options.floating_base && *options.floating_base != floating)
    args.fail("--floating-base and --fixed-base exclude each other");
  options.floating_base = floating;
}

/// --lock JOINT=VALUE. Whether the joint exists is the model's question (an input error).
void lock_joint(const std::string& assignment, const ArgumentReader& args, RobotOptions& options) {
  const auto equals = assignment.find('=');
  if (equals == std::string::npos || equals == 0)
    args.fail("--lock " + assignment + ": expected JOINT=VALUE");
  const std::string joint = assignment.substr(0, equals);
  const std::optional<double> value = parse_finite_number(assignment.substr(equals + 1));
  if (!value)
    args.fail("--lock " + assignment + ": the value of '" + joint + "' is not a finite number");
  if (!options.locked_joints.emplace(joint, *value).second)
    args.fail("--lock " + assignment + ": joint '" + joint + "' is locked twice");
}

/// Consumes `option` if it is a model option or ROBOT; false if it is neither.
bool take_model_argument(const Option& option, ArgumentReader& args, ModelSelection& model) {
  if (option.name == "--floating-base" || option.name == "--fixed-base") {
    choose_base(option, args, model.options);
  } else if (option.name == "--lock") {
    lock_joint(args.value_of(option), args, model.options);
  } else if (option.name == "--srdf") {
    if (model.options.srdf_path) args.fail("--srdf given twice");
    model.options.srdf_path = args.value_of(option);
  } else if (looks_like_option(option.name)) {
    return false;
  } else if (model.robot) {
    args.fail("unexpected argument '" + option.name + "' (the robot is '" + *model.robot + "')");
  } else {
    model.robot = option.name;
  }
  return true;
}

Robot load_selected_robot(const ModelSelection& model, const ArgumentReader& args) {
  if (!model.robot) args.fail("missing ROBOT (a bundled robot name or a URDF file)");
  return load_robot(*model.robot, model.options);
}

[[noreturn]] void fail_unknown_option(const ArgumentReader& args, const std::string& option) {
  args.fail("unknown option '" + option + "' for '" + args.command() + "'");
}

int run_info(ArgumentReader args) {
  ModelSelection model;
  bool json = false;
  while (!args.done()) {
    const std::string argument = args.next();
    if (is_help_flag(argument)) {
      print_info_help(std::cout);
      return 0;
    }
    const Option option = split_option(argument);
    if (take_model_argument(option, args, model)) continue;
    if (option.name != "--json") fail_unknown_option(args, option.name);
    args.expect_no_value(option);
    json = true;
  }
  const Robot robot = load_selected_robot(model, args);
  if (json)
    std::cout << to_text(model_info_json(robot));
  else
    print_model_info(std::cout, robot);
  return 0;
}

struct EvalArguments {
  ModelSelection model;
  std::optional<std::string> input_path;
  std::optional<std::uint32_t> random_seed;
  std::vector<std::string> frames;
  std::optional<std::string> output_path;
  bool derivatives = false;
};

/// Consumes an option of `eval` only; false if `option` is not one.
bool take_eval_option(const Option& option, ArgumentReader& args, EvalArguments& eval) {
  const auto once = [&](auto& field, auto value) {
    if (field) args.fail(option.name + " given twice");
    field = value;
  };
  if (option.name == "--input") {
    once(eval.input_path, args.value_of(option));
  } else if (option.name == "--random") {
    const std::string text = args.value_of(option);
    const std::optional<std::uint32_t> seed = parse_seed(text);
    if (!seed) args.fail("--random " + text + ": the seed must be an integer in [0, 4294967295]");
    once(eval.random_seed, *seed);
  } else if (option.name == "--output") {
    once(eval.output_path, args.value_of(option));
  } else if (option.name == "--frame") {
    eval.frames.push_back(args.value_of(option));
  } else if (option.name == "--derivatives") {
    args.expect_no_value(option);
    eval.derivatives = true;
  } else {
    return false;
  }
  return true;
}

EvalState load_eval_state(const EvalArguments& eval, const Model<double>& model) {
  EvalState state = eval.input_path ? eval_state_from_json(read_json_file(*eval.input_path), model,
                                                           *eval.input_path)
                                    : random_eval_state(model, *eval.random_seed);
  for (const std::string& frame : eval.frames)
    add_reported_frame(state, model, frame, "--frame " + frame);
  return state;
}

int run_eval(ArgumentReader args) {
  EvalArguments eval;
  while (!args.done()) {
    const std::string argument = args.next();
    if (is_help_flag(argument)) {
      print_eval_help(std::cout);
      return 0;
    }
    const Option option = split_option(argument);
    if (!take_model_argument(option, args, eval.model) && !take_eval_option(option, args, eval))
      fail_unknown_option(args, option.name);
  }
  if (eval.input_path.has_value() == eval.random_seed.has_value())
    args.fail("give exactly one of --input STATE.json and --random SEED");
  const Robot robot = load_selected_robot(eval.model, args);
  const EvalState state = load_eval_state(eval, robot.model);

  Json out = {{"robot", robot.source}};
  if (eval.random_seed) out["random_seed"] = *eval.random_seed;
  out.update(evaluate_dynamics(robot, state));
  if (eval.derivatives) out.update(evaluate_dynamics_derivatives(robot, state));
  // Everything is computed before anything is written: an error leaves no output behind.
  if (eval.output_path)
    write_file_atomically(*eval.output_path, to_text(out));
  else
    std::cout << to_text(out);
  return 0;
}

}  // namespace

void print_model_command_summary(std::ostream& out) {
  out << "  model info ROBOT        what a robot model contains (text or --json)\n"
      << "  model eval ROBOT        the dynamics at a state (--input STATE.json or --random "
         "SEED)\n";
}

int run_model_command(std::vector<std::string> arguments) {
  ArgumentReader args(std::move(arguments), "torq model");
  if (args.done()) args.fail("missing subcommand: info or eval");
  const std::string subcommand = args.next();
  if (is_help_flag(subcommand)) {
    print_model_help(std::cout);
    return 0;
  }
  std::vector<std::string> rest;
  while (!args.done()) rest.push_back(args.next());
  if (subcommand == "info") return run_info(ArgumentReader(std::move(rest), "torq model info"));
  if (subcommand == "eval") return run_eval(ArgumentReader(std::move(rest), "torq model eval"));
  if (looks_like_option(subcommand)) fail_unknown_option(args, subcommand);
  args.fail("unknown subcommand '" + subcommand + "' (expected info or eval)");
}

}  // namespace torq::cli
