// Reading a task file (the schema is in README.md, "Task files"). Each section has its own
// reader; all of them go through YamlField, so every error names the file, the line and the
// field.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "torq/algorithms/kinematics.hpp"
#include "torq/model/data.hpp"
#include "torq/solvers/ipopt/ipopt_solver.hpp"
#include "torq/tasks/option_words.hpp"
#include "torq/tasks/task.hpp"
#include "torq/transcription/clearance_constraint.hpp"
#include "yaml_field.hpp"

namespace torq {
namespace {

using detail::YamlField;

// Times given in seconds must fall on a knot to within this, in seconds.
constexpr double kTimeTolerance = 1e-7;

// A link whose collision shape comes this close to a contact point (metres) rests on the
// ground with it in stance (ANYmal's shank rod ends at its foot, TALOS's ankle at its sole).
constexpr double kTouchesContact = 1e-3;
// A link that reaches the ground within this horizontal distance of a contact frame (metres)
// in the nominal stance stands on the ground with that contact (an ankle beside its sole).
constexpr double kBesideContact = 0.15;

struct Placement {
  Vector3<double> position;
  Matrix3<double> rotation;
};

class TaskReader {
 public:
  TaskReader(const std::string& source, std::string base_directory)
      : source_(source), base_directory_(std::move(base_directory)) {}

  Task read(const YAML::Node& document) {
    const YamlField root(document, "", &source_);
    if (!root.is_map()) root.fail("expected a map of task fields (robot, duration, rate, ...)");
    root.expect_map({"name", "robot", "duration", "rate", "nominal", "initial_configuration",
                     "final_configuration", "contacts", "targets", "clearance", "bounds", "cost",
                     "solver"});
    task_.path = source_;
    task_.name = root["name"].defined() ? root["name"].text()
                                        : std::filesystem::path(source_).stem().string();
    read_robot(required(root, "robot"));
    read_horizon(root);
    // The solver section first: it is independent of the rest, and the dynamics option
    // belongs to the problem.
    if (root["solver"].defined()) read_solver(root["solver"]);
    read_contacts_frames(root["contacts"]);
    read_nominal(root["nominal"]);
    task_.problem.initial_configuration = read_configuration_choice(root["initial_configuration"]);
    task_.problem.final_configuration = read_configuration_choice(root["final_configuration"]);
    read_contacts(root["contacts"]);
    read_targets(root["targets"]);
    if (root["clearance"].defined()) read_clearance(root["clearance"]);
    if (root["bounds"].defined()) read_bounds(root["bounds"]);
    if (root["cost"].defined()) {
      const std::string cost = root["cost"].text();
      if (cost != "none" && cost != "effort")
        root["cost"].fail("expected 'none' or 'effort', got '" + cost + "'");
      task_.problem.minimize_effort = cost == "effort";
    }
    return std::move(task_);
  }

 private:
  const Model<double>& model() const { return task_.robot.model; }
  int num_knots() const { return task_.problem.num_knots; }

  static YamlField required(const YamlField& parent, const std::string& key) {
    const YamlField field = parent[key];
    if (!field.defined()) field.fail("required field is missing");
    return field;
  }

  void read_robot(const YamlField& robot) {
    robot.expect_map({"model", "floating_base", "locked_joints", "srdf"});
    const YamlField model_field = required(robot, "model");
    std::string model = model_field.text();
    const std::vector<std::string> builtins = builtin_robot_names();
    const bool builtin = std::find(builtins.begin(), builtins.end(), model) != builtins.end();
    if (!builtin) model = resolve(model);
    task_.robot_model = model;
    RobotOptions& options = task_.robot_options;
    if (robot["floating_base"].defined()) options.floating_base = robot["floating_base"].boolean();
    if (robot["srdf"].defined()) options.srdf_path = resolve(robot["srdf"].text());
    if (robot["locked_joints"].defined()) {
      const YamlField locked = robot["locked_joints"];
      if (!locked.is_map()) locked.fail("expected a map of joint names to values");
      for (const std::string& joint : locked.keys()) {
        const double value = locked[joint].number();
        if (!std::isfinite(value)) locked[joint].fail("expected a finite number");
        options.locked_joints[joint] = value;
      }
    }
    try {
      task_.robot = load_robot(model, options);
    } catch (const InputError& error) {
      model_field.fail(error.what());
    }
  }

