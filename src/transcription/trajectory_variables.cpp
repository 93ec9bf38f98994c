#include "torq/transcription/trajectory_variables.hpp"

#include <algorithm>
#include <string>

#include "torq/algorithms/check.hpp"
#include "torq/common/error.hpp"

namespace torq {

namespace {

// Index checks hold in every build, not only in debug ones: an index past the end would read
// or write another knot's variables without a sign.
// The message is built only on failure: these checks run on every evaluation.
[[noreturn]] void index_error(const std::string& what) {
  throw InternalError("torq: internal error: " + what);
}

}  // namespace

TrajectoryVariables::TrajectoryVariables(int nq, int nv, int num_actuated, int contact_dimension,
                                         int num_knots)
    : nq_(nq),
      nv_(nv),
      num_actuated_(num_actuated),
      contact_dimension_(contact_dimension),
      num_knots_(num_knots),
      knot_stride_(nq + nv + num_actuated + contact_dimension),
      size_((num_knots - 1) * knot_stride_ + nq + nv) {
  if (num_knots < 2)
    throw InputError("a trajectory needs at least 2 knots, got " + std::to_string(num_knots));
}

int TrajectoryVariables::knot_offset(int knot) const {
  if (knot < 0 || knot >= num_knots_)
    index_error("knot " + std::to_string(knot) + " of a trajectory of " +
                std::to_string(num_knots_) + " knots");
  return knot * knot_stride_;
}

VariableBlock TrajectoryVariables::configuration(int knot) const {
  return {knot_offset(knot), nq_};
}

VariableBlock TrajectoryVariables::velocity(int knot) const {
  return {knot_offset(knot) + nq_, nv_};
}

VariableBlock TrajectoryVariables::torque(int knot) const {
  if (knot >= num_knots_ - 1)
    index_error("torques at knot " + std::to_string(knot) + " of a trajectory of " +
                std::to_string(num_knots_) + " knots (the last has none)");
  return {knot_offset(knot) + nq_ + nv_, num_actuated_};
}

VariableBlock TrajectoryVariables::contact_force(int knot) const {
  if (knot >= num_knots_ - 1)
    index_error("contact forces at knot " + std::to_string(knot) + " of a trajectory of " +
                std::to_string(num_knots_) + " knots (the last has none)");
  return {knot_offset(knot) + nq_ + nv_ + num_actuated_, contact_dimension_};
}

int TrajectoryVariables::knot_of(int column) const {
  if (column < 0 || column >= size_)
    index_error("column " + std::to_string(column) + " of " + std::to_string(size_) +
                " decision variables");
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
