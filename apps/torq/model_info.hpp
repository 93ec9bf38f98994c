#pragma once
// `torq model info`: what a loaded robot model contains, as text for people or as JSON.
#include <ostream>

#include "json_io.hpp"
#include "torq/model/robot_library.hpp"

namespace torq::cli {

/// Keys: robot, builtin, name, nq, nv, floating_base, joint_names, limits (arrays aligned with
/// joint_names; infinite limits are null), frames, frame_details, locked_joints,
/// reference_poses (name -> q), mass.
Json model_info_json(const Robot& robot);

void print_model_info(std::ostream& out, const Robot& robot);

}  // namespace torq::cli