  std::string resolve(const std::string& path) const {
    const std::filesystem::path p(path);
    if (p.is_absolute() || base_directory_.empty()) return path;
    return (std::filesystem::path(base_directory_) / p).lexically_normal().string();
  }

  void read_horizon(const YamlField& root) {
    const YamlField duration_field = required(root, "duration");
    const YamlField rate_field = required(root, "rate");
    const double duration = duration_field.number_in(1e-9, 1e6, "a positive number of seconds");
    const double rate = rate_field.number_in(1e-9, 1e9, "a positive number of knots per second");
    const double steps = duration * rate;
    const double whole_steps = std::round(steps);
    if (whole_steps < 1 || std::abs(steps - whole_steps) > 1e-6 * std::max(1.0, steps))
      rate_field.fail("duration * rate must be a whole number of time steps (at least 1), got " +
                      std::to_string(steps));
    if (whole_steps > 1e6) rate_field.fail("expected at most a million time steps");
    task_.duration = duration;
    task_.rate = rate;
    task_.problem.num_knots = static_cast<int>(whole_steps) + 1;
    task_.problem.time_step = 1.0 / rate;
  }

  /// The index of the frame a field names.
  int read_frame(const YamlField& field) const {
    const std::string name = field.text();
    const int frame = model().find_frame(name);
    if (frame < 0) field.fail("unknown frame '" + name + "' in robot '" + model().name + "'");
    return frame;
  }

  /// Remembers the contact frames (for placing the nominal configuration on the ground)
  /// before the contacts themselves can be read.
  void read_contacts_frames(const YamlField& contacts) {
    if (!contacts.defined()) return;
    contacts.expect_sequence();
    for (std::size_t c = 0; c < contacts.size(); ++c) {
      const YamlField contact = contacts.at(c);
      contact.expect_map({"frame", "type", "friction", "sole", "stance"});
      contact_frames_.push_back(read_frame(required(contact, "frame")));
    }
  }

  VectorX<double> joint_configuration(const YamlField& joints, VectorX<double> q) const {
    if (!joints.is_map()) joints.fail("expected a map of joint names to values");
    for (const std::string& joint : joints.keys()) {
      const int body = model().find_joint(joint);
      if (body < 1 || model().joint_types[body] == JointType::FloatingBaseMRP)
        joints[joint].fail("unknown joint '" + joint + "' in robot '" + model().name + "'" +
                           (model().locked_joints.count(joint) ? " (it is locked)" : ""));
      const double value = joints[joint].number();
      if (!std::isfinite(value)) joints[joint].fail("expected a finite number");
      q[model().idx_q[body]] = value;
    }
    return q;
  }

  void read_nominal(const YamlField& nominal) {
    VectorX<double> q = VectorX<double>::Zero(model().nq);
    bool on_ground = model().floating_base && !contact_frames_.empty();
    if (nominal.defined()) {
      nominal.expect_map({"pose", "configuration", "joints", "on_ground"});
      if (nominal["pose"].defined() && nominal["configuration"].defined())
        nominal.fail("expected either 'pose' or 'configuration', not both");
      if (nominal["pose"].defined()) {
        const std::string pose = nominal["pose"].text();
        const auto it = task_.robot.reference_configurations.find(pose);
        if (it == task_.robot.reference_configurations.end()) {
          std::string known;
          for (const auto& [name, value] : task_.robot.reference_configurations)
            known += (known.empty() ? "" : ", ") + name;
          nominal["pose"].fail("unknown reference pose '" + pose + "' (the robot's SRDF has: " +
                               (known.empty() ? "none" : known) + ")");
        }
        q = it->second;
      }
      if (nominal["configuration"].defined()) q = nominal["configuration"].vector(model().nq);
      if (nominal["joints"].defined()) q = joint_configuration(nominal["joints"], q);
      if (nominal["on_ground"].defined()) {
        on_ground = nominal["on_ground"].boolean();
        if (on_ground && !model().floating_base)
          nominal["on_ground"].fail("a fixed-base robot cannot be moved onto the ground");
        if (on_ground && contact_frames_.empty())
          nominal["on_ground"].fail("needs contacts: their lowest frame is put on z = 0");
      }
    }
    if (on_ground) {
      // FORMULATION.md: the base placed so that the feet touch the ground z = 0.
      double lowest = std::numeric_limits<double>::infinity();
      for (int frame : contact_frames_)
        lowest = std::min(lowest, frame_placement_at(q, frame).position.z());
      q[2] -= lowest;
    }
    task_.nominal_configuration = q;
  }

