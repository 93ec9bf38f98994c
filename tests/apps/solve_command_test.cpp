// `torq solve` run as a user would: tiny tasks (a one-link pendulum from a URDF file, the
// iiwa over 0.1 s) solved by the real binary, solution.json and solver_log.csv read back and
// checked against FORMULATION.md, and the exit codes of every way a solve can end.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "apps/cli_runner.hpp"
#include "transcription/test_problems.hpp"

namespace torq {
namespace {

using nlohmann::json;
using test::Contains;
using test::run_torq;

constexpr int kSolved = 0;
constexpr int kInputError = 1;
constexpr int kUsageError = 2;
constexpr int kNotSolved = 4;

// The pendulum swings 0.3 rad in 0.2 s at 50 Hz: 11 knots, a few iterations.
constexpr const char* kEasyTask = R"(robot: {model: pendulum.urdf}
duration: 0.2
rate: 50
initial_configuration: [0]
final_configuration: [0.3]
cost: effort
)";

// The torque-limited swing-up (tests/solvers): 41 knots, tens of iterations.
constexpr const char* kSwingUpTask = R"(robot: {model: pendulum.urdf}
duration: 2.0
rate: 20
initial_configuration: [0]
final_configuration: [3.141592653589793]
bounds: {torque_limit: 3}
cost: effort
)";

// 0.5 rad in 0.1 s with 0.01 N m: no trajectory satisfies the dynamics.
constexpr const char* kInfeasibleTask = R"(robot: {model: pendulum.urdf}
duration: 0.1
rate: 50
initial_configuration: [0]
final_configuration: [0.5]
bounds: {torque_limit: 0.01}
)";

// The iiwa moves its first joint by 0.05 rad in 0.1 s against gravity: 6 knots. The task
// asks for forward dynamics, so that --dynamics inverse visibly overrides it.
constexpr const char* kIiwaTask = R"(robot: {model: iiwa14}
duration: 0.1
rate: 50
nominal: {configuration: [0, 0.5, 0, -1.0, 0, 0.5, 0]}
initial_configuration: nominal
final_configuration: [0.05, 0.5, 0, -1.0, 0, 0.5, 0]
cost: effort
solver: {dynamics: forward}
)";

class SolveCommand : public ::testing::Test {
 protected:
  void SetUp() override { dir_.write("pendulum.urdf", test::pendulum_urdf(1)); }

  /// Writes `yaml` as `name` beside the pendulum's URDF and returns its path.
  std::string task(const std::string& yaml, const std::string& name = "task.yaml") const {
    return dir_.write(name, yaml);
  }
  std::string out(const std::string& name = "out") const { return dir_.file(name); }

  /// Runs `torq solve TASK --out OUT --quiet EXTRA...`.
  test::CliResult solve(const std::string& task_path, const std::string& out_dir,
                        const std::vector<std::string>& extra = {}) const {
    std::vector<std::string> arguments{"solve", task_path, "--out", out_dir, "--quiet"};
    arguments.insert(arguments.end(), extra.begin(), extra.end());
    return run_torq(arguments);
  }

  test::ScratchDirectory dir_;
};

json read_json(const std::string& path) {
  const std::string text = test::read_file(path);
  try {
    return json::parse(text);
  } catch (const json::exception& e) {
    ADD_FAILURE() << path << " is not JSON: " << e.what() << "\n" << text;
    return json::object();
  }
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::set<std::string> entries_of(const std::string& directory) {
  std::set<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(directory))
    names.insert(entry.path().filename().string());
  return names;
}

const std::set<std::string> kOutputFiles = {"solution.json", "solver_log.csv"};

/// Checks that `rows` is an array of `count` arrays of `size` numbers.
void expect_rows(const json& rows, std::size_t count, std::size_t size, const std::string& name) {
  ASSERT_TRUE(rows.is_array()) << name;
  ASSERT_EQ(rows.size(), count) << name;
  for (const json& row : rows) {
    ASSERT_TRUE(row.is_array()) << name;
    ASSERT_EQ(row.size(), size) << name;
    for (const json& value : row) ASSERT_TRUE(value.is_number()) << name << ": " << row;
  }
}

/// The log's entries against the rows of solver_log.csv: the same iterations, in order.
void expect_log_matches_csv(const json& log, const std::string& csv) {
  const std::vector<std::string> lines = lines_of(csv);
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines[0], "iteration,objective,infeasibility,time_s");
  ASSERT_EQ(lines.size(), log.size() + 1) << csv;
  for (std::size_t i = 0; i < log.size(); ++i) {
    std::istringstream row(lines[i + 1]);
    std::string iteration, objective, infeasibility, time;
    std::getline(row, iteration, ',');
    std::getline(row, objective, ',');
    std::getline(row, infeasibility, ',');
    std::getline(row, time, ',');
    EXPECT_EQ(std::stoi(iteration), log[i]["iter"].get<int>()) << lines[i + 1];
    EXPECT_NEAR(std::stod(objective), log[i]["objective"].get<double>(),
                1e-12 * (1 + std::abs(log[i]["objective"].get<double>())));
    EXPECT_NEAR(std::stod(infeasibility), log[i]["infeasibility"].get<double>(),
                1e-12 * (1 + log[i]["infeasibility"].get<double>()));
    EXPECT_NEAR(std::stod(time), log[i]["time_s"].get<double>(), 1e-9);
  }
}

