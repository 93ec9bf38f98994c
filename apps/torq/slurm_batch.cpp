#include "slurm_batch.hpp"

#include <cstdlib>
#include <fstream>
#include <ostream>
#include <sstream>
#include <system_error>

#include "torq/common/error.hpp"
#include "torq/io/json.hpp"

namespace torq::cli {
namespace {

namespace fs = std::filesystem;

// In a run's directory: the array job and task it was submitted as. A follow-up job that
// finds it without a run.json knows the run was lost (a node failure, a cancelled job).
constexpr const char* kSubmittedMarker = "slurm_job.txt";

/// The program's path from PATH, or empty.
std::string find_program(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::istringstream folders(path ? path : "/usr/local/bin:/usr/bin:/bin");
  for (std::string folder; std::getline(folders, folder, ':');) {
    const fs::path candidate = fs::path(folder.empty() ? "." : folder) / name;
    std::error_code error;
    if (fs::is_regular_file(candidate, error) &&
        (fs::status(candidate, error).permissions() & fs::perms::owner_exec) != fs::perms::none)
      return candidate.string();
  }
  return {};
}

/// Runs `sbatch --parsable ARGUMENTS...` (its output into `directory`) and returns the job id.
std::string submit(const std::vector<std::string>& arguments, const fs::path& directory) {
  const std::string sbatch = find_program("sbatch");
  if (sbatch.empty())
    throw InputError("--slurm: sbatch not found on PATH (Slurm's client, Debian: slurm-client)");
  RunSpec spec{directory.filename().string(), {sbatch, "--parsable"}, directory, 120};
  spec.command.insert(spec.command.end(), arguments.begin(), arguments.end());
  const std::vector<RunRecord> records = run_all({spec}, SchedulerOptions{});
  std::ifstream out(directory / "stdout.txt"), err(directory / "stderr.txt");
  std::string id, message((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
  std::getline(out, id);
  id = id.substr(0, id.find(';'));  // "id;cluster" on a federation
  if (!records.front().exited_with(0) || id.empty() ||
      id.find_first_not_of("0123456789") != std::string::npos)
    throw InputError("--slurm: sbatch refused the job (" + (directory / "stderr.txt").string() +
                     "): " + message);
  return id;
}

void write_text(const fs::path& path, const std::string& text) {
  io::write_file_atomically(path.string(), text);
}

std::string command_text(const std::vector<std::string>& command) {
  std::string text;
  for (const std::string& word : command) {
    if (!text.empty()) text += ' ';
    text += shell_quoted(word);
  }
  return text;
}

}  // namespace

std::string shell_quoted(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) {
    if (c == '\'')
      quoted += "'\\''";  // end the quote, an escaped quote, quote again
    else
      quoted += c;
  }
  quoted += '\'';
  return quoted;
}

std::vector<RunRecord> run_on_slurm(const std::vector<RunSpec>& runs, const fs::path& directory,
                                    const SlurmSettings& settings, std::ostream* progress) {
  std::vector<RunRecord> records(runs.size());
  std::vector<std::size_t> missing;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::optional<RunRecord> record = read_run_record(runs[i].directory);
    const bool on_disk = record && record->id == runs[i].id;
    if (on_disk && (settings.continuation || (settings.resume && reusable(record)))) {
      records[i] = *record;
      records[i].reused = true;
    } else if (settings.continuation && fs::exists(runs[i].directory / kSubmittedMarker)) {
      records[i] = {runs[i].id, "not_started", -1, 0, 0, false};  // submitted, never recorded
      if (progress) *progress << runs[i].id << ": submitted to Slurm but left no record\n";
    } else {
      missing.push_back(i);
    }
  }
  if (missing.empty()) return records;

  // batch-N: the first number not taken, so that every submission keeps its files.
  int number = 0;
  while (fs::exists(directory / ("batch-" + std::to_string(number)))) ++number;
  const fs::path batch = directory / ("batch-" + std::to_string(number));
  std::error_code error;
  fs::create_directories(batch, error);
  if (error)
    throw InputError(batch.string() +
                     ": cannot create the Slurm batch's folder: " + error.message());
  for (std::size_t task = 0; task < missing.size(); ++task) {
    const RunSpec& run = runs[missing[task]];
    io::Json spec;
    spec["id"] = run.id;
    spec["command"] = run.command;
    spec["directory"] = fs::absolute(run.directory).string();
    spec["timeout_s"] = run.timeout_s;
    write_text(batch / ("run-" + std::to_string(task) + ".json"), io::to_text(spec));
  }
  // Streams, not "literal" + string: GCC 12 warns falsely (-Wrestrict) on the latter.
  const std::string batch_path = fs::absolute(batch).string();
  std::ostringstream array_script, follow_up_script;
  array_script << "#!/bin/sh\n"
               << "# torq experiment: one run per array task (" << missing.size() << " runs).\n"
               << "#SBATCH --job-name=" << settings.job_name << "\n"
               << "#SBATCH --array=0-" << missing.size() - 1 << "\n"
               << "#SBATCH --ntasks=1\n"
               << "#SBATCH --cpus-per-task=1\n"
               << "#SBATCH --output=" << batch_path << "/array-%a.log\n"
               << "exec " << shell_quoted(settings.torq) << " experiment --run-spec "
               << shell_quoted(batch_path) << "/run-\"$SLURM_ARRAY_TASK_ID\".json\n";
  follow_up_script << "#!/bin/sh\n"
                   << "# torq experiment: when the array has ended, the sweep goes on (the next "
                      "runs, or the report).\n"
                   << "#SBATCH --job-name=" << settings.job_name << "-continue\n"
                   << "#SBATCH --ntasks=1\n"
                   << "#SBATCH --output=" << batch_path << "/follow-up.log\n"
                   << "exec " << command_text(settings.follow_up) << "\n";
  write_text(batch / "array.sh", array_script.str());
  write_text(batch / "follow-up.sh", follow_up_script.str());

  const std::string array_job = submit({(batch / "array.sh").string()}, batch / "submit-array");
  for (std::size_t task = 0; task < missing.size(); ++task) {
    const RunSpec& run = runs[missing[task]];
    fs::create_directories(run.directory, error);
    fs::remove(run.directory / "run.json", error);  // no stale record while it waits
    write_text(run.directory / kSubmittedMarker, array_job + "_" + std::to_string(task) + "\n");
  }
  const std::string follow_up_job =
      submit({"--dependency=afterany:" + array_job, (batch / "follow-up.sh").string()},
             batch / "submit-follow-up");
  throw SlurmSubmitted("submitted " + std::to_string(missing.size()) + " of " +
                       std::to_string(runs.size()) + " runs as Slurm array job " + array_job +
                       " (" + (batch / "array.sh").string() + "); job " + follow_up_job +
                       " goes on when they end (" + (batch / "follow-up.log").string() + ")");
}

void run_spec_file(const std::string& path) {
  const io::Json json = io::read_json_file(path);
  const io::JsonLocation where(path);
  RunSpec spec;
  try {
    spec.id = json.at("id").get<std::string>();
    spec.command = json.at("command").get<std::vector<std::string>>();
    spec.directory = json.at("directory").get<std::string>();
    spec.timeout_s = json.at("timeout_s").get<double>();
  } catch (const std::exception& e) {
    where.fail(std::string("expected a run spec {id, command, directory, timeout_s}: ") + e.what());
  }
  if (spec.command.empty()) where.key("command").fail("expected a program and its arguments");
  run_all({spec}, SchedulerOptions{});
}

}  // namespace torq::cli