  Placement frame_placement_at(const VectorX<double>& q, int frame) const {
    Data<double> data(model());
    forward_kinematics(model(), data, q);
    const SE3<double> placement = frame_placement(model(), data, frame);
    return {placement.translation, placement.rotation};
  }

  std::optional<VectorX<double>> read_configuration_choice(const YamlField& field) const {
    if (!field.defined()) return std::nullopt;
    if (field.is_scalar()) {
      if (field.text() != "nominal")
        field.fail("expected 'nominal' or a list of " + std::to_string(model().nq) + " numbers");
      return task_.nominal_configuration;
    }
    return field.vector(model().nq);
  }

  /// Knot of a time in seconds that must fall on a knot.
  int knot_at_time(const YamlField& field) const {
    const double t = field.number();
    const double h = task_.problem.time_step;
    if (!std::isfinite(t) || t < -kTimeTolerance || t > task_.duration + kTimeTolerance)
      field.fail("time " + field.text() + " s is outside the horizon [0, " +
                 format(task_.duration) + "] s");
    const int knot = static_cast<int>(std::lround(t / h));
    if (std::abs(knot * h - t) > kTimeTolerance)
      field.fail("time " + field.text() + " s is not a knot time (the step is " + format(h) +
                 " s)");
    return knot;
  }

  static std::string format(double value) {
    std::ostringstream out;
    out << value;
    return out.str();
  }

  /// An orientation: {rpy: [roll, pitch, yaw]} (R = Rz(yaw) Ry(pitch) Rx(roll), radians) or
  /// {quaternion: [x, y, z, w]}.
  static Matrix3<double> read_rotation(const YamlField& field) {
    field.expect_map({"rpy", "quaternion"});
    if (field["rpy"].defined() == field["quaternion"].defined())
      field.fail("expected exactly one of 'rpy' or 'quaternion'");
    if (field["rpy"].defined()) {
      const Vector3<double> rpy = field["rpy"].vector3();
      return (Eigen::AngleAxisd(rpy[2], Vector3<double>::UnitZ()) *
              Eigen::AngleAxisd(rpy[1], Vector3<double>::UnitY()) *
              Eigen::AngleAxisd(rpy[0], Vector3<double>::UnitX()))
          .toRotationMatrix();
    }
    const VectorX<double> xyzw = field["quaternion"].vector(4);
    if (std::abs(xyzw.norm() - 1) > 1e-6)
      field["quaternion"].fail("expected a unit quaternion [x, y, z, w]");
    return Eigen::Quaterniond(xyzw[3], xyzw[0], xyzw[1], xyzw[2]).normalized().toRotationMatrix();
  }

