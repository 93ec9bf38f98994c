#pragma once
#include <iosfwd>
#include <string>
#include <vector>

namespace torq::cli {

/// `torq compare SOLUTION.json...`: the solution files side by side (formulation, Hessian,
/// status, iterations, solve time, time per iteration, constraint violation, largest
/// dynamics defect, objective).
int run_compare_command(std::vector<std::string> arguments);
void print_compare_command_summary(std::ostream& out);

}  // namespace torq::cli
