#pragma once
// Sweeps on a Slurm cluster (`torq experiment NAME --slurm`): the runs an experiment needs
// and does not have on disk go to Slurm as one job array, each array task running one run
// (`torq experiment --run-spec FILE`, which records it as the local scheduler does), and a
// follow-up job, started when the array has ended, runs the same experiment again. That one
// finds the runs on disk and either submits the next runs the experiment needs (its later
// phases: the simulation plays back plans the first array made) or, when none are
// missing, writes the report: the same report as the local scheduler writes from the same
// runs, since it is built from the same files.
#include <filesystem>
#include <iosfwd>
#include <stdexcept>
#include <string>
#include <vector>

#include "run_scheduler.hpp"

namespace torq::cli {

struct SlurmSettings {
  /// The command line of the follow-up job: this experiment again, with --slurm-continue.
  std::vector<std::string> follow_up;
  /// This process is a follow-up job: a run with a record is final, however it ended (it was
  /// submitted once), and a run submitted without leaving a record is reported not_started.
  bool continuation = false;
  bool resume = false;  // (first submission) skip the runs --resume would skip
  std::string torq;     // the binary the array tasks run
  std::string job_name = "torq";
};

/// Thrown by run_on_slurm once it has submitted runs: the process has nothing more to do.
class SlurmSubmitted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The records of `runs` when every one is on disk (see SlurmSettings); otherwise writes the
/// job array of the missing ones (run specs, array and follow-up scripts, the sbatch output)
/// into `directory`/batch-N, submits both jobs with sbatch and throws SlurmSubmitted saying
/// what it submitted. Throws InputError when sbatch is not found or refuses a job.
std::vector<RunRecord> run_on_slurm(const std::vector<RunSpec>& runs,
                                    const std::filesystem::path& directory,
                                    const SlurmSettings& settings, std::ostream* progress);

/// An array task: runs the run of the spec file (written by run_on_slurm) as the local
/// scheduler does (its directory gets stdout.txt, stderr.txt and run.json). Throws InputError
/// for a malformed spec file.
void run_spec_file(const std::string& path);

/// `text` quoted for a POSIX shell.
std::string shell_quoted(const std::string& text);

}  // namespace torq::cli