  void read_contacts(const YamlField& contacts) {
    if (!contacts.defined()) return;
    for (std::size_t c = 0; c < contacts.size(); ++c) {
      const YamlField contact = contacts.at(c);
      ContactSchedule schedule;
      schedule.frame = contact["frame"].text();
      const int frame = contact_frames_[c];
      const std::string type = contact["type"].defined() ? contact["type"].text() : "point";
      if (type != "point" && type != "surface")
        contact["type"].fail("expected 'point' or 'surface', got '" + type + "'");
      schedule.type = type == "point" ? ContactType::Point : ContactType::Surface;
      if (contact["friction"].defined())
        schedule.friction_coefficient =
            contact["friction"].number_in(0, 1e6, "a nonnegative friction coefficient");
      if (schedule.type == ContactType::Surface) {
        const YamlField sole = required(contact, "sole");
        const VectorX<double> lengths = sole.vector(2);
        if (!(lengths.minCoeff() > 0))
          sole.fail(
              "expected the sole's two lengths (along the frame's x and y), in metres, "
              "both positive");
        schedule.sole_half_length_x = lengths[0] / 2;
        schedule.sole_half_length_y = lengths[1] / 2;
      } else if (contact["sole"].defined()) {
        contact["sole"].fail("only a surface contact has a sole");
      }
      // Default placement: the frame's placement in the nominal configuration (FORMULATION.md:
      // the feet held at the nominal stance), which the nominal's on_ground puts on z = 0.
      // Kept exactly, not levelled or projected, so that a task starting from the nominal
      // configuration starts in contact.
      const Placement placement = frame_placement_at(task_.nominal_configuration, frame);
      const YamlField stances = required(contact, "stance");
      stances.expect_sequence();
      std::vector<int> stance_of_knot(num_knots(), -1);
      for (std::size_t s = 0; s < stances.size(); ++s)
        schedule.stances.push_back(read_stance(stances.at(s), placement, stance_of_knot, s));
      task_.problem.contacts.push_back(std::move(schedule));
    }
  }

  /// One stance: [t0, t1] or {from, to, position | shift, rotation}.
  ContactStance read_stance(const YamlField& field, const Placement& nominal,
                            std::vector<int>& stance_of_knot, std::size_t index) const {
    ContactStance stance{{}, nominal.position, nominal.rotation};
    if (field.is_sequence() && field.size() != 2) field.fail("expected [start, end] in seconds");
    if (!field.is_sequence()) field.expect_map({"from", "to", "position", "shift", "rotation"});
    const YamlField from = field.is_sequence() ? field.at(0) : required(field, "from");
    const YamlField to = field.is_sequence() ? field.at(1) : required(field, "to");
    if (!field.is_sequence()) {
      if (field["position"].defined() && field["shift"].defined())
        field.fail("expected either 'position' or 'shift', not both");
      if (field["position"].defined()) stance.position = field["position"].vector3();
      if (field["shift"].defined()) stance.position += field["shift"].vector3();
      if (field["rotation"].defined()) stance.rotation = read_rotation(field["rotation"]);
    }
    const double t0 = from.number(), t1 = to.number();
    if (!(t1 >= t0)) field.fail("expected start <= end");
    if (t0 < -kTimeTolerance || t1 > task_.duration + kTimeTolerance)
      field.fail("stance [" + format(t0) + ", " + format(t1) + "] s is outside the horizon [0, " +
                 format(task_.duration) + "] s");
    const double h = task_.problem.time_step;
    for (int k = 0; k < num_knots(); ++k) {
      const double t = k * h;
      if (t < t0 - kTimeTolerance || t > t1 + kTimeTolerance) continue;
      if (stance_of_knot[k] >= 0)
        field.fail("overlaps stance " + std::to_string(stance_of_knot[k]) + " at t = " + format(t) +
                   " s");
      stance_of_knot[k] = static_cast<int>(index);
      stance.knots.push_back(k);
    }
    if (stance.knots.empty())
      field.fail("no knot falls in [" + format(t0) + ", " + format(t1) + "] s");
    return stance;
  }

  /// `at`: all, start, end, a time in seconds or a list of times.
  std::vector<int> read_knots(const YamlField& at) const {
    std::vector<int> knots;
    if (at.is_scalar()) {
      const std::string word = at.text();
      if (word == "all") {
        for (int k = 0; k < num_knots(); ++k) knots.push_back(k);
        return knots;
      }
      if (word == "start") return {0};
      if (word == "end") return {num_knots() - 1};
      if (!at.reads_as_number())
        at.fail("expected all, start, end, a time in seconds or a list of times");
      return {knot_at_time(at)};
    }
    at.expect_sequence();
    for (std::size_t i = 0; i < at.size(); ++i) knots.push_back(knot_at_time(at.at(i)));
    return knots;
  }

