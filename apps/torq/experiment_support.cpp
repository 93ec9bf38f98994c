#include "experiment_support.hpp"

#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <thread>

#include "torq/common/error.hpp"

namespace torq::cli {
namespace fs = std::filesystem;

void write_task_variant(const ExperimentContext& context, const TaskVariant& variant,
                        const fs::path& path) {
  const fs::path shipped = context.tasks / (variant.task + ".yaml");
  YAML::Node root;
  try {
    root = YAML::LoadFile(shipped.string());
  } catch (const YAML::Exception& e) {
    throw InputError(shipped.string() + ": cannot read the task file (--tasks): " + e.what());
  }
  if (variant.rate) root["rate"] = *variant.rate;
  if (variant.cost) root["cost"] = *variant.cost;
  if (variant.without_clearance) root["clearance"] = "none";
  // The runs name their solver and its options on the command line, as the paper's
  // comparison needs them: a shipped file's choice for everyday use (TALOS: torq's method
  // with the physical scaling) is not carried into them.
  if (YAML::Node solver = root["solver"]; solver && solver.IsMap())
    for (const char* key : {"solver", "scaling"}) solver.remove(key);
  for (const char* key : {"model", "srdf"}) {
    YAML::Node robot = root["robot"];
    if (!robot || !robot.IsMap() || !robot[key]) continue;
    const fs::path file = robot[key].as<std::string>();
    if (file.is_relative() && fs::exists(shipped.parent_path() / file))
      robot[key] = fs::absolute(shipped.parent_path() / file).string();
  }
  YAML::Emitter emitter;
  emitter << root;
  io::write_file_atomically(path.string(), std::string("# derived from ") + shipped.string() +
                                               " by torq experiment " + context.name + "\n" +
                                               emitter.c_str() + "\n");
}

RunSpec solve_run(const ExperimentContext& context, const std::string& id,
                  const TaskVariant& variant, const std::string& dynamics,
                  const std::vector<std::string>& extra, double timeout_s) {
  const fs::path directory = context.runs_directory() / id;
  fs::create_directories(directory);
  write_task_variant(context, variant, directory / "task.yaml");
  std::vector<std::string> command{
      context.torq, "solve", (directory / "task.yaml").string(), "--dynamics", dynamics, "--quiet",
      "--out", directory.string(),
      // One thread, as the paper's times were taken; `--jobs` runs solves side by side.
      "--threads", "1"};
  command.insert(command.end(), extra.begin(), extra.end());
  return {id, command, directory, context.timeout_s > 0 ? context.timeout_s : timeout_s};
}

bool SolveOutcome::solved() const {
  return solution && solution->value("status", std::string()) == "solved";
}

std::string SolveOutcome::status() const {
  if (solution && record.status == "exited") return solution->value("status", std::string("?"));
  if (record.status == "exited") return "exit " + std::to_string(record.exit_code);
  return record.status;
}

int SolveOutcome::iterations() const { return solution ? solution->value("iterations", -1) : -1; }

double SolveOutcome::solve_time_s() const {
  return solution ? solution->value("solve_time_s", std::nan("")) : std::nan("");
}

double SolveOutcome::objective() const {
  if (!solution || !(*solution)["objective"].is_number()) return std::nan("");
  return (*solution)["objective"].get<double>();
}

std::vector<SolveOutcome> read_outcomes(const std::vector<RunSpec>& runs,
                                        const std::vector<RunRecord>& records) {
  std::vector<SolveOutcome> outcomes;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    SolveOutcome outcome{records[i], runs[i].directory, std::nullopt};
    const fs::path solution = runs[i].directory / "solution.json";
    // Only a run that ended by itself wrote its solution now (a resumed one: before).
    if (records[i].status == "exited" && fs::exists(solution)) {
      try {
        outcome.solution = io::read_json_file(solution.string());
      } catch (const InputError&) {
      }
    }
    outcomes.push_back(std::move(outcome));
  }
  return outcomes;
}

std::vector<RunRecord> run_sweep(const ExperimentContext& context,
                                 const std::vector<RunSpec>& runs) {
  if (!context.slurm) return run_all(runs, context.scheduler);
  SlurmSettings settings = *context.slurm;
  settings.resume = context.scheduler.resume;
  settings.job_name = "torq-" + context.name;
  return run_on_slurm(runs, context.slurm_directory(), settings, context.scheduler.progress);
}

std::vector<SolveOutcome> run_solves(const ExperimentContext& context,
                                     const std::vector<RunSpec>& runs) {
  return read_outcomes(runs, run_sweep(context, runs));
}

