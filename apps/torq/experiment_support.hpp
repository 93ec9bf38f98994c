#pragma once
// What the experiments of `torq experiment` share: where they write, the solve runs they
// make (a task file derived from a shipped one, run by `torq solve` in its own directory),
// the numbers read back from the files the runs wrote, and the report's text (CSV,
// Markdown tables with the paper's numbers in brackets).
#include <algorithm>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "run_scheduler.hpp"
#include "slurm_batch.hpp"
#include "torq/io/json.hpp"

namespace torq::cli {

/// The settings every experiment runs with.
struct ExperimentContext {
  std::string name;                       // table1, table2, rmse, minimization, simulation
  std::filesystem::path out;              // DIR: DIR/NAME.csv, DIR/NAME.md, DIR/NAME/runs/...
  std::filesystem::path tasks;            // the shipped task files (tasks/)
  std::string torq;                       // the torq binary the runs execute
  int trials = 10;                        // repetitions of each timed run; the minimum time counts
  std::vector<std::string> table1_tasks;  // table1's tasks; empty: all three
  bool quick = false;
  double timeout_s = 0;  // per run; 0: the experiment's default
  SchedulerOptions scheduler;
  /// Set: the runs go to Slurm (slurm_batch.hpp) instead of the local scheduler.
  std::optional<SlurmSettings> slurm;

  std::filesystem::path runs_directory() const { return out / name / "runs"; }
  std::filesystem::path slurm_directory() const { return out / name / "slurm"; }
};

/// A task derived from a shipped one: the file's YAML with the rate, the cost or the
/// clearance replaced (a relative URDF path made absolute, so that the copy loads anywhere).
struct TaskVariant {
  std::string task;                 // the shipped file's stem: anymal_jump, ...
  std::optional<double> rate;       // Hz
  std::optional<std::string> cost;  // none | effort
  bool without_clearance = false;   // the paper's problem: `clearance: none`
};

/// The shipped task without its ground clearance: the paper's problem.
inline TaskVariant paper_problem(std::string task) { return {std::move(task), {}, {}, true}; }

/// Ipopt's CPU-time limit for one solve: 600 s, 30 s with --quick (which then reports the
/// status time_limit rather than waiting for a slow solve).
inline double solve_time_limit(const ExperimentContext& context, double full = 600) {
  return context.quick ? 30 : full;
}
/// --quick's cap on the effort-minimizing solves, which take hundreds of iterations (tens of
/// seconds to minutes each at 10-30 Hz): 20 iterations, so that the preset stays at a minute
/// and shows their status (iteration_limit) instead of a result.
inline std::vector<std::string> quick_iteration_cap(const ExperimentContext& context) {
  if (!context.quick) return {};
  return {"--max-iterations", "20"};
}

/// The wall-clock limit of a run whose solve stops itself after `max_time` CPU seconds: twice
/// that and a minute, for a machine whose cores are shared.
inline double run_timeout(double max_time) { return 2 * max_time + 60; }

/// Writes the variant's task file to `path` (throws InputError naming the shipped file when it
/// cannot be read).
void write_task_variant(const ExperimentContext& context, const TaskVariant& variant,
                        const std::filesystem::path& path);

/// A `torq solve` run of the variant: its task.yaml written into DIR/NAME/runs/ID, solved with
/// `--dynamics DYNAMICS --quiet` and `extra` options into the same directory.
RunSpec solve_run(const ExperimentContext& context, const std::string& id,
                  const TaskVariant& variant, const std::string& dynamics,
                  const std::vector<std::string>& extra, double timeout_s);

/// What a solve run left: its record, and from its solution.json the status, counts, times
/// and the per-iteration log. `solution` is empty when the run wrote none.
struct SolveOutcome {
  RunRecord record;
  std::filesystem::path directory;
  std::optional<io::Json> solution;

  bool solved() const;
  /// "solved", the solution's status, or the run's (crashed, timed_out, ...).
  std::string status() const;
  int iterations() const;
  double solve_time_s() const;
  double objective() const;
};

std::vector<SolveOutcome> read_outcomes(const std::vector<RunSpec>& runs,
                                        const std::vector<RunRecord>& records);

/// Runs `runs` with the local scheduler, or on Slurm (which throws SlurmSubmitted while runs
/// are missing), with the context's options; the records in the order of `runs`.
std::vector<RunRecord> run_sweep(const ExperimentContext& context,
                                 const std::vector<RunSpec>& runs);

/// Schedules `runs` with the context's options (run_sweep) and reads back what they left.
std::vector<SolveOutcome> run_solves(const ExperimentContext& context,
                                     const std::vector<RunSpec>& runs);

/// The trials of one configuration: solved when any trial solved; the minimum solve time over
/// the solved trials (the paper's rule: timing noise is only ever positive; over all trials
/// when none solved); the iterations of the first solved trial (a solve is deterministic, so
/// all trials agree).
struct TrialSummary {
  std::string status;
  int iterations = -1;
  double min_time_s = 0;
  const SolveOutcome* first = nullptr;  // the trial whose solution the report links to
  bool solved() const { return status == "solved"; }
  double time_per_iteration_s() const { return min_time_s / std::max(1, iterations); }
};
TrialSummary summarize_trials(const std::vector<const SolveOutcome*>& trials);

/// "1.234 (12)": a time and its iterations, or the status of a configuration that did not
/// solve.
std::string time_and_iterations(const TrialSummary& summary, int digits = 3);

/// Fixed-point text with `digits` decimals; "—" for NaN.
std::string fixed(double value, int digits);
/// Scientific text with `digits` decimals.
std::string scientific(double value, int digits);
/// A path relative to DIR, for the report's links.
std::string relative_to_out(const ExperimentContext& context, const std::filesystem::path& path);

/// A CSV file: a header and rows of cells (a cell with a comma or quote is quoted).
class CsvTable {
 public:
  explicit CsvTable(std::vector<std::string> header) : rows_{std::move(header)} {}
  void add(std::vector<std::string> row) { rows_.push_back(std::move(row)); }
  std::string text() const;

 private:
  std::vector<std::vector<std::string>> rows_;
};

/// A Markdown table.
std::string markdown_table(const std::vector<std::string>& header,
                           const std::vector<std::vector<std::string>>& rows);

/// Writes DIR/NAME.csv and DIR/NAME.md (atomically) and prints where they are.
void write_report(const ExperimentContext& context, const CsvTable& csv,
                  const std::string& markdown);

/// The header every report starts with: the experiment, the preset, the machine, the commit
/// (when the tasks directory is in a git checkout) and the date.
std::string report_preamble(const ExperimentContext& context, const std::string& title);

}  // namespace torq::cli
