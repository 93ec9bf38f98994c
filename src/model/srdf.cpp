#include "torq/model/srdf.hpp"

#include <tinyxml2.h>

#include <cmath>

#include "torq/common/error.hpp"

namespace torq {

std::map<std::string, JointValues> read_srdf_poses(const std::string& srdf_xml, const std::string& source) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(srdf_xml.c_str(), srdf_xml.size()) != tinyxml2::XML_SUCCESS)
    throw InputError(source + ": malformed SRDF XML: " + std::string(doc.ErrorStr()));
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (!robot) throw InputError(source + ": an SRDF must have a <robot> root element");
  std::map<std::string, JointValues> poses;
  for (const auto* state = robot->FirstChildElement("group_state"); state;
       state = state->NextSiblingElement("group_state")) {
    const char* name = state->Attribute("name");
    if (!name) throw InputError(source + ": <group_state> without a 'name' attribute");
    JointValues& values = poses[name];
    for (const auto* joint = state->FirstChildElement("joint"); joint; joint = joint->NextSiblingElement("joint")) {
      const char* joint_name = joint->Attribute("name");
      double value = 0;
      if (!joint_name || joint->QueryDoubleAttribute("value", &value) != tinyxml2::XML_SUCCESS || !std::isfinite(value))
        throw InputError(source + ": <group_state name=\"" + name +
                         "\">: every <joint> needs a 'name' and a finite numeric 'value'");
      values[joint_name] = value;
    }
  }
  return poses;
}

VectorX<double> configuration_from_joint_values(const Model<double>& model, const JointValues& values) {
  VectorX<double> q = VectorX<double>::Zero(model.nq);
  for (const auto& [name, value] : values) {
    const int body = model.find_joint(name);
    if (body > 0 && model.joint_types[body] != JointType::FloatingBaseMRP) q[model.idx_q[body]] = value;
  }
  return q;
}

}  // namespace torq
