#include "experiment_command.hpp"

#include <array>
#include <filesystem>
#include <iostream>
#include <optional>

#include "command_line.hpp"
#include "experiments.hpp"
#include "torq/common/error.hpp"

namespace torq::cli {
namespace {

constexpr const char* kCommand = "torq experiment";

#ifdef TORQ_TASKS_DIR
constexpr const char* kDefaultTasks = TORQ_TASKS_DIR;
#else
constexpr const char* kDefaultTasks = "tasks";
#endif

struct Experiment {
  const char* name;
  void (*run)(const ExperimentContext&);
};
// In the order of the paper's sec. V, and the order of `all` (simulation plays table2's
// plans back, so it follows it).
constexpr std::array<Experiment, 5> kExperiments{{{"table1", run_table1_experiment},
                                                  {"table2", run_table2_experiment},
                                                  {"rmse", run_rmse_experiment},
                                                  {"minimization", run_minimization_experiment},
                                                  {"simulation", run_simulation_experiment}}};

void print_experiment_help(std::ostream& out) {
  out << R"(usage: torq experiment NAME [--out DIR] [--trials K] [--jobs N | --slurm] [--resume]
                       [--quick] [--timeout SECONDS] [--tasks DIR] [--task NAME]...

Reproduces an experiment of the paper (sec. V) with torq's solvers; NAME is one of
  table1        the three reference tasks x {forward, inverse} x barrier strategies x linear
                solvers x Hessian {exact, limited-memory}: minimum time over K trials,
                iterations, time per iteration (mean and spread over the strategies)
  table2        the ANYmal jump at 100, 90, ..., 20 Hz, both formulations: time, iterations
  rmse          the same rates against a 120 Hz baseline: RMSE of joint positions,
                velocities, torques and contact forces, for the shipped (feasibility) task
                and for the effort-minimizing one
  minimization  the effort cost on the ANYmal jump, both formulations, as the paper wrote it
                (no clearance) and with ground clearance: objectives, RMSE between the two,
                iterations, times, convergence plots
  simulation    every plan of table2 played back in MuJoCo (torq simulate)
  all           all of them, in this order
Each writes DIR/NAME.csv, DIR/NAME.md (torq's numbers, the paper's in brackets, and findings
computed from the numbers), figures (SVG and PNG) and DIR/NAME/runs/ID/ per run: the task
file, the solver's files, stdout.txt, stderr.txt and run.json (how the run ended). Runs are
separate torq processes; one line is printed per finished run.

  --out DIR          where to write (default: experiments; created if missing)
  --trials K         repetitions of every timed run (default 10, --quick 1)
  --jobs N           runs at a time (default 1: timings are the paper's single-threaded
                     ones only when runs do not share the cores)
  --slurm            run the sweep on a Slurm cluster instead: the missing runs go to sbatch
                     as one job array (scripts and logs in DIR/NAME/slurm/batch-N), and a
                     job that starts when the array has ended goes on with the sweep (the
                     next runs, or the report, the same as --jobs writes); this command
                     returns once they are submitted. sbatch's own environment variables
                     (SBATCH_PARTITION, SBATCH_ACCOUNT, SBATCH_TIMELIMIT) choose where.
                     The runs must see DIR and this torq binary at the same paths.
  --resume           skip the runs whose run.json says they finished (or timed out)
  --quick            few trials, coarse rates, few configurations: minutes, not hours
  --timeout SECONDS  kill a run after this long and record it as timed_out (default: per
                     experiment, 900 s for full solves)
  --tasks DIR        the shipped task files (default: the source tree's tasks/)
  --task NAME        table1 on this task only (iiwa_circle, anymal_jump, talos_jump);
                     repeatable

exit codes: 0 the report was written (runs that failed are in it), or with --slurm the
runs were submitted; 1 bad input; 2 bad command line.
(Internal: --slurm-continue marks the follow-up job; torq experiment --run-spec FILE runs
one array task.)
)";
}

int positive_integer(ArgumentReader& args, const Option& option) {
  const std::string text = args.value_of(option);
  const std::optional<double> value = parse_finite_number(text);
  if (!value || *value < 1 || *value > 1e6 || *value != static_cast<int>(*value))
    args.fail(option.name + ": expected a positive integer, got '" + text + "'");
  return static_cast<int>(*value);
}

struct ExperimentSettings {
  std::optional<std::string> name;
  std::string out = "experiments";
  std::optional<int> trials;
  int jobs = 1;
  bool resume = false, quick = false, slurm = false, slurm_continue = false;
  double timeout_s = 0;
  std::string tasks = kDefaultTasks;
  std::vector<std::string> table1_tasks;
};

bool known_name(const std::string& name) {
  if (name == "all") return true;
  for (const Experiment& experiment : kExperiments)
    if (name == experiment.name) return true;
  return false;
}

ExperimentSettings parse_arguments(std::vector<std::string> arguments) {
  ArgumentReader args(std::move(arguments), kCommand);
  ExperimentSettings settings;
  while (!args.done()) {
    const std::string argument = args.next();
    if (!looks_like_option(argument)) {
      if (settings.name) args.fail("more than one experiment: '" + argument + "'");
      if (!known_name(argument))
        args.fail("unknown experiment '" + argument +
                  "': expected table1, table2, rmse, minimization, simulation or all");
      settings.name = argument;
      continue;
    }
    const Option option = split_option(argument);
    const std::string& name = option.name;
    if (name == "--out") {
      settings.out = args.value_of(option);
    } else if (name == "--trials") {
      settings.trials = positive_integer(args, option);
    } else if (name == "--jobs") {
      settings.jobs = positive_integer(args, option);
    } else if (name == "--timeout") {
      settings.timeout_s = positive_integer(args, option);
    } else if (name == "--task") {
      const std::string task = args.value_of(option);
      if (task != "iiwa_circle" && task != "anymal_jump" && task != "talos_jump")
        args.fail("--task: expected iiwa_circle, anymal_jump or talos_jump, got '" + task + "'");
      settings.table1_tasks.push_back(task);
    } else if (name == "--tasks") {
      settings.tasks = args.value_of(option);
    } else if (name == "--resume" || name == "--quick") {
      args.expect_no_value(option);
      (name == "--resume" ? settings.resume : settings.quick) = true;
    } else if (name == "--slurm" || name == "--slurm-continue") {
      args.expect_no_value(option);
      (name == "--slurm" ? settings.slurm : settings.slurm_continue) = true;
    } else {
      args.fail("unknown option '" + name + "'");
    }
  }
  if (!settings.name) args.fail("missing the experiment's name");
  if (settings.slurm_continue && !settings.slurm) args.fail("--slurm-continue: only with --slurm");
  if (settings.slurm && settings.jobs != 1)
    args.fail("--jobs: not with --slurm (Slurm decides how many runs run at a time)");
  return settings;
}

}  // namespace

void print_experiment_command_summary(std::ostream& out) {
  out << "  experiment NAME         reproduce the paper's experiments (table1, table2, rmse,\n"
         "                          minimization, simulation, all) as sweeps of runs\n";
}

int run_experiment_command(std::vector<std::string> arguments) {
  namespace fs = std::filesystem;
  for (const std::string& argument : arguments)
    if (is_help_flag(argument)) {
      print_experiment_help(std::cout);
      return 0;
    }
  // An array task of a Slurm sweep: one run.
  if (arguments.size() == 2 && arguments[0] == "--run-spec") {
    run_spec_file(arguments[1]);
    return 0;
  }
  const ExperimentSettings settings = parse_arguments(std::move(arguments));
  if (!fs::is_directory(settings.tasks))
    throw InputError(settings.tasks + ": --tasks: expected the folder of the shipped task files");
  // Every task file the experiments read, before anything is written.
  std::vector<std::string> needed;
  if (*settings.name != "table1") needed.push_back("anymal_jump");
  if (*settings.name == "table1" || *settings.name == "all") {
    const std::vector<std::string> table1 =
        settings.table1_tasks.empty()
            ? std::vector<std::string>{"iiwa_circle", "anymal_jump", "talos_jump"}
            : settings.table1_tasks;
    needed.insert(needed.end(), table1.begin(), table1.end());
  }
  for (const std::string& task : needed)
    if (!fs::is_regular_file(fs::path(settings.tasks) / (task + ".yaml")))
      throw InputError((fs::path(settings.tasks) / (task + ".yaml")).string() +
                       ": --tasks: expected this task file");
  ExperimentContext context;
  context.out = create_output_directory(settings.out);
  context.tasks = fs::absolute(settings.tasks);
  context.torq = fs::read_symlink("/proc/self/exe").string();
  context.quick = settings.quick;
  context.trials = settings.trials.value_or(settings.quick ? 1 : 10);
  context.timeout_s = settings.timeout_s;
  context.table1_tasks = settings.table1_tasks;
  context.scheduler = {settings.jobs, settings.resume, &std::cout};
  if (settings.slurm) {
    // The follow-up job runs this experiment again, with absolute paths (it starts elsewhere).
    SlurmSettings slurm;
    slurm.torq = context.torq;
    slurm.continuation = settings.slurm_continue;
    slurm.follow_up = {context.torq,
                       "experiment",
                       *settings.name,
                       "--out",
                       fs::absolute(context.out).string(),
                       "--tasks",
                       context.tasks.string(),
                       "--trials",
                       std::to_string(context.trials)};
    if (settings.quick) slurm.follow_up.push_back("--quick");
    if (settings.timeout_s > 0)
      slurm.follow_up.insert(slurm.follow_up.end(),
                             {"--timeout", std::to_string(static_cast<int>(settings.timeout_s))});
    for (const std::string& task : settings.table1_tasks)
      slurm.follow_up.insert(slurm.follow_up.end(), {"--task", task});
    slurm.follow_up.insert(slurm.follow_up.end(), {"--slurm", "--slurm-continue"});
    context.slurm = slurm;
  }
  try {
    for (const Experiment& experiment : kExperiments) {
      if (*settings.name != "all" && *settings.name != experiment.name) continue;
      context.name = experiment.name;
      std::cout << "== torq experiment " << experiment.name << (context.quick ? " --quick" : "")
                << "\n"
                << std::flush;
      experiment.run(context);
    }
  } catch (const SlurmSubmitted& submitted) {
    std::cout << submitted.what() << "\n";
  }
  return 0;
}

}  // namespace torq::cli
