#pragma once
#include <iosfwd>
#include <string>
#include <vector>

namespace torq::cli {

/// `torq simulate SOLUTION.json [options] --out DIR`: plays a plan back in MuJoCo with the
/// paper's joint controller, writes DIR/simulation.json and DIR/tracking.csv, prints how well
/// the robot followed the plan. Exit code 0 followed, 4 not followed.
int run_simulate_command(std::vector<std::string> arguments);
void print_simulate_command_summary(std::ostream& out);

}  // namespace torq::cli
