#include "fuzz/reader_harness.hpp"

#include <cxxabi.h>

#include <exception>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <typeinfo>

#include "eval_state.hpp"
#include "model_eval.hpp"
#include "torq/common/error.hpp"
#include "torq/io/solution_file.hpp"
#include "torq/model/robot_library.hpp"
#include "torq/tasks/task.hpp"

namespace torq::fuzz {
namespace {

std::string file_text(const std::filesystem::path& path) {
  std::ifstream file(path);
  if (!file) throw std::runtime_error("cannot read the seed " + path.string());
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

/// A URDF as load_robot reads one: the model with a fixed and with a floating base, the
/// visual and the collision shapes.
void read_urdf(const std::string& text) {
  for (const bool floating_base : {false, true}) {
    ModelOptions options;
    options.floating_base = floating_base;
    model_from_urdf_string(text, options, "robot.urdf");
  }
  visual_shapes_from_urdf_string(text, "robot.urdf");
  collision_shapes_from_urdf_string(text, "robot.urdf");
}

/// An SRDF's poses as configurations of the robot it belongs to.
void read_srdf(const std::string& text, const Model<double>& model) {
  for (const auto& [name, pose] : read_srdf_poses(text, "robot.srdf"))
    configuration_from_pose(model, pose);
}

/// A state of `torq model eval --input`, evaluated as the command does.
void read_state(const std::string& text, const Robot& robot) {
  const cli::EvalState state =
      cli::eval_state_from_json(io::parse_json_text(text, "state.json"), robot.model, "state.json");
  cli::evaluate_dynamics(robot, state);
  cli::evaluate_dynamics_derivatives(robot, state);
}

/// States of the ANYmal (a floating base, point and surface contacts, frames) and the iiwa.
std::vector<std::string> state_seeds() {
  std::vector<std::string> seeds;
  for (std::uint32_t seed = 1; seed <= 3; ++seed) {
    const Robot robot = load_robot("anymal_b");
    cli::EvalState state = cli::random_eval_state(robot.model, seed);
    state.contacts = {{"LF_FOOT", ContactType::Point, Eigen::Vector3d(1, 2, 100)},
                      {"RH_FOOT", ContactType::Surface, VectorX<double>::Ones(6)}};
    state.frames = {"base", "LF_FOOT"};
    seeds.push_back(io::to_text(cli::eval_state_to_json(state)));
  }
  return seeds;
}

/// Solution files as `torq solve` writes their shared fields: the ANYmal with a stance of
/// each foot, and the iiwa without contacts.
std::vector<std::string> solution_seeds() {
  std::vector<std::string> seeds;
  for (const std::string& robot_name : {std::string("anymal_b"), std::string("iiwa14")}) {
    const Robot robot = load_robot(robot_name);
    const Model<double>& model = robot.model;
    io::Solution solution;
    solution.task = robot_name + "_task";
    solution.robot = {robot_name, model.floating_base, model.locked_joints};
    solution.joint_names = model.actuated_joint_names();
    if (model.floating_base)
      for (const char* foot : {"LF_FOOT", "RF_FOOT", "LH_FOOT", "RH_FOOT"})
        solution.contacts.push_back(
            {foot, ContactType::Point, 0.7, std::nullopt,
             std::vector<io::SolutionStance>{
                 {0, 1, Eigen::Vector3d(0.3, 0.2, 0), Eigen::Matrix3d::Identity()}}});
    solution.dynamics = "inverse";
    solution.hessian = "exact";
    solution.time_step = 0.05;
    const int knots = 4;
    for (int k = 0; k < knots; ++k) {
      solution.times.push_back(k * solution.time_step);
      solution.q.push_back(VectorX<double>::Constant(model.nq, 0.1 * k));
      solution.v.push_back(VectorX<double>::Constant(model.nv, -0.2 * k));
      if (k + 1 < knots) {
        solution.tau.push_back(VectorX<double>::Constant(model.num_actuated(), 3.0 + k));
        solution.lambda.push_back(VectorX<double>::Constant(solution.contact_dimension(), 50.0));
      }
    }
    seeds.push_back(io::to_text(io::solution_json(solution)));
  }
  return seeds;
}

std::string type_name(const std::type_info& type) {
  int status = 0;
  char* demangled = abi::__cxa_demangle(type.name(), nullptr, nullptr, &status);
  std::string name = status == 0 && demangled ? demangled : type.name();
  std::free(demangled);
  return name;
}

}  // namespace

std::vector<std::string> reader_names() { return {"urdf", "srdf", "task", "state", "solution"}; }

Reader reader_named(const std::string& name, const std::string& source_dir) {
  const std::filesystem::path root(source_dir);
  if (name == "urdf")
    return {name,
            "robot.urdf",
            read_urdf,
            {file_text(root / "models/iiwa14/iiwa14.urdf"),
             file_text(root / "models/anymal_b/anymal_b.urdf"),
             file_text(root / "models/talos/talos.urdf")}};
  if (name == "srdf") {
    // Robots are loaded once: the reader under test is the SRDF's.
    auto anymal = std::make_shared<Robot>(load_robot("anymal_b"));
    auto talos = std::make_shared<Robot>(load_robot("talos"));
    return {name,
            "robot.srdf",
            [anymal, talos](const std::string& text) {
              read_srdf(text, anymal->model);
              read_srdf(text, talos->model);
            },
            {file_text(root / "models/anymal_b/anymal_b.srdf"),
             file_text(root / "models/talos/talos.srdf")}};
  }
  if (name == "task") {
    const std::string tasks = (root / "tasks").string();
    return {name,
            "task.yaml",
            [tasks](const std::string& text) { parse_task(text, "task.yaml", tasks); },
            {file_text(root / "tasks/iiwa_circle.yaml"), file_text(root / "tasks/anymal_jump.yaml"),
             file_text(root / "tasks/talos_jump.yaml")}};
  }
  if (name == "state") {
    auto anymal = std::make_shared<Robot>(load_robot("anymal_b"));
    return {name, "state.json", [anymal](const std::string& text) { read_state(text, *anymal); },
            state_seeds()};
  }
  if (name == "solution")
    return {name, "solution.json",
            [](const std::string& text) { io::read_solution_text(text, "solution.json"); },
            solution_seeds()};
  throw std::invalid_argument("no reader named '" + name + "'");
}

ReaderOutcome check_reader(const Reader& reader, const std::string& text) {
  try {
    reader.read(text);
  } catch (const InputError& error) {
    const std::string message = error.what();
    const std::string prefix = reader.source + ":";
    // "SOURCE: what" or "SOURCE:LINE: FIELD: what": the file, then something that says what.
    if (!message.starts_with(prefix) || message.size() < prefix.size() + 3)
      return {ReaderOutcome::Failed,
              "an InputError that does not name the file " + reader.source + ": " + message};
    return {ReaderOutcome::Rejected, message};
  } catch (const std::exception& error) {
    return {ReaderOutcome::Failed, "an exception other than InputError (" +
                                       type_name(typeid(error)) + "): " + error.what()};
  } catch (...) {
    return {ReaderOutcome::Failed, "an exception of a type that is not a std::exception"};
  }
  return {ReaderOutcome::Read, ""};
}

}  // namespace torq::fuzz
