#pragma once
// Robots by name or path: the bundled robots (iiwa14, anymal_b, talos) or any URDF file.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "torq/model/srdf.hpp"
#include "torq/model/urdf.hpp"
#include "torq/model/visual_shapes.hpp"

namespace torq {

struct RobotOptions {
  /// Floating base or not; unset = the robot's default (bundled robots) or fixed (URDF).
  std::optional<bool> floating_base;
  /// Joints to lock in addition to (or instead of the values of) the robot's defaults.
  std::map<std::string, double> locked_joints;
  /// SRDF with reference poses; unset = the bundled one, or FILE.srdf beside FILE.urdf.
  std::optional<std::string> srdf_path;
};

struct Robot {
  std::string source;  // bundled robot name or URDF path
  bool builtin = false;
  Model<double> model;
  /// Reference poses (SRDF group states) as configurations of `model`.
  std::map<std::string, VectorX<double>> reference_configurations;
  /// The URDF links' visual shapes (for `torq view`), attached to the frames of those links.
  std::vector<LinkVisual> visuals;
  /// The URDF links' collision shapes (for the clearance constraint and `torq simulate`),
  /// in the same form.
  std::vector<LinkVisual> collisions;
};

/// The names of the bundled robots.
std::vector<std::string> builtin_robot_names();

/// Loads a bundled robot by name, or a URDF file by path. Throws InputError.
Robot load_robot(const std::string& name_or_path, const RobotOptions& options = {});

/// The text of a bundled model file, e.g. "talos/talos.urdf"; throws InputError if unknown.
std::string builtin_model_file(const std::string& relative_path);

}  // namespace torq