TEST_F(SolveCommand, TinyTaskSolvesAndWritesTheSolutionFile) {
  const std::string task_path = task(kEasyTask);
  const test::CliResult result = solve(task_path, out());
  ASSERT_TRUE(result.exited) << result;
  ASSERT_EQ(result.exit_code, kSolved) << result;
  EXPECT_TRUE(Contains(result.out, "status: solved"));
  EXPECT_EQ(entries_of(out()), kOutputFiles) << "a stray file in --out";

  const json solution = read_json(out() + "/solution.json");
  for (const char* key : {"robot", "joint_names", "contacts", "dynamics", "hessian", "time_step",
                          "times", "q", "v", "tau", "lambda", "status", "iterations",
                          "solve_time_s", "objective", "constraint_violation", "log"})
    ASSERT_TRUE(solution.contains(key)) << key;
  EXPECT_EQ(solution["robot"]["model"], dir_.file("pendulum.urdf"));
  EXPECT_EQ(solution["robot"]["floating_base"], false);
  EXPECT_EQ(solution["robot"]["locked_joints"], json::object());
  EXPECT_EQ(solution["joint_names"], json({"joint1"}));
  EXPECT_EQ(solution["contacts"], json::array());
  EXPECT_EQ(solution["dynamics"], "inverse");
  EXPECT_EQ(solution["hessian"], "exact");
  EXPECT_DOUBLE_EQ(solution["time_step"].get<double>(), 0.02);
  // For torq view: the bounds the solve used, and the task's targets (none here).
  EXPECT_EQ(solution["targets"], json::array());
  ASSERT_TRUE(solution["limits"].is_object());
  EXPECT_EQ(solution["limits"]["lower_configuration"].size(), 1u);
  EXPECT_EQ(solution["limits"]["torque"].size(), 1u);

  const std::size_t M = 11;
  ASSERT_EQ(solution["times"].size(), M);
  for (std::size_t k = 0; k < M; ++k)
    EXPECT_NEAR(solution["times"][k].get<double>(), 0.02 * k, 1e-12) << k;
  expect_rows(solution["q"], M, 1, "q");
  expect_rows(solution["v"], M, 1, "v");
  expect_rows(solution["tau"], M - 1, 1, "tau");
  expect_rows(solution["lambda"], M - 1, 0, "lambda");

  EXPECT_EQ(solution["status"], "solved");
  EXPECT_GT(solution["iterations"].get<int>(), 0);
  EXPECT_GE(solution["solve_time_s"].get<double>(), 0.0);
  EXPECT_GT(solution["objective"].get<double>(), 0.0) << "the effort of a swing";
  EXPECT_LT(solution["constraint_violation"].get<double>(), 1e-6);

  // The trajectory is the task's: fixed ends, at rest, and semi-implicit Euler
  // q_{k+1} = q_k + h v_{k+1} between the knots.
  const auto q = [&](std::size_t k) { return solution["q"][k][0].get<double>(); };
  const auto v = [&](std::size_t k) { return solution["v"][k][0].get<double>(); };
  EXPECT_NEAR(q(0), 0.0, 1e-8);
  EXPECT_NEAR(q(M - 1), 0.3, 1e-8);
  EXPECT_NEAR(v(0), 0.0, 1e-8);
  EXPECT_NEAR(v(M - 1), 0.0, 1e-8);
  for (std::size_t k = 0; k + 1 < M; ++k) EXPECT_NEAR(q(k + 1), q(k) + 0.02 * v(k + 1), 1e-7) << k;

  // The log: one entry per iteration from 0, each with its four fields.
  const json& log = solution["log"];
  ASSERT_TRUE(log.is_array());
  ASSERT_EQ(log.size(), solution["iterations"].get<std::size_t>() + 1);
  for (std::size_t i = 0; i < log.size(); ++i) {
    EXPECT_EQ(log[i]["iter"], static_cast<int>(i));
    EXPECT_TRUE(log[i]["objective"].is_number());
    EXPECT_TRUE(log[i]["infeasibility"].is_number());
    EXPECT_GE(log[i]["time_s"].get<double>(), i ? log[i - 1]["time_s"].get<double>() : 0.0);
  }
  EXPECT_NEAR(log.back()["objective"].get<double>(), solution["objective"].get<double>(),
              1e-6 * solution["objective"].get<double>());
  expect_log_matches_csv(log, test::read_file(out() + "/solver_log.csv"));
}

TEST_F(SolveCommand, ProgressLinesUnlessQuiet) {
  const std::string task_path = task(kEasyTask);
  const test::CliResult verbose = run_torq({"solve", task_path, "--out", out()});
  ASSERT_EQ(verbose.exit_code, kSolved) << verbose;
  const test::CliResult quiet = solve(task_path, out("quiet"));
  ASSERT_EQ(quiet.exit_code, kSolved) << quiet;
  EXPECT_TRUE(Contains(verbose.out, "iter   objective"));
  EXPECT_FALSE(Contains(quiet.out, "iter   objective"));
  EXPECT_GT(lines_of(verbose.out).size(), lines_of(quiet.out).size() + 3);
}

