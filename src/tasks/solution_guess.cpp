#include "torq/tasks/solution_guess.hpp"

#include <optional>
#include <vector>

#include "torq/transcription/dynamics_formulation.hpp"
#include "torq/transcription/trajectory_variables.hpp"

namespace torq {

VectorX<double> solution_as_guess(const io::Json& json, const std::string& source,
                                  const Transcription& transcription) {
  const io::JsonLocation root(source);
  if (!json.is_object()) root.fail("expected a solution object (solution.json)");
  const TrajectoryVariables& variables = transcription.variables();
  const Model<double>& model = transcription.model();
  const int M = variables.num_knots();
  const int contact_dimension = variables.contact_force(0).size;  // all contacts, stacked
  Trajectory trajectory;
  auto read_rows = [&](const char* key, int count, int size, std::vector<VectorX<double>>& out) {
    const io::JsonLocation where = root.key(key);
    if (!json.contains(key)) where.fail("missing (a solution file has q, v, tau and lambda)");
    const io::Json& value = json.at(key);
    if (!value.is_array() || static_cast<int>(value.size()) != count)
      where.fail("expected " + std::to_string(count) + " rows (the task has " + std::to_string(M) +
                 " knots), got " +
                 (value.is_array() ? std::to_string(value.size()) + " rows"
                                   : io::describe_json_value(value)));
    for (std::size_t i = 0; i < value.size(); ++i)
      out.push_back(io::read_finite_numbers(value[i], where.index(i), size));
  };
  read_rows("q", M, model.nq, trajectory.q);
  read_rows("v", M, model.nv, trajectory.v);
  read_rows("tau", M - 1, model.num_actuated(), trajectory.tau);
  read_rows("lambda", M - 1, contact_dimension, trajectory.lambda);
  return variables.pack(trajectory);
}

std::optional<Multipliers> solution_multipliers(const io::Json& json, const std::string& source,
                                                const Transcription& transcription,
                                                std::string& why_not) {
  const io::JsonLocation root(source);
  if (!json.is_object()) root.fail("expected a solution object (solution.json)");
  if (!json.contains("multipliers")) {
    why_not = "it has no multipliers";
    return {};
  }
  const std::string formulation(dynamics_formulation_name(transcription.dynamics()));
  if (json.contains("dynamics") && json.at("dynamics") != formulation) {
    why_not = "its multipliers are of the other formulation";
    return {};
  }
  const io::JsonLocation where = root.key("multipliers");
  const io::Json& multipliers = json.at("multipliers");
  if (!multipliers.is_object())
    where.fail(
        "expected an object with constraints, variable_lower_bounds and "
        "variable_upper_bounds, got " +
        io::describe_json_value(multipliers));
  auto read = [&](const char* key, int size, VectorX<double>& out) {
    const io::JsonLocation field = where.key(key);
    if (!multipliers.contains(key)) field.fail("missing");
    const io::Json& value = multipliers.at(key);
    if (!value.is_array())
      field.fail("expected an array of numbers, got " + io::describe_json_value(value));
    if (static_cast<int>(value.size()) != size) {
      why_not = std::string("its multipliers are of a problem of another size (") + key + ": " +
                std::to_string(value.size()) + ", this task's: " + std::to_string(size) + ")";
      return false;
    }
    out = io::read_finite_numbers(value, field, size);
    return true;
  };
  Multipliers result;
  if (!read("constraints", transcription.num_constraints(), result.constraint_multipliers) ||
      !read("variable_lower_bounds", transcription.num_variables(),
            result.lower_bound_multipliers) ||
      !read("variable_upper_bounds", transcription.num_variables(), result.upper_bound_multipliers))
    return {};
  return result;
}

SolutionStart solution_start(const io::Json& document, const std::string& source,
                             const Transcription& transcription) {
  SolutionStart start;
  start.guess = solution_as_guess(document, source, transcription);
  start.warm_start = solution_multipliers(document, source, transcription, start.no_warm_start);
  return start;
}

SolutionStart read_solution_start(const std::string& path, const Transcription& transcription) {
  return solution_start(io::read_json_file(path), path, transcription);
}

}  // namespace torq
