#pragma once
// What `torq view` embeds in its page for one solution file: the JSON object that
// viewer/src/main.js reads as one of `solutions` (see there). torq computes everything the
// page draws (link and contact-frame poses at every knot, contact forces in world axes,
// stances, targets, limits); the page does no kinematics. The command line and the Python
// module (torq.view) make their pages with these functions, so the pages are the same.
#include <string>
#include <vector>

#include "torq/io/json.hpp"
#include "torq/io/solution_file.hpp"

namespace torq::viewer {

/// The page's data for a solution read with io::read_solution_file (or read_solution_text);
/// `source` names it on the page and in messages. Throws InputError naming the source and the
/// field for an optional field of the wrong type or size, or inconsistent with the robot (an
/// unknown frame of a target).
io::Json view_data(const io::SolutionFile& file, const std::string& source);

/// Reads a solution file of `torq solve`, loads its robot and computes the page's data.
/// Throws InputError naming the file and the field for anything missing, of the wrong type
/// or size, or inconsistent with the robot (an unknown robot, frame or joint).
io::Json view_data_of_solution(const std::string& path);

/// The whole page (view_page_html) showing `solutions`, each one view_data's object; the
/// first is animated, the others are its ghosts.
std::string view_page_of_solutions(const std::vector<io::Json>& solutions);

}  // namespace torq::viewer
