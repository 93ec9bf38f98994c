#pragma once
// How well a playback followed its plan, and the verdict of `torq simulate`.
//
// The robot followed the plan when all of these hold (README.md, "Playing plans back"):
// - at the end of the simulation the floating base is within 5 cm and 5 degrees of the
//   plan's last configuration (held after the plan);
// - every contact changed (lifted off, touched down) as often as the plan's stances say, each
//   change within two control periods of the plan's interval for it: a stance that ends at
//   knot k lifts off during interval k (its force may act until knot k + 1), one that starts
//   at knot k touches down during interval k - 1;
// - nothing but the contact frames touched the ground (a knee, a shin, the base: a fall);
// - a robot without a floating base (an arm): its joints end within 0.05 rad (RMS) of the
//   plan's last configuration.
// A contact phase (on or off the ground) shorter than 50 ms is a bounce, not a contact change:
// the summary counts bounces, the verdict does not fail on them.
#include <string>
#include <vector>

#include "torq/io/solution_file.hpp"
#include "torq/simulation/playback.hpp"

namespace torq::simulation {

struct TrackingThresholds {
  double base_position = 0.05;        // m
  double base_orientation_deg = 5;    // degrees
  double contact_change_periods = 2;  // control periods
  double bounce = 0.05;               // s: shorter contact phases are bounces
  double joint_end = 0.05;            // rad (RMS over the joints): fixed-base robots only
};

struct ContactChange {
  bool touch_down = false;  // else a lift-off
  double time = 0;          // observed; for a planned change, the window's start
  double latest = 0;        // planned changes: the window's end
};

struct ContactTracking {
  std::string frame;
  std::vector<ContactChange> planned, observed;
  int bounces = 0;  // contact phases shorter than TrackingThresholds::bounce
  bool followed = true;
};

struct OtherContact {
  std::string link;
  double first_time = 0;
  double last_time = 0;
};

struct TrackingSummary {
  double joint_rmse = 0;       // rad (or m), over all actuated joints and control ticks
  double joint_error_end = 0;  // RMS over the joints at the end of the simulation
  bool floating_base = false;
  double base_position_error_end = 0, base_position_error_worst = 0;        // m
  double base_orientation_error_end = 0, base_orientation_error_worst = 0;  // degrees
  double worst_position_time = 0, worst_orientation_time = 0;
  std::vector<ContactTracking> contacts;
  std::vector<OtherContact> other_contacts;
  TrackingThresholds thresholds;
  bool followed = true;
  std::vector<std::string> failures;  // why not, one sentence each
};

/// The summary of a playback against its plan.
TrackingSummary evaluate_tracking(const io::SolutionFile& plan, const Playback& playback,
                                  const TrackingThresholds& thresholds = {});

/// A contact frame is on the ground when the ground pushes it with more than this share of
/// the robot's weight (MuJoCo's soft contacts carry tiny forces while grazing).
inline constexpr double kContactForceShare = 0.01;

/// Per control tick: time, base errors, joint RMS error, and per contact whether the plan and
/// the simulation have it on the ground and its normal force.
std::string tracking_csv(const io::SolutionFile& plan, const Playback& playback);

/// The printed summary, a few lines.
std::string summary_text(const TrackingSummary& summary);

/// The summary as simulation.json holds it.
io::Json summary_json(const TrackingSummary& summary);

/// simulation.json: the playback in the solution file's schema (times, q, v, the applied tau,
/// MuJoCo's contact forces as lambda, the plan's stances moved to the control ticks), with
/// the settings and the summary.
io::Json simulation_json(const io::SolutionFile& plan, const Playback& playback,
                         const TrackingSummary& summary, const std::string& plan_path);

}  // namespace torq::simulation
