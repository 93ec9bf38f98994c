#pragma once
// The runs of an experiment: each one a child process (torq solve, torq simulate), because
// MUMPS is not thread-safe and a crash must not end the sweep. N run at a time; a run that
// crashes or outlives its timeout is recorded with its status and the others go on; every
// run leaves DIR/run.json, so that an interrupted sweep resumes from the runs on disk.
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace torq::cli {

/// One run: a program and its arguments, and the directory that gets its output
/// (stdout.txt, stderr.txt, run.json, and whatever the program writes there).
struct RunSpec {
  std::string id;                    // unique in a sweep; names the run in progress lines
  std::vector<std::string> command;  // command[0] is the program's path
  std::filesystem::path directory;
  double timeout_s = 0;  // 0: none
};

/// How a run ended: "exited" (with exit_code), "crashed" (killed by `signal`, not by us),
/// "timed_out" (killed by the scheduler after timeout_s) or "not_started" (spawn failed).
struct RunRecord {
  std::string id;
  std::string status;
  int exit_code = -1;
  int signal = 0;
  double wall_time_s = 0;
  bool reused = false;  // read back from disk by --resume, not run now

  bool exited_with(int code) const { return status == "exited" && exit_code == code; }
};

struct SchedulerOptions {
  int jobs = 1;
  /// Skip the runs whose run.json says they ended by themselves or timed out; runs killed by
  /// a signal (a crash, or the kill of an interrupted sweep) and runs without a record run.
  bool resume = false;
  std::ostream* progress = nullptr;  // one line per finished run; none when null
};

/// Runs `runs` (ids unique), `options.jobs` at a time, and returns their records in the
/// order of `runs`. Never throws for a run that fails; throws InputError when a run's
/// directory cannot be created.
std::vector<RunRecord> run_all(const std::vector<RunSpec>& runs, const SchedulerOptions& options);

/// Whether --resume keeps a run with this record: one that ended by itself or ran into its
/// timeout (running it again would give the same). A crash may have been the kill of an
/// interrupted sweep.
bool reusable(const std::optional<RunRecord>& record);

/// The record in DIR/run.json, if there is a readable one.
std::optional<RunRecord> read_run_record(const std::filesystem::path& directory);

/// "3 m 20 s", "45 s", "1 h 05 m": a duration for progress lines.
std::string duration_text(double seconds);

}  // namespace torq::cli
