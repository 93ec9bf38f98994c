#pragma once
// The root-mean-square difference of two solutions of one task (paper sec. V-B, fig. 5 and
// sec. V-C), possibly at different rates: the first is resampled on the second's knots,
// joint positions and velocities linearly between knots, torques and contact forces held
// over their interval (as they act in the transcription: tau_k, lambda_k from t_k to
// t_{k+1}).
#include "torq/io/solution_file.hpp"

namespace torq::cli {

struct TrajectoryRmse {
  double joint_positions = 0;   // rad (the actuated joints; a floating base's pose is left out)
  double joint_velocities = 0;  // rad/s
  double torques = 0;           // N m
  double contact_forces = 0;    // N (N m for a surface contact's moments)
  /// Over every entry of q, v, tau and lambda together, base included (sec. V-C's number).
  double all = 0;
};

/// `solution` against `reference` on the reference's knots: q and v at its M knots, tau and
/// lambda at the starts of its M - 1 intervals. Both must be of the same robot and contacts
/// and span the same duration; throws InputError naming what differs.
TrajectoryRmse trajectory_rmse(const io::Solution& solution, const io::Solution& reference);

}  // namespace torq::cli
