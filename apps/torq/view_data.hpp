#pragma once
// What `torq view` embeds in its page for one solution file: the JSON object that
// viewer/src/main.js reads as one of `solutions` (see there). torq computes everything the
// page draws (link and contact-frame poses at every knot, contact forces in world axes,
// stances, targets, limits); the page does no kinematics.
#include <string>

#include "json_io.hpp"

namespace torq::cli {

/// Reads a solution file of `torq solve`, loads its robot and computes the page's data.
/// Throws InputError naming the file and the field for anything missing, of the wrong type
/// or size, or inconsistent with the robot (an unknown robot, frame or joint).
Json view_data_of_solution(const std::string& path);

}  // namespace torq::cli
