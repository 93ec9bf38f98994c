#pragma once
// torq experiment NAME: the paper's experiments (sec. V) run as sweeps of torq solve and
// torq simulate child processes, reported beside the paper's numbers.
#include <iosfwd>
#include <string>
#include <vector>

namespace torq::cli {

void print_experiment_command_summary(std::ostream& out);
int run_experiment_command(std::vector<std::string> arguments);

}  // namespace torq::cli
