#pragma once
// A trajectory-optimization task as a user writes it: a YAML file (docs in README.md,
// examples in tasks/) naming the robot, the horizon, the nominal configuration, contacts
// with stance intervals in seconds, end-effector targets, bounds, the cost and the solver
// settings. Loading it resolves everything to a TrajectoryProblem on a loaded robot, so a
// task that loads is one the transcription accepts.
#include <map>
#include <optional>
#include <string>

#include "torq/model/robot_library.hpp"
#include "torq/solvers/solver_settings.hpp"
#include "torq/transcription/trajectory_problem.hpp"

namespace torq {

/// The most threads a task or `torq solve --threads` may ask for.
constexpr int kMaxThreads = 256;

struct Task {
  std::string path;  // the task file, as given
  std::string name;  // `name:` in the file, else the file's stem

  // The robot as the file asks for it (echoed in solution.json) and as loaded.
  std::string robot_model;  // bundled name, or the URDF path resolved against the file
  RobotOptions robot_options;
  Robot robot;

  double duration = 0;  // seconds
  double rate = 0;      // knots per second; num_knots = duration * rate + 1
  /// The initial guess at every knot (FORMULATION.md) and the reference for default
  /// contact placements.
  VectorX<double> nominal_configuration;

  TrajectoryProblem problem;
  /// The solver (Ipopt or torq's method) and its settings: the task file's `solver:`.
  SolverSettings solver;
  /// Threads that evaluate the transcription's blocks (Transcription::set_threads): 0, the
  /// default, one per core; the results do not depend on it.
  int threads = 0;

  const Model<double>& model() const { return robot.model; }
  /// Time of knot k (0-based), seconds.
  double time_of_knot(int knot) const { return knot * problem.time_step; }
};

/// Loads a task file. Throws InputError whose message starts with the file (and line, where
/// known) and names the field and what was expected: unknown keys, unknown frames or
/// joints, wrong sizes, stance or target times outside the horizon, and so on.
Task load_task(const std::string& path);

/// The same from YAML text; `source` names it in messages and `base_directory` resolves
/// relative URDF paths.
Task parse_task(const std::string& yaml_text, const std::string& source,
                const std::string& base_directory);

}  // namespace torq
