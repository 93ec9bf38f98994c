#include "torq/transcription/variable_bounds.hpp"

#include <limits>

namespace torq {

VariableBounds variable_bounds(const TrajectoryProblem& problem,
                               const TranscriptionContext& context) {
  const Model<double>& model = context.model;
  const TrajectoryVariables& variables = context.variables;
  const int M = variables.num_knots();
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  const BoundOverrides& overrides = problem.bounds;
  const VectorX<double> lower_q =
      overrides.lower_configuration.value_or(model.lower_position_limit);
  const VectorX<double> upper_q =
      overrides.upper_configuration.value_or(model.upper_position_limit);
  const VectorX<double> velocity_limit = overrides.velocity_limit.value_or(model.velocity_limit);
  const VectorX<double> torque_limit =
      overrides.torque_limit.value_or(model.effort_limit.tail(model.num_actuated()));

  VariableBounds bounds{VectorX<double>::Constant(variables.size(), -kInfinity),
                        VectorX<double>::Constant(variables.size(), kInfinity)};
  auto set = [&](VariableBlock block, const VectorX<double>& lower, const VectorX<double>& upper) {
    bounds.lower.segment(block.offset, block.size) = lower;
    bounds.upper.segment(block.offset, block.size) = upper;
  };
  for (int k = 0; k < M; ++k) {
    set(variables.configuration(k), lower_q, upper_q);
    if (k == 0 || k == M - 1)
      set(variables.velocity(k), VectorX<double>::Zero(model.nv), VectorX<double>::Zero(model.nv));
    else
      set(variables.velocity(k), -velocity_limit, velocity_limit);
    if (k < M - 1) set(variables.torque(k), -torque_limit, torque_limit);
  }
  if (problem.initial_configuration)
    set(variables.configuration(0), *problem.initial_configuration, *problem.initial_configuration);
  if (problem.final_configuration)
    set(variables.configuration(M - 1), *problem.final_configuration, *problem.final_configuration);

  for (std::size_t c = 0; c < problem.contacts.size(); ++c) {
    const ContactSchedule& schedule = problem.contacts[c];
    const int dimension = context.contacts[c].dimension();
    const std::vector<bool> in_stance = schedule.in_stance_at_each_knot(M);
    for (int k = 0; k < M - 1; ++k) {
      const VariableBlock force =
          variables.contact_force(k).sub(context.contact_offsets[c], dimension);
      if (!in_stance[k]) {
        set(force, VectorX<double>::Zero(dimension), VectorX<double>::Zero(dimension));
        continue;
      }
      // The normal force pushes: world z for a point contact, frame z for a surface contact.
      bounds.lower[force.offset + 2] = 0.0;
    }
  }
  return bounds;
}

}  // namespace torq
