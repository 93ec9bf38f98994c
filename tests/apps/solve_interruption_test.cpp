// `torq solve` interrupted as a user or a job scheduler does it: SIGINT or SIGTERM while it
// iterates stops it at the end of the iteration with the least infeasible iterate written as
// user_stop (exit 4); a second signal ends it at once, by that signal, with no file written
// and no temporary file left. The shipped ANYmal jump takes about a second per iteration, so
// the signal always comes while it iterates.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <nlohmann/json.hpp>
#include <thread>

#include "apps/cli_runner.hpp"

namespace torq {
namespace {

using test::Contains;

constexpr int kNotSolved = 4;

class SolveInterruption : public ::testing::Test {
 protected:
  /// Starts the shipped ANYmal jump into `out` and returns once it has printed an iteration.
  std::unique_ptr<test::TorqProcess> start_solve() {
    auto process = std::make_unique<test::TorqProcess>(
        std::vector<std::string>{"solve", std::string(TORQ_SOURCE_DIR) + "/tasks/anymal_jump.yaml",
                                 "--max-iterations", "200", "--out", dir_.file("out")});
    const auto start = std::chrono::steady_clock::now();
    // The header, then iteration 0's line ("     0   ...").
    while (process->output_so_far().find("\n     0 ") == std::string::npos) {
      if (std::chrono::steady_clock::now() - start > std::chrono::minutes(5)) {
        ADD_FAILURE() << "no iteration after 5 minutes:\n" << process->output_so_far();
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return process;
  }

  test::ScratchDirectory dir_;
};

TEST_F(SolveInterruption, OneSignalWritesTheLeastInfeasibleIterateAsUserStop) {
  for (const int signal : {SIGTERM, SIGINT}) {
    std::filesystem::remove_all(dir_.file("out"));
    auto solve = start_solve();
    solve->send(signal);
    const test::CliResult result = solve->wait(600);
    ASSERT_TRUE(result.exited) << result;
    EXPECT_EQ(result.exit_code, kNotSolved) << result;
    EXPECT_TRUE(Contains(result.out, "status: user_stop"));
    EXPECT_TRUE(Contains(result.err, signal == SIGINT ? "SIGINT" : "SIGTERM"));
    const nlohmann::json solution =
        nlohmann::json::parse(test::read_file(dir_.file("out/solution.json")));
    EXPECT_EQ(solution["status"], "user_stop");
    // Stopped at the end of the iteration it was in, long before the limit of 200.
    EXPECT_LT(solution["iterations"].get<int>(), 20);
    EXPECT_EQ(solution["q"].size(), 201u);
    EXPECT_TRUE(std::filesystem::exists(dir_.file("out/solver_log.csv")));
    EXPECT_EQ(test::ScratchDirectory::entries_of(dir_.file("out")),
              (std::set<std::string>{"solution.json", "solver_log.csv"}));
  }
}

TEST_F(SolveInterruption, ASecondSignalEndsItAtOnceWritingNothing) {
  auto solve = start_solve();
  solve->send(SIGINT);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const auto second = std::chrono::steady_clock::now();
  solve->send(SIGINT);
  const test::CliResult result = solve->wait(600);
  EXPECT_LT(std::chrono::steady_clock::now() - second, std::chrono::seconds(5));
  ASSERT_FALSE(result.exited) << result;
  EXPECT_EQ(result.signal, SIGINT) << result;
  EXPECT_TRUE(Contains(result.err, "stopped at once"));
  EXPECT_EQ(test::ScratchDirectory::entries_of(dir_.file("out")), std::set<std::string>{});
}

}  // namespace
}  // namespace torq
