#pragma once
// Playing a plan back in MuJoCo as the paper did on the real robots (sec. V-D): each joint
// commanded with the planned torque as feedforward plus feedback on the planned joint
// position and velocity, the command updated at the control rate and held in between, the
// physics stepped at the simulation rate. Between knots the torques are held (the plan's
// tau_k acts on the whole interval k) and the positions and velocities are interpolated
// linearly; after the last knot the last configuration (at rest) is held, with the torques
// that hold it statically against gravity and the plan's last contact forces.
#include <string>
#include <vector>

#include "torq/io/solution_file.hpp"

namespace torq::simulation {

enum class Controller { Feedforward, Pd, FeedforwardPd };

std::string controller_name(Controller controller);

/// Per actuated joint, in v order.
struct Gains {
  VectorX<double> kp, kd;
};

struct PlaybackOptions {
  Controller controller = Controller::FeedforwardPd;
  double control_rate = 0;     // Hz; 0: default_control_rate
  double simulation_rate = 0;  // Hz; 0: kDefaultSimulationRate
  std::optional<Gains> gains;  // unset: default_gains
  double duration = 0;         // s; 0: the plan's duration + kDefaultHoldTime
};

/// The physics rate: fine enough to resolve stiff ground contacts, and a multiple of every
/// default control rate.
inline constexpr double kDefaultSimulationRate = 4000;
/// How long the last configuration is held after the plan by default.
inline constexpr double kDefaultHoldTime = 0.5;

/// The paper's rates (sec. V-D): 400 Hz for a robot on point feet (ANYmal), 2 kHz for one on
/// soles (TALOS); 1 kHz for a robot without contacts (an arm's usual torque loop).
double default_control_rate(const io::Solution& solution);

/// The same gains on every joint, by the kind of robot as the control rate is (the paper
/// gives no gains): kp = 100 N m/rad, kd = 2 N m s/rad on point feet (a 30 kg quadruped),
/// kp = 3000, kd = 30 on soles (a 95 kg humanoid, whose knees carry ten times the torque),
/// kp = 300, kd = 20 without contacts (an arm). Measured on the reference tasks (README.md):
/// softer gains let the humanoid sink, stiffer ones make the quadruped bounce on landing.
/// A light joint (a wrist) gets less, so that the loop stays stable at the control period T:
/// kp <= M_jj w^2 and kd <= 2 M_jj w with w = 1 / (4 T), M_jj the joint's inertia (the
/// diagonal of the mass matrix) at the plan's first configuration.
Gains default_gains(const io::SolutionFile& plan, double control_rate);

/// The torques that hold the plan's last configuration at rest: inverse dynamics at it with
/// zero velocity and acceleration and the plan's last contact forces (the actuated rows).
VectorX<double> holding_torques(const io::SolutionFile& plan);

/// The plan's references at time t (seconds from its first knot); after the plan, the last
/// configuration at rest with `holding` torques.
struct Reference {
  VectorX<double> q, v, tau;
};
Reference reference_at(const io::Solution& solution, double t, const VectorX<double>& holding);

/// What the simulation did, at the control ticks.
struct Playback {
  Controller controller = Controller::FeedforwardPd;
  double control_rate = 0, simulation_rate = 0;
  Gains gains;
  /// The floating base raised at the start so that no contact geometry starts inside the
  /// ground (ANYmal's foot spheres reach 7.75 mm below the frames the plan puts on z = 0).
  double initial_lift = 0;
  std::vector<double> times;            // N + 1 ticks from 0
  std::vector<VectorX<double>> q, v;    // at the ticks
  std::vector<VectorX<double>> tau;     // N: applied over each control period
  std::vector<VectorX<double>> lambda;  // N: MuJoCo's forces at each period's start
  std::vector<std::vector<std::string>> other_contacts;  // N: links not contact frames
  std::vector<std::string> warnings;
};

/// Plays the plan back. Throws InputError for a plan MuJoCo cannot simulate (no torques, a
/// rate that is not a positive multiple of the control rate, gains of the wrong size).
Playback play_back(const io::SolutionFile& plan, const PlaybackOptions& options);

}  // namespace torq::simulation
