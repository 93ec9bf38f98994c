// The command line fed seeded mutations of real invocations (every command but experiment,
// whose sweeps take minutes by design): arguments deleted, repeated, swapped, replaced by
// options and values of other commands or by extreme ones, or edited character by character
// (input_mutator.hpp). Each run of torq must end by itself within a minute with exit code 0,
// 1, 2 or 4 (never 3, an internal error, nor a signal), and a rejection must say what it
// rejects: "torq: error: " and a message that names an argument it was given.
#include <gtest/gtest.h>

#include <iostream>
#include <iterator>
#include <map>
#include <random>
#include <string_view>

#include "apps/cli_runner.hpp"
#include "fuzz/input_mutator.hpp"

namespace torq {
namespace {

// 3 knots of the iiwa: every solve of it takes well under a second, whatever the options.
constexpr const char* kTinyTask = R"(robot: {model: iiwa14}
duration: 0.1
rate: 20
nominal: {configuration: [0, 0.5, 0, -1.0, 0, 0.5, 0]}
initial_configuration: nominal
targets:
  - {frame: iiwa_link_ee, at: end, rotation: {rpy: [0, 3.0, 0]}}
cost: effort
)";

constexpr const char* kState = R"({"q": [0, 0.1, 0, -1, 0, 0.5, 0], "v": [1, 0, 0, 0, 0, 0, 0],
 "frames": ["iiwa_link_ee"]})";

const std::vector<std::vector<std::string>> kSeedCommands = {
    {"model", "info", "iiwa14", "--json"},
    {"model", "info", "anymal_b", "--lock", "LF_KFE=-0.5", "--fixed-base"},
    {"model", "eval", "iiwa14", "--random", "3", "--frame", "iiwa_link_ee", "--derivatives",
     "--output", "eval.json"},
    {"model", "eval", "iiwa14", "--input", "state.json", "--output=out.json"},
    {"solve", "tiny.yaml", "--max-iterations", "5", "--dynamics", "forward", "--out", "run",
     "--quiet"},
    {"solve", "tiny.yaml", "--ipopt-option", "bound_push=0.1", "--tolerance", "1e-4",
     "--hessian=limited-memory", "--initial-guess", "solution.json", "--out", "run"},
    {"compare", "solution.json", "solution.json"},
    {"view", "solution.json", "--out", "page.html"},
    {"simulate", "solution.json", "--controller", "pd", "--out", "sim"},
};

// Options of every command, for an argument that is an option, and values of every kind,
// for one that is not: a mutant then mostly stays a command line torq can parse far enough
// to read its files and values.
constexpr std::string_view kOptions[] = {"--help",
                                         "-h",
                                         "--version",
                                         "--",
                                         "-",
                                         "--out",
                                         "--out=",
                                         "--json",
                                         "--input",
                                         "--output",
                                         "--random",
                                         "--lock",
                                         "--srdf",
                                         "--frame",
                                         "--floating-base",
                                         "--fixed-base",
                                         "--max-time",
                                         "--max-cpu-time",
                                         "--max-iterations",
                                         "--print-level",
                                         "--mu-strategy",
                                         "--mu-oracle",
                                         "--corrector",
                                         "--linear-solver",
                                         "--scaling",
                                         "--initial-guess",
                                         "--ipopt-option",
                                         "--controller",
                                         "--gains",
                                         "--quiet",
                                         "--derivatives",
                                         "--tolerance",
                                         "--dynamics",
                                         "--hessian"};
constexpr std::string_view kValues[] = {"",
                                        "=",
                                        "nan",
                                        "inf",
                                        "-1",
                                        "0",
                                        "1e999",
                                        "99999999999",
                                        "0.5",
                                        "x=y",
                                        "solution.json",
                                        "tiny.yaml",
                                        "state.json",
                                        "missing.json",
                                        "iiwa14",
                                        "talos",
                                        "run",
                                        "torq",
                                        "torq-riccati",
                                        "linear_solver=ma57",
                                        "max_iter=nan",
                                        "forward",
                                        "adaptive",
                                        "physical",
                                        "feedforward",
                                        "iiwa_joint_1=0.1",
                                        "iiwa_joint_1=9"};

std::vector<std::string> mutate_arguments(std::vector<std::string> arguments, std::uint32_t seed) {
  std::mt19937 random(seed);
  const auto below = [&](std::size_t n) { return n == 0 ? 0 : random() % n; };
  const auto word_like = [&](const std::string& argument) {
    return std::string(argument.starts_with('-') ? kOptions[below(std::size(kOptions))]
                                                 : kValues[below(std::size(kValues))]);
  };
  const std::size_t edits = 1 + below(2);
  for (std::size_t e = 0; e < edits && !arguments.empty(); ++e) {
    const std::size_t at = below(arguments.size());
    const auto place = arguments.begin() + static_cast<long>(below(arguments.size() + 1));
    switch (below(7)) {
      case 0:
        arguments.erase(arguments.begin() + static_cast<long>(at));
        break;
      case 1:
        arguments.insert(place, arguments[at]);
        break;
      case 2:
        std::swap(arguments[at], arguments[below(arguments.size())]);
        break;
      case 3:
        arguments.insert(place, std::string(kOptions[below(std::size(kOptions))]));
        break;
      case 4:
      case 5:
        arguments[at] = word_like(arguments[at]);
        break;
      default:
        arguments[at] = fuzz::InputMutator(random()).mutate(arguments[at]);
        break;
    }
  }
  return arguments;
}

