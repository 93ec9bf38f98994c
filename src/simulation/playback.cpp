#include "torq/simulation/playback.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>

#include "torq/algorithms/inverse_dynamics.hpp"
#include "torq/algorithms/mass_matrix.hpp"
#include "torq/common/error.hpp"
#include "torq/simulation/mujoco_robot.hpp"

namespace torq::simulation {
namespace {

/// The plan's contacts as the MJCF's contact geometry, and the ground's friction: the plan's
/// (all contacts of reference tasks share one; the largest stands for the ground otherwise).
MjcfOptions mjcf_options(const io::Solution& solution, double simulation_rate) {
  MjcfOptions options;
  options.time_step = 1.0 / simulation_rate;
  double friction = -1;
  for (const io::SolutionContact& contact : solution.contacts) {
    options.contacts.push_back({contact.frame, contact.type, contact.sole});
    friction = std::max(friction, contact.friction);
  }
  if (friction >= 0) options.ground_friction = friction;
  return options;
}

}  // namespace

std::string controller_name(Controller controller) {
  switch (controller) {
    case Controller::Feedforward:
      return "feedforward";
    case Controller::Pd:
      return "pd";
    case Controller::FeedforwardPd:
      return "feedforward-pd";
  }
  return "unknown";
}

double default_control_rate(const io::Solution& solution) {
  if (solution.contacts.empty()) return 1000;
  for (const io::SolutionContact& contact : solution.contacts)
    if (contact.type == ContactType::Surface) return 2000;
  return 400;
}

Gains default_gains(const io::SolutionFile& plan, double control_rate) {
  const io::Solution& solution = plan.solution;
  double kp = 300, kd = 20;
  if (!solution.contacts.empty()) {
    kp = 100;
    kd = 2;
    for (const io::SolutionContact& contact : solution.contacts)
      if (contact.type == ContactType::Surface) {
        kp = 3000;
        kd = 30;
      }
  }
  const Model<double>& model = plan.robot.model;
  Data<double> data(model);
  const MatrixX<double> M = mass_matrix(model, data, solution.q.front());
  const int n = model.num_actuated(), first = model.first_actuated_dof();
  const double w = control_rate / 4;
  Gains gains{VectorX<double>(n), VectorX<double>(n)};
  for (int j = 0; j < n; ++j) {
    const double inertia = M(first + j, first + j);
    gains.kp[j] = std::min(kp, inertia * w * w);
    gains.kd[j] = std::min(kd, 2 * inertia * w);
  }
  return gains;
}

VectorX<double> holding_torques(const io::SolutionFile& plan) {
  const Model<double>& model = plan.robot.model;
  std::vector<Contact> contacts;
  for (const io::SolutionContact& contact : plan.solution.contacts)
    contacts.push_back({model.frame_index(contact.frame), contact.type});
  Data<double> data(model);
  const VectorX<double> zero = VectorX<double>::Zero(model.nv);
  return inverse_dynamics(model, data, plan.solution.q.back(), zero, zero, contacts,
                          plan.solution.lambda.back())
      .tail(model.num_actuated());
}

Reference reference_at(const io::Solution& solution, double t, const VectorX<double>& holding) {
  const std::vector<double>& times = solution.times;
  const double time = times.front() + t;
  if (time >= times.back())
    return {solution.q.back(), VectorX<double>::Zero(solution.v.back().size()), holding};
  const auto after = std::upper_bound(times.begin(), times.end(), time);
  const int k = std::max(0, static_cast<int>(after - times.begin()) - 1);
  const double s = (time - times[k]) / (times[k + 1] - times[k]);
  return {(1 - s) * solution.q[k] + s * solution.q[k + 1],
          (1 - s) * solution.v[k] + s * solution.v[k + 1], solution.tau[k]};
}

Playback play_back(const io::SolutionFile& plan, const PlaybackOptions& options) {
  const io::Solution& solution = plan.solution;
  const Model<double>& model = plan.robot.model;
  Playback result;
  result.controller = options.controller;
  result.control_rate =
      options.control_rate > 0 ? options.control_rate : default_control_rate(solution);
  result.simulation_rate = options.simulation_rate > 0
                               ? options.simulation_rate
                               : std::max(kDefaultSimulationRate, result.control_rate);
  const double ratio = result.simulation_rate / result.control_rate;
  const int substeps = static_cast<int>(std::lround(ratio));
  if (substeps < 1 || std::abs(ratio - substeps) > 1e-9 * ratio)
    throw InputError("the simulation rate (" + std::to_string(result.simulation_rate) +
                     " Hz) must be a whole multiple of the control rate (" +
                     std::to_string(result.control_rate) + " Hz)");
  const int n = model.num_actuated(), first = model.first_actuated_dof();
  result.gains = options.gains ? *options.gains : default_gains(plan, result.control_rate);
  if (result.gains.kp.size() != n || result.gains.kd.size() != n)
    throw InputError("gains: expected " + std::to_string(n) + " values of kp and of kd (the " +
                     "actuated joints of robot '" + model.name + "'), got " +
                     std::to_string(result.gains.kp.size()) + " and " +
                     std::to_string(result.gains.kd.size()));
  const double plan_duration = solution.times.back() - solution.times.front();
  const double duration =
      options.duration > 0 ? options.duration : plan_duration + kDefaultHoldTime;

  MujocoRobot robot(plan.robot, mjcf_options(solution, result.simulation_rate));
  result.warnings = robot.mjcf().warnings;
  VectorX<double> q0 = solution.q.front();
  robot.set_state(q0, solution.v.front());
  if (model.floating_base) {
    // No contact geometry may start inside the ground: MuJoCo's soft contacts would throw the
    // robot up. The deepest penetration at the start raises the base.
    const mjData* d = robot.mujoco_data();
    double deepest = 0;
    for (int c = 0; c < d->ncon; ++c) deepest = std::min(deepest, d->contact[c].dist);
    if (deepest < 0) {
      result.initial_lift = -deepest;
      q0[2] += result.initial_lift;
      robot.set_state(q0, solution.v.front());
    }
  }
  const VectorX<double> lower = -model.effort_limit.tail(n), upper = model.effort_limit.tail(n);
  const VectorX<double> holding = holding_torques(plan);
  const double period = 1.0 / result.control_rate;
  const int ticks = static_cast<int>(std::lround(duration / period));
  result.times.push_back(0);
  result.q.push_back(robot.configuration());
  result.v.push_back(robot.velocity());
  for (int tick = 0; tick < ticks; ++tick) {
    const double t = tick * period;
    const Reference reference = reference_at(solution, t, holding);
    const VectorX<double>& q = result.q.back();
    const VectorX<double>& v = result.v.back();
    VectorX<double> tau = VectorX<double>::Zero(n);
    if (options.controller != Controller::Pd) tau += reference.tau;
    if (options.controller != Controller::Feedforward)
      tau += result.gains.kp.cwiseProduct(reference.q.segment(first, n) - q.segment(first, n)) +
             result.gains.kd.cwiseProduct(reference.v.segment(first, n) - v.segment(first, n));
    tau = tau.cwiseMax(lower).cwiseMin(upper);  // the model's torque limits
    robot.set_joint_torques(tau);
    // The contact forces depend on the torques applied: MuJoCo's constraint solver runs again.
    robot.forward();
    const ContactReading reading = robot.contact_forces();
    result.tau.push_back(tau);
    result.lambda.push_back(reading.lambda);
    result.other_contacts.push_back(reading.other_links);
    for (int s = 0; s < substeps; ++s) robot.step();
    result.times.push_back((tick + 1) * period);
    result.q.push_back(robot.configuration());
    result.v.push_back(robot.velocity());
  }
  return result;
}

}  // namespace torq::simulation
