#pragma once
// `torq model info|eval ...`.
#include <ostream>
#include <string>
#include <vector>

namespace torq::cli {

/// Runs `torq model` with the arguments after "model"; returns the exit code. Throws
/// UsageError for a bad command line and InputError for bad files or values.
int run_model_command(std::vector<std::string> arguments);

/// The one-paragraph summary of `torq model` for the top-level help.
void print_model_command_summary(std::ostream& out);

}  // namespace torq::cli