/// Mutants that could reach outside the run's folder (torq runs as root here) or start an
/// experiment sweep are not run.
bool stays_in_its_folder(const std::vector<std::string>& arguments) {
  if (!arguments.empty() && arguments.front() == "experiment") return false;
  for (const std::string& argument : arguments) {
    const std::string_view value = std::string_view(argument).substr(
        argument.find('=') == std::string::npos ? 0 : argument.find('=') + 1);
    if (value.starts_with('/') || value.starts_with('~') ||
        argument.find("..") != std::string::npos || argument.find('\0') != std::string::npos)
      return false;
  }
  return true;
}

/// Whether the error message names one of the arguments (or the part of one before or after
/// its '='), or says which one is missing.
bool names_an_argument(const std::string& message, const std::vector<std::string>& arguments) {
  if (message.find("missing") != std::string::npos) return true;
  for (const std::string& argument : arguments) {
    if (argument.empty() && message.find("''") != std::string::npos) return true;
    const auto equals = argument.find('=');
    for (const std::string& piece :
         {argument, argument.substr(0, equals),
          equals == std::string::npos ? std::string() : argument.substr(equals + 1)})
      if (!piece.empty() && message.find(piece) != std::string::npos) return true;
  }
  return false;
}

std::string shown(const std::vector<std::string>& arguments) {
  std::string text = "torq";
  for (const std::string& argument : arguments) text += " '" + argument + "'";
  return text;
}

class CommandLineMutation : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    folder_ = new test::ScratchDirectory;
    folder_->write("tiny.yaml", kTinyTask);
    folder_->write("state.json", kState);
    const test::CliResult solve = test::run_torq(
        {"solve", folder_->file("tiny.yaml"), "--out", folder_->file("."), "--quiet"});
    ASSERT_EQ(solve.exit_code, 0) << solve;
    solution_ = new std::string(test::read_file(folder_->file("solution.json")));
  }
  static void TearDownTestSuite() {
    delete folder_;
    delete solution_;
  }

  /// A fresh folder with the seed files, so that no run sees another's output.
  static void fill(const test::ScratchDirectory& folder) {
    folder.write("tiny.yaml", kTinyTask);
    folder.write("state.json", kState);
    folder.write("solution.json", *solution_);
  }

  static test::ScratchDirectory* folder_;
  static std::string* solution_;
};

test::ScratchDirectory* CommandLineMutation::folder_ = nullptr;
std::string* CommandLineMutation::solution_ = nullptr;

constexpr int kMutantsPerSeed = 40;
constexpr double kTimeout = 60;

TEST_F(CommandLineMutation, EveryMutantEndsCleanlyAndNamesWhatItRejects) {
  int failures = 0, runs = 0;
  std::map<int, int> exit_codes;
  for (std::size_t s = 0; s < kSeedCommands.size(); ++s) {
    for (int m = 0; m < kMutantsPerSeed; ++m) {
      const std::vector<std::string> arguments =
          mutate_arguments(kSeedCommands[s], static_cast<std::uint32_t>(7919 * s + m));
      if (!stays_in_its_folder(arguments)) continue;
      const test::ScratchDirectory folder;
      fill(folder);
      const test::CliResult result = test::TorqProcess(arguments, folder.file(".")).wait(kTimeout);
      ++runs;
      ++exit_codes[result.exited ? result.exit_code : -result.signal];
      std::string problem;
      if (result.timed_out)
        problem = "did not end within a minute";
      else if (!result.exited)
        problem = "killed by signal " + std::to_string(result.signal);
      else if (result.exit_code == 3 || result.exit_code > 4)
        problem = "exit code " + std::to_string(result.exit_code);
      else if ((result.exit_code == 1 || result.exit_code == 2) &&
               (!result.err.starts_with("torq: error: ") ||
                !names_an_argument(result.err, arguments)))
        problem = "a rejection that names none of its arguments";
      if (problem.empty()) continue;
      ADD_FAILURE() << shown(arguments) << " (seed command " << s << ", mutant " << m
                    << "): " << problem << "\n"
                    << result;
      if (++failures == 5) return;
    }
  }
  EXPECT_GT(runs, static_cast<int>(kSeedCommands.size()) * kMutantsPerSeed / 2);
  std::cout << runs << " mutated command lines, exit codes:";
  for (const auto& [code, count] : exit_codes) std::cout << " " << code << " x " << count;
  std::cout << "\n";
}

}  // namespace
}  // namespace torq