TEST_F(SolveCommand, BothDynamicsFormulationsSolveTheSameProblem) {
  const std::string task_path = task(kIiwaTask);
  const test::CliResult forward = solve(task_path, out("forward"), {"--dynamics", "forward"});
  const test::CliResult inverse = solve(task_path, out("inverse"), {"--dynamics=inverse"});
  ASSERT_EQ(forward.exit_code, kSolved) << forward;
  ASSERT_EQ(inverse.exit_code, kSolved) << inverse;
  const json f = read_json(out("forward") + "/solution.json");
  const json i = read_json(out("inverse") + "/solution.json");
  EXPECT_EQ(f["dynamics"], "forward");
  EXPECT_EQ(i["dynamics"], "inverse");
  EXPECT_TRUE(Contains(inverse.out, "inverse dynamics"));
  EXPECT_EQ(f["robot"]["model"], "iiwa14");
  EXPECT_EQ(f["joint_names"].size(), 7u);
  expect_rows(f["q"], 6, 7, "q");
  expect_rows(f["tau"], 5, 7, "tau");
  // FORMULATION.md: both describe the same discrete dynamics, so the optimal effort agrees.
  EXPECT_EQ(f["status"], "solved");
  EXPECT_EQ(i["status"], "solved");
  EXPECT_NEAR(f["objective"].get<double>(), i["objective"].get<double>(),
              1e-4 * i["objective"].get<double>());
  // Holding the arm up against gravity takes torque.
  EXPECT_GT(i["objective"].get<double>(), 1.0);
}

TEST_F(SolveCommand, CompareShowsSolutionsSideBySide) {
  const std::string task_path = task(kIiwaTask);
  ASSERT_EQ(solve(task_path, out("forward"), {"--dynamics", "forward"}).exit_code, kSolved);
  ASSERT_EQ(solve(task_path, out("inverse"), {"--dynamics", "inverse"}).exit_code, kSolved);
  const test::CliResult compared =
      run_torq({"compare", out("inverse") + "/solution.json", out("forward") + "/solution.json"});
  ASSERT_EQ(compared.exit_code, 0) << compared;
  const std::vector<std::string> lines = lines_of(compared.out);
  ASSERT_EQ(lines.size(), 12u) << compared.out;
  // One row per quantity, the inverse column first, as given.
  EXPECT_TRUE(lines[1].find("dynamics") == 0 && lines[1].find("inverse") < lines[1].find("forward"))
      << lines[1];
  EXPECT_TRUE(lines[3].starts_with("solver") && Contains(lines[3], "ipopt, mumps")) << lines[3];
  EXPECT_TRUE(Contains(lines[4], "solved")) << lines[4];
  const json i = read_json(out("inverse") + "/solution.json");
  EXPECT_TRUE(Contains(lines[5], std::to_string(i["iterations"].get<int>()))) << lines[5];
  EXPECT_TRUE(Contains(compared.out, "max dynamics defect"));
  // Ipopt holds the unscaled violation to its constr_viol_tol (1e-4), not to the tolerance
  // (1e-8): the rows left above the tolerance are named, with their knot.
  EXPECT_TRUE(lines[9].starts_with("largest violation")) << lines[9];
  EXPECT_TRUE(Contains(lines[9], "none") || Contains(lines[9], "dynamics defect at knot"))
      << lines[9];

  const test::CliResult not_a_solution = run_torq({"compare", task_path});
  EXPECT_EQ(not_a_solution.exit_code, 1) << not_a_solution;
  EXPECT_EQ(run_torq({"compare"}).exit_code, 2);
}

TEST_F(SolveCommand, LimitedMemoryHessian) {
  const test::CliResult result = solve(task(kEasyTask), out(), {"--hessian", "limited-memory"});
  ASSERT_EQ(result.exit_code, kSolved) << result;
  EXPECT_TRUE(Contains(result.out, "limited-memory Hessian"));
  const json solution = read_json(out() + "/solution.json");
  EXPECT_EQ(solution["hessian"], "limited-memory");
  EXPECT_EQ(solution["status"], "solved");
}

TEST_F(SolveCommand, IterationLimitExitsNotSolvedAndStillWritesBothFiles) {
  const test::CliResult result = solve(task(kSwingUpTask), out(), {"--max-iterations", "1"});
  ASSERT_TRUE(result.exited) << result;
  EXPECT_EQ(result.exit_code, kNotSolved) << result;
  EXPECT_TRUE(Contains(result.out, "status: iteration_limit"));
  ASSERT_EQ(entries_of(out()), kOutputFiles);
  const json solution = read_json(out() + "/solution.json");
  EXPECT_EQ(solution["status"], "iteration_limit");
  EXPECT_EQ(solution["iterations"], 1);
  EXPECT_GT(solution["constraint_violation"].get<double>(), 1e-3) << "not yet feasible";
  expect_rows(solution["q"], 41, 1, "q");
  ASSERT_EQ(solution["log"].size(), 2u);
  expect_log_matches_csv(solution["log"], test::read_file(out() + "/solver_log.csv"));
}

