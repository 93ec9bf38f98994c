// `torq experiment --slurm` against a real single-node Slurm cluster that the test starts on
// localhost (Debian's slurm-wlm and munge: munged, slurmctld and slurmd with a configuration
// of its own in a scratch folder, on free ports) and stops: the sweep goes to sbatch as a job
// array and a follow-up job, and the report it writes is the one the local scheduler writes.
// Also, without a cluster: what a follow-up job does with runs that left no record, and the
// error when sbatch is not there.
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <pwd.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "apps/cli_runner.hpp"
#include "slurm_batch.hpp"
#include "torq/common/error.hpp"

extern char** environ;

namespace torq {
namespace {

namespace fs = std::filesystem;
using test::Contains;
using test::run_torq;

/// A port nobody listens on now (the kernel's choice for port 0).
int free_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t length = sizeof(address);
  ::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address));
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length);
  ::close(fd);
  return ntohs(address.sin_port);
}

/// Starts `argv` (found on PATH) with its output into `log`; 0 if it cannot be started.
pid_t start_program(const std::vector<std::string>& command, const std::string& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::vector<std::string> strings = command;
  std::vector<char*> argv;
  for (std::string& s : strings) argv.push_back(s.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int error = ::posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return error == 0 ? pid : 0;
}

/// The output of a short command (sinfo, squeue), or empty.
std::string output_of(const std::vector<std::string>& command, const std::string& log) {
  const pid_t pid = start_program(command, log);
  if (pid == 0) return {};
  int status = 0;
  ::waitpid(pid, &status, 0);
  return test::read_file(log);
}

/// munged, slurmctld and slurmd in `folder`, stopped on destruction. SLURM_CONF points the
/// clients (sbatch, and so torq) at it.
class LocalSlurmCluster {
 public:
  explicit LocalSlurmCluster(const test::ScratchDirectory& dir) : dir_(dir) {
    char host[256] = {};
    ::gethostname(host, sizeof(host) - 1);
    const passwd* account = ::getpwuid(::getuid());
    const std::string user = account ? account->pw_name : "root";
    const std::string folder = dir.file("slurm");
    for (const char* sub : {"", "/munge", "/state", "/spool"}) fs::create_directories(folder + sub);
    fs::permissions(folder + "/munge", fs::perms::owner_all);
    const std::string key = folder + "/munge/munge.key", socket = folder + "/munge/munge.socket";
    output_of({"mungekey", "--create", "--keyfile=" + key}, folder + "/mungekey.log");
    daemons_.push_back(start_program(
        {"munged", "--foreground", "--force", "--socket=" + socket, "--key-file=" + key,
         "--pid-file=" + folder + "/munge/munged.pid", "--log-file=" + folder + "/munge/munged.log",
         "--seed-file=" + folder + "/munge/munged.seed"},
        folder + "/munged.out"));
    std::ostringstream conf;
    conf << "ClusterName=torqtest\nSlurmctldHost=" << host << "(127.0.0.1)\n"
         << "SlurmUser=" << user << "\nSlurmdUser=" << user << "\n"
         << "SlurmctldPort=" << free_port() << "\nSlurmdPort=" << free_port() << "\n"
         << "AuthType=auth/munge\nCredType=cred/munge\nAuthInfo=socket=" << socket << "\n"
         << "StateSaveLocation=" << folder << "/state\nSlurmdSpoolDir=" << folder << "/spool\n"
         << "SlurmctldPidFile=" << folder << "/slurmctld.pid\nSlurmdPidFile=" << folder
         << "/slurmd.pid\nSlurmctldLogFile=" << folder << "/slurmctld.log\nSlurmdLogFile=" << folder
         << "/slurmd.log\n"
         << "ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\n"
         << "SchedulerType=sched/backfill\nSelectType=select/cons_tres\n"
         << "SelectTypeParameters=CR_Core\nReturnToService=2\nJobCompType=jobcomp/none\n"
         << "AccountingStorageType=accounting_storage/none\nJobAcctGatherType=jobacct_gather/none\n"
         << "MpiDefault=none\n"
         << "NodeName=" << host << " NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN\n"
         << "PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP\n";
    conf_ = dir.write("slurm/slurm.conf", conf.str());
    ::setenv("SLURM_CONF", conf_.c_str(), 1);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // munged's socket
    daemons_.push_back(start_program({"slurmctld", "-D", "-f", conf_}, folder + "/slurmctld.out"));
    daemons_.push_back(start_program({"slurmd", "-D", "-f", conf_}, folder + "/slurmd.out"));
    for (int attempt = 0; attempt < 150 && !ready_; ++attempt) {
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      ready_ = output_of({"sinfo", "-h", "-o", "%T"}, folder + "/sinfo.out").find("idle") !=
               std::string::npos;
    }
  }
  ~LocalSlurmCluster() {
    for (pid_t pid : daemons_)
      if (pid > 0) ::kill(pid, SIGTERM);
    for (pid_t pid : daemons_)
      if (pid > 0) ::waitpid(pid, nullptr, 0);
    ::unsetenv("SLURM_CONF");
  }
  bool ready() const { return ready_; }
  std::string logs() const {
    std::string text;
    for (const char* log : {"munged.out", "slurmctld.out", "slurmd.out", "sinfo.out"})
      text += std::string("--- ") + log + "\n" + test::read_file(dir_.file("slurm/") + log);
    return text;
  }

 private:
  const test::ScratchDirectory& dir_;
  std::string conf_;
  std::vector<pid_t> daemons_;
  bool ready_ = false;
};

/// The shipped ANYmal jump made smaller, as the experiments' own test makes it: 1 s, the
/// clearance on the base alone.
void write_smaller_anymal_jump(const test::ScratchDirectory& dir) {
  std::string text = test::read_file(std::string(TORQ_SOURCE_DIR) + "/tasks/anymal_jump.yaml");
  auto replace = [&text](const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  replace("duration: 2.0", "duration: 1.0");
  replace("clearance: {links: all", "clearance: {links: [base]");
  for (int foot = 0; foot < 4; ++foot)
    replace("stance: [[0.0, 1.0], [1.2, 2.0]]", "stance: [[0.0, 0.4], [0.6, 1.0]]");
  fs::create_directories(dir.file("tasks"));
  dir.write("tasks/anymal_jump.yaml", text);
}

/// The CSV's rows without the columns of wall-clock times, which no two runs share.
std::vector<std::string> rows_without_times(const std::string& path) {
  std::vector<std::string> rows;
  std::istringstream text(test::read_file(path));
  std::vector<bool> keep;
  for (std::string line; std::getline(text, line);) {
    std::vector<std::string> cells;
    std::istringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    if (keep.empty())
      for (const std::string& name : cells) keep.push_back(name != "solve_time_s");
    std::string kept;
    for (std::size_t i = 0; i < cells.size(); ++i)
      if (i < keep.size() && keep[i]) kept += cells[i] + ",";
    rows.push_back(kept);
  }
  return rows;
}

TEST(ExperimentOnSlurm, Table2OnASingleNodeClusterWritesTheReportTheLocalSchedulerWrites) {
  test::ScratchDirectory dir;
  write_smaller_anymal_jump(dir);
  LocalSlurmCluster cluster(dir);
  ASSERT_TRUE(cluster.ready()) << "the local Slurm cluster did not start\n" << cluster.logs();

  const test::CliResult submitted =
      run_torq({"experiment", "table2", "--quick", "--slurm", "--tasks", dir.file("tasks"), "--out",
                dir.file("slurm-out")});
  ASSERT_EQ(submitted.exit_code, 0) << submitted;
  EXPECT_TRUE(Contains(submitted.out, "submitted 4 of 4 runs as Slurm array job")) << submitted;
  EXPECT_FALSE(fs::exists(dir.file("slurm-out/table2.csv")));  // not until the jobs have run
  const std::string batch = dir.file("slurm-out/table2/slurm/batch-0");
  EXPECT_TRUE(Contains(test::read_file(batch + "/array.sh"), "#SBATCH --array=0-3"));
  EXPECT_TRUE(Contains(test::read_file(batch + "/follow-up.sh"), "'--slurm-continue'"));

  const test::CliResult local =
      run_torq({"experiment", "table2", "--quick", "--jobs", "2", "--tasks", dir.file("tasks"),
                "--out", dir.file("local-out")});
  ASSERT_EQ(local.exit_code, 0) << local;

  // The follow-up job writes the report once the array has ended.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(6);
  while (!fs::exists(dir.file("slurm-out/table2.md")) &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::seconds(1));
  ASSERT_TRUE(fs::exists(dir.file("slurm-out/table2.md")))
      << "no report from the follow-up job\n"
      << test::read_file(batch + "/follow-up.log") << test::read_file(batch + "/array-0.log")
      << cluster.logs();
  EXPECT_TRUE(Contains(test::read_file(batch + "/follow-up.log"), "wrote "));
  for (const char* run : {"anymal_jump-10hz-inverse", "anymal_jump-20hz-forward"}) {
    const std::string folder = dir.file("slurm-out/table2/runs/") + run;
    EXPECT_TRUE(fs::exists(folder + "/solution.json")) << run;
    EXPECT_TRUE(fs::exists(folder + "/slurm_job.txt")) << run;
  }
  const std::vector<std::string> on_slurm = rows_without_times(dir.file("slurm-out/table2.csv"));
  const std::vector<std::string> on_this_machine =
      rows_without_times(dir.file("local-out/table2.csv"));
  EXPECT_EQ(on_slurm, on_this_machine);
  EXPECT_EQ(on_slurm.size(), 5u);  // header, 2 rates x 2 formulations
}

TEST(ExperimentOnSlurm, AFollowUpJobReportsASubmittedRunThatLeftNoRecord) {
  test::ScratchDirectory dir;
  const fs::path run_directory = dir.file("runs/lost");
  fs::create_directories(run_directory);
  dir.write("runs/lost/slurm_job.txt", "7_0\n");
  cli::SlurmSettings settings;
  settings.continuation = true;
  const std::vector<cli::RunRecord> records = cli::run_on_slurm(
      {{"lost", {"/bin/true"}, run_directory, 0}}, dir.file("slurm"), settings, nullptr);
  ASSERT_EQ(records.size(), 1u);
  EXPECT_EQ(records[0].status, "not_started");
  EXPECT_FALSE(fs::exists(dir.file("slurm")));  // nothing submitted
}

TEST(ExperimentOnSlurm, WithoutSbatchOnThePathSubmittingIsBadInput) {
  test::ScratchDirectory dir;
  const char* path = std::getenv("PATH");
  const std::string saved = path ? path : "";
  ::setenv("PATH", dir.file("empty").c_str(), 1);
  cli::SlurmSettings settings;
  settings.torq = "/bin/true";
  try {
    cli::run_on_slurm({{"run", {"/bin/true"}, dir.file("runs/run"), 0}}, dir.file("slurm"),
                      settings, nullptr);
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& error) {
    EXPECT_TRUE(Contains(error.what(), "sbatch not found on PATH")) << error.what();
  }
  ::setenv("PATH", saved.c_str(), 1);
}

}  // namespace
}  // namespace torq
