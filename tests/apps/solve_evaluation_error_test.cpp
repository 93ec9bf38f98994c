// A NaN or an infinity in an evaluation stops `torq solve` with the status evaluation_error
// (exit 4) and a message naming the block, its knot and time; nothing is written as solved.
// The guess of a two-link pendulum with a speed whose square overflows makes the dynamics at
// that knot infinite.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "apps/cli_runner.hpp"
#include "transcription/test_problems.hpp"

namespace torq {
namespace {

using nlohmann::json;
using test::Contains;
using test::run_torq;

constexpr int kNotSolved = 4;

// 6 knots; the velocity bound is out of the way, so that Ipopt keeps the guess's speed.
constexpr const char* kTask = R"(robot: {model: pendulum.urdf}
duration: 0.1
rate: 50
initial_configuration: [0, 0]
final_configuration: [0.2, 0]
bounds: {velocity_limit: 1e300}
cost: effort
)";

TEST(SolveEvaluationError, NamesTheBlockAndKnotAndWritesNothingAsSolved) {
  const test::ScratchDirectory dir;
  dir.write("pendulum.urdf", test::pendulum_urdf(2));
  const std::string task = dir.write("task.yaml", kTask);
  for (const std::string dynamics : {"inverse", "forward"}) {
    // A guess file of the task's shape, then its speeds at knot 3 made huge.
    const test::CliResult shape = run_torq({"solve", task, "--max-iterations", "0", "--out",
                                            dir.file("shape"), "--quiet", "--dynamics", dynamics});
    ASSERT_EQ(shape.exit_code, kNotSolved) << shape;
    json guess = json::parse(test::read_file(dir.file("shape/solution.json")));
    guess["v"][3] = {1e200, 1e200};
    dir.write("guess.json", guess.dump());

    const test::CliResult result =
        run_torq({"solve", task, "--initial-guess", dir.file("guess.json"), "--out",
                  dir.file("run"), "--quiet", "--dynamics", dynamics});
    EXPECT_EQ(result.exit_code, kNotSolved) << result;
    EXPECT_TRUE(Contains(result.out, "status: evaluation_error"));
    EXPECT_TRUE(Contains(result.out, "not finite: the " + dynamics +
                                         " dynamics defect at knot 3 (t = 0.06 s), row "));
    const json solution = json::parse(test::read_file(dir.file("run/solution.json")));
    EXPECT_EQ(solution["status"], "evaluation_error");
    EXPECT_TRUE(Contains(solution["message"].get<std::string>(), "at knot 3"));
  }
}

// Not an evaluation error, but the same summary: a solve of 0 iterations has no time per
// iteration (it printed the whole setup time as "ms per iteration").
TEST(SolveSummary, NoTimePerIterationWithoutIterations) {
  const test::ScratchDirectory dir;
  dir.write("pendulum.urdf", test::pendulum_urdf(2));
  const std::string task = dir.write("task.yaml", kTask);
  const test::CliResult none =
      run_torq({"solve", task, "--max-iterations", "0", "--out", dir.file("none"), "--quiet"});
  EXPECT_TRUE(Contains(none.out, "iterations 0, solve time "));
  EXPECT_EQ(none.out.find("per iteration"), std::string::npos) << none;
  const test::CliResult some =
      run_torq({"solve", task, "--max-iterations", "2", "--out", dir.file("some"), "--quiet"});
  EXPECT_TRUE(Contains(some.out, "ms per iteration)"));
}

}  // namespace
}  // namespace torq
