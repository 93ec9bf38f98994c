#pragma once
#include <iosfwd>
#include <string>
#include <vector>

namespace torq::cli {

/// `torq view SOLUTION.json [MORE.json...] [--out FILE.html]`: one self-contained HTML page
/// (no server, no network) that animates the first solution's robot, with the others as
/// ghosts, and plots the trajectories and the solver's convergence.
int run_view_command(std::vector<std::string> arguments);
void print_view_command_summary(std::ostream& out);

}  // namespace torq::cli