// Ipopt's acceptable level is a (less accurate) solution: exit 0, the status said as it is,
// and what it leaves violated named; --max-time is wall time, --max-cpu-time Ipopt's own.
TEST_F(SolveCommand, AcceptableLevelExitsZeroAndTimeLimitsAreNamed) {
  std::vector<std::string> acceptable{"--ipopt-option", "tol=1e-30", "--ipopt-option",
                                      "acceptable_iter=2"};
  for (const char* name : {"acceptable_tol", "acceptable_constr_viol_tol",
                           "acceptable_dual_inf_tol", "acceptable_compl_inf_tol"}) {
    acceptable.push_back("--ipopt-option");
    acceptable.push_back(std::string(name) + "=1e20");
  }
  const test::CliResult result = solve(task(kSwingUpTask), out(), acceptable);
  ASSERT_TRUE(result.exited) << result;
  EXPECT_EQ(result.exit_code, kSolved) << result;
  EXPECT_TRUE(Contains(result.out, "status: solved_to_acceptable_level")) << result;
  EXPECT_TRUE(Contains(result.out, "constraint violated: ")) << result;
  EXPECT_EQ(read_json(out() + "/solution.json")["status"], "solved_to_acceptable_level");

  const test::CliResult wall = solve(task(kSwingUpTask), out("wall"), {"--max-time", "1e-9"});
  EXPECT_EQ(wall.exit_code, kNotSolved) << wall;
  EXPECT_TRUE(Contains(wall.out, "status: time_limit (maximum wall time exceeded")) << wall;
  const test::CliResult cpu = solve(task(kSwingUpTask), out("cpu"), {"--max-cpu-time", "1e-9"});
  EXPECT_EQ(cpu.exit_code, kNotSolved) << cpu;
  EXPECT_TRUE(Contains(cpu.out, "status: time_limit (maximum CPU time exceeded")) << cpu;
}

// An infeasible end says whether the violated rows' gradient vanishes, and what to try.
TEST_F(SolveCommand, AnInfeasibleEndSaysWhetherTheViolatedRowsGradientVanishes) {
  for (const char* solver : {"ipopt", "torq"}) {
    const test::CliResult result = solve(task(kInfeasibleTask), out(solver), {"--solver", solver});
    ASSERT_TRUE(result.exited) << result;
    EXPECT_EQ(result.exit_code, kNotSolved) << result;
    EXPECT_TRUE(Contains(result.out, "status: infeasible")) << result;
    EXPECT_TRUE(Contains(result.out, "rows stay violated (|c| ")) << result;
    // 0.5 rad in 0.1 s at 0.01 N m: the last configuration defect could shrink, by moving
    // q at knot 4, only by breaking the dynamics rows before it.
    EXPECT_TRUE(Contains(result.out, "hint: the gradient does not vanish")) << result;
  }
}

// An unsolved result says which rows stay violated, by name, in the summary and in
// solution.json; the worst of them is the constraint violation the summary gives.
TEST_F(SolveCommand, AnUnsolvedResultNamesTheWorstViolations) {
  const test::CliResult result = solve(task(kSwingUpTask), out(), {"--max-iterations", "1"});
  ASSERT_EQ(result.exit_code, kNotSolved) << result;
  EXPECT_TRUE(Contains(result.out, "  constraint violated: ")) << result.out;
  EXPECT_TRUE(Contains(result.out, "dynamics defect at knot ")) << result.out;
  const json solution = read_json(out() + "/solution.json");
  const json& violations = solution["violations"];
  ASSERT_TRUE(violations.is_array());
  ASSERT_FALSE(violations.empty());
  double worst = 0;
  for (const json& v : violations) {
    EXPECT_TRUE(v["kind"] == "constraint" || v["kind"] == "bound") << v;
    EXPECT_FALSE(v["where"].get<std::string>().empty()) << v;
    EXPECT_FALSE(v["row"].get<std::string>().empty()) << v;
    EXPECT_GE(v["knot"].get<int>(), 0) << v;
    EXPECT_NEAR(v["time"].get<double>(), 0.05 * v["knot"].get<int>(), 1e-12) << v;
    worst = std::max(worst, v["amount"].get<double>());
  }
  EXPECT_EQ(violations[0]["kind"], "constraint");
  EXPECT_DOUBLE_EQ(worst, solution["constraint_violation"].get<double>());
  // The pendulum's dynamics rows are named by its one joint.
  for (const json& v : violations)
    if (Contains(v["where"].get<std::string>(), "dynamics defect")) {
      EXPECT_TRUE(v["row"].get<std::string>().ends_with(" joint1")) << v;
    }
}

// A solved result names nothing in its summary unless asked (--diagnose), and its file lists
// no violation beyond the tolerance.
TEST_F(SolveCommand, DiagnoseNamesViolationsOfASolvedResultToo) {
  const std::string task_path = task(kEasyTask);
  const test::CliResult plain = solve(task_path, out("plain"));
  ASSERT_EQ(plain.exit_code, kSolved) << plain;
  EXPECT_FALSE(Contains(plain.out, "violated")) << plain.out;
  const test::CliResult diagnosed = solve(task_path, out("diagnosed"), {"--diagnose"});
  ASSERT_EQ(diagnosed.exit_code, kSolved) << diagnosed;
  EXPECT_TRUE(Contains(diagnosed.out, "no constraint row or bound violated beyond the tolerance"))
      << diagnosed.out;
  EXPECT_TRUE(read_json(out("diagnosed") + "/solution.json")["violations"].empty());
  EXPECT_EQ(run_torq({"solve", task_path, "--diagnose=yes"}).exit_code, kUsageError);
}

// A solution file keeps the multipliers; --initial-guess starts from them too (a warm
// start), with either solver and from either solver's file.
class SolveCommandWarmStart : public SolveCommand,
                              public ::testing::WithParamInterface<const char*> {};

