#pragma once
// Problems solved by the solver tests: a pendulum held still and a pendulum swing-up, each
// small enough to solve in well under a second.
#include <gtest/gtest.h>

#include <string>

#include "torq/transcription/transcription.hpp"
#include "transcription/test_problems.hpp"

namespace torq::test {

constexpr double kPendulumLength = 0.5;  // test_problems.hpp's rods

/// A one-link pendulum held at `angle` over `num_knots` knots: its configuration bounds
/// are that angle (overriding the model's limits), so it stays there.
inline TrajectoryProblem pendulum_hold_problem(double angle, DynamicsFormulation dynamics,
                                               int num_knots = 6) {
  TrajectoryProblem problem;
  problem.dynamics = dynamics;
  problem.num_knots = num_knots;
  problem.time_step = 0.05;
  problem.bounds.lower_configuration = VectorX<double>::Constant(1, angle);
  problem.bounds.upper_configuration = VectorX<double>::Constant(1, angle);
  return problem;
}

/// A one-link pendulum swung up from hanging (q = 0) to upright (q = pi) in `duration`,
/// from rest to rest. The upright end is a fixed final configuration rather than a tip
/// position target: for a planar robot the out-of-plane row of a position target is zero,
/// which MUMPS's scaling can report as a singular system.
inline TrajectoryProblem swing_up_problem(DynamicsFormulation dynamics, int num_knots = 41,
                                          double duration = 2.0) {
  TrajectoryProblem problem;
  problem.dynamics = dynamics;
  problem.num_knots = num_knots;
  problem.time_step = duration / (num_knots - 1);
  problem.initial_configuration = VectorX<double>::Zero(1);
  problem.final_configuration = VectorX<double>::Constant(1, M_PI);
  return problem;
}

/// The swing-up pendulum's torque limit, below the m g L = 4.9 N m it would take to lift
/// it straight up, so that it has to swing.
constexpr double kSwingUpTorqueLimit = 3.0;  // N m

/// The inverse-dynamics swing-up's transcription and initial guess, for the tests that only
/// need a solve.
struct SwingUp {
  Model<double> pendulum = pendulum_model(1, kSwingUpTorqueLimit);
  Transcription transcription{pendulum, swing_up_problem(DynamicsFormulation::Inverse)};
  VectorX<double> guess = transcription.initial_guess(VectorX<double>::Zero(1));
};

/// Test-name suffix of a test parameterized by the formulation ("forward", "inverse").
inline std::string formulation_name(const ::testing::TestParamInfo<DynamicsFormulation>& info) {
  return std::string(dynamics_formulation_name(info.param));
}

}  // namespace torq::test
