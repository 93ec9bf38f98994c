#pragma once
// Reference poses (SRDF <group_state>) and configurations built from them.
#include <map>
#include <string>

#include "torq/model/model.hpp"

namespace torq {

/// Joint values of one named pose: joint name -> value.
using JointValues = std::map<std::string, double>;

/// Every <group_state> of an SRDF document, by name. Throws InputError naming `source`.
std::map<std::string, JointValues> read_srdf_poses(const std::string& srdf_xml,
                                                    const std::string& source = "<string>");

/// A configuration: the floating base (if any) at the origin with identity orientation, the
/// joints named in `values` at their values, the others at zero. Names the model does not
/// have as movable joints (locked joints, or joints of a larger robot) are ignored.
VectorX<double> configuration_from_joint_values(const Model<double>& model, const JointValues& values);

}  // namespace torq