TEST_P(SolveCommandWarmStart, ResolvesASolutionInAtMostThreeIterations) {
  const std::string task_path = task(kSwingUpTask);
  const test::CliResult first = solve(task_path, out("first"), {"--solver", GetParam()});
  ASSERT_EQ(first.exit_code, kSolved) << first;
  const json cold = read_json(out("first") + "/solution.json");
  ASSERT_TRUE(cold.contains("multipliers")) << cold.dump().substr(0, 200);
  const json& multipliers = cold["multipliers"];
  // 41 knots of one joint: q and v per knot, tau and lambda (none) per interval.
  const std::size_t variables = 41 * 2 + 40;
  EXPECT_EQ(multipliers["variable_lower_bounds"].size(), variables);
  EXPECT_EQ(multipliers["variable_upper_bounds"].size(), variables);
  EXPECT_EQ(multipliers["constraints"].size(), 40u * 2);  // the defects of q and v
  for (const char* other : {"ipopt", "torq"}) {
    const std::string name = std::string("second-") + other;
    const test::CliResult second =
        solve(task_path, out(name),
              {"--solver", other, "--initial-guess", out("first") + "/solution.json"});
    ASSERT_EQ(second.exit_code, kSolved) << second;
    EXPECT_TRUE(Contains(second.out, "a warm start from its trajectory and multipliers")) << second;
    const json warm = read_json(out(name) + "/solution.json");
    EXPECT_GT(cold["iterations"].get<int>(), 20);
    EXPECT_LE(warm["iterations"].get<int>(), 3)
        << other << " from " << GetParam() << ": cold " << cold["iterations"] << ", warm "
        << warm["iterations"];
    EXPECT_NEAR(warm["objective"].get<double>(), cold["objective"].get<double>(),
                1e-5 * cold["objective"].get<double>());
  }
}

TEST_P(SolveCommandWarmStart, SolvesANearbyTaskInAFractionOfAColdStart) {
  const test::CliResult first = solve(task(kSwingUpTask), out("first"), {"--solver", GetParam()});
  ASSERT_EQ(first.exit_code, kSolved) << first;
  // The end moved by 0.02 rad.
  std::string yaml = kSwingUpTask;
  const std::string end = "final_configuration: [3.141592653589793]";
  yaml.replace(yaml.find(end), end.size(), "final_configuration: [3.121592653589793]");
  const std::string moved = task(yaml, "moved.yaml");
  const test::CliResult cold = solve(moved, out("cold"), {"--solver", GetParam()});
  const test::CliResult warm =
      solve(moved, out("warm"),
            {"--solver", GetParam(), "--initial-guess", out("first") + "/solution.json"});
  ASSERT_EQ(cold.exit_code, kSolved) << cold;
  ASSERT_EQ(warm.exit_code, kSolved) << warm;
  const int cold_iterations = read_json(out("cold") + "/solution.json")["iterations"].get<int>();
  const int warm_iterations = read_json(out("warm") + "/solution.json")["iterations"].get<int>();
  EXPECT_LE(2 * warm_iterations, cold_iterations)
      << "cold " << cold_iterations << ", warm " << warm_iterations;
}

INSTANTIATE_TEST_SUITE_P(BothSolvers, SolveCommandWarmStart, ::testing::Values("ipopt", "torq"),
                         [](const auto& info) { return std::string(info.param); });

TEST_F(SolveCommand, InitialGuessWithoutMultipliersStartsFromTheTrajectory) {
  const std::string task_path = task(kSwingUpTask);
  const test::CliResult first = solve(task_path, out("first"));
  ASSERT_EQ(first.exit_code, kSolved) << first;
  json cold = read_json(out("first") + "/solution.json");
  cold.erase("multipliers");  // as a file of an older torq, or of another program
  const std::string trajectory_only = dir_.write("trajectory.json", cold.dump());
  const test::CliResult second =
      solve(task_path, out("second"), {"--initial-guess", trajectory_only});
  ASSERT_EQ(second.exit_code, kSolved) << second;
  EXPECT_TRUE(Contains(second.out, "its trajectory only (it has no multipliers)")) << second;
  const json warm = read_json(out("second") + "/solution.json");
  EXPECT_LT(warm["iterations"].get<int>(), cold["iterations"].get<int>() / 2)
      << "cold " << cold["iterations"] << ", warm " << warm["iterations"];
  // The guess begins at the solution: feasible at iteration 0.
  EXPECT_LT(warm["log"][0]["infeasibility"].get<double>(), 1e-6);
  EXPECT_GT(cold["log"][0]["infeasibility"].get<double>(), 1.0);
  EXPECT_NEAR(warm["objective"].get<double>(), cold["objective"].get<double>(),
              1e-5 * cold["objective"].get<double>());

  // The other formulation's multipliers are of other rows: the trajectory alone.
  const test::CliResult other =
      solve(task_path, out("other"),
            {"--dynamics", "forward", "--initial-guess", out("first") + "/solution.json"});
  ASSERT_EQ(other.exit_code, kSolved) << other;
  EXPECT_TRUE(Contains(other.out, "its multipliers are of the other formulation")) << other;
}

TEST_F(SolveCommand, MalformedMultipliersAreBadInput) {
  const std::string task_path = task(kEasyTask);
  const test::CliResult first = solve(task_path, out("first"));
  ASSERT_EQ(first.exit_code, kSolved) << first;
  json solution = read_json(out("first") + "/solution.json");
  solution["multipliers"]["constraints"][0] = "one";
  const std::string bad = dir_.write("bad.json", solution.dump());
  const test::CliResult result = solve(task_path, out("second"), {"--initial-guess", bad});
  EXPECT_EQ(result.exit_code, kInputError) << result;
  EXPECT_TRUE(Contains(result.err, "bad.json: multipliers.constraints[0]")) << result;
  EXPECT_FALSE(std::filesystem::exists(out("second") + "/solution.json"));
}

