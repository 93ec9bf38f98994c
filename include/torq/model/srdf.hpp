#pragma once
// Reference poses (SRDF <group_state>) and configurations built from them.
#include <map>
#include <optional>
#include <string>

#include "torq/model/model.hpp"

namespace torq {

/// Joint values of one named pose: joint name -> value.
using JointValues = std::map<std::string, double>;

/// The name of the floating-base joint in SRDF poses (as Pinocchio and example-robot-data
/// name it); its value is "x y z qx qy qz qw".
inline constexpr const char* kFloatingBaseJointName = "root_joint";

/// One named reference pose (an SRDF <group_state>).
struct ReferencePose {
  JointValues joints;                         // one-DoF joints
  std::optional<SE3<double>> base_placement;  // worldMbase, if the pose gives "root_joint"
};

/// Every <group_state> of an SRDF document, by name. Throws InputError naming `source`.
std::map<std::string, ReferencePose> read_srdf_poses(const std::string& srdf_xml,
                                                     const std::string& source = "<string>");

/// A configuration: the floating base (if any) at the origin with identity orientation, the
/// joints named in `values` at their values, the others at zero. Names the model does not
/// have as movable joints (locked joints, or joints of a larger robot) are ignored.
VectorX<double> configuration_from_joint_values(const Model<double>& model,
                                                const JointValues& values);

/// A configuration from a reference pose: as configuration_from_joint_values, with the
/// floating base (if the model has one) at the pose's base placement when it gives one.
VectorX<double> configuration_from_pose(const Model<double>& model, const ReferencePose& pose);

}  // namespace torq
