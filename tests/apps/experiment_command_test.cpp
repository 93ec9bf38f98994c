// `torq experiment` run as a user would, with --quick: every experiment once (`all`, two runs
// at a time) into one directory shared by the tests below, which check its files, that its
// numbers are those of the runs' own solution files and of the same `torq solve` run, and that
// --resume completes an interrupted sweep without rerunning what finished. So that the suite
// stays at a minute, the tasks are the shipped ones made smaller (--tasks): 1 s instead of 2,
// the ANYmal's clearance on its base alone, and table1 without TALOS (--task).
#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "apps/cli_runner.hpp"

namespace torq {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::Contains;
using test::run_torq;

std::vector<std::vector<std::string>> read_csv(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream text(test::read_file(path));
  for (std::string line; std::getline(text, line);) {
    std::vector<std::string> cells;
    std::istringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

/// The column `name` of a CSV's rows, as a map from the header's names.
std::size_t column(const std::vector<std::vector<std::string>>& csv, const std::string& name) {
  for (std::size_t i = 0; i < csv.front().size(); ++i)
    if (csv.front()[i] == name) return i;
  ADD_FAILURE() << "no column " << name;
  return 0;
}

/// The shipped task `name` with each of `replacements` (text, new text) made once.
void write_smaller_task(const test::ScratchDirectory& dir, const std::string& name,
                        const std::vector<std::pair<std::string, std::string>>& replacements) {
  std::string text = test::read_file(std::string(TORQ_SOURCE_DIR) + "/tasks/" + name + ".yaml");
  for (const auto& [from, to] : replacements) {
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << name << ": no '" << from << "'";
    text.replace(at, from.size(), to);
  }
  fs::create_directories(dir.file("tasks"));
  dir.write("tasks/" + name + ".yaml", text);
}

// ctest runs every test in its own process, so the sweep runs once, in one test, and the
// checks are functions of it.
class QuickExperiments {
 public:
  void run_all() {
    dir_ = std::make_unique<test::ScratchDirectory>();
    // The iiwa's file names torq's method and the physical scaling, as the shipped TALOS
    // jump does: the runs take their solver and scaling from the experiment, not the file.
    write_smaller_task(*dir_, "iiwa_circle",
                       {{"duration: 2.0", "duration: 1.0"},
                        {"\nsolver:\n", "\nsolver:\n  solver: torq\n  scaling: physical\n"}});
    const std::string stances = "stance: [[0.0, 1.0], [1.2, 2.0]]";
    const std::string shorter = "stance: [[0.0, 0.4], [0.6, 1.0]]";
    write_smaller_task(*dir_, "anymal_jump",
                       {{"duration: 2.0", "duration: 1.0"},
                        {"clearance: {links: all", "clearance: {links: [base]"},
                        {stances, shorter},
                        {stances, shorter},
                        {stances, shorter},
                        {stances, shorter}});
    result_ =
        run_torq({"experiment", "all", "--quick", "--jobs", "2", "--task", "iiwa_circle", "--task",
                  "anymal_jump", "--tasks", dir_->file("tasks"), "--out", dir_->file("out")});
  }
  std::string out(const std::string& name = "") const { return dir_->file("out/" + name); }
  void writes_every_report_and_figure() const;
  void table2_numbers_are_those_of_its_runs() const;
  void rmse_of_each_rate_is_reported() const;
  void resume_completes_an_interrupted_sweep() const;

  std::unique_ptr<test::ScratchDirectory> dir_;
  test::CliResult result_;
};

void QuickExperiments::writes_every_report_and_figure() const {
  for (const std::string name : {"table1", "table2", "rmse", "minimization", "simulation"}) {
    EXPECT_TRUE(fs::exists(out(name + ".csv"))) << name;
    EXPECT_TRUE(Contains(test::read_file(out(name + ".md")), "## Findings") ||
                Contains(test::read_file(out(name + ".md")), "Findings ("))
        << name;
  }
  for (const std::string figure : {"table2", "rmse-feasibility", "rmse-effort",
                                   "minimization-paper", "minimization-clearance", "simulation"}) {
    EXPECT_TRUE(Contains(test::read_file(out(figure + ".svg")), "<svg")) << figure;
    EXPECT_GT(fs::file_size(out(figure + ".png")), 1000u) << figure;
  }
  // The paper's numbers in brackets beside torq's.
  EXPECT_TRUE(Contains(test::read_file(out("table2.md")), "[0.354 (7)]"));
  // table1 runs torq's own method beside Ipopt: a row per task and formulation, solved.
  const auto table1 = read_csv(out("table1.csv"));
  int torq_method_rows = 0;
  for (std::size_t r = 1; r < table1.size(); ++r)
    if (table1[r][column(table1, "solver")] == "torq") {
      ++torq_method_rows;
      EXPECT_EQ(table1[r][column(table1, "status")], "solved") << table1[r][column(table1, "run")];
    }
  EXPECT_EQ(torq_method_rows, 4);  // iiwa and ANYmal, both formulations
  for (std::size_t r = 1; r < table1.size(); ++r) {
    const std::string run = table1[r][column(table1, "run")];
    const json solution = json::parse(test::read_file(out(run + "/solution.json")));
    EXPECT_EQ(solution["solver"], table1[r][column(table1, "solver")]) << run;
    EXPECT_FALSE(Contains(test::read_file(out(run + "/task.yaml")), "physical")) << run;
  }
  EXPECT_TRUE(Contains(test::read_file(out("table1.md")), "| torq's method | torq | exact |"));
  EXPECT_TRUE(Contains(test::read_file(out("minimization.md")), "[3.567804e+04]"));
  // One progress line per run, with what is left.
  EXPECT_TRUE(Contains(result_.out, "0 left"));
  EXPECT_TRUE(Contains(result_.out, "left, about"));
}

void QuickExperiments::table2_numbers_are_those_of_its_runs() const {
  const auto csv = read_csv(out("table2.csv"));
  ASSERT_EQ(csv.size(), 5u);  // 20 and 10 Hz, forward and inverse
  for (std::size_t r = 1; r < csv.size(); ++r) {
    const json solution =
        json::parse(test::read_file(out(csv[r][column(csv, "run")] + "/solution.json")));
    EXPECT_EQ(csv[r][column(csv, "status")], solution["status"]);
    EXPECT_EQ(std::stoi(csv[r][column(csv, "iterations")]), solution["iterations"].get<int>());
    EXPECT_NEAR(std::stod(csv[r][column(csv, "solve_time_s")]),
                solution["solve_time_s"].get<double>(), 1e-4);
  }
  // The same solve by hand: the same iterations and objective.
  const std::string run = out("table2/runs/anymal_jump-10hz-inverse");
  const test::CliResult by_hand = run_torq({"solve", run + "/task.yaml", "--dynamics", "inverse",
                                            "--quiet", "--out", dir_->file("by-hand")});
  ASSERT_EQ(by_hand.exit_code, 0) << by_hand;
  const json mine = json::parse(test::read_file(dir_->file("by-hand/solution.json")));
  const json theirs = json::parse(test::read_file(run + "/solution.json"));
  EXPECT_EQ(mine["iterations"], theirs["iterations"]);
  EXPECT_EQ(mine["objective"], theirs["objective"]);
  EXPECT_EQ(mine["q"], theirs["q"]);
}

void QuickExperiments::rmse_of_each_rate_is_reported() const {
  const auto csv = read_csv(out("rmse.csv"));
  ASSERT_EQ(csv.size(), 9u);  // two studies x two rates x two formulations
  for (std::size_t r = 1; r < csv.size(); ++r) {
    if (csv[r][column(csv, "status")] == "solved") {
      EXPECT_GE(std::stod(csv[r][column(csv, "rmse_q_rad")]), 0.0);
    }
  }
}

void QuickExperiments::resume_completes_an_interrupted_sweep() const {
  // As a sweep killed during one run leaves it: its outputs half written, no record.
  const std::string killed = out("table2/runs/anymal_jump-20hz-forward");
  fs::remove(killed + "/run.json");
  fs::remove(killed + "/solution.json");
  const std::string kept = out("table2/runs/anymal_jump-10hz-inverse/solution.json");
  const auto kept_time = fs::last_write_time(kept);
  const test::CliResult resumed = run_torq({"experiment", "table2", "--quick", "--resume",
                                            "--tasks", dir_->file("tasks"), "--out", out()});
  ASSERT_EQ(resumed.exit_code, 0) << resumed;
  EXPECT_TRUE(Contains(resumed.out, "resume: 3 of 4 runs already on disk"));
  EXPECT_TRUE(Contains(resumed.out, "[4/4] anymal_jump-20hz-forward"));
  EXPECT_TRUE(fs::exists(killed + "/solution.json"));
  EXPECT_EQ(fs::last_write_time(kept), kept_time);
}

TEST(ExperimentCommand, QuickPresetOfEveryExperimentAndResume) {
  QuickExperiments sweep;
  sweep.run_all();
  ASSERT_TRUE(sweep.result_.exited && sweep.result_.exit_code == 0) << sweep.result_;
  {
    SCOPED_TRACE("files");
    sweep.writes_every_report_and_figure();
  }
  {
    SCOPED_TRACE("table2");
    sweep.table2_numbers_are_those_of_its_runs();
  }
  {
    SCOPED_TRACE("rmse");
    sweep.rmse_of_each_rate_is_reported();
  }
  {
    SCOPED_TRACE("resume");  // last: it changes the sweep's files
    sweep.resume_completes_an_interrupted_sweep();
  }
}

TEST(ExperimentCommand, BadCommandLines) {
  const test::ScratchDirectory dir;
  for (const auto& [arguments, message] :
       std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"experiment"}, "missing the experiment's name"},
           {{"experiment", "table3"}, "unknown experiment 'table3'"},
           {{"experiment", "table2", "--jobs", "0"}, "--jobs: expected a positive integer"},
           {{"experiment", "table2", "--trials", "x"}, "--trials: expected a positive integer"},
           {{"experiment", "table2", "--bogus"}, "unknown option '--bogus'"}}) {
    const test::CliResult result = run_torq(arguments);
    EXPECT_EQ(result.exit_code, 2) << result;
    EXPECT_TRUE(Contains(result.err, message));
  }
  const test::CliResult no_tasks =
      run_torq({"experiment", "table2", "--tasks", dir.file("none"), "--out", dir.file("out")});
  EXPECT_EQ(no_tasks.exit_code, 1) << no_tasks;
  EXPECT_TRUE(Contains(no_tasks.err, "--tasks"));
  EXPECT_FALSE(fs::exists(dir.file("out")));
  // A tasks folder without the ANYmal's task: named, and nothing written.
  fs::create_directories(dir.file("empty"));
  const test::CliResult missing =
      run_torq({"experiment", "table2", "--tasks", dir.file("empty"), "--out", dir.file("out")});
  EXPECT_EQ(missing.exit_code, 1) << missing;
  EXPECT_TRUE(Contains(missing.err, "anymal_jump.yaml: --tasks: expected this task file"));
  EXPECT_FALSE(fs::exists(dir.file("out")));
}

}  // namespace
}  // namespace torq
