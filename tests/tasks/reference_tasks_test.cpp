// The three reference tasks (FORMULATION.md, paper sec. V-A), each at a coarse rate of the
// shipped task file so that a solve takes seconds, solved with both dynamics formulations
// and the exact Hessian, by Ipopt and by torq's interior-point method. Every solution is checked
// from first principles, independently of the constraint blocks that produced it: it satisfies the
// other formulation's defects, its contact forces lie in their friction pyramids or wrench cones
// and vanish in flight, the contact frames rest at their placements in stance (by forward
// kinematics), the task itself is done (the circle, the jump, the landing 0.20 m ahead), it starts
// and ends at rest from the nominal configuration, and every link is above the ground (by forward
// kinematics of its collision shapes, exact lowest points). Each check is also shown to fail on a
// corrupted copy of the solution. The ANYmal jump with the effort cost ends standing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "solvers/solver_test_problems.hpp"
#include "tasks/coarse_task.hpp"
#include "torq/algorithms/kinematics.hpp"
#include "torq/model/data.hpp"
#include "torq/solvers/ipopt/ipopt_solver.hpp"
#include "torq/tasks/option_words.hpp"
#include "torq/tasks/solve_task.hpp"
#include "torq/tasks/task.hpp"
#include "torq/transcription/transcription.hpp"

namespace torq {
namespace {

constexpr double kPi = std::numbers::pi;

// Tolerances. Ipopt stops at tol = 1e-6 (the task files' tolerance), which bounds the
// solution's own defects; measured, they are 1e-9 or less.
constexpr double kOwnDefectTolerance = 1e-6;
// A velocity defect e of one formulation is a torque defect of about M e / h of the other,
// and a torque defect r a velocity defect of about h M^-1 r: the other formulation's
// defects are met less tightly, by up to the conditioning of M / h (measured: at most 15
// times the own defects, 1e-8 or less).
constexpr double kOtherDefectTolerance = 1e-4;
constexpr double kPlacementTolerance = 1e-6;  // metres; and for rotation matrices
constexpr double kCircleTolerance = 1e-6;     // metres
constexpr double kRestTolerance = 1e-9;       // v_1 = v_M = 0 and q_1 are variable bounds
constexpr double kFlightClearance = 5e-3;     // metres: a foot in flight is clear of the ground
constexpr double kGroundTolerance = 1e-6;     // metres: Ipopt's constraint tolerance
// A base at least this fraction of its nominal height stands: the folded legs of an effort
// minimum without clearance put it at 0.3 of it or below (0.13 m inverse, -0.01 m forward,
// of 0.48 m); with clearance the robot ends crouched on its feet at 0.67-0.71 of it.
constexpr double kStandingFraction = 0.5;
// Forces: newtons, relative to the robot's weight.
constexpr double kRelativeForceTolerance = 1e-7;

/// A reference task and how it is coarsened and checked.
struct ReferenceCase {
  const char* task;  // tasks/<task>.yaml
  int coarse_rate;   // knots per second, replacing the file's `rate:`
  // The flight phase (open interval, seconds); none when flight_start == flight_end.
  double flight_start = 0, flight_end = 0;
  std::vector<const char*> contact_frames = {};  // in the order of lambda
  ContactType contact_type = ContactType::Point;
  Vector3<double> landing_shift = Vector3<double>::Zero();  // stances after the flight
  bool initial_configuration_fixed = false;
  // The links that rest on the ground with the contacts in stance (the contact frames' links
  // and the ones whose shapes end at the contact points), and a knee.
  std::vector<const char*> resting_links = {};
  const char* knee = nullptr;
};

// Rates: the coarsest at which the task keeps its meaning (stance and flight boundaries on
// knots, several knots in flight) and each solve takes a few seconds.
const ReferenceCase kIiwa{.task = "iiwa_circle", .coarse_rate = 30};  // 61 knots
const ReferenceCase kAnymal{
    .task = "anymal_jump",
    .coarse_rate = 20,  // 41 knots; flight 1.0..1.2 s: knots 21..23
    .flight_start = 1.0,
    .flight_end = 1.2,
    .contact_frames = {"LF_FOOT", "RF_FOOT", "LH_FOOT", "RH_FOOT"},
    .initial_configuration_fixed = true,
    .resting_links = {"LF_FOOT", "RF_FOOT", "LH_FOOT", "RH_FOOT", "LF_ADAPTER", "RF_ADAPTER",
                      "LH_ADAPTER", "RH_ADAPTER"},
    .knee = "RF_SHANK"};
const ReferenceCase kTalos{
    .task = "talos_jump",
    .coarse_rate = 20,  // 25 knots; flight 0.5..0.8 s: knots 11..15
    .flight_start = 0.5,
    .flight_end = 0.8,
    .contact_frames = {"left_sole_link", "right_sole_link"},
    .contact_type = ContactType::Surface,
    .landing_shift = Vector3<double>(0.20, 0, 0),
    .initial_configuration_fixed = true,
    .resting_links = {"left_sole_link", "right_sole_link", "leg_left_6_link", "leg_right_6_link",
                      "leg_left_5_link", "leg_right_5_link"},
    .knee = "leg_left_4_link"};

void PrintTo(const ReferenceCase& reference, std::ostream* out) {
  *out << reference.task << " at " << reference.coarse_rate << " Hz";
}

/// The shipped task file at the reference's coarse rate.
Task load_coarse_task(const ReferenceCase& reference) {
  return test::coarse_task(reference.task, reference.coarse_rate);
}

bool in_flight(const ReferenceCase& reference, const Task& task, int knot) {
  constexpr double kTimeEpsilon = 1e-9;
  const double t = task.time_of_knot(knot);
  return t > reference.flight_start + kTimeEpsilon && t < reference.flight_end - kTimeEpsilon;
}

bool after_flight(const ReferenceCase& reference, const Task& task, int knot) {
  return reference.flight_end > reference.flight_start &&
         task.time_of_knot(knot) >= reference.flight_end - 1e-9;
}

SE3<double> placement(const Model<double>& model, Data<double>& data, const VectorX<double>& q,
                      int frame) {
  forward_kinematics(model, data, q);
  return frame_placement(model, data, frame);
}

std::string knot_text(int knot) { return "knot " + std::to_string(knot); }

// --- the checks: each returns success or the first few violations ------------------------------

/// Collects violations; success when there are none.
class Violations {
 public:
  void add(const std::string& what) {
    if (count_++ < kShown) text_ << "\n  " << what;
  }
  /// `summary` (the measured margins) is the message of a success.
  ::testing::AssertionResult result(const std::string& summary = "") const {
    if (count_ == 0) return ::testing::AssertionSuccess() << summary;
    return ::testing::AssertionFailure() << count_ << " violation(s):" << text_.str();
  }

