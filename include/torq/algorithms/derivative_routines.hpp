#pragma once
// The catalogue of torq's derivative routines. Every routine that returns derivatives has
// an entry here, and the test harness (tests/algorithms/derivative_routines_test.cpp) checks
// each entry against central finite differences of the function it differentiates (first
// order) or of its analytical gradient (second order), on every bundled robot and on random
// trees. The harness has a case per entry and fails for an entry without one, so a new
// routine is checked as soon as it is listed.
#include <array>
#include <string_view>

namespace torq {

enum class DerivativeRoutine {
  InverseDynamics,          // inverse_dynamics_derivatives + contact_jacobian_transpose
  ForwardDynamics,          // forward_dynamics_derivatives + forward_dynamics_contact_derivative
  FramePosition,            // frame_position_derivative
  FrameOrientationError,    // frame_orientation_error_derivative
  BodyPoint,                // body_point_derivative
  ConfigurationRate,        // configuration_rate_derivative, configuration_rate_matrix
  InverseDynamicsGradient,  // inverse_dynamics_gradient (of mu^T ID)
  InverseDynamicsVelocityHessian,  // inverse_dynamics_velocity_hessian (of mu^T ID)
  InverseDynamicsHessian,          // SecondOrderDerivatives::inverse_dynamics_hessian
  ForwardDynamicsHessian,          // SecondOrderDerivatives::forward_dynamics_hessian
  FramePositionHessian,            // SecondOrderDerivatives::frame_position_hessian
  FrameOrientationErrorHessian,    // SecondOrderDerivatives::frame_orientation_error_hessian
  BodyPointHessian,                // SecondOrderDerivatives::body_point_hessian
  ConfigurationRateHessian,        // SecondOrderDerivatives::configuration_rate_hessian
  Count,
};

inline constexpr std::array<DerivativeRoutine, static_cast<int>(DerivativeRoutine::Count)>
    kDerivativeRoutines = {
        DerivativeRoutine::InverseDynamics,
        DerivativeRoutine::ForwardDynamics,
        DerivativeRoutine::FramePosition,
        DerivativeRoutine::FrameOrientationError,
        DerivativeRoutine::BodyPoint,
        DerivativeRoutine::ConfigurationRate,
        DerivativeRoutine::InverseDynamicsGradient,
        DerivativeRoutine::InverseDynamicsVelocityHessian,
        DerivativeRoutine::InverseDynamicsHessian,
        DerivativeRoutine::ForwardDynamicsHessian,
        DerivativeRoutine::FramePositionHessian,
        DerivativeRoutine::FrameOrientationErrorHessian,
        DerivativeRoutine::BodyPointHessian,
        DerivativeRoutine::ConfigurationRateHessian,
};

constexpr std::string_view derivative_routine_name(DerivativeRoutine routine) {
  switch (routine) {
    case DerivativeRoutine::InverseDynamics:
      return "inverse_dynamics";
    case DerivativeRoutine::ForwardDynamics:
      return "forward_dynamics";
    case DerivativeRoutine::FramePosition:
      return "frame_position";
    case DerivativeRoutine::FrameOrientationError:
      return "frame_orientation_error";
    case DerivativeRoutine::BodyPoint:
      return "body_point";
    case DerivativeRoutine::ConfigurationRate:
      return "configuration_rate";
    case DerivativeRoutine::InverseDynamicsGradient:
      return "inverse_dynamics_gradient";
    case DerivativeRoutine::InverseDynamicsVelocityHessian:
      return "inverse_dynamics_velocity_hessian";
    case DerivativeRoutine::InverseDynamicsHessian:
      return "inverse_dynamics_hessian";
    case DerivativeRoutine::ForwardDynamicsHessian:
      return "forward_dynamics_hessian";
    case DerivativeRoutine::FramePositionHessian:
      return "frame_position_hessian";
    case DerivativeRoutine::FrameOrientationErrorHessian:
      return "frame_orientation_error_hessian";
    case DerivativeRoutine::BodyPointHessian:
      return "body_point_hessian";
    case DerivativeRoutine::ConfigurationRateHessian:
      return "configuration_rate_hessian";
    case DerivativeRoutine::Count:
      break;
  }
  return "unknown";
}

}  // namespace torq
