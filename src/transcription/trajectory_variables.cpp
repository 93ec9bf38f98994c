#include "torq/transcription/trajectory_variables.hpp"

#include <algorithm>
#include <cassert>

#include "torq/algorithms/check.hpp"

namespace torq {

TrajectoryVariables::TrajectoryVariables(int nq, int nv, int num_actuated, int contact_dimension,
                                         int num_knots)
    : nq_(nq),
      nv_(nv),
      num_actuated_(num_actuated),
      contact_dimension_(contact_dimension),
      num_knots_(num_knots),
      knot_stride_(nq + nv + num_actuated + contact_dimension),
      size_((num_knots - 1) * knot_stride_ + nq + nv) {
  assert(num_knots >= 2);
}

int TrajectoryVariables::knot_offset(int knot) const {
  assert(knot >= 0 && knot < num_knots_);
  return knot * knot_stride_;
}

VariableBlock TrajectoryVariables::configuration(int knot) const {
  return {knot_offset(knot), nq_};
}

VariableBlock TrajectoryVariables::velocity(int knot) const {
  return {knot_offset(knot) + nq_, nv_};
}

VariableBlock TrajectoryVariables::torque(int knot) const {
  assert(knot < num_knots_ - 1);
  return {knot_offset(knot) + nq_ + nv_, num_actuated_};
}

VariableBlock TrajectoryVariables::contact_force(int knot) const {
  assert(knot < num_knots_ - 1);
  return {knot_offset(knot) + nq_ + nv_ + num_actuated_, contact_dimension_};
}

int TrajectoryVariables::knot_of(int column) const {
  assert(column >= 0 && column < size_);
  return std::min(column / knot_stride_, num_knots_ - 1);
}

Trajectory TrajectoryVariables::unpack(const VectorX<double>& x) const {
  check_size(x.size(), size_, "decision variables");
  Trajectory trajectory;
  for (int k = 0; k < num_knots_; ++k) {
    trajectory.q.push_back(segment(x, configuration(k)));
    trajectory.v.push_back(segment(x, velocity(k)));
    if (k + 1 < num_knots_) {
      trajectory.tau.push_back(segment(x, torque(k)));
      trajectory.lambda.push_back(segment(x, contact_force(k)));
    }
  }
  return trajectory;
}

VectorX<double> TrajectoryVariables::pack(const Trajectory& trajectory) const {
  check_size(static_cast<long>(trajectory.q.size()), num_knots_, "trajectory knots (q)");
  check_size(static_cast<long>(trajectory.v.size()), num_knots_, "trajectory knots (v)");
  check_size(static_cast<long>(trajectory.tau.size()), num_knots_ - 1, "trajectory knots (tau)");
  check_size(static_cast<long>(trajectory.lambda.size()), num_knots_ - 1,
             "trajectory knots (lambda)");
  VectorX<double> x(size_);
  for (int k = 0; k < num_knots_; ++k) {
    check_size(trajectory.q[k].size(), nq_, "q");
    check_size(trajectory.v[k].size(), nv_, "v");
    x.segment(configuration(k).offset, nq_) = trajectory.q[k];
    x.segment(velocity(k).offset, nv_) = trajectory.v[k];
    if (k + 1 < num_knots_) {
      check_size(trajectory.tau[k].size(), num_actuated_, "tau (actuated joints)");
      check_size(trajectory.lambda[k].size(), contact_dimension_, "lambda (contact forces)");
      x.segment(torque(k).offset, num_actuated_) = trajectory.tau[k];
      x.segment(contact_force(k).offset, contact_dimension_) = trajectory.lambda[k];
    }
  }
  return x;
}

}  // namespace torq
