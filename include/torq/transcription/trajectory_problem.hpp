#pragma once
// What a transcription is asked to solve (FORMULATION.md, "Transcription" and
// "Constraints"): the dynamics formulation, the knots, bounds, boundary conditions,
// end-effector position / orientation / pose targets, the contact schedule, the links kept
// above the ground and the optional effort cost. Knots are numbered from 0 (knot 0 is
// FORMULATION.md's k = 1).
#include <optional>
#include <string>
#include <vector>

#include "torq/algorithms/contact.hpp"
#include "torq/transcription/dynamics_formulation.hpp"

namespace torq {

/// One stance of a contact: the knots at which the contact frame rests at a placement
/// (point: position; surface: position and orientation).
struct ContactStance {
  std::vector<int> knots;
  Vector3<double> position = Vector3<double>::Zero();      // world position
  Matrix3<double> rotation = Matrix3<double>::Identity();  // world orientation (surface)
};

/// A contact frame and its stances. Outside stance its force is zero; in stance the frame
/// stays at the stance's placement. A point contact's force lies in the friction pyramid of
/// the ground (normal: world z); a surface contact's wrench lies in the contact wrench cone
/// of its rectangular sole (Caron, Pham and Nakamura, ICRA 2015), in the contact frame,
/// whose z axis is the sole's normal.
struct ContactSchedule {
  std::string frame;
  ContactType type = ContactType::Point;
  std::vector<ContactStance> stances;  // disjoint knot sets
  double friction_coefficient = 0.7;
  /// Half-lengths of the sole along the contact frame's x and y axes (surface contacts),
  /// metres; the sole is centred on the frame's origin.
  double sole_half_length_x = 0.1, sole_half_length_y = 0.05;

  /// The stance that holds `knot`, or null in flight.
  const ContactStance* stance_at(int knot) const {
    for (const ContactStance& stance : stances)
      for (int k : stance.knots)
        if (k == knot) return &stance;
    return nullptr;
  }
  /// Whether each of `num_knots` knots is in stance: one pass over the stances, where
  /// stance_at in a loop over the knots takes time quadratic in them.
  std::vector<bool> in_stance_at_each_knot(int num_knots) const {
    std::vector<bool> in_stance(num_knots, false);
    for (const ContactStance& stance : stances)
      for (int k : stance.knots)
        if (k >= 0 && k < num_knots) in_stance[k] = true;
    return in_stance;
  }
};

/// A placement of a frame at one knot: its origin's world position, its world orientation,
/// or both (a pose). At least one is set.
struct FrameTarget {
  std::string frame;
  int knot = 0;
  std::optional<Vector3<double>> position;
  std::optional<Matrix3<double>> rotation;
};

/// A candidate lowest point of a link's collision geometry (clearance_constraint.hpp): its
/// height minus `radius` (a sphere's, 0 for a vertex) must be at least the margin.
struct ClearancePoint {
  Vector3<double> position = Vector3<double>::Zero();  // in the link frame's axes
  double radius = 0;
};

/// A link kept at or above the ground plane z = margin at some knots: every candidate point
/// of its collision shapes, or the frame's origin when it has none.
struct LinkClearance {
  std::string frame;                   // the link's frame
  std::vector<ClearancePoint> points;  // empty: the frame's origin
  std::vector<int> knots;
  double margin = 0;  // metres above z = 0
};

/// Bounds that replace the model's limits (URDF); unset entries keep the model's.
struct BoundOverrides {
  std::optional<VectorX<double>> lower_configuration, upper_configuration;  // nq each
  std::optional<VectorX<double>> velocity_limit;                            // nv: |v| <= limit
  std::optional<VectorX<double>> torque_limit;  // actuated joints: |tau| <= limit
};

struct TrajectoryProblem {
  DynamicsFormulation dynamics = DynamicsFormulation::Inverse;
  int num_knots = 2;        // M >= 2
  double time_step = 0.01;  // h > 0, seconds
  /// Fixes q at knot 0 when set. v is zero at the first and last knots regardless.
  std::optional<VectorX<double>> initial_configuration;
  /// Fixes q at the last knot when set (for tasks that end in a given configuration).
  std::optional<VectorX<double>> final_configuration;
  BoundOverrides bounds;
  std::vector<ContactSchedule> contacts;  // their order is the order of lambda
  std::vector<FrameTarget> frame_targets;
  std::vector<LinkClearance> clearances;
  /// Adds the cost sum_k (tau_k^T tau_k + lambda_k^T lambda_k) / (M - 1) (paper sec. V-C).
  bool minimize_effort = false;
};

}  // namespace torq
