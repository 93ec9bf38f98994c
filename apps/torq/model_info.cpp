#include "model_info.hpp"

#include <algorithm>
#include <iomanip>

namespace torq::cli {
namespace {

std::string_view frame_type_name(FrameType type) {
  switch (type) {
    case FrameType::Body:
      return "body";
    case FrameType::Link:
      return "link";
    case FrameType::FixedJoint:
      return "fixed_joint";
    case FrameType::Joint:
      return "joint";
  }
  return "unknown";
}

std::string base_description(const Model<double>& model) {
  return model.floating_base ? "floating (MRP): q[0:6] = [r, psi], v[0:6] = [v_B, w_B]" : "fixed";
}

std::string source_description(const Robot& robot) {
  return robot.builtin ? robot.source + " (bundled)" : robot.source + " (URDF file)";
}

/// The limits of one movable joint; position limits are indexed by q, the others by v.
struct JointLimits {
  double lower, upper, velocity, effort;
};

JointLimits limits_of_joint(const Model<double>& model, int body) {
  const int iq = model.idx_q[body], iv = model.idx_v[body];
  return {model.lower_position_limit[iq], model.upper_position_limit[iq], model.velocity_limit[iv],
          model.effort_limit[iv]};
}

/// The bodies moved by the joints of v after the base, in v order.
std::vector<int> actuated_bodies(const Model<double>& model) {
  std::vector<int> bodies;
  for (const std::string& name : model.actuated_joint_names())
    bodies.push_back(model.find_joint(name));
  return bodies;
}

Json limits_json(const Model<double>& model) {
  Json lower = Json::array(), upper = Json::array(), velocity = Json::array(),
       effort = Json::array();
  for (int body : actuated_bodies(model)) {
    const JointLimits limits = limits_of_joint(model, body);
    lower.push_back(number_or_null(limits.lower));
    upper.push_back(number_or_null(limits.upper));
    velocity.push_back(number_or_null(limits.velocity));
    effort.push_back(number_or_null(limits.effort));
  }
  return {{"lower_position", lower},
          {"upper_position", upper},
          {"velocity", velocity},
          {"effort", effort}};
}

Json frames_json(const Model<double>& model, bool with_details) {
  Json frames = Json::array();
  for (const Frame<double>& frame : model.frames) {
    if (!with_details) {
      frames.push_back(frame.name);
      continue;
    }
    frames.push_back({{"name", frame.name},
                      {"type", frame_type_name(frame.type)},
                      {"body", model.body_names[frame.body]}});
  }
  return frames;
}

Json reference_poses_json(const Robot& robot) {
  Json poses = Json::object();
  for (const auto& [name, q] : robot.reference_configurations) poses[name] = to_json(q);
  return poses;
}

std::size_t longest_name(const std::vector<std::string>& names, std::size_t at_least) {
  for (const std::string& name : names) at_least = std::max(at_least, name.size());
  return at_least;
}

void print_joints(std::ostream& out, const Model<double>& model) {
  const std::vector<std::string> names = model.actuated_joint_names();
  out << "\njoints (" << names.size() << ", in v order"
      << (model.floating_base ? " after the six of the base" : "") << ")\n";
  if (names.empty()) return;
  const int width = static_cast<int>(longest_name(names, 4)) + 2;
  out << std::left << "  " << std::setw(5) << "v" << std::setw(width) << "name" << std::setw(11)
      << "type" << std::right << std::setw(12) << "lower" << std::setw(12) << "upper"
      << std::setw(12) << "velocity" << std::setw(12) << "effort"
      << "\n";
  for (int body : actuated_bodies(model)) {
    const JointLimits limits = limits_of_joint(model, body);
    out << std::left << "  " << std::setw(5) << model.idx_v[body] << std::setw(width)
        << model.joint_names[body] << std::setw(11) << joint_type_name(model.joint_types[body])
        << std::right << std::setw(12) << limits.lower << std::setw(12) << limits.upper
        << std::setw(12) << limits.velocity << std::setw(12) << limits.effort << "\n";
  }
}

void print_frames(std::ostream& out, const Model<double>& model) {
  out << "\nframes (" << model.frames.size() << ")\n";
  std::vector<std::string> names;
  for (const Frame<double>& frame : model.frames) names.push_back(frame.name);
  const int width = static_cast<int>(longest_name(names, 4)) + 2;
  out << std::left << "  " << std::setw(width) << "name" << std::setw(13) << "type"
      << "body\n";
  for (const Frame<double>& frame : model.frames)
    out << "  " << std::setw(width) << frame.name << std::setw(13) << frame_type_name(frame.type)
        << model.body_names[frame.body] << "\n";
}

void print_locked_joints(std::ostream& out, const Model<double>& model) {
  out << "\nlocked joints (" << model.locked_joints.size() << ")\n";
  for (const auto& [name, value] : model.locked_joints)
    out << "  " << name << " = " << value << "\n";
}

void print_reference_poses(std::ostream& out, const Robot& robot) {
  out << "\nreference poses:";
  if (robot.reference_configurations.empty()) out << " none";
  for (const auto& [name, q] : robot.reference_configurations) out << " " << name;
  out << "\n";
}

}  // namespace

Json model_info_json(const Robot& robot) {
  const Model<double>& model = robot.model;
  Json locked = Json::object();
  for (const auto& [name, value] : model.locked_joints) locked[name] = value;
  return {{"robot", robot.source},
          {"builtin", robot.builtin},
          {"name", model.name},
          {"nq", model.nq},
          {"nv", model.nv},
          {"floating_base", model.floating_base},
          {"joint_names", model.actuated_joint_names()},
          {"limits", limits_json(model)},
          {"frames", frames_json(model, false)},
          {"frame_details", frames_json(model, true)},
          {"locked_joints", locked},
          {"reference_poses", reference_poses_json(robot)},
          {"mass", model.total_mass()}};
}

void print_model_info(std::ostream& out, const Robot& robot) {
  const Model<double>& model = robot.model;
  out << "robot        " << source_description(robot) << "\n"
      << "URDF name    " << model.name << "\n"
      << "nq           " << model.nq << "\n"
      << "nv           " << model.nv << "\n"
      << "base         " << base_description(model) << "\n"
      << "total mass   " << model.total_mass() << " kg\n";
  print_joints(out, model);
  print_frames(out, model);
  print_locked_joints(out, model);
  print_reference_poses(out, robot);
}

}  // namespace torq::cli
