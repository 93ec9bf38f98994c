#pragma once
#include <iosfwd>
#include <string>
#include <vector>

namespace torq::cli {

/// `torq solve TASK.yaml [options]`. Returns the exit code: 0 solved, 4 not solved (the
/// status says why; the files are written all the same).
int run_solve_command(std::vector<std::string> arguments);
void print_solve_command_summary(std::ostream& out);

}  // namespace torq::cli