TrialSummary summarize_trials(const std::vector<const SolveOutcome*>& trials) {
  TrialSummary summary;
  summary.min_time_s = std::nan("");
  for (const SolveOutcome* trial : trials) {
    if (!summary.first) {
      summary.first = trial;
      summary.status = trial->status();
      summary.iterations = trial->iterations();
    }
    if (!trial->solved()) {
      // Until a trial solves, the time is that of the unsolved runs (a time limit, say).
      if (summary.status != "solved" && !std::isnan(trial->solve_time_s()) &&
          (std::isnan(summary.min_time_s) || trial->solve_time_s() < summary.min_time_s))
        summary.min_time_s = trial->solve_time_s();
      continue;
    }
    if (summary.status != "solved") {
      summary.min_time_s = std::nan("");
      summary.first = trial;
      summary.status = "solved";
      summary.iterations = trial->iterations();
    }
    if (std::isnan(summary.min_time_s) || trial->solve_time_s() < summary.min_time_s)
      summary.min_time_s = trial->solve_time_s();
  }
  return summary;
}

std::string time_and_iterations(const TrialSummary& summary, int digits) {
  if (!summary.solved()) return summary.status.empty() ? "—" : summary.status;
  return fixed(summary.min_time_s, digits) + " (" + std::to_string(summary.iterations) + ")";
}

std::string fixed(double value, int digits) {
  if (std::isnan(value)) return "—";
  std::ostringstream text;
  text << std::fixed << std::setprecision(digits) << value;
  return text.str();
}

std::string scientific(double value, int digits) {
  if (std::isnan(value)) return "—";
  std::ostringstream text;
  text << std::scientific << std::setprecision(digits) << value;
  return text.str();
}

std::string relative_to_out(const ExperimentContext& context, const fs::path& path) {
  return fs::relative(path, context.out).generic_string();
}

std::string CsvTable::text() const {
  std::ostringstream out;
  for (const auto& row : rows_) {
    for (std::size_t i = 0; i < row.size(); ++i) {
      const std::string& cell = row[i];
      if (i > 0) out << ",";
      if (cell.find_first_of(",\"\n") == std::string::npos) {
        out << cell;
      } else {
        out << '"';
        for (char c : cell) out << (c == '"' ? "\"\"" : std::string(1, c));
        out << '"';
      }
    }
    out << "\n";
  }
  return out.str();
}

std::string markdown_table(const std::vector<std::string>& header,
                           const std::vector<std::vector<std::string>>& rows) {
  std::ostringstream out;
  auto line = [&out](const std::vector<std::string>& cells) {
    out << "|";
    for (const std::string& cell : cells) out << " " << cell << " |";
    out << "\n";
  };
  line(header);
  line(std::vector<std::string>(header.size(), "---"));
  for (const auto& row : rows) line(row);
  return out.str();
}

void write_report(const ExperimentContext& context, const CsvTable& csv,
                  const std::string& markdown) {
  const fs::path csv_path = context.out / (context.name + ".csv");
  const fs::path md_path = context.out / (context.name + ".md");
  io::write_file_atomically(csv_path.string(), csv.text());
  io::write_file_atomically(md_path.string(), markdown);
  std::cout << "wrote " << csv_path.string() << " and " << md_path.string() << "\n" << std::flush;
}

namespace {

/// The first line a command prints, or empty.
std::string first_output_line(const std::string& command) {
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return "";
  char buffer[512] = {0};
  std::string line = std::fgets(buffer, sizeof buffer, pipe) ? buffer : "";
  ::pclose(pipe);
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
  return line;
}

std::string cpu_model() {
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpuinfo, line))
    if (line.starts_with("model name")) return line.substr(line.find(':') + 2);
  return "unknown CPU";
}

}  // namespace

std::string report_preamble(const ExperimentContext& context, const std::string& title) {
  std::ostringstream out;
  const std::time_t now = std::time(nullptr);
  char date[64];
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  // The tasks folder's checkout is the commit the runs' tasks came from.
  const std::string git = "git -C '" + context.tasks.string() + "' ";
  std::string commit = first_output_line(git + "rev-parse --short HEAD 2>/dev/null");
  if (!commit.empty() &&
      !first_output_line(git + "status --porcelain --untracked-files=no 2>/dev/null").empty())
    commit += " with uncommitted changes";
  out << "# " << title << "\n\n"
      << "`torq experiment " << context.name << (context.quick ? " --quick" : "")
      << "`: " << context.trials << (context.trials == 1 ? " trial" : " trials")
      << " per timed run (the minimum time counts, as in the paper), " << context.scheduler.jobs
      << (context.scheduler.jobs == 1 ? " run" : " runs") << " at a time; " << cpu_model() << ", "
      << std::thread::hardware_concurrency() << " hardware threads; the tasks' checkout at commit "
      << (commit.empty() ? "unknown" : commit) << " when this report was written (a resumed "
      << "sweep's runs may come from earlier ones); " << date << ". "
      << "The paper's numbers are in brackets (Knitro with HSL solvers on an i7-6700K at 4 GHz; "
         "torq runs Ipopt).\n\n";
  return out.str();
}

}  // namespace torq::cli
