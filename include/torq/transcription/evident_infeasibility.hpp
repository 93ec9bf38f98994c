#pragma once
// Checks, before anything is solved, for tasks that no trajectory can satisfy and that can be
// seen from the task alone: a position target beyond the reach of its frame's kinematic
// chain, and a placement (a target, or a contact's stance) at a knot whose configuration the
// task fixes elsewhere (the initial configuration at knot 0; the final configuration at the
// last two knots, which v_M = 0 makes equal) that the fixed configuration contradicts.
// These are sufficient conditions of infeasibility only: a task that passes may still be
// infeasible.
#include "torq/model/model.hpp"
#include "torq/transcription/trajectory_problem.hpp"

namespace torq {

/// An upper bound on the distance from the origin of the first joint of `frame`'s chain
/// (where the chain meets the world) to the frame's origin, over every configuration within
/// the bounds: the sum of the chain's link lengths (the distances between consecutive joint
/// origins), the frame's offset from its body and the prismatic joints' largest travel.
/// Infinite for a floating-base robot, or a prismatic joint without limits. Conservative:
/// the chain may not be able to stretch out straight.
struct ChainReach {
  Vector3<double> anchor = Vector3<double>::Zero();  // world position of the chain's root
  double radius = 0;                                 // metres
};
ChainReach chain_reach(const Model<double>& model, int frame, const BoundOverrides& bounds = {});

/// Throws InputError naming the field (targets[i], contacts[c].stances[s]), the knot and the
/// distances for a problem that the checks above show infeasible.
void check_evident_infeasibility(const Model<double>& model, const TrajectoryProblem& problem);

}  // namespace torq