  void read_targets(const YamlField& targets) {
    if (!targets.defined()) return;
    targets.expect_sequence();
    for (std::size_t t = 0; t < targets.size(); ++t) {
      const YamlField target = targets.at(t);
      target.expect_map({"frame", "at", "position", "circle", "rotation"});
      const YamlField frame = required(target, "frame");
      const std::string name = model().frames[read_frame(frame)].name;
      const std::vector<int> knots = read_knots(required(target, "at"));
      if (target["position"].defined() && target["circle"].defined())
        target.fail("expected either 'position' or 'circle', not both");
      if (!target["position"].defined() && !target["circle"].defined() &&
          !target["rotation"].defined())
        target.fail("expected a position, a circle or a rotation");
      std::optional<Matrix3<double>> rotation;
      if (target["rotation"].defined()) rotation = read_rotation(target["rotation"]);
      std::vector<Vector3<double>> positions;
      if (target["position"].defined())
        positions.assign(knots.size(), target["position"].vector3());
      if (target["circle"].defined()) positions = read_circle(target["circle"], knots);
      for (std::size_t i = 0; i < knots.size(); ++i) {
        FrameTarget placement{name, knots[i], std::nullopt, rotation};
        if (!positions.empty()) placement.position = positions[i];
        task_.problem.frame_targets.push_back(placement);
      }
    }
  }

  /// The frame of a URDF link (a body's frame or a link merged into it), or -1.
  int find_link(const std::string& name) const {
    const int frame = model().find_frame(name);
    if (frame < 0) return -1;
    const FrameType type = model().frames[frame].type;
    return type == FrameType::Body || type == FrameType::Link ? frame : -1;
  }

  /// Links named by a list: each must be a link of the robot.
  std::vector<int> read_links(const YamlField& field) const {
    field.expect_sequence();
    std::vector<int> links;
    for (std::size_t i = 0; i < field.size(); ++i) {
      const std::string name = field.at(i).text();
      const int frame = find_link(name);
      if (frame < 0)
        field.at(i).fail("unknown link '" + name + "' in robot '" + model().name + "'" +
                         (model().has_frame(name) ? " (it is a joint's frame, not a link)" : ""));
      links.push_back(frame);
    }
    return links;
  }

  const std::vector<VisualShape>* collision_shapes(int link) const {
    for (const LinkVisual& shapes : task_.robot.collisions)
      if (shapes.link == model().frames[link].name) return &shapes.shapes;
    return nullptr;
  }

  /// Whether `link` rests on the ground with contact `c` in stance: it is the contact frame's
  /// link (on its body at its placement), or one of its collision shapes reaches the contact
  /// point. Its rows would then hold at best with equality, or not at all when it tilts.
  bool rests_with_contact(int link, std::size_t c) const {
    const Frame<double>& contact = model().frames[contact_frames_[c]];
    const Frame<double>& frame = model().frames[link];
    if (frame.body != contact.body) return false;
    if ((frame.placement.translation - contact.placement.translation).norm() < 1e-12 &&
        (frame.placement.rotation - contact.placement.rotation).norm() < 1e-12)
      return true;
    const std::vector<VisualShape>* shapes = collision_shapes(link);
    if (!shapes) return false;
    const Vector3<double> point = frame.placement.act_inverse(contact.placement.translation);
    for (const VisualShape& shape : *shapes)
      if (shape.type != ShapeType::Mesh && distance_to_shape(shape, point) <= kTouchesContact)
        return true;
    return false;
  }

  /// The contact beside which `link` reaches the ground (to within kTouchesContact of the
  /// margin) in the nominal configuration, where the contacts stand, or -1: the contact
  /// frame nearest to its lowest point, horizontally, if within kBesideContact. TALOS's
  /// ankle-roll links have boxes that bound the ankle's meshes and reach 12 mm below the
  /// sole: in stance the sole's placement decides where they are, and their rows could not
  /// hold.
  /// `nominal` holds the forward kinematics of the nominal configuration.
  int contact_grounding(int link, const std::vector<ClearancePoint>& points, double margin,
                        const Data<double>& nominal) const {
    if (contact_frames_.empty()) return -1;
    const SE3<double> frame = frame_placement(model(), nominal, link);
    Vector3<double> lowest = frame.translation;
    double height = frame.translation.z();
    for (const ClearancePoint& point : points) {
      const Vector3<double> world = frame.act(point.position);
      if (world.z() - point.radius < height) {
        height = world.z() - point.radius;
        lowest = world;
      }
    }
    if (height >= margin + kTouchesContact) return -1;
    int nearest = -1;
    double nearest_distance = std::numeric_limits<double>::infinity();
    for (std::size_t c = 0; c < contact_frames_.size(); ++c) {
      const Vector3<double> contact =
          frame_placement(model(), nominal, contact_frames_[c]).translation;
      const double distance = (contact - lowest).head<2>().norm();
      if (distance < nearest_distance) {
        nearest_distance = distance;
        nearest = static_cast<int>(c);
      }
    }
    return nearest_distance <= kBesideContact ? nearest : -1;
  }