TEST_F(SolveCommand, InitialGuessOfTheWrongSizeIsBadInput) {
  const test::CliResult first = solve(task(kEasyTask), out("first"));
  ASSERT_EQ(first.exit_code, kSolved) << first;
  const std::string guess = out("first") + "/solution.json";
  // 11 knots of the pendulum for a task of 16 knots.
  std::string yaml = kEasyTask;
  yaml.replace(yaml.find("duration: 0.2"), 13, "duration: 0.3");
  const std::string longer = task(yaml, "longer.yaml");
  const test::CliResult knots = solve(longer, out("second"), {"--initial-guess", guess});
  ASSERT_TRUE(knots.exited) << knots;
  EXPECT_EQ(knots.exit_code, kInputError) << knots;
  EXPECT_TRUE(Contains(knots.err, "solution.json: q: expected 16 rows"));
  // The pendulum's single joint for the iiwa's seven, with as many knots.
  std::string iiwa = kIiwaTask;
  iiwa.replace(iiwa.find("duration: 0.1"), 13, "duration: 0.2");
  const test::CliResult width =
      solve(task(iiwa, "iiwa.yaml"), out("second"), {"--initial-guess", guess});
  EXPECT_EQ(width.exit_code, kInputError) << width;
  EXPECT_TRUE(Contains(width.err, "solution.json: q[0]: expected 7 numbers"));
  const test::CliResult missing =
      solve(longer, out("second"), {"--initial-guess", dir_.file("nowhere.json")});
  EXPECT_EQ(missing.exit_code, kInputError) << missing;
  EXPECT_TRUE(Contains(missing.err, "nowhere.json"));
  EXPECT_FALSE(std::filesystem::exists(out("second") + "/solution.json"));
}

TEST_F(SolveCommand, BadCommandLinesAreUsageErrors) {
  const std::string task_path = task(kEasyTask);
  struct Case {
    std::vector<std::string> arguments;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"solve", task_path, "--colour"}, "unknown option '--colour'"},
      {{"solve"}, "missing the task file"},
      {{"solve", "--quiet"}, "missing the task file"},
      {{"solve", task_path, task_path}, "more than one task file"},
      {{"solve", task_path, "--dynamics", "sideways"}, "--dynamics: expected forward or inverse"},
      {{"solve", task_path, "--dynamics"}, "option --dynamics needs a value"},
      {{"solve", task_path, "--hessian", "bfgs"}, "--hessian: expected exact or limited-memory"},
      {{"solve", task_path, "--ipopt-option", "max_iter"}, "--ipopt-option: expected NAME=VALUE"},
      {{"solve", task_path, "--ipopt-option", "=5"}, "expected NAME=VALUE"},
      {{"solve", task_path, "--max-iterations", "-1"}, "--max-iterations: expected an integer"},
      {{"solve", task_path, "--max-iterations", "2.5"}, "--max-iterations: expected an integer"},
      {{"solve", task_path, "--threads", "-1"}, "--threads: expected an integer in 0..256"},
      {{"solve", task_path, "--tolerance", "0"}, "--tolerance: expected a positive number"},
      {{"solve", task_path, "--mu-strategy", "fast"}, "--mu-strategy: expected monotone"},
      {{"solve", task_path, "--corrector", "gondzio"},
       "--corrector: expected none or affine, got 'gondzio'"},
      {{"solve", task_path, "--quiet=yes"}, "takes no value"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.message);
    const test::CliResult result = run_torq(c.arguments);
    ASSERT_TRUE(result.exited) << result;
    EXPECT_EQ(result.exit_code, kUsageError) << result;
    EXPECT_TRUE(Contains(result.err, c.message));
    EXPECT_TRUE(Contains(result.err, "torq solve --help"));
  }
  EXPECT_EQ(dir_.entries(), (std::set<std::string>{"pendulum.urdf", "task.yaml"}))
      << "a usage error wrote something";
}

TEST_F(SolveCommand, HelpExitsZero) {
  const test::CliResult result = run_torq({"solve", "--help"});
  EXPECT_EQ(result.exit_code, 0) << result;
  EXPECT_TRUE(Contains(result.out, "usage: torq solve TASK.yaml"));
}

TEST_F(SolveCommand, BadIpoptOptionsAreBadInputAndWriteNothing) {
  const std::string task_path = task(kEasyTask);
  struct Case {
    std::vector<std::string> arguments;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"--ipopt-option", "no_such_option=3"}, "Ipopt option no_such_option: cannot set it to 3"},
      {{"--ipopt-option", "max_iter=many"}, "Ipopt option max_iter: cannot set it to 'many'"},
      {{"--ipopt-option", "max_iter=-5"}, "Ipopt option max_iter"},
      {{"--linear-solver", "no_such_solver"},
       "Ipopt option linear_solver: 'no_such_solver' is not available"},
      // The same through the pass-through: the linear solver Ipopt would use is checked.
      {{"--ipopt-option", "linear_solver=no_such_solver"},
       "Ipopt option linear_solver: 'no_such_solver' is not available"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.message);
    const test::CliResult result = solve(task_path, out(), c.arguments);
    ASSERT_TRUE(result.exited) << result;
    EXPECT_EQ(result.exit_code, kInputError) << result;
    EXPECT_TRUE(Contains(result.err, "torq: error: " + c.message));
    EXPECT_FALSE(std::filesystem::exists(out())) << "created the --out directory";
  }
  // From the task file's solver.options, too.
  const test::CliResult from_file =
      solve(task(std::string(kEasyTask) + "solver: {options: {no_such_option: yes}}\n"), out());
  EXPECT_EQ(from_file.exit_code, kInputError) << from_file;
  EXPECT_TRUE(Contains(from_file.err, "Ipopt option no_such_option"));
}

