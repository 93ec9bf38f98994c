#include "torq/tasks/task_solution.hpp"

#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include "torq/io/solution_file.hpp"
#include "torq/tasks/option_words.hpp"

namespace torq {

namespace {

using io::Json;
using io::number_or_null;
using io::to_json;

Json matrix_rows(const Matrix3<double>& m) { return to_json(MatrixX<double>(m)); }

/// Limits as numbers, null where unbounded (JSON has no infinity).
Json limits_json(const VectorX<double>& x) {
  Json array = Json::array();
  for (int i = 0; i < x.size(); ++i) array.push_back(number_or_null(x[i]));
  return array;
}

/// The stances of a contact: where `torq view` draws friction pyramids and `torq simulate`
/// expects contact changes.
std::vector<io::SolutionStance> stances_of(const ContactSchedule& schedule) {
  std::vector<io::SolutionStance> stances;
  for (const ContactStance& stance : schedule.stances) {
    if (stance.knots.empty()) continue;
    const auto [first, last] = std::minmax_element(stance.knots.begin(), stance.knots.end());
    stances.push_back({*first, *last, stance.position, stance.rotation});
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

std::vector<Transcription::Violation> reported_violations(const Task& task,
                                                          Transcription& transcription,
                                                          const SolveResult& result) {
  if (result.x.size() != transcription.num_variables()) return {};
  return transcription.worst_violations(result.x, kReportedViolations, task.solver.tolerance);
}

std::string violation_text(const Transcription::Violation& violation) {
  std::ostringstream text;
  text << violation.where << " (t = " << violation.time << " s), " << violation.row << ": "
       << violation.value << " (bounds [" << violation.lower << ", " << violation.upper
       << "], off by " << violation.amount << ")";
  return text.str();
}

io::Json solution_document(const Task& task, const Transcription& transcription,
                           HessianApproximation hessian, const SolveResult& result,
                           double max_dynamics_defect,
                           const std::vector<Transcription::Violation>& violations) {
  const Model<double>& model = transcription.model();
  Trajectory trajectory = transcription.variables().unpack(result.x);
  io::Solution solution;
  solution.task = task.name;
  solution.robot = {robot_model_reference(task.robot_model), model.floating_base,
                    model.locked_joints};
  solution.joint_names = model.actuated_joint_names();
  for (const Contact& contact : transcription.contacts()) {
    io::SolutionContact entry;
    entry.frame = model.frames[contact.frame].name;
    entry.type = contact.type;
    // The schedule with the same frame as this contact (the transcription keeps their order).
    for (const ContactSchedule& schedule : task.problem.contacts)
      if (schedule.frame == entry.frame) {
        entry.friction = schedule.friction_coefficient;
        if (contact.type == ContactType::Surface)
          entry.sole =
              Eigen::Vector2d(2 * schedule.sole_half_length_x, 2 * schedule.sole_half_length_y);
        entry.stances = stances_of(schedule);
      }
    solution.contacts.push_back(std::move(entry));
  }
  solution.dynamics = dynamics_formulation_name(transcription.dynamics());
  solution.hessian = option_word_text(kHessianWords, hessian);
  const double h = task.problem.time_step;
  solution.time_step = h;
  for (int k = 0; k < transcription.variables().num_knots(); ++k) solution.times.push_back(k * h);
  solution.q = std::move(trajectory.q);
  solution.v = std::move(trajectory.v);
  solution.tau = std::move(trajectory.tau);
  solution.lambda = std::move(trajectory.lambda);

  Json json = io::solution_json(solution);
  Json targets = Json::array();
  for (const FrameTarget& target : task.problem.frame_targets) {
    Json entry = {{"frame", target.frame}, {"knot", target.knot}};
    if (target.position) entry["position"] = to_json(VectorX<double>(*target.position));
    if (target.rotation) entry["rotation"] = matrix_rows(*target.rotation);
    targets.push_back(entry);
  }
  json["targets"] = targets;
  json["limits"] = limits_of(task.problem, model);
  json["solver"] = option_word_text(kSolverWords, task.solver.backend);
  json["linear_solver"] = linear_solver_name(task.solver);
  json["status"] = std::string(solve_status_name(result.status));
  json["message"] = result.message;
  json["iterations"] = result.iterations;
  json["solve_time_s"] = result.solve_time_s;
  json["objective"] = number_or_null(result.objective);
  json["constraint_violation"] = number_or_null(result.constraint_violation);
  json["max_dynamics_defect"] = number_or_null(max_dynamics_defect);
  Json violation_list = Json::array();
  for (const Transcription::Violation& v : violations)
    violation_list.push_back({{"kind", v.bound ? "bound" : "constraint"},
                              {"where", v.where},
                              {"row", v.row},
                              {"knot", v.knot},
                              {"time", v.time},
                              {"value", number_or_null(v.value)},
                              {"lower", number_or_null(v.lower)},
                              {"upper", number_or_null(v.upper)},
                              {"amount", number_or_null(v.amount)}});
  json["violations"] = violation_list;
  // For a warm start from this file (torq solve --initial-guess): in the transcription's
  // order, so they serve a task of the same sizes and formulation only.
  if (const std::optional<Multipliers> multipliers = result.multipliers())
    json["multipliers"] = {
        {"constraints", to_json(multipliers->constraint_multipliers)},
        {"variable_lower_bounds", to_json(multipliers->lower_bound_multipliers)},
        {"variable_upper_bounds", to_json(multipliers->upper_bound_multipliers)}};
  Json log = Json::array();
  for (const IterationRecord& record : result.log)
    log.push_back({{"iter", record.iteration},
                   {"objective", number_or_null(record.objective)},
                   {"infeasibility", number_or_null(record.infeasibility)},
                   {"time_s", record.time_s}});
  json["log"] = log;
  return json;
}

std::string solution_json(const Task& task, const Transcription& transcription,
                          HessianApproximation hessian, const SolveResult& result,
                          double max_dynamics_defect,
                          const std::vector<Transcription::Violation>& violations) {
  return io::to_text(
      solution_document(task, transcription, hessian, result, max_dynamics_defect, violations));
}

std::string solver_log_csv(const SolveResult& result) {
  std::ostringstream out;
  out << "iteration,objective,infeasibility,time_s\n" << std::setprecision(17);
  for (const IterationRecord& record : result.log)
    out << record.iteration << ',' << record.objective << ',' << record.infeasibility << ','
        << record.time_s << '\n';
  return out.str();
}

}  // namespace torq
