#pragma once
// Solution files (FORMULATION.md, "Solution file"): the one reader and writer that `torq
// solve`, `torq view`, `torq simulate` and bindings share. Reading loads the solution's robot
// and checks that the file is a trajectory of that robot (its joints, its contact frames, the
// sizes of every row), so that a solution is never played on the wrong robot.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "torq/algorithms/contact.hpp"
#include "torq/io/json.hpp"
#include "torq/model/robot_library.hpp"

namespace torq::io {

/// One stance of a contact: the knots it spans and the frame's placement meanwhile.
struct SolutionStance {
  int first_knot = 0;
  int last_knot = 0;
  Vector3<double> position = Vector3<double>::Zero();
  Matrix3<double> rotation = Matrix3<double>::Identity();
};

struct SolutionContact {
  std::string frame;
  ContactType type = ContactType::Point;
  double friction = 0.7;
  std::optional<Eigen::Vector2d> sole;  // a surface contact's lengths along its frame's x, y
  /// Absent in files of older torq versions, which named no stances.
  std::optional<std::vector<SolutionStance>> stances;
  int dimension() const { return type == ContactType::Point ? 3 : 6; }
};

/// How the solution names its robot, as load_robot takes it.
struct SolutionRobot {
  std::string model;  // a bundled robot's name or a URDF path
  bool floating_base = false;
  std::map<std::string, double> locked_joints;
};

/// The fields every solution file has. q and v have one row per knot, tau and lambda one per
/// interval between knots (lambda: the contacts' forces stacked in the order of `contacts`).
struct Solution {
  std::string task;
  SolutionRobot robot;
  std::vector<std::string> joint_names;  // the actuated joints, in v order
  std::vector<SolutionContact> contacts;
  std::string dynamics;  // "forward", "inverse", or empty when not known
  std::string hessian;
  double time_step = 0;
  std::vector<double> times;
  std::vector<VectorX<double>> q, v, tau, lambda;

  int num_knots() const { return static_cast<int>(times.size()); }
  int contact_dimension() const;
};

/// The JSON object of the shared fields, in FORMULATION.md's order; writers append their own
/// fields (a solve's status and log, a simulation's summary) to it.
Json solution_json(const Solution& solution);

/// For readers of a solution file's own fields (the viewer's): `object[key]`, or InputError
/// naming `where` and the key when the file has no such field.
const Json& required_solution_field(const Json& object, const JsonLocation& where, const char* key);
/// `object[key]` as text, or `fallback` when the file has no such field.
std::string optional_solution_text(const Json& object, const JsonLocation& where, const char* key,
                                   const std::string& fallback);

/// A solution read back with the robot it names.
struct SolutionFile {
  Solution solution;
  Robot robot;
  Json document;  // the whole file, for the fields a reader of its own looks at
};

/// Reads and checks a solution file. Throws InputError naming the file and the field for a
/// missing or malformed file or field, an unknown robot, joint names or contact frames that
/// are not the robot's, and rows of the wrong number or length (a truncated file).
SolutionFile read_solution_file(const std::string& path);
/// The same for the file's text already read (`path` names it in messages, and a relative
/// URDF path of its robot is tried beside it).
SolutionFile read_solution_text(const std::string& text, const std::string& path);

}  // namespace torq::io