TEST_F(SolveCommand, IntegerValuesAreAcceptedForNumericIpoptOptions) {
  // "1" reads as an integer; tol and bound_push are Ipopt Numbers.
  const test::CliResult result = solve(task(kEasyTask), out(),
                                       {"--ipopt-option", "bound_push=1", "--ipopt-option", "tol=1",
                                        "--ipopt-option", "acceptable_iter=3"});
  ASSERT_EQ(result.exit_code, kSolved) << result;
  const test::CliResult from_file =
      solve(task(std::string(kEasyTask) + "solver:\n  options: {acceptable_tol: 1, mu_init: 1}\n"),
            out());
  EXPECT_EQ(from_file.exit_code, kSolved) << from_file;
}

TEST_F(SolveCommand, OptionsOverrideTheTask) {
  // The task stops after 1 iteration; the command line lifts the limit.
  const std::string limited =
      task(std::string(kEasyTask) + "solver: {max_iterations: 1}\n", "limited.yaml");
  EXPECT_EQ(solve(limited, out("a")).exit_code, kNotSolved);
  const test::CliResult lifted = solve(limited, out("b"), {"--max-iterations", "100"});
  EXPECT_EQ(lifted.exit_code, kSolved) << lifted;
  const test::CliResult passed = solve(task(kEasyTask), out("c"), {"--ipopt-option", "max_iter=1"});
  EXPECT_EQ(passed.exit_code, kNotSolved) << passed;
}

TEST_F(SolveCommand, BadTaskExitsOneAndLeavesTheOutputUntouched) {
  std::filesystem::create_directory(out());
  dir_.write("out/solution.json", "{\"old\": true}\n");
  const std::set<std::string> before = entries_of(out());
  const std::string bad = task(std::string(kEasyTask) + "durations: 2\n", "bad.yaml");
  const test::CliResult result = solve(bad, out());
  ASSERT_TRUE(result.exited) << result;
  EXPECT_EQ(result.exit_code, kInputError) << result;
  EXPECT_TRUE(Contains(result.err, "torq: error: " + bad + ":7: durations: unknown key"));
  EXPECT_EQ(result.out, "");
  EXPECT_EQ(entries_of(out()), before);
  EXPECT_EQ(test::read_file(out() + "/solution.json"), "{\"old\": true}\n");

  const test::CliResult missing = solve(dir_.file("nowhere.yaml"), out());
  EXPECT_EQ(missing.exit_code, kInputError) << missing;
  EXPECT_TRUE(Contains(missing.err, "nowhere.yaml: cannot read the task file"));
  const test::CliResult no_robot = solve(
      task("robot: {model: robots/missing.urdf}\nduration: 0.1\nrate: 50\n", "r.yaml"), out());
  EXPECT_EQ(no_robot.exit_code, kInputError) << no_robot;
  EXPECT_TRUE(Contains(no_robot.err, "r.yaml:1: robot.model"));
  EXPECT_TRUE(Contains(no_robot.err, "missing.urdf"));
  EXPECT_EQ(entries_of(out()), before);
  EXPECT_EQ(test::read_file(out() + "/solution.json"), "{\"old\": true}\n");
}

TEST_F(SolveCommand, ASolveThatFailsWritesItsStatus) {
  std::filesystem::create_directory(out());
  dir_.write("out/solution.json", "{\"old\": true}\n");
  const test::CliResult result = solve(task(kInfeasibleTask), out());
  ASSERT_TRUE(result.exited) << result;
  EXPECT_EQ(result.exit_code, kNotSolved) << result;
  EXPECT_TRUE(Contains(result.out, "status: infeasible"));
  ASSERT_EQ(entries_of(out()), kOutputFiles);
  const json solution = read_json(out() + "/solution.json");
  EXPECT_EQ(solution["status"], "infeasible");
  EXPECT_GT(solution["constraint_violation"].get<double>(), 1e-2);
  expect_rows(solution["q"], 6, 1, "q");
  expect_rows(solution["tau"], 5, 1, "tau");
  // The last iterate keeps to the torque limit the task sets.
  for (const json& tau : solution["tau"]) EXPECT_LE(std::abs(tau[0].get<double>()), 0.01 + 1e-6);
  expect_log_matches_csv(solution["log"], test::read_file(out() + "/solver_log.csv"));
}