 private:
  static constexpr int kShown = 5;
  int count_ = 0;
  std::ostringstream text_;
};

/// (a) x satisfies the dynamics defects of `transcription` (either formulation).
::testing::AssertionResult satisfies_dynamics(Transcription& transcription,
                                              const VectorX<double>& x, double tolerance) {
  const double defect = transcription.largest_dynamics_defect(x);
  if (defect <= tolerance) return ::testing::AssertionSuccess() << "defect " << defect;
  return ::testing::AssertionFailure() << dynamics_formulation_name(transcription.dynamics())
                                       << " dynamics defect " << defect << " > " << tolerance;
}

/// (b) Point contacts: f_z >= 0, |f_x|, |f_y| <= mu f_z (world frame). Surface contacts: the
/// contact wrench cone of Caron, Pham and Nakamura (ICRA 2015) re-derived here: friction on
/// f, the centre of pressure (-m_y / f_z, m_x / f_z) inside the sole, and the yaw-torque
/// bounds. In flight every force is zero.
::testing::AssertionResult forces_are_admissible(const ReferenceCase& reference, const Task& task,
                                                 const Trajectory& trajectory) {
  Violations violations;
  const double tolerance = kRelativeForceTolerance * task.model().total_mass() * 9.81;
  for (std::size_t c = 0; c < reference.contact_frames.size(); ++c) {
    const ContactSchedule& schedule = task.problem.contacts[c];
    const double mu = schedule.friction_coefficient;
    const double X = schedule.sole_half_length_x, Y = schedule.sole_half_length_y;
    const int dimension = reference.contact_type == ContactType::Point ? 3 : 6;
    for (std::size_t k = 0; k < trajectory.lambda.size(); ++k) {
      const VectorX<double> w = trajectory.lambda[k].segment(c * dimension, dimension);
      const std::string where =
          std::string(reference.contact_frames[c]) + " at " + knot_text(static_cast<int>(k));
      if (in_flight(reference, task, static_cast<int>(k))) {
        if (w.cwiseAbs().maxCoeff() > tolerance)
          violations.add(where + ": force in flight " + std::to_string(w.cwiseAbs().maxCoeff()));
        continue;
      }
      const double fx = w[0], fy = w[1], fz = w[2];
      if (fz < -tolerance) violations.add(where + ": f_z = " + std::to_string(fz));
      if (std::abs(fx) > mu * fz + tolerance || std::abs(fy) > mu * fz + tolerance)
        violations.add(where + ": outside the friction pyramid, f = " + std::to_string(fx) + " " +
                       std::to_string(fy) + " " + std::to_string(fz));
      if (dimension == 3) continue;
      const double mx = w[3], my = w[4], mz = w[5];
      if (std::abs(mx) > Y * fz + tolerance || std::abs(my) > X * fz + tolerance)
        violations.add(where + ": centre of pressure outside the sole, m_x = " +
                       std::to_string(mx) + ", m_y = " + std::to_string(my));
      const double yaw_min =
          -mu * (X + Y) * fz + std::abs(Y * fx - mu * mx) + std::abs(X * fy - mu * my);
      const double yaw_max =
          mu * (X + Y) * fz - std::abs(Y * fx + mu * mx) - std::abs(X * fy + mu * my);
      if (mz < yaw_min - tolerance || mz > yaw_max + tolerance)
        violations.add(where + ": yaw torque " + std::to_string(mz) + " outside [" +
                       std::to_string(yaw_min) + ", " + std::to_string(yaw_max) + "]");
    }
  }
  return violations.result();
}

/// (c) In stance, each contact frame is where it is at the nominal configuration (shifted
/// by the landing shift after the flight): position, and orientation for a surface contact.
::testing::AssertionResult stance_frames_rest(const ReferenceCase& reference, const Task& task,
                                              const Trajectory& trajectory) {
  Violations violations;
  const Model<double>& model = task.model();
  Data<double> data(model);
  for (const char* frame_name : reference.contact_frames) {
    const int frame = model.frame_index(frame_name);
    const SE3<double> nominal = placement(model, data, task.nominal_configuration, frame);
    for (std::size_t k = 0; k < trajectory.q.size(); ++k) {
      const int knot = static_cast<int>(k);
      if (in_flight(reference, task, knot)) continue;
      const Vector3<double> expected =
          nominal.translation +
          (after_flight(reference, task, knot) ? reference.landing_shift : Vector3<double>::Zero());
      const SE3<double> actual = placement(model, data, trajectory.q[k], frame);
      const double position_error = (actual.translation - expected).norm();
      if (position_error > kPlacementTolerance)
        violations.add(std::string(frame_name) + " at " + knot_text(knot) + " is " +
                       std::to_string(position_error) + " m from its stance position");
      if (reference.contact_type != ContactType::Surface) continue;
      const double rotation_error = (actual.rotation - nominal.rotation).norm();
      if (rotation_error > kPlacementTolerance)
        violations.add(std::string(frame_name) + " at " + knot_text(knot) + " is turned by " +
                       std::to_string(rotation_error) + " from its stance orientation");
    }
  }
  return violations.result();
}

/// (d) iiwa: the end effector at [0.5, 0.2 cos(theta_k), 0.8 + 0.2 sin(theta_k)] at every
/// knot, theta_k = 2 pi k / (M - 2) (the circle closes at the second-to-last knot; v_M = 0
/// holds the last one there): in the plane x = 0.5, at radius 0.2 and at its angle.
::testing::AssertionResult traces_the_circle(const Task& task, const Trajectory& trajectory) {
  Violations violations;
  const Model<double>& model = task.model();
  Data<double> data(model);
  const int frame = model.frame_index("iiwa_link_ee");
  const int M = static_cast<int>(trajectory.q.size());
  double largest_error = 0;
  for (int k = 0; k < M; ++k) {
    const Vector3<double> p = placement(model, data, trajectory.q[k], frame).translation;
    const double theta = 2 * kPi * std::min(k, M - 2) / (M - 2);
    const double plane_error = std::abs(p.x() - 0.5);
    const double radius_error = std::abs(std::hypot(p.y(), p.z() - 0.8) - 0.2);
    const double error =
        (p - Vector3<double>(0.5, 0.2 * std::cos(theta), 0.8 + 0.2 * std::sin(theta))).norm();
    largest_error = std::max(largest_error, error);
    if (plane_error > kCircleTolerance || radius_error > kCircleTolerance ||
        error > kCircleTolerance)
      violations.add(knot_text(k) + ": off the plane by " + std::to_string(plane_error) +
                     " m, off the radius by " + std::to_string(radius_error) +
                     " m, off its point by " + std::to_string(error) + " m");
  }
  std::ostringstream summary;
  summary << "the end effector at most " << largest_error << " m from its point of the circle";
  return violations.result(summary.str());
}

/// (d) ANYmal: every foot is clear of the ground (z > 5 mm) at every knot of the flight, and
/// the base rises above its nominal height during it.
::testing::AssertionResult jumps(const ReferenceCase& reference, const Task& task,
                                 const Trajectory& trajectory) {
  Violations violations;
  const Model<double>& model = task.model();
  Data<double> data(model);
  double highest_base = -1e9, lowest_foot = 1e9;
  for (std::size_t k = 0; k < trajectory.q.size(); ++k) {
    if (!in_flight(reference, task, static_cast<int>(k))) continue;
    highest_base = std::max(highest_base, trajectory.q[k][2]);
    for (const char* foot : reference.contact_frames) {
      const double z =
          placement(model, data, trajectory.q[k], model.frame_index(foot)).translation.z();
      lowest_foot = std::min(lowest_foot, z);
      if (!(z > kFlightClearance))
        violations.add(std::string(foot) + " at " + knot_text(static_cast<int>(k)) +
                       " is not clear of the ground: z = " + std::to_string(z));
    }
  }
  const double nominal_base = task.nominal_configuration[2];
  if (!(highest_base > nominal_base))
    violations.add("the base does not rise in flight: highest " + std::to_string(highest_base) +
                   " m, nominal " + std::to_string(nominal_base) + " m");
  return violations.result("the lowest foot in flight at z = " + std::to_string(lowest_foot) +
                           " m, the base up to " + std::to_string(highest_base - nominal_base) +
                           " m above its nominal height");
}

/// (d) TALOS: after the flight each sole is 0.20 m ahead of where it starts (at knot 0 of
/// the solution), level with it, in the same orientation.
::testing::AssertionResult lands_ahead(const ReferenceCase& reference, const Task& task,
                                       const Trajectory& trajectory) {
  Violations violations;
  const Model<double>& model = task.model();
  Data<double> data(model);
  double largest_error = 0;
  for (const char* sole : reference.contact_frames) {
    const int frame = model.frame_index(sole);
    const SE3<double> start = placement(model, data, trajectory.q.front(), frame);
    for (std::size_t k = 0; k < trajectory.q.size(); ++k) {
      if (!after_flight(reference, task, static_cast<int>(k))) continue;
      const SE3<double> landed = placement(model, data, trajectory.q[k], frame);
      const Vector3<double> moved = landed.translation - start.translation;
      largest_error = std::max(largest_error, (moved - Vector3<double>(0.20, 0, 0)).norm());
      if ((moved - Vector3<double>(0.20, 0, 0)).norm() > kPlacementTolerance ||
          (landed.rotation - start.rotation).norm() > kPlacementTolerance)
        violations.add(std::string(sole) + " at " + knot_text(static_cast<int>(k)) + " moved by [" +
                       std::to_string(moved.x()) + ", " + std::to_string(moved.y()) + ", " +
                       std::to_string(moved.z()) + "]");
    }
  }
  std::ostringstream summary;
  summary << "the landed soles at most " << largest_error << " m from 0.20 m ahead";
  return violations.result(summary.str());
}

/// (e) v_1 = v_M = 0, and q_1 is the nominal configuration when the task fixes it.
::testing::AssertionResult starts_and_ends_at_rest(const ReferenceCase& reference, const Task& task,
                                                   const Trajectory& trajectory) {
  Violations violations;
  const double first = trajectory.v.front().cwiseAbs().maxCoeff();
  const double last = trajectory.v.back().cwiseAbs().maxCoeff();
  if (first > kRestTolerance) violations.add("|v_1| = " + std::to_string(first));
  if (last > kRestTolerance) violations.add("|v_M| = " + std::to_string(last));
  if (reference.initial_configuration_fixed) {
    const double error = (trajectory.q.front() - task.nominal_configuration).cwiseAbs().maxCoeff();
    if (error > kRestTolerance)
      violations.add("q_1 differs from the nominal configuration by " + std::to_string(error));
  }
  return violations.result();
}

/// The lowest point of a link at configuration q, exactly: a box's lowest corner, a
/// sphere's centre less its radius, a cylinder's centre less half its length along its axis
/// and its radius across it; the frame's origin when the link has no such shape.
double lowest_point(const Model<double>& model, Data<double>& data, const VectorX<double>& q,
                    const Robot& robot, int frame) {
  const SE3<double> link = placement(model, data, q, frame);
  double lowest = std::numeric_limits<double>::infinity();
  bool any = false;
  for (const LinkVisual& shapes : robot.collisions) {
    if (shapes.link != model.frames[frame].name) continue;
    for (const VisualShape& shape : shapes.shapes) {
      const SE3<double> world = link * shape.origin;
      const double z = world.translation.z();
      const Vector3<double> down = world.rotation.row(2).transpose();  // e_z in shape axes
      switch (shape.type) {
        case ShapeType::Box:
          lowest = std::min(lowest, z - down.cwiseAbs().dot(shape.size / 2));
          any = true;
          break;
        case ShapeType::Sphere:
          lowest = std::min(lowest, z - shape.radius);
          any = true;
          break;
        case ShapeType::Cylinder:
          lowest = std::min(lowest, z - shape.length / 2 * std::abs(down.z()) -
                                        shape.radius * std::hypot(down.x(), down.y()));
          any = true;
          break;
        case ShapeType::Mesh:
          break;
      }
    }
  }
  return any ? lowest : link.translation.z();
}

/// (f) Every link that moves is at or above the ground at every knot, but the links that
/// rest with a contact in stance.
::testing::AssertionResult links_above_ground(const ReferenceCase& reference, const Task& task,
                                              const Trajectory& trajectory) {
  Violations violations;
  const Model<double>& model = task.model();
  Data<double> data(model);
  double lowest = std::numeric_limits<double>::infinity();
  for (std::size_t f = 0; f < model.frames.size(); ++f) {
    const Frame<double>& frame = model.frames[f];
    if ((frame.type != FrameType::Body && frame.type != FrameType::Link) || frame.body == 0)
      continue;
    const bool rests = std::find_if(reference.resting_links.begin(), reference.resting_links.end(),
                                    [&](const char* link) { return frame.name == link; }) !=
                       reference.resting_links.end();
    for (std::size_t k = 0; k < trajectory.q.size(); ++k) {
      const int knot = static_cast<int>(k);
      if (rests && !in_flight(reference, task, knot)) continue;
      const double z = lowest_point(model, data, trajectory.q[k], task.robot, static_cast<int>(f));
      lowest = std::min(lowest, z);
      if (z < -kGroundTolerance)
        violations.add(frame.name + " at " + knot_text(knot) + " reaches z = " + std::to_string(z));
    }
  }
  return violations.result("the lowest link point at z = " + std::to_string(lowest) + " m");
}

/// (d) for the task at hand.
::testing::AssertionResult does_the_task(const ReferenceCase& reference, const Task& task,
                                         const Trajectory& trajectory) {
  const std::string name = reference.task;
  if (name == "iiwa_circle") return traces_the_circle(task, trajectory);
  if (name == "anymal_jump") return jumps(reference, task, trajectory);
  return lands_ahead(reference, task, trajectory);
}

// --- corruptions of a solution, each of which one check must catch ------------------------------

int middle_knot(const Trajectory& trajectory) {
  return static_cast<int>(trajectory.tau.size()) / 2;
}

/// A knot with a force, in stance (the last force knot is in stance for every task).
int stance_force_knot(const Trajectory& trajectory) {
  return static_cast<int>(trajectory.lambda.size()) - 1;
}

int first_flight_knot(const ReferenceCase& reference, const Task& task) {
  for (int k = 0; k < task.problem.num_knots; ++k)
    if (in_flight(reference, task, k)) return k;
  return -1;
}

// --- the test ------------------------------------------------------------------------------

/// A reference task, the formulation, the solver, and whether the NLP is scaled physically.
using ReferenceSolve = std::tuple<ReferenceCase, DynamicsFormulation, SolverBackend, bool>;

class ReferenceTask : public ::testing::TestWithParam<ReferenceSolve> {};

TEST_P(ReferenceTask, SolvesAndTheSolutionDoesTheTaskWithinItsConstraints) {
  const auto& [reference, dynamics, solver, physical_scaling] = GetParam();
  Task task = load_coarse_task(reference);
  task.problem.dynamics = dynamics;
  task.solver.backend = solver;
  task.solver.physical_scaling = physical_scaling;
  if (reference.task == kTalos.task && solver == SolverBackend::Ipopt) {
    // The shipped TALOS jump keeps every link above the ground, which torq's method with the
    // physical scaling solves here in 6 (inverse) and 70 (forward) iterations; Ipopt takes
    // 164 and 311 (81 and 135 s). Its cases keep the rows of the pelvis, thighs and knees
    // alone, as the shipped task did until 2026-12-22; every link is still checked below.
    const std::set<std::string> kept = {"base_link", "leg_left_3_link", "leg_left_4_link",
                                        "leg_right_3_link", "leg_right_4_link"};
    std::erase_if(task.problem.clearances,
                  [&](const LinkClearance& clearance) { return !kept.count(clearance.frame); });
    ASSERT_EQ(task.problem.clearances.size(), 5u);
  }
  task.solver.hessian = HessianApproximation::Exact;
  task.solver.max_cpu_time_s = 150;  // a runaway solve fails rather than hangs
  const Model<double>& model = task.model();

  // The coarse task is the one meant: its knots, contacts and schedule.
  ASSERT_EQ(task.problem.num_knots,
            static_cast<int>(std::lround(task.duration * reference.coarse_rate)) + 1);
  ASSERT_EQ(task.problem.contacts.size(), reference.contact_frames.size());
  for (std::size_t c = 0; c < reference.contact_frames.size(); ++c) {
    const ContactSchedule& schedule = task.problem.contacts[c];
    ASSERT_EQ(schedule.frame, reference.contact_frames[c]);
    ASSERT_EQ(schedule.type, reference.contact_type);
    for (int k = 0; k < task.problem.num_knots; ++k)
      ASSERT_EQ(schedule.stance_at(k) == nullptr, in_flight(reference, task, k))
          << schedule.frame << " at " << knot_text(k);
  }
  ASSERT_EQ(task.problem.initial_configuration.has_value(), reference.initial_configuration_fixed);
  if (reference.flight_end > reference.flight_start) {
    ASSERT_GE(first_flight_knot(reference, task), 0) << "no knot in flight";
  }

  Transcription transcription(model, task.problem);
  const SolveResult result =
      solve_task(task, transcription, transcription.initial_guess(task.nominal_configuration));
  std::cout << "[ solve    ] " << reference.task << " at " << reference.coarse_rate << " Hz, "
            << dynamics_formulation_name(dynamics) << ", " << option_word_text(kSolverWords, solver)
            << ": " << solve_status_name(result.status) << ", " << result.iterations
            << " iterations, " << result.solve_time_s << " s\n";
  ASSERT_TRUE(result.solved()) << solve_status_name(result.status) << ": " << result.message;
  EXPECT_LT(result.constraint_violation, 1e-6);
  const Trajectory solution = transcription.variables().unpack(result.x);

  // (a) Both formulations' defects, at the same x: the variable layout is the same.
  TrajectoryProblem other_problem = task.problem;
  other_problem.dynamics = dynamics == DynamicsFormulation::Forward ? DynamicsFormulation::Inverse
                                                                    : DynamicsFormulation::Forward;
  Transcription other(model, other_problem);
  ASSERT_EQ(other.num_variables(), transcription.num_variables());
  EXPECT_TRUE(satisfies_dynamics(transcription, result.x, kOwnDefectTolerance));
  EXPECT_TRUE(satisfies_dynamics(other, result.x, kOtherDefectTolerance));
  std::cout << "[ defects  ] own " << transcription.largest_dynamics_defect(result.x)
            << ", other formulation's " << other.largest_dynamics_defect(result.x) << "\n";
  // (b) to (e).
  EXPECT_TRUE(forces_are_admissible(reference, task, solution));
  EXPECT_TRUE(stance_frames_rest(reference, task, solution));
  const ::testing::AssertionResult task_done = does_the_task(reference, task, solution);
  EXPECT_TRUE(task_done);
  if (task_done) std::cout << "[ task     ] " << task_done.message() << "\n";
  EXPECT_TRUE(starts_and_ends_at_rest(reference, task, solution));
  if (!task.problem.clearances.empty()) {
    const ::testing::AssertionResult above = links_above_ground(reference, task, solution);
    EXPECT_TRUE(above);
    if (above) std::cout << "[ ground   ] " << above.message() << "\n";
  }

  // Each check catches a corrupted solution.
  const int middle = middle_knot(solution);
  {
    Trajectory corrupted = solution;
    corrupted.tau[middle][0] += 1.0;  // N m
    const VectorX<double> x = transcription.variables().pack(corrupted);
    EXPECT_FALSE(satisfies_dynamics(transcription, x, kOwnDefectTolerance));
    EXPECT_FALSE(satisfies_dynamics(other, x, kOtherDefectTolerance));
  }
  if (!reference.contact_frames.empty()) {
    const double weight = model.total_mass() * 9.81;
    const int stance = stance_force_knot(solution);
    const ContactSchedule& first_contact = task.problem.contacts.front();
    const double mu = first_contact.friction_coefficient;
    const double X = first_contact.sole_half_length_x, Y = first_contact.sole_half_length_y;
    Trajectory sliding = solution;  // a tangential force beyond friction
    sliding.lambda[stance][0] = mu * sliding.lambda[stance][2] + 1e-3 * weight;
    EXPECT_FALSE(forces_are_admissible(reference, task, sliding));
    Trajectory pulling = solution;  // the ground pulls the foot
    pulling.lambda[stance].head<3>() = Vector3<double>(0, 0, -1e-3 * weight);
    EXPECT_FALSE(forces_are_admissible(reference, task, pulling));
    Trajectory pushing = solution;  // a force in flight
    pushing.lambda[first_flight_knot(reference, task)][2] = 1e-3 * weight;
    EXPECT_FALSE(forces_are_admissible(reference, task, pushing));
    if (reference.contact_type == ContactType::Surface) {
      Trajectory tipping = solution;  // the centre of pressure beyond the toes
      tipping.lambda[stance][4] = -1.01 * X * tipping.lambda[stance][2];
      EXPECT_FALSE(forces_are_admissible(reference, task, tipping));
      Trajectory twisting = solution;  // a yaw torque beyond the sole's friction
      twisting.lambda[stance][5] = mu * (X + Y) * twisting.lambda[stance][2] + 1e-3 * weight;
      EXPECT_FALSE(forces_are_admissible(reference, task, twisting));
    }
    Trajectory slipped = solution;  // the base, and so every contact, moved 1 mm in stance
    slipped.q[stance][0] += 1e-3;
    EXPECT_FALSE(stance_frames_rest(reference, task, slipped));
    if (reference.contact_type == ContactType::Surface) {
      // The left sole turned about its ankle: caught as a turn, not only as a move.
      Trajectory turned = solution;
      const int ankle = model.find_joint("leg_left_6_joint");
      ASSERT_GT(ankle, 0);
      turned.q[stance][model.idx_q[ankle]] += 1e-3;
      const ::testing::AssertionResult rests = stance_frames_rest(reference, task, turned);
      EXPECT_FALSE(rests);
      EXPECT_NE(std::string(rests.message()).find("from its stance orientation"), std::string::npos)
          << rests.message();
    }
  }
  {
    Trajectory undone = solution;  // the task undone: a joint off at one knot, or no jump
    if (std::string(reference.task) == "iiwa_circle") {
      undone.q[middle][0] += 1e-3;
    } else if (std::string(reference.task) == "anymal_jump") {
      for (int k = 0; k < task.problem.num_knots; ++k)
        if (in_flight(reference, task, k)) undone.q[k] = task.nominal_configuration;
    } else {
      undone.q.back() = undone.q.front();  // landed where it started
    }
    EXPECT_FALSE(does_the_task(reference, task, undone));
  }
  if (reference.knee) {
    Trajectory knee_down = solution;  // the robot lowered until a knee is at z = -0.05
    const int knot = middle_knot(solution);
    Data<double> data(model);
    const double knee = placement(model, data, knee_down.q[knot], model.frame_index(reference.knee))
                            .translation.z();
    knee_down.q[knot][2] -= knee + 0.05;
    EXPECT_FALSE(links_above_ground(reference, task, knee_down));
  }
  {
    Trajectory moving_at_end = solution;
    moving_at_end.v.back()[model.nv - 1] = 1e-6;
    EXPECT_FALSE(starts_and_ends_at_rest(reference, task, moving_at_end));
    Trajectory moving_at_start = solution;
    moving_at_start.v.front()[0] = 1e-6;
    EXPECT_FALSE(starts_and_ends_at_rest(reference, task, moving_at_start));
    if (reference.initial_configuration_fixed) {
      Trajectory elsewhere = solution;
      elsewhere.q.front()[model.nq - 1] += 1e-6;
      EXPECT_FALSE(starts_and_ends_at_rest(reference, task, elsewhere));
    }
  }
}

/// The ANYmal jump minimizing effort: without clearance its legs fold through the ground and
/// the base ends at z = 0.13 m (inverse) or -0.01 m (forward); with it, the robot lands and
/// ends standing, its base near the nominal height, every link above the ground.
class AnymalJumpWithEffortCost : public ::testing::TestWithParam<DynamicsFormulation> {};

TEST_P(AnymalJumpWithEffortCost, EndsWithTheBaseAtAStandingHeight) {
  Task task = load_coarse_task(kAnymal);
  ASSERT_FALSE(task.problem.clearances.empty()) << "the shipped task keeps links above ground";
  task.problem.dynamics = GetParam();
  task.problem.minimize_effort = true;
  task.solver.hessian = HessianApproximation::Exact;
  task.solver.max_cpu_time_s = 150;
  // MUMPS's fill on the forward formulation's KKT matrices with the clearance rows makes an
  // iteration take over 10 s (16 iterations in 180 s); torq's knot-structured solver with
  // pivoted fronts takes 121 iterations in 22-34 s.
  if (GetParam() == DynamicsFormulation::Forward)
    task.solver.linear_solver = kTorqPivotedLinearSolver;
  Transcription transcription(task.model(), task.problem);
  const SolveResult result = solve_with_ipopt(
      transcription, transcription.initial_guess(task.nominal_configuration), task.solver);
  std::cout << "[ solve    ] anymal_jump with the effort cost at " << kAnymal.coarse_rate << " Hz, "
            << dynamics_formulation_name(GetParam()) << ": " << solve_status_name(result.status)
            << ", " << result.iterations << " iterations, " << result.solve_time_s << " s\n";
  ASSERT_TRUE(result.solved()) << solve_status_name(result.status) << ": " << result.message;
  const Trajectory solution = transcription.variables().unpack(result.x);
  const double nominal = task.nominal_configuration[2], last = solution.q.back()[2];
  std::cout << "[ standing ] the base ends at z = " << last << " m (nominal " << nominal << ")\n";
  EXPECT_GT(last, kStandingFraction * nominal);
  EXPECT_TRUE(links_above_ground(kAnymal, task, solution));
}

/// The plan `make demo` makes (the shipped ANYmal jump at its own 100 Hz, both
/// formulations): without clearance its right front knee went 6.3 cm below the ground; now
/// every link stays above it, by forward kinematics of the collision shapes.
class DemoPlan : public ::testing::TestWithParam<DynamicsFormulation> {};

TEST_P(DemoPlan, KeepsEveryLinkAboveTheGround) {
  Task task = load_task(std::string(TORQ_SOURCE_DIR) + "/tasks/anymal_jump.yaml");
  task.problem.dynamics = GetParam();
  task.solver.max_cpu_time_s = 240;
  Transcription transcription(task.model(), task.problem);
  const SolveResult result = solve_with_ipopt(
      transcription, transcription.initial_guess(task.nominal_configuration), task.solver);
  std::cout << "[ solve    ] anymal_jump at 100 Hz, " << dynamics_formulation_name(GetParam())
            << ": " << solve_status_name(result.status) << ", " << result.iterations
            << " iterations, " << result.solve_time_s << " s\n";
  ASSERT_TRUE(result.solved()) << solve_status_name(result.status) << ": " << result.message;
  const ::testing::AssertionResult above =
      links_above_ground(kAnymal, task, transcription.variables().unpack(result.x));
  EXPECT_TRUE(above);
  if (above) std::cout << "[ ground   ] " << above.message() << "\n";
}

INSTANTIATE_TEST_SUITE_P(BothFormulations, DemoPlan,
                         ::testing::Values(DynamicsFormulation::Forward,
                                           DynamicsFormulation::Inverse),
                         [](const auto& info) {
                           return std::string(dynamics_formulation_name(info.param));
                         });

INSTANTIATE_TEST_SUITE_P(BothFormulations, AnymalJumpWithEffortCost,
                         ::testing::Values(DynamicsFormulation::Forward,
                                           DynamicsFormulation::Inverse),
                         [](const auto& info) {
                           return std::string(dynamics_formulation_name(info.param));
                         });

std::string reference_solve_name(const ::testing::TestParamInfo<ReferenceSolve>& info) {
  return std::string(std::get<0>(info.param).task) + "_" +
         std::string(dynamics_formulation_name(std::get<1>(info.param))) + "_" +
         option_word_text(kSolverWords, std::get<2>(info.param)) +
         (std::get<3>(info.param) ? "_physical_scaling" : "");
}

INSTANTIATE_TEST_SUITE_P(BothFormulations, ReferenceTask,
                         ::testing::Combine(::testing::Values(kIiwa, kAnymal, kTalos),
                                            ::testing::Values(DynamicsFormulation::Forward,
                                                              DynamicsFormulation::Inverse),
                                            ::testing::Values(SolverBackend::Ipopt),
                                            ::testing::Values(false)),
                         reference_solve_name);

// torq's interior-point method solves every task. The TALOS jump is solved with the
// physical scaling, as its task file says: with the gradient-based one torq's KKT solver
// certifies a minimizer's inertia on the forward formulation only with regularizations of
// 1e4-1e6, the steps shrink, and the restoration fails (24 iterations at 20 Hz, with the
// five links the task kept above the ground before; README, "torq's interior-point
// method"), and the inverse one takes 43 iterations and 100 s with every link.
INSTANTIATE_TEST_SUITE_P(
    TorqsInteriorPointMethod, ReferenceTask,
    ::testing::Values(
        ReferenceSolve{kIiwa, DynamicsFormulation::Forward, SolverBackend::Torq, false},
        ReferenceSolve{kIiwa, DynamicsFormulation::Inverse, SolverBackend::Torq, false},
        ReferenceSolve{kAnymal, DynamicsFormulation::Forward, SolverBackend::Torq, false},
        ReferenceSolve{kAnymal, DynamicsFormulation::Inverse, SolverBackend::Torq, false},
        ReferenceSolve{kTalos, DynamicsFormulation::Inverse, SolverBackend::Torq, true},
        ReferenceSolve{kTalos, DynamicsFormulation::Forward, SolverBackend::Torq, true}),
    reference_solve_name);

}  // namespace
}  // namespace torq