  /// `clearance: none` or {links: all | [...], except: [...], margin: metres, at: ...}: the
  /// links kept at or above z = margin (clearance_constraint.hpp), but at the knots where a
  /// contact that they rest with is in stance (its placement decides where they are).
  void read_clearance(const YamlField& clearance) {
    if (clearance.is_scalar()) {
      if (clearance.text() != "none")
        clearance.fail("expected 'none' or a map {links, except, margin, at}, got '" +
                       clearance.text() + "'");
      return;
    }
    clearance.expect_map({"links", "except", "margin", "at"});
    std::vector<int> links;
    const YamlField links_field = clearance["links"];
    if (!links_field.defined() || (links_field.is_scalar() && links_field.text() == "all")) {
      // Every link that moves; a link fixed to the world cannot be moved above the ground.
      for (std::size_t f = 0; f < model().frames.size(); ++f)
        if (find_link(model().frames[f].name) == static_cast<int>(f) && model().frames[f].body > 0)
          links.push_back(static_cast<int>(f));
    } else if (links_field.is_scalar()) {
      links_field.fail("expected 'all' or a list of link names, got '" + links_field.text() + "'");
    } else {
      links = read_links(links_field);
    }
    if (clearance["except"].defined()) {
      const std::vector<int> excepted = read_links(clearance["except"]);
      std::erase_if(links, [&](int link) {
        return std::find(excepted.begin(), excepted.end(), link) != excepted.end();
      });
    }
    double margin = 0;
    if (clearance["margin"].defined())
      margin = clearance["margin"].number_in(-1e6, 1e6, "a height in metres");
    const std::vector<int> knots =
        clearance["at"].defined() ? read_knots(clearance["at"]) : read_knots_all();
    Data<double> nominal(model());
    forward_kinematics(model(), nominal, task_.nominal_configuration);
    const std::vector<ContactSchedule>& contacts = task_.problem.contacts;
    std::vector<std::vector<bool>> in_stance;
    for (const ContactSchedule& contact : contacts)
      in_stance.push_back(contact.in_stance_at_each_knot(num_knots()));
    for (int link : links) {
      LinkClearance link_clearance;
      link_clearance.frame = model().frames[link].name;
      link_clearance.margin = margin;
      if (const std::vector<VisualShape>* shapes = collision_shapes(link))
        link_clearance.points = clearance_points(*shapes);
      const int grounded_with = contact_grounding(link, link_clearance.points, margin, nominal);
      std::vector<bool> rests_with(contacts.size());
      for (std::size_t c = 0; c < contacts.size(); ++c)
        rests_with[c] = rests_with_contact(link, c) || grounded_with == static_cast<int>(c);
      for (int k : knots) {
        bool resting = false;
        for (std::size_t c = 0; c < contacts.size(); ++c)
          resting = resting || (in_stance[c][k] && rests_with[c]);
        if (!resting) link_clearance.knots.push_back(k);
      }
      if (!link_clearance.knots.empty())
        task_.problem.clearances.push_back(std::move(link_clearance));
    }
  }

  std::vector<int> read_knots_all() const {
    std::vector<int> knots(num_knots());
    for (int k = 0; k < num_knots(); ++k) knots[k] = k;
    return knots;
  }

