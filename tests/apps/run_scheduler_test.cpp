// The run scheduler of `torq experiment` on small shell commands: every way a child can end
// (exit codes, a crash, a timeout, a program that does not exist) is recorded and the
// others go on, N run at a time, and --resume reruns only what did not finish.
#include "run_scheduler.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <sstream>

#include "apps/cli_runner.hpp"

namespace torq::cli {
namespace {

RunSpec shell_run(const test::ScratchDirectory& dir, const std::string& id,
                  const std::string& script, double timeout_s = 0) {
  return {id, {"/bin/sh", "-c", script}, dir.file("runs/" + id), timeout_s};
}

TEST(RunScheduler, RecordsEveryWayARunEndsAndGoesOn) {
  const test::ScratchDirectory dir;
  const std::vector<RunSpec> runs{
      shell_run(dir, "ok", "echo hello"),
      shell_run(dir, "fails", "echo bad >&2; exit 3"),
      shell_run(dir, "crashes", "kill -SEGV $$"),
      shell_run(dir, "hangs", "exec sleep 30", 0.3),
      {"missing", {"/nonexistent/program"}, dir.file("runs/missing"), 0},
      shell_run(dir, "after", "exit 0"),
  };
  std::ostringstream progress;
  const std::vector<RunRecord> records = run_all(runs, {2, false, &progress});
  ASSERT_EQ(records.size(), runs.size());
  EXPECT_TRUE(records[0].exited_with(0));
  EXPECT_EQ(test::read_file(dir.file("runs/ok/stdout.txt")), "hello\n");
  EXPECT_TRUE(records[1].exited_with(3));
  EXPECT_EQ(test::read_file(dir.file("runs/fails/stderr.txt")), "bad\n");
  EXPECT_EQ(records[2].status, "crashed");
  EXPECT_EQ(records[2].signal, SIGSEGV);
  EXPECT_EQ(records[3].status, "timed_out");
  EXPECT_LT(records[3].wall_time_s, 5.0);
  // posix_spawn reports a missing program either at once or as the child's exit 127.
  EXPECT_TRUE(records[4].status == "not_started" || records[4].exited_with(127)) << records[4].status;
  EXPECT_TRUE(records[5].exited_with(0));
  for (const RunSpec& run : runs) {
    const std::optional<RunRecord> on_disk = read_run_record(run.directory);
    ASSERT_TRUE(on_disk) << run.id;
    EXPECT_EQ(on_disk->id, run.id);
  }
  // One progress line per run, the last with nothing left.
  std::istringstream lines(progress.str());
  std::string line, last;
  int count = 0;
  while (std::getline(lines, line)) {
    ++count;
    last = line;
  }
  EXPECT_EQ(count, 6) << progress.str();
  EXPECT_TRUE(test::Contains(last, "[6/6]"));
  EXPECT_TRUE(test::Contains(last, "0 left"));
  EXPECT_TRUE(test::Contains(progress.str(), "5 left, about"));
}

TEST(RunScheduler, RunsJobsAtATime) {
  const test::ScratchDirectory dir;
  std::vector<RunSpec> runs;
  for (int i = 0; i < 4; ++i) runs.push_back(shell_run(dir, "sleep" + std::to_string(i), "sleep 0.4"));
  const auto start = std::chrono::steady_clock::now();
  run_all(runs, {4, false, nullptr});
  const double parallel = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(parallel, 1.2);  // serially it would take 1.6 s
}

TEST(RunScheduler, ResumeRerunsOnlyTheRunsThatDidNotFinish) {
  const test::ScratchDirectory dir;
  const std::string counter = dir.file("count");
  // Each run appends its name to one file: what ran shows there.
  const std::vector<RunSpec> runs{
      shell_run(dir, "a", "echo a >> " + counter),
      shell_run(dir, "b", "echo b >> " + counter + "; exit 4"),
      shell_run(dir, "c", "echo c >> " + counter + "; kill -KILL $$"),
  };
  run_all(runs, {1, false, nullptr});
  EXPECT_EQ(test::read_file(counter), "a\nb\nc\n");
  std::filesystem::remove_all(runs[1].directory / "run.json");  // as if interrupted there

  std::ostringstream progress;
  const std::vector<RunRecord> records = run_all(runs, {1, true, &progress});
  EXPECT_EQ(test::read_file(counter), "a\nb\nc\nb\nc\n");
  EXPECT_TRUE(records[0].reused);
  EXPECT_TRUE(records[0].exited_with(0));
  EXPECT_FALSE(records[1].reused);
  EXPECT_TRUE(records[1].exited_with(4));
  EXPECT_EQ(records[2].status, "crashed");
  EXPECT_TRUE(test::Contains(progress.str(), "resume: 1 of 3 runs already on disk"));
}

TEST(RunScheduler, DurationText) {
  EXPECT_EQ(duration_text(4.4), "4 s");
  EXPECT_EQ(duration_text(200), "3 m 20 s");
  EXPECT_EQ(duration_text(3900), "1 h 05 m");
}

}  // namespace
}  // namespace torq::cli
