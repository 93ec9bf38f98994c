#pragma once
// The decision variables of a transcription, in the order of FORMULATION.md: per knot
// q_k, v_k, tau_k (actuated joints only), lambda_k for every knot but the last, then q_M, v_M.
// Knots are numbered from 0 here (knot 0 is FORMULATION.md's k = 1).
#include <vector>

#include "torq/spatial/types.hpp"
#include "torq/transcription/variable_block.hpp"

namespace torq {

/// A trajectory split per knot: q and v at every knot, tau and lambda at all but the last.
struct Trajectory {
  std::vector<VectorX<double>> q, v, tau, lambda;
};

class TrajectoryVariables {
 public:
  TrajectoryVariables(int nq, int nv, int num_actuated, int contact_dimension, int num_knots);

  int num_knots() const { return num_knots_; }
  /// Number of decision variables.
  int size() const { return size_; }

  VariableBlock configuration(int knot) const;
  VariableBlock velocity(int knot) const;
  /// Actuated joint torques at knot < num_knots() - 1.
  VariableBlock torque(int knot) const;
  /// Stacked contact forces at knot < num_knots() - 1 (empty without contacts).
  VariableBlock contact_force(int knot) const;

  /// The knot whose variables include column `column` of x.
  int knot_of(int column) const;

  Trajectory unpack(const VectorX<double>& x) const;
  VectorX<double> pack(const Trajectory& trajectory) const;

 private:
  int knot_offset(int knot) const;

  int nq_, nv_, num_actuated_, contact_dimension_, num_knots_;
  int knot_stride_;  // variables of a knot with controls
  int size_;
};

}  // namespace torq
