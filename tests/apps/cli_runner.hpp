#pragma once
// Test helpers for the command line: run the built torq binary (TORQ_CLI) with its output
// captured, and scratch directories for the files it reads and writes.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace torq::test {

/// A fresh directory under the system temporary directory, removed with its contents.
class ScratchDirectory {
 public:
  ScratchDirectory() {
    std::string pattern =
        (std::filesystem::temp_directory_path() / "torq-cli-test-XXXXXX").string();
    if (!::mkdtemp(pattern.data())) throw std::runtime_error("cannot create a temporary directory");
    path_ = pattern;
  }
  ~ScratchDirectory() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchDirectory(const ScratchDirectory&) = delete;
  ScratchDirectory& operator=(const ScratchDirectory&) = delete;

  std::string file(const std::string& name) const { return (path_ / name).string(); }

  /// Writes `text` to the file `name` and returns its path.
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(file(name)) << text;
    return file(name);
  }

  /// The names of the entries, hidden ones included (a stray temporary file shows up).
  std::set<std::string> entries() const { return entries_of(path_.string()); }
  /// The same for any folder.
  static std::set<std::string> entries_of(const std::string& folder) {
    std::set<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(folder))
      names.insert(entry.path().filename().string());
    return names;
  }

 private:
  std::filesystem::path path_;
};

inline std::string read_file(const std::string& path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

/// How a run of torq ended.
struct CliResult {
  bool exited = false;  // false: killed by a signal (a crash)
  int exit_code = -1;
  int signal = 0;
  bool timed_out = false;  // killed by the runner after its time limit
  std::string out, err;
};

inline std::ostream& operator<<(std::ostream& os, const CliResult& r) {
  os << (r.timed_out ? "timed out, " : "")
     << (r.exited ? "exit " + std::to_string(r.exit_code) : "signal " + std::to_string(r.signal))
     << "\n--- stderr:\n"
     << r.err << "\n--- stdout (first 2000 characters):\n"
     << r.out.substr(0, 2000);
  return os;
}

/// A running TORQ_CLI with `arguments`: no shell, so no quoting, and the exit status is the
/// program's own (a crash is a signal, not a shell's 128 + n). Its output goes to files that
/// can be read while it runs.
class TorqProcess {
 public:
  /// `working_directory`: where it runs (empty: here).
  explicit TorqProcess(const std::vector<std::string>& arguments,
                       const std::string& working_directory = "")
      : out_path_(capture_.file("stdout")), err_path_(capture_.file("stderr")) {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out_path_.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err_path_.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (!working_directory.empty())
      posix_spawn_file_actions_addchdir_np(&actions, working_directory.c_str());
    std::vector<std::string> argv_strings{TORQ_CLI};
    argv_strings.insert(argv_strings.end(), arguments.begin(), arguments.end());
    std::vector<char*> argv;
    for (std::string& s : argv_strings) argv.push_back(s.data());
    argv.push_back(nullptr);
    const int spawn_error = ::posix_spawn(&pid_, TORQ_CLI, &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (spawn_error != 0) throw std::runtime_error(std::string("cannot run ") + TORQ_CLI);
  }
  ~TorqProcess() {
    if (!finished_) {
      ::kill(pid_, SIGKILL);
      reap();
    }
  }
  TorqProcess(const TorqProcess&) = delete;
  TorqProcess& operator=(const TorqProcess&) = delete;

  void send(int signal) const { ::kill(pid_, signal); }
  /// What it has written to its standard output so far.
  std::string output_so_far() const { return read_file(out_path_); }

  /// Waits for it to end; after `timeout_s` seconds (0: no limit) kills it (timed_out).
  CliResult wait(double timeout_s = 0) {
    CliResult result;
    const auto start = std::chrono::steady_clock::now();
    int status = 0;
    while (timeout_s > 0) {
      const pid_t done = ::waitpid(pid_, &status, WNOHANG);
      if (done == pid_) break;
      if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >
          timeout_s) {
        ::kill(pid_, SIGKILL);
        result.timed_out = true;
        timeout_s = 0;
        continue;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    if (timeout_s == 0) status = reap();
    finished_ = true;
    result.exited = WIFEXITED(status);
    result.exit_code = result.exited ? WEXITSTATUS(status) : -1;
    result.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
    result.out = read_file(out_path_);
    result.err = read_file(err_path_);
    return result;
  }

 private:
  int reap() const {
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    return status;
  }

  const ScratchDirectory capture_;
  const std::string out_path_, err_path_;
  pid_t pid_ = 0;
  bool finished_ = false;
};

/// Runs TORQ_CLI with `arguments` to its end.
inline CliResult run_torq(const std::vector<std::string>& arguments) {
  return TorqProcess(arguments).wait();
}

/// Passes if `text` contains `piece`; prints the text otherwise.
inline ::testing::AssertionResult Contains(const std::string& text, const std::string& piece) {
  if (text.find(piece) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << piece << "' not found in:\n" << text;
}

}  // namespace torq::test
