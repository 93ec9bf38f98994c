#include "solution_file.hpp"

#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include "json_io.hpp"
#include "torq/tasks/option_words.hpp"

namespace torq::cli {
namespace {

Json rows(const std::vector<VectorX<double>>& vectors) {
  Json array = Json::array();
  for (const VectorX<double>& v : vectors) array.push_back(to_json(v));
  return array;
}

Json matrix_rows(const Matrix3<double>& m) { return to_json(MatrixX<double>(m)); }

/// Limits as numbers, null where unbounded (JSON has no infinity).
Json limits_json(const VectorX<double>& x) {
  Json array = Json::array();
  for (int i = 0; i < x.size(); ++i) array.push_back(number_or_null(x[i]));
  return array;
}

/// The stances of a contact: where `torq view` draws friction pyramids.
Json stances_json(const ContactSchedule& schedule) {
  Json stances = Json::array();
  for (const ContactStance& stance : schedule.stances) {
    if (stance.knots.empty()) continue;
    const auto [first, last] = std::minmax_element(stance.knots.begin(), stance.knots.end());
    stances.push_back({{"first_knot", *first},
                       {"last_knot", *last},
                       {"position", to_json(VectorX<double>(stance.position))},
                       {"rotation", matrix_rows(stance.rotation)}});
  }
  return stances;
}

/// The bounds the transcription used: the task's overrides, else the model's limits.
Json limits_of(const TrajectoryProblem& problem, const Model<double>& model) {
  const BoundOverrides& bounds = problem.bounds;
  const VectorX<double> torque = model.effort_limit.tail(model.num_actuated());
  return {{"lower_configuration",
           limits_json(bounds.lower_configuration.value_or(model.lower_position_limit))},
          {"upper_configuration",
           limits_json(bounds.upper_configuration.value_or(model.upper_position_limit))},
          {"velocity", limits_json(bounds.velocity_limit.value_or(model.velocity_limit))},
          {"torque", limits_json(bounds.torque_limit.value_or(torque))}};
}

/// A URDF path as an absolute path, so the solution names its robot from any folder.
std::string robot_model_reference(const std::string& model) {
  for (const std::string& name : builtin_robot_names())
    if (name == model) return model;
  std::error_code error;
  const std::filesystem::path absolute = std::filesystem::absolute(model, error);
  return error ? model : absolute.lexically_normal().string();
}

}  // namespace

std::string solution_json(const Task& task, const Transcription& transcription,
                          HessianApproximation hessian, const SolveResult& result,
                          double max_dynamics_defect) {
  const Model<double>& model = transcription.model();
  const Trajectory trajectory = transcription.variables().unpack(result.x);
  Json json;
  json["task"] = task.name;
  Json locked = Json::object();
  for (const auto& [joint, value] : model.locked_joints) locked[joint] = value;
  json["robot"] = {{"model", robot_model_reference(task.robot_model)},
                   {"floating_base", model.floating_base},
                   {"locked_joints", locked}};
  json["joint_names"] = model.actuated_joint_names();
  Json contacts = Json::array();
  for (std::size_t c = 0; c < transcription.contacts().size(); ++c) {
    const Contact& contact = transcription.contacts()[c];
    const bool point = contact.type == ContactType::Point;
    Json entry = {{"frame", model.frames[contact.frame].name},
                  {"type", point ? "point" : "surface"},
                  {"dim", contact.dimension()}};
    // The schedule with the same frame as this contact (the transcription keeps their order).
    for (const ContactSchedule& schedule : task.problem.contacts)
      if (schedule.frame == model.frames[contact.frame].name) {
        entry["friction"] = schedule.friction_coefficient;
        if (!point)
          entry["sole"] = {2 * schedule.sole_half_length_x, 2 * schedule.sole_half_length_y};
        entry["stances"] = stances_json(schedule);
      }
    contacts.push_back(entry);
  }
  json["contacts"] = contacts;
  Json targets = Json::array();
  for (const FrameTarget& target : task.problem.frame_targets) {
    Json entry = {{"frame", target.frame}, {"knot", target.knot}};
    if (target.position) entry["position"] = to_json(VectorX<double>(*target.position));
    if (target.rotation) entry["rotation"] = matrix_rows(*target.rotation);
    targets.push_back(entry);
  }
  json["targets"] = targets;
  json["limits"] = limits_of(task.problem, model);
  json["dynamics"] = dynamics_formulation_name(transcription.dynamics());
  json["hessian"] = option_word_text(kHessianWords, hessian);
  const double h = task.problem.time_step;
  json["time_step"] = h;
  Json times = Json::array();
  for (int k = 0; k < transcription.variables().num_knots(); ++k) times.push_back(k * h);
  json["times"] = times;
  json["q"] = rows(trajectory.q);
  json["v"] = rows(trajectory.v);
  json["tau"] = rows(trajectory.tau);
  json["lambda"] = rows(trajectory.lambda);
  json["status"] = std::string(solve_status_name(result.status));
  json["message"] = result.message;
  json["iterations"] = result.iterations;
  json["solve_time_s"] = result.solve_time_s;
  json["objective"] = number_or_null(result.objective);
  json["constraint_violation"] = number_or_null(result.constraint_violation);
  json["max_dynamics_defect"] = number_or_null(max_dynamics_defect);
  Json log = Json::array();
  for (const IterationRecord& record : result.log)
    log.push_back({{"iter", record.iteration},
                   {"objective", number_or_null(record.objective)},
                   {"infeasibility", number_or_null(record.infeasibility)},
                   {"time_s", record.time_s}});
  json["log"] = log;
  return to_text(json);
}

std::string solver_log_csv(const SolveResult& result) {
  std::ostringstream out;
  out << "iteration,objective,infeasibility,time_s\n" << std::setprecision(17);
  for (const IterationRecord& record : result.log)
    out << record.iteration << ',' << record.objective << ',' << record.infeasibility << ','
        << record.time_s << '\n';
  return out.str();
}

VectorX<double> read_solution_as_guess(const std::string& path,
                                       const Transcription& transcription) {
  const Json json = read_json_file(path);
  const JsonLocation root(path);
  if (!json.is_object()) root.fail("expected a solution object (solution.json)");
  const TrajectoryVariables& variables = transcription.variables();
  const Model<double>& model = transcription.model();
  const int M = variables.num_knots();
  const int contact_dimension = variables.contact_force(0).size;  // all contacts, stacked
  Trajectory trajectory;
  auto read_rows = [&](const char* key, int count, int size, std::vector<VectorX<double>>& out) {
    const JsonLocation where = root.key(key);
    if (!json.contains(key)) where.fail("missing (a solution file has q, v, tau and lambda)");
    const Json& value = json.at(key);
    if (!value.is_array() || static_cast<int>(value.size()) != count)
      where.fail(
          "expected " + std::to_string(count) + " rows (the task has " + std::to_string(M) +
          " knots), got " +
          (value.is_array() ? std::to_string(value.size()) + " rows" : describe_json_value(value)));
    for (std::size_t i = 0; i < value.size(); ++i)
      out.push_back(read_finite_numbers(value[i], where.index(i), size));
  };
  read_rows("q", M, model.nq, trajectory.q);
  read_rows("v", M, model.nv, trajectory.v);
  read_rows("tau", M - 1, model.num_actuated(), trajectory.tau);
  read_rows("lambda", M - 1, contact_dimension, trajectory.lambda);
  return variables.pack(trajectory);
}

}  // namespace torq::cli
