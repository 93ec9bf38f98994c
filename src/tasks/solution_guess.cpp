#include "torq/tasks/solution_guess.hpp"

#include <vector>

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

VectorX<double> read_solution_as_guess(const std::string& path,
                                       const Transcription& transcription) {
  return solution_as_guess(io::read_json_file(path), path, transcription);
}

}  // namespace torq
