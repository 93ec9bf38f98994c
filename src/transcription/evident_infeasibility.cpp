#include "torq/transcription/evident_infeasibility.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <string>

#include "torq/algorithms/kinematics.hpp"
#include "torq/common/error.hpp"
#include "torq/model/data.hpp"

namespace torq {

namespace {

// Placements are compared to this (metres, radians): far above rounding, far below a
// placement anyone means.
constexpr double kPlacementTolerance = 1e-6;

std::string vector_text(const Vector3<double>& v) {
  std::ostringstream text;
  text << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return text.str();
}

std::string number_text(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

/// The angle of the rotation between two orientations.
double angle_between(const Matrix3<double>& a, const Matrix3<double>& b) {
  const double cosine = ((a.transpose() * b).trace() - 1) / 2;
  return std::acos(std::clamp(cosine, -1.0, 1.0));
}

/// A configuration the task fixes at some knots, and the frames' placements there.
struct FixedConfiguration {
  const char* name;  // "initial configuration"
  std::vector<int> knots;
  VectorX<double> q;
};

}  // namespace

ChainReach chain_reach(const Model<double>& model, int frame, const BoundOverrides& bounds) {
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  ChainReach reach;
  if (model.floating_base) {
    reach.radius = kInfinity;
    return reach;
  }
  const Frame<double>& f = model.frames.at(frame);
  reach.radius = f.placement.translation.norm();
  const VectorX<double>& lower = bounds.lower_configuration.value_or(model.lower_position_limit);
  const VectorX<double>& upper = bounds.upper_configuration.value_or(model.upper_position_limit);
  for (int body = f.body; body > 0; body = model.parents[body]) {
    if (model.joint_types[body] == JointType::Prismatic) {
      const int i = model.idx_q[body];
      reach.radius += std::max(std::abs(lower[i]), std::abs(upper[i]));  // inf if unlimited
    }
    // A revolute joint turns about its own origin: it keeps the distance from its parent's.
    if (model.parents[body] > 0)
      reach.radius += model.joint_placements[body].translation.norm();
    else
      reach.anchor = model.joint_placements[body].translation;
  }
  if (f.body == 0) {  // a frame on the world itself stays where it is
    reach.anchor = f.placement.translation;
    reach.radius = 0;
  }
  return reach;
}

void check_evident_infeasibility(const Model<double>& model, const TrajectoryProblem& problem) {
  const int M = problem.num_knots;
  const double h = problem.time_step;
  const auto at_knot = [&](int knot) {
    return "knot " + std::to_string(knot) + " (t = " + number_text(knot * h) + " s)";
  };
  for (std::size_t t = 0; t < problem.frame_targets.size(); ++t) {
    const FrameTarget& target = problem.frame_targets[t];
    if (!target.position) continue;
    const int frame = model.find_frame(target.frame);
    if (frame < 0) continue;  // named by the transcription's own checks
    const ChainReach reach = chain_reach(model, frame, problem.bounds);
    const double distance = (*target.position - reach.anchor).norm();
    if (distance > reach.radius + kPlacementTolerance)
      throw InputError("trajectory problem: frame_targets[" + std::to_string(t) + "]: the target " +
                       vector_text(*target.position) + " of frame '" + target.frame + "' at " +
                       at_knot(target.knot) + " is " + number_text(distance) +
                       " m from its chain's first joint at " + vector_text(reach.anchor) +
                       ", beyond the chain's reach (at most " + number_text(reach.radius) +
                       " m: the sum of its link lengths, a conservative bound)");
  }

  std::vector<FixedConfiguration> fixed;
  if (problem.initial_configuration)
    fixed.push_back({"initial configuration", {0}, *problem.initial_configuration});
  // v_M = 0 and the last configuration defect make q_{M-1} = q_M (README).
  if (problem.final_configuration)
    fixed.push_back({"final configuration (which v_M = 0 makes the last two knots')",
                     {M - 2, M - 1},
                     *problem.final_configuration});
  Data<double> data(model);
  for (const FixedConfiguration& configuration : fixed) {
    if (configuration.q.size() != model.nq) continue;  // named by the transcription's checks
    forward_kinematics(model, data, configuration.q);
    const auto placement_of = [&](const std::string& name) -> std::optional<SE3<double>> {
      const int frame = model.find_frame(name);
      if (frame < 0) return std::nullopt;
      return frame_placement(model, data, frame);
    };
    const auto fixed_here = [&](int knot) {
      for (int k : configuration.knots)
        if (k == knot) return true;
      return false;
    };
    for (std::size_t t = 0; t < problem.frame_targets.size(); ++t) {
      const FrameTarget& target = problem.frame_targets[t];
      const std::optional<SE3<double>> placement = placement_of(target.frame);
      if (!placement || !fixed_here(target.knot)) continue;
      const std::string field = "trajectory problem: frame_targets[" + std::to_string(t) + "]: ";
      if (target.position &&
          (*target.position - placement->translation).norm() > kPlacementTolerance)
        throw InputError(field + "frame '" + target.frame + "' must be at " +
                         vector_text(*target.position) + " at " + at_knot(target.knot) +
                         ", where the " + configuration.name + " puts it at " +
                         vector_text(placement->translation));
      if (target.rotation &&
          angle_between(*target.rotation, placement->rotation) > kPlacementTolerance)
        throw InputError(
            field + "frame '" + target.frame + "' must have the target's orientation at " +
            at_knot(target.knot) + ", from which the " + configuration.name + " turns it by " +
            number_text(angle_between(*target.rotation, placement->rotation)) + " rad");
    }
    for (std::size_t c = 0; c < problem.contacts.size(); ++c) {
      const ContactSchedule& schedule = problem.contacts[c];
      const std::optional<SE3<double>> placement = placement_of(schedule.frame);
      if (!placement) continue;
      for (std::size_t s = 0; s < schedule.stances.size(); ++s) {
        const ContactStance& stance = schedule.stances[s];
        for (int knot : stance.knots) {
          if (!fixed_here(knot)) continue;
          const std::string field = "trajectory problem: contacts[" + std::to_string(c) +
                                    "].stances[" + std::to_string(s) + "]: ";
          const double off = (stance.position - placement->translation).norm();
          if (off > kPlacementTolerance)
            throw InputError(field + "contact '" + schedule.frame + "' rests at " +
                             vector_text(stance.position) + " at " + at_knot(knot) +
                             ", where the " + configuration.name + " puts it at " +
                             vector_text(placement->translation) + " (" + number_text(off) +
                             " m away)");
          if (schedule.type == ContactType::Surface &&
              angle_between(stance.rotation, placement->rotation) > kPlacementTolerance)
            throw InputError(
                field + "contact '" + schedule.frame + "' rests with the stance's orientation at " +
                at_knot(knot) + ", from which the " + configuration.name + " turns it by " +
                number_text(angle_between(stance.rotation, placement->rotation)) + " rad");
        }
      }
    }
  }
}

}  // namespace torq
