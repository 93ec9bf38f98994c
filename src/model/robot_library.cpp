#include "torq/model/robot_library.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

#include "torq/common/error.hpp"
#include "torq/common/text_file.hpp"

namespace torq {
namespace detail {
// Generated at build time from models/ (cmake/embed_models.cmake).
const std::vector<std::pair<std::string_view, std::string_view>>& embedded_model_files();
}  // namespace detail

namespace {

struct BuiltinRobot {
  const char* name;
  const char* urdf;
  const char* srdf;  // nullptr: no reference poses
  bool floating_base;
  const char* locking_pose;  // pose whose values the locked joints take
  std::vector<std::string> locked_joints;
};

const std::vector<BuiltinRobot>& builtin_robots() {
  static const std::vector<BuiltinRobot> robots = {
      {"iiwa14", "iiwa14/iiwa14.urdf", nullptr, false, nullptr, {}},
      {"anymal_b", "anymal_b/anymal_b.urdf", "anymal_b/anymal_b.srdf", true, nullptr, {}},
      // 27 actuated joints as in the paper: the second torso joint, the neck and the grippers
      // are locked at the half-sitting pose.
      {"talos",
       "talos/talos.urdf",
       "talos/talos.srdf",
       true,
       "half_sitting",
       {"torso_2_joint", "head_1_joint", "head_2_joint", "gripper_left_joint",
        "gripper_right_joint"}},
  };
  return robots;
}

}  // namespace

std::vector<std::string> builtin_robot_names() {
  std::vector<std::string> names;
  for (const auto& robot : builtin_robots()) names.push_back(robot.name);
  return names;
}

std::string builtin_model_file(const std::string& relative_path) {
  for (const auto& [path, text] : detail::embedded_model_files())
    if (path == relative_path) return std::string(text);
  throw InputError("bundled model file '" + relative_path + "' is missing from this build of torq");
}

Robot load_robot(const std::string& name_or_path, const RobotOptions& options) {
  Robot robot;
  robot.source = name_or_path;
  ModelOptions model_options;
  std::string urdf_xml, urdf_source = name_or_path;
  std::optional<std::string> srdf_xml;
  std::string srdf_source;
  JointValues locking_values;

  const BuiltinRobot* builtin = nullptr;
  for (const auto& candidate : builtin_robots())
    if (name_or_path == candidate.name) builtin = &candidate;

  if (builtin) {
    robot.builtin = true;
    urdf_xml = builtin_model_file(builtin->urdf);
    urdf_source = std::string("bundled ") + builtin->urdf;
    model_options.floating_base = options.floating_base.value_or(builtin->floating_base);
    if (builtin->srdf) {
      srdf_xml = builtin_model_file(builtin->srdf);
      srdf_source = std::string("bundled ") + builtin->srdf;
    }
  } else {
    // The error_code overloads: a name the file system rejects (too long, say) is simply not
    // a file, rather than a filesystem_error escaping as an internal error.
    std::error_code error;
    if (!std::filesystem::exists(name_or_path, error)) {
      std::string names;
      for (const auto& n : builtin_robot_names()) names += (names.empty() ? "" : ", ") + n;
      // An empty name would make a message that starts with ": ", naming nothing.
      const std::string message = (name_or_path.empty() ? "robot ''" : name_or_path) +
                                  ": no such URDF file, and not a bundled robot (" + names + ")";
      // A name that reads as a path is a missing file; any other is an unknown robot.
      const bool looks_like_path = name_or_path.find('/') != std::string::npos ||
                                   std::filesystem::path(name_or_path).extension() == ".urdf";
      if (looks_like_path) throw MissingFileError(message);
      throw InputError(message);
    }
    urdf_xml = read_text_file(name_or_path, "URDF");
    model_options.floating_base = options.floating_base.value_or(false);
    const std::filesystem::path beside =
        std::filesystem::path(name_or_path).replace_extension(".srdf");
    if (!options.srdf_path && std::filesystem::is_regular_file(beside, error)) {
      srdf_xml = read_text_file(beside.string(), "SRDF");
      srdf_source = beside.string();
    }
  }
  if (options.srdf_path) {
    srdf_xml = read_text_file(*options.srdf_path, "SRDF");
    srdf_source = *options.srdf_path;
  }

  std::map<std::string, ReferencePose> poses;
  if (srdf_xml) poses = read_srdf_poses(*srdf_xml, srdf_source);

  if (builtin && builtin->locking_pose) {
    // A user SRDF (--srdf) replaces the bundled one and may lack the pose.
    const auto found = poses.find(builtin->locking_pose);
    if (found == poses.end())
      throw InputError(srdf_source + ": has no <group_state name=\"" + builtin->locking_pose +
                       "\">, which " + builtin->name +
                       " needs for the values of its locked joints");
    const JointValues& pose = found->second.joints;
    for (const auto& joint : builtin->locked_joints) {
      const auto it = pose.find(joint);
      model_options.locked_joints[joint] = it == pose.end() ? 0.0 : it->second;
    }
  }
  for (const auto& [joint, value] : options.locked_joints)
    model_options.locked_joints[joint] = value;

  robot.model = model_from_urdf_string(urdf_xml, model_options, urdf_source);
  robot.visuals = visual_shapes_from_urdf_string(urdf_xml, urdf_source);
  robot.collisions = collision_shapes_from_urdf_string(urdf_xml, urdf_source);
  for (const auto& [pose_name, values] : poses)
    robot.reference_configurations[pose_name] = configuration_from_pose(robot.model, values);
  return robot;
}

}  // namespace torq