  /// A circle traced once (or `turns` times) at constant speed over the target's knots:
  /// center + radius (cos(theta) u + sin(theta) w), theta from 0 at the first knot to
  /// 2 pi turns at the last. When the knots end with the last two of the horizon, the
  /// circle ends at the second-to-last: v_M = 0 and q_M = q_{M-1} + h G v_M hold the last
  /// knot where the one before it is, so a path that still moved there would be infeasible.
  std::vector<Vector3<double>> read_circle(const YamlField& circle,
                                           const std::vector<int>& knots) const {
    circle.expect_map({"center", "radius", "axes", "turns"});
    const Vector3<double> center = required(circle, "center").vector3();
    const double radius = required(circle, "radius").number_in(0, 1e6, "a nonnegative radius");
    Vector3<double> u = Vector3<double>::UnitY(), w = Vector3<double>::UnitZ();
    if (circle["axes"].defined()) {
      const YamlField axes = circle["axes"];
      axes.expect_sequence();
      if (axes.size() != 2) axes.fail("expected two axes [[u], [w]]");
      u = axes.at(0).vector3();
      w = axes.at(1).vector3();
      if (std::abs(u.norm() - 1) > 1e-6 || std::abs(w.norm() - 1) > 1e-6 ||
          std::abs(u.dot(w)) > 1e-6)
        axes.fail("expected two orthogonal unit vectors");
    }
    const double turns =
        circle["turns"].defined() ? circle["turns"].number_in(-1e6, 1e6, "a number of turns") : 1.0;
    if (!std::is_sorted(knots.begin(), knots.end()) ||
        std::adjacent_find(knots.begin(), knots.end()) != knots.end())
      circle.fail("expected the times in 'at' in increasing order");
    const int last = num_knots() - 1;
    const bool held_at_end =
        knots.size() >= 3 && knots.back() == last && knots[knots.size() - 2] == last - 1;
    const double first_knot = knots.front();
    const double end_knot = held_at_end ? last - 1 : knots.back();
    if (end_knot <= first_knot) circle.fail("a circle needs at least two knots in 'at'");
    std::vector<Vector3<double>> positions;
    for (int k : knots) {
      const double s = (std::min<double>(k, end_knot) - first_knot) / (end_knot - first_knot);
      const double theta = 2 * std::numbers::pi * turns * s;
      positions.push_back(center + radius * (std::cos(theta) * u + std::sin(theta) * w));
    }
    return positions;
  }

  void read_bounds(const YamlField& bounds) {
    bounds.expect_map(
        {"lower_configuration", "upper_configuration", "velocity_limit", "torque_limit"});
    BoundOverrides& overrides = task_.problem.bounds;
    auto vector_or_scalar = [](const YamlField& field, long size) -> VectorX<double> {
      if (field.is_scalar()) {
        const double value = field.number();
        if (!(value >= 0)) field.fail("expected a nonnegative limit");
        return VectorX<double>::Constant(size, value);
      }
      const VectorX<double> values = field.vector(size);
      if (!(values.minCoeff() >= 0)) field.fail("expected nonnegative limits");
      return values;
    };
    if (bounds["lower_configuration"].defined())
      overrides.lower_configuration = bounds["lower_configuration"].vector(model().nq);
    if (bounds["upper_configuration"].defined())
      overrides.upper_configuration = bounds["upper_configuration"].vector(model().nq);
    if (bounds["velocity_limit"].defined())
      overrides.velocity_limit = vector_or_scalar(bounds["velocity_limit"], model().nv);
    if (bounds["torque_limit"].defined())
      overrides.torque_limit = vector_or_scalar(bounds["torque_limit"], model().num_actuated());
  }

  /// One of `words`, or an error listing them.
  template <typename Value, std::size_t N>
  static Value read_word(const YamlField& field, const std::array<OptionWord<Value>, N>& words) {
    const std::string text = field.text();
    const std::optional<Value> value = parse_option_word(words, text);
    if (!value) field.fail("expected " + list_option_words(words, "'") + ", got '" + text + "'");
    return *value;
  }

