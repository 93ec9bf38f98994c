#include "run_scheduler.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <deque>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <system_error>
#include <thread>

#include "torq/common/error.hpp"
#include "torq/io/json.hpp"

extern char** environ;

namespace torq::cli {
namespace {

using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

constexpr const char* kRecordFile = "run.json";

struct RunningChild {
  std::size_t index = 0;
  pid_t pid = 0;
  Clock::time_point start;
  bool killed_for_timeout = false;
};

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

void write_record(const RunSpec& run, const RunRecord& record) {
  io::Json json;
  json["id"] = record.id;
  json["command"] = run.command;
  json["status"] = record.status;
  json["exit_code"] = record.exit_code;
  json["signal"] = record.signal;
  json["wall_time_s"] = record.wall_time_s;
  io::write_file_atomically((run.directory / kRecordFile).string(), io::to_text(json));
}

/// Starts the run with stdin from /dev/null and stdout, stderr into its directory; 0 when
/// the program cannot be started.
pid_t spawn(const RunSpec& run) {
  const std::string out = (run.directory / "stdout.txt").string();
  const std::string err = (run.directory / "stderr.txt").string();
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<std::string> strings = run.command;
  std::vector<char*> argv;
  for (std::string& s : strings) argv.push_back(s.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int error = ::posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return error == 0 ? pid : 0;
}

RunRecord record_of_wait_status(const RunSpec& run, const RunningChild& child, int status) {
  RunRecord record;
  record.id = run.id;
  record.wall_time_s = seconds_since(child.start);
  if (child.killed_for_timeout) {
    record.status = "timed_out";
    record.signal = SIGKILL;
  } else if (WIFEXITED(status)) {
    record.status = "exited";
    record.exit_code = WEXITSTATUS(status);
  } else {
    record.status = "crashed";
    record.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  }
  return record;
}

std::string outcome_text(const RunRecord& record) {
  if (record.status == "exited") return "exit " + std::to_string(record.exit_code);
  if (record.status == "crashed") return "crashed (signal " + std::to_string(record.signal) + ")";
  return record.status == "timed_out" ? "timed out" : "could not be started";
}

class ProgressReporter {
 public:
  ProgressReporter(std::ostream* out, std::size_t total, int jobs)
      : out_(out), total_(total), jobs_(jobs) {}

  void skipped(std::size_t count) {
    done_ += count;
    if (out_ && count > 0)
      *out_ << "resume: " << count << " of " << total_ << " runs already on disk\n" << std::flush;
  }

  void finished(const RunRecord& record) {
    ++done_;
    ++measured_;
    measured_time_s_ += record.wall_time_s;
    if (!out_) return;
    const std::size_t left = total_ - done_;
    *out_ << "[" << done_ << "/" << total_ << "] " << record.id << ": " << outcome_text(record)
          << " in " << std::fixed << std::setprecision(1) << record.wall_time_s << " s"
          << std::defaultfloat << "; " << left << " left";
    if (left > 0) {
      // The mean run so far, `jobs_` at a time.
      const double estimate = measured_time_s_ / static_cast<double>(measured_) *
                              static_cast<double>(left) / static_cast<double>(jobs_);
      *out_ << ", about " << duration_text(estimate);
    }
    *out_ << "\n" << std::flush;
  }

 private:
  std::ostream* out_;
  std::size_t total_, done_ = 0, measured_ = 0;
  int jobs_;
  double measured_time_s_ = 0;
};

}  // namespace

std::string duration_text(double seconds) {
  const long total = std::lround(std::max(0.0, seconds));
  std::ostringstream text;
  if (total < 60) {
    text << total << " s";
  } else if (total < 3600) {
    text << total / 60 << " m " << std::setw(2) << std::setfill('0') << total % 60 << " s";
  } else {
    text << total / 3600 << " h " << std::setw(2) << std::setfill('0') << (total % 3600) / 60
         << " m";
  }
  return text.str();
}

bool reusable(const std::optional<RunRecord>& record) {
  return record && (record->status == "exited" || record->status == "timed_out");
}

std::optional<RunRecord> read_run_record(const fs::path& directory) {
  const fs::path path = directory / kRecordFile;
  if (!fs::exists(path)) return std::nullopt;
  try {
    const io::Json json = io::read_json_file(path.string());
    RunRecord record;
    record.id = json.at("id").get<std::string>();
    record.status = json.at("status").get<std::string>();
    record.exit_code = json.at("exit_code").get<int>();
    record.signal = json.at("signal").get<int>();
    record.wall_time_s = json.at("wall_time_s").get<double>();
    return record;
  } catch (const std::exception&) {
    return std::nullopt;  // a damaged record: the run is done again
  }
}

std::vector<RunRecord> run_all(const std::vector<RunSpec>& runs, const SchedulerOptions& options) {
  std::vector<RunRecord> records(runs.size());
  std::deque<std::size_t> pending;
  std::size_t skipped = 0;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    std::optional<RunRecord> old =
        options.resume ? read_run_record(runs[i].directory) : std::nullopt;
    if (reusable(old) && old->id == runs[i].id) {
      records[i] = *old;
      records[i].reused = true;
      ++skipped;
    } else {
      pending.push_back(i);
    }
  }
  ProgressReporter progress(options.progress, runs.size(), std::max(1, options.jobs));
  progress.skipped(skipped);

  std::vector<RunningChild> running;
  while (!pending.empty() || !running.empty()) {
    while (!pending.empty() && static_cast<int>(running.size()) < std::max(1, options.jobs)) {
      const std::size_t i = pending.front();
      pending.pop_front();
      const RunSpec& run = runs[i];
      std::error_code error;
      fs::create_directories(run.directory, error);
      if (error)
        throw InputError(run.directory.string() +
                         ": cannot create the run's directory: " + error.message());
      fs::remove(run.directory / kRecordFile, error);  // no stale record while it runs
      RunningChild child{i, spawn(run), Clock::now(), false};
      if (child.pid == 0) {
        records[i] = {run.id, "not_started", -1, 0, 0, false};
        write_record(run, records[i]);
        progress.finished(records[i]);
        continue;
      }
      running.push_back(child);
    }
    bool any_ended = false;
    for (auto it = running.begin(); it != running.end();) {
      int status = 0;
      const pid_t ended = ::waitpid(it->pid, &status, WNOHANG);
      if (ended == it->pid || (ended < 0 && errno != EINTR)) {
        const RunSpec& run = runs[it->index];
        records[it->index] = record_of_wait_status(run, *it, status);
        write_record(run, records[it->index]);
        progress.finished(records[it->index]);
        it = running.erase(it);
        any_ended = true;
        continue;
      }
      const double timeout = runs[it->index].timeout_s;
      if (timeout > 0 && !it->killed_for_timeout && seconds_since(it->start) > timeout) {
        ::kill(it->pid, SIGKILL);
        it->killed_for_timeout = true;
      }
      ++it;
    }
    if (!any_ended) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return records;
}

}  // namespace torq::cli
