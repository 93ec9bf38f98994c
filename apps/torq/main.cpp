// The torq command line: dispatch to the commands, help, and the exit codes
//   0 success, 1 bad input (a file, a value), 2 bad command line, 3 internal error (a bug),
//   4 a solve that ended without a solution, or a playback the robot did not follow.
#include <iostream>
#include <string>
#include <vector>

#include "command_line.hpp"
#include "compare_command.hpp"
#include "experiment_command.hpp"
#include "model_command.hpp"
#include "simulate_command.hpp"
#include "solve_command.hpp"
#include "torq/common/error.hpp"
#include "torq/common/heap_pages.hpp"
#include "torq/solvers/ipopt/ipopt_solver.hpp"
#include "view_command.hpp"

namespace {

// The build may pass the project version; otherwise keep this in step with CMakeLists.txt.
#ifdef TORQ_VERSION
constexpr const char* kVersion = TORQ_VERSION;
#else
constexpr const char* kVersion = "0.1.0";
#endif

void print_help(std::ostream& out) {
  out << "usage: torq COMMAND [ARGUMENTS]\n"
         "       torq --help | --version\n\n"
         "torq: trajectory optimisation for robots (inverse vs forward dynamics).\n\n"
         "commands:\n";
  torq::cli::print_model_command_summary(out);
  torq::cli::print_solve_command_summary(out);
  torq::cli::print_compare_command_summary(out);
  torq::cli::print_view_command_summary(out);
  torq::cli::print_simulate_command_summary(out);
  torq::cli::print_experiment_command_summary(out);
  out << "\nRun 'torq model --help' or 'torq solve --help' for the commands and their "
         "options.\n\n"
         "exit codes: 0 success, 1 bad input (a file or a value), 2 bad command line,\n"
         "            3 internal error (please report it), 4 solve ended unsolved (simulate:\n"
         "            the robot did not follow the plan)\n";
}

int run(std::vector<std::string> arguments) {
  using torq::cli::UsageError;
  if (arguments.empty()) throw UsageError("missing command");
  const std::string command = arguments.front();
  arguments.erase(arguments.begin());
  if (torq::cli::is_help_flag(command)) {
    print_help(std::cout);
    return 0;
  }
  if (command == "--version") {
    std::cout << "torq " << kVersion << "\n";
    return 0;
  }
  if (command == "model") return torq::cli::run_model_command(std::move(arguments));
  if (command == "solve") return torq::cli::run_solve_command(std::move(arguments));
  if (command == "compare") return torq::cli::run_compare_command(std::move(arguments));
  if (command == "view") return torq::cli::run_view_command(std::move(arguments));
  if (command == "simulate") return torq::cli::run_simulate_command(std::move(arguments));
  if (command == "experiment") return torq::cli::run_experiment_command(std::move(arguments));
  if (torq::cli::looks_like_option(command)) throw UsageError("unknown option '" + command + "'");
  throw UsageError("unknown command '" + command + "'");
}

/// A full disk or a closed pipe must not pass for success.
int check_standard_output(int exit_code) {
  if (exit_code == 0 && !std::cout.flush()) {
    std::cerr << "torq: error: cannot write to standard output\n";
    return 1;
  }
  return exit_code;
}

}  // namespace

int main(int argc, char** argv) {
  torq::retain_freed_memory();  // see there: each factorization reuses the memory of the last
  // Memory touched for the first time is a large part of a solve where page faults are dear
  // (14-16 us per 4 KB page on the virtual machines torq was measured on); 2 MB pages for
  // the first gigabyte of the heap (virtual until touched).
  torq::back_heap_with_huge_pages(1L << 30);
  try {
    return check_standard_output(run(std::vector<std::string>(argv + 1, argv + argc)));
  } catch (const torq::cli::UsageError& e) {
    std::cerr << "torq: error: " << e.what() << "\n"
              << "Run '" << e.command() << " --help' for usage.\n";
    return 2;
  } catch (const torq::InputError& e) {
    std::cerr << "torq: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "torq: internal error: " << e.what() << "\n";
    return 3;
  }
}
