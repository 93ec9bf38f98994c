#pragma once
// `torq model eval`: the dynamics quantities of a robot at one state, as JSON.
#include "eval_state.hpp"
#include "json_io.hpp"
#include "torq/model/robot_library.hpp"

namespace torq::cli {

/// inverse_dynamics, forward_dynamics, mass_matrix, nonlinear_effects, gravity,
/// center_of_mass, contact_jacobian, frames and the state they were computed at.
Json evaluate_dynamics(const Robot& robot, const EvalState& state);

/// d_inverse_dynamics {dq, dv, da} and d_forward_dynamics {dq, dv, dtau} at the state.
Json evaluate_dynamics_derivatives(const Robot& robot, const EvalState& state);

}  // namespace torq::cli