TEST_F(SolveCommand, TorqsInteriorPointMethodSolvesWhatIpoptSolves) {
  const std::string task_path = task(kIiwaTask);
  for (const char* dynamics : {"forward", "inverse"}) {
    SCOPED_TRACE(dynamics);
    const std::string ipopt_out = out(std::string("ipopt-") + dynamics);
    const std::string torq_out = out(std::string("torq-") + dynamics);
    ASSERT_EQ(solve(task_path, ipopt_out, {"--dynamics", dynamics}).exit_code, kSolved);
    const test::CliResult result =
        solve(task_path, torq_out, {"--dynamics", dynamics, "--solver", "torq"});
    ASSERT_EQ(result.exit_code, kSolved) << result;
    EXPECT_TRUE(Contains(result.out, "solver torq"));
    EXPECT_TRUE(Contains(result.out, "torq's KKT solver:"));
    const json ipopt = read_json(ipopt_out + "/solution.json");
    const json torq = read_json(torq_out + "/solution.json");
    EXPECT_EQ(ipopt["solver"], "ipopt");
    EXPECT_EQ(ipopt["linear_solver"], "mumps");
    EXPECT_EQ(torq["solver"], "torq");
    EXPECT_EQ(torq["linear_solver"], "torq");  // its own KKT solver, whatever the task said
    EXPECT_EQ(torq["status"], "solved");
    EXPECT_LT(torq["constraint_violation"].get<double>(), 1e-6);
    // Both find the least effort of the task (solved to 1e-8, the optima agree closely).
    EXPECT_NEAR(torq["objective"].get<double>(), ipopt["objective"].get<double>(),
                1e-6 * ipopt["objective"].get<double>());
    expect_log_matches_csv(torq["log"], test::read_file(torq_out + "/solver_log.csv"));
  }
  // The adaptive barrier update (Mehrotra's probing), without and with Mehrotra's corrector
  // (the default), finds the same optimum, with both solvers.
  const double optimum =
      read_json(out("ipopt-forward") + "/solution.json")["objective"].get<double>();
  for (const std::vector<std::string>& options :
       {std::vector<std::string>{"--solver", "torq", "--corrector", "none"},
        std::vector<std::string>{"--solver", "torq", "--corrector", "affine"},
        std::vector<std::string>{"--solver", "ipopt", "--corrector", "affine"}}) {
    SCOPED_TRACE(options[1] + " " + options[3]);
    std::vector<std::string> arguments = options;
    arguments.insert(arguments.end(), {"--mu-strategy", "adaptive"});
    const test::CliResult adaptive = solve(task_path, out("adaptive"), arguments);
    ASSERT_EQ(adaptive.exit_code, kSolved) << adaptive;
    EXPECT_NEAR(read_json(out("adaptive") + "/solution.json")["objective"].get<double>(), optimum,
                1e-6 * optimum);
  }
  // The physical scaling is both solvers' (the variables over their magnitudes): the same
  // optimum.
  for (const char* solver : {"torq", "ipopt"}) {
    SCOPED_TRACE(solver);
    const test::CliResult scaled =
        solve(task_path, out("physical"), {"--solver", solver, "--scaling", "physical"});
    ASSERT_EQ(scaled.exit_code, kSolved) << scaled;
    EXPECT_NEAR(read_json(out("physical") + "/solution.json")["objective"].get<double>(), optimum,
                1e-6 * optimum);
  }
  // The task file chooses the solver too.
  const test::CliResult from_file =
      solve(task(std::string(kEasyTask) + "solver: {solver: torq}\n", "torq.yaml"), out("file"));
  ASSERT_EQ(from_file.exit_code, kSolved) << from_file;
  EXPECT_EQ(read_json(out("file") + "/solution.json")["solver"], "torq");
}

// Until issue 11's point 6 this was an Ipopt-only option; torq's method now has its own
// L-BFGS, from the command line and from the task file.
TEST_F(SolveCommand, TorqsInteriorPointMethodSolvesWithALimitedMemoryHessian) {
  const test::CliResult result =
      solve(task(kEasyTask), out(), {"--solver", "torq", "--hessian", "limited-memory"});
  ASSERT_EQ(result.exit_code, kSolved) << result;
  EXPECT_TRUE(Contains(result.out, "limited-memory Hessian"));
  EXPECT_TRUE(Contains(result.out, "solver torq"));
  const json solution = read_json(out() + "/solution.json");
  EXPECT_EQ(solution["solver"], "torq");
  EXPECT_EQ(solution["hessian"], "limited-memory");
  EXPECT_EQ(solution["status"], "solved");
  EXPECT_LT(solution["constraint_violation"].get<double>(), 1e-6);
  const test::CliResult from_file =
      solve(task(std::string(kEasyTask) + "solver: {solver: torq, hessian: limited-memory}\n",
                 "torq.yaml"),
            out("file"));
  ASSERT_EQ(from_file.exit_code, kSolved) << from_file;
  const json from_file_solution = read_json(out("file") + "/solution.json");
  EXPECT_EQ(from_file_solution["solver"], "torq");
  EXPECT_EQ(from_file_solution["hessian"], "limited-memory");
}

TEST_F(SolveCommand, IpoptOnlyOptionsWithTorqsSolverAreBadInputAndWriteNothing) {
  const std::string task_path = task(kEasyTask);
  const std::vector<std::vector<std::string>> cases = {
      {"--mu-strategy", "adaptive", "--mu-oracle", "quality-function"},
      {"--linear-solver", "mumps"},
      {"--ipopt-option", "max_iter=3"},
  };
  for (std::vector<std::string> arguments : cases) {
    SCOPED_TRACE(arguments[0]);
    arguments.insert(arguments.end(), {"--solver", "torq"});
    const test::CliResult result = solve(task_path, out(), arguments);
    ASSERT_TRUE(result.exited) << result;
    EXPECT_EQ(result.exit_code, kInputError) << result;
    EXPECT_TRUE(Contains(result.err, "torq: error: solver torq: ")) << result.err;
    EXPECT_FALSE(std::filesystem::exists(out())) << "created the --out directory";
  }
  const test::CliResult unknown = solve(task_path, out(), {"--solver", "knitro"});
  EXPECT_EQ(unknown.exit_code, kUsageError) << unknown;
  EXPECT_TRUE(Contains(unknown.err, "--solver: expected ipopt or torq, got 'knitro'"))
      << unknown.err;
}

}  // namespace
}  // namespace torq
