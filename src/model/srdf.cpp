#include "torq/model/srdf.hpp"

#include <tinyxml2.h>

#include <optional>
#include <string_view>
#include <vector>

#include "torq/common/error.hpp"
#include "torq/common/number_text.hpp"

namespace torq {

namespace {

/// Whitespace-separated finite numbers; nullopt if any word is not one.
std::optional<std::vector<double>> parse_number_list(std::string_view text) {
  std::vector<double> numbers;
  std::size_t at = 0;
  while ((at = text.find_first_not_of(" \t\n\r", at)) != std::string_view::npos) {
    const std::size_t end = std::min(text.find_first_of(" \t\n\r", at), text.size());
    const std::optional<double> value = parse_finite_number(text.substr(at, end - at));
    if (!value) return std::nullopt;
    numbers.push_back(*value);
    at = end;
  }
  return numbers;
}

/// The floating-base pose "x y z qx qy qz qw" (Pinocchio's order for "root_joint").
SE3<double> read_base_placement(std::string_view text, const std::string& where) {
  const auto numbers = parse_number_list(text);
  if (!numbers || numbers->size() != 7)
    throw InputError(where +
                     ": expected 7 numbers (position x y z, then quaternion x y z w), got '" +
                     std::string(text) + "'");
  const auto& n = *numbers;
  const Eigen::Quaterniond quat(n[6], n[3], n[4], n[5]);
  if (quat.norm() < 1e-9) throw InputError(where + ": the quaternion must not be zero");
  return {quat.normalized().toRotationMatrix(), Vector3<double>(n[0], n[1], n[2])};
}

/// The joint values of one <group_state>; `where` names it in error messages.
ReferencePose read_group_state(const tinyxml2::XMLElement& state, const std::string& where) {
  ReferencePose pose;
  for (const auto* joint = state.FirstChildElement("joint"); joint;
       joint = joint->NextSiblingElement("joint")) {
    const char* joint_name = joint->Attribute("name");
    if (!joint_name) throw InputError(where + ": a <joint> without a 'name' attribute");
    const std::string joint_where = where + ", joint '" + joint_name + "'";
    const char* text = joint->Attribute("value");
    if (!text) throw InputError(joint_where + ": no 'value' attribute");
    if (std::string_view(joint_name) == kFloatingBaseJointName) {
      if (pose.base_placement) throw InputError(joint_where + ": given twice");
      pose.base_placement = read_base_placement(text, joint_where);
      continue;
    }
    const std::optional<double> value = parse_finite_number(text);
    if (!value)
      throw InputError(joint_where + ": value '" + std::string(text) + "' is not a finite number");
    if (!pose.joints.emplace(joint_name, *value).second)
      throw InputError(joint_where + ": given twice");
  }
  return pose;
}

}  // namespace

std::map<std::string, ReferencePose> read_srdf_poses(const std::string& srdf_xml,
                                                     const std::string& source) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(srdf_xml.c_str(), srdf_xml.size()) != tinyxml2::XML_SUCCESS)
    throw InputError(source + ": malformed SRDF XML: " + std::string(doc.ErrorStr()));
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (!robot) throw InputError(source + ": an SRDF must have a <robot> root element");
  std::map<std::string, ReferencePose> poses;
  for (const auto* state = robot->FirstChildElement("group_state"); state;
       state = state->NextSiblingElement("group_state")) {
    const char* name = state->Attribute("name");
    if (!name) throw InputError(source + ": <group_state> without a 'name' attribute");
    const std::string where = source + ": <group_state name=\"" + name + "\">";
    // Two poses of one name would silently merge into one.
    if (poses.contains(name)) throw InputError(where + ": a pose of that name is already defined");
    poses[name] = read_group_state(*state, where);
  }
  return poses;
}

VectorX<double> configuration_from_joint_values(const Model<double>& model,
                                                const JointValues& values) {
  VectorX<double> q = VectorX<double>::Zero(model.nq);
  for (const auto& [name, value] : values) {
    const int body = model.find_joint(name);
    if (body > 0 && model.joint_types[body] != JointType::FloatingBaseMRP)
      q[model.idx_q[body]] = value;
  }
  return q;
}

}  // namespace torq

namespace torq {

VectorX<double> configuration_from_pose(const Model<double>& model, const ReferencePose& pose) {
  VectorX<double> q = configuration_from_joint_values(model, pose.joints);
  if (model.floating_base && pose.base_placement) {
    q.head<3>() = pose.base_placement->translation;
    q.segment<3>(3) = mrp_from_rotation(pose.base_placement->rotation);
  }
  return q;
}

}  // namespace torq