  void read_solver(const YamlField& solver) {
    solver.expect_map({"solver", "dynamics", "hessian", "tolerance", "max_iterations", "max_time",
                       "max_cpu_time", "mu_strategy", "mu_oracle", "corrector", "linear_solver",
                       "print_level", "scaling", "threads", "options"});
    SolverSettings& options = task_.solver;
    if (solver["solver"].defined()) options.backend = read_word(solver["solver"], kSolverWords);
    if (solver["dynamics"].defined())
      task_.problem.dynamics = read_word(solver["dynamics"], kDynamicsWords);
    if (solver["hessian"].defined()) options.hessian = read_word(solver["hessian"], kHessianWords);
    if (solver["tolerance"].defined())
      options.tolerance = solver["tolerance"].number_in(1e-300, 1e300, "a positive tolerance");
    if (solver["max_iterations"].defined()) {
      options.max_iterations = solver["max_iterations"].integer();
      if (options.max_iterations < 0) solver["max_iterations"].fail("expected a count >= 0");
    }
    // max_time is the wall time a user waits; max_cpu_time is Ipopt's own max_cpu_time.
    if (solver["max_time"].defined())
      options.max_wall_time_s =
          solver["max_time"].number_in(1e-300, 1e300, "a positive number of seconds");
    if (solver["max_cpu_time"].defined())
      options.max_cpu_time_s =
          solver["max_cpu_time"].number_in(1e-300, 1e300, "a positive number of seconds");
    if (solver["mu_strategy"].defined())
      options.mu_strategy = read_word(solver["mu_strategy"], kMuStrategyWords);
    if (solver["mu_oracle"].defined())
      options.ipopt.mu_oracle = read_word(solver["mu_oracle"], kMuOracleWords);
    if (solver["corrector"].defined())
      options.corrector = read_word(solver["corrector"], kCorrectorWords);
    if (solver["linear_solver"].defined()) options.linear_solver = solver["linear_solver"].text();
    if (solver["scaling"].defined())
      options.physical_scaling = read_word(solver["scaling"], kScalingWords);
    if (solver["threads"].defined()) {
      task_.threads = solver["threads"].integer();
      if (task_.threads < 0 || task_.threads > kMaxThreads)
        solver["threads"].fail("expected 0 (one per core) or a count of threads up to " +
                               std::to_string(kMaxThreads));
    }
    if (solver["print_level"].defined()) {
      options.print_level = solver["print_level"].integer();
      if (options.print_level < 0 || options.print_level > 12)
        solver["print_level"].fail("expected 0..12");
    }
    if (solver["options"].defined()) {
      const YamlField pass_through = solver["options"];
      if (!pass_through.is_map())
        pass_through.fail("expected a map of Ipopt option names to values");
      for (const std::string& name : pass_through.keys())
        add_ipopt_option(pass_through[name], name, options.ipopt);
    }
  }

  /// A pass-through Ipopt option, typed by how its value is written
  /// (add_ipopt_option_from_text, as `torq solve --ipopt-option` types it).
  static void add_ipopt_option(const YamlField& field, const std::string& name,
                               IpoptSettings& options) {
    add_ipopt_option_from_text(options, name, field.text());
  }

  const std::string& source_;
  std::string base_directory_;
  Task task_;
  std::vector<int> contact_frames_;
};

}  // namespace

Task parse_task(const std::string& yaml_text, const std::string& source,
                const std::string& base_directory) {
  YAML::Node document;
  try {
    document = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& error) {
    throw InputError(source + ":" + std::to_string(error.mark.line + 1) +
                     ": not valid YAML: " + error.msg);
  }
  if (!document.IsDefined() || document.IsNull())
    throw InputError(source + ": the task file is empty (expected robot, duration, rate, ...)");
  return TaskReader(source, base_directory).read(document);
}

Task load_task(const std::string& path) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error))
    throw InputError(path + ": is a directory, expected a task file (YAML)");
  std::ifstream file(path);
  if (!file) {
    if (!std::filesystem::exists(path, error))
      throw MissingFileError(path + ": cannot read the task file");
    throw InputError(path + ": cannot read the task file");
  }
  std::stringstream text;
  text << file.rdbuf();
  const std::filesystem::path file_path(path);
  return parse_task(text.str(), path, file_path.parent_path().string());
}

}  // namespace torq
