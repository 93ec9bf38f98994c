#include "solve_command.hpp"

#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>

#include "command_line.hpp"
#include "json_io.hpp"
#include "stop_on_signal.hpp"
#include "torq/common/error.hpp"
#include "torq/solvers/ipopt/ipopt_solver.hpp"
#include "torq/tasks/option_words.hpp"
#include "torq/tasks/solution_guess.hpp"
#include "torq/tasks/solve_task.hpp"
#include "torq/tasks/task.hpp"
#include "torq/tasks/task_solution.hpp"

namespace torq::cli {
namespace {

constexpr const char* kCommand = "torq solve";
// Exit code of a solve that ended without a solution (FORMULATION.md statuses).
constexpr int kNotSolved = 4;

void print_solve_help(std::ostream& out) {
  out << R"(usage: torq solve TASK.yaml [--solver ipopt|torq] [--dynamics forward|inverse]
                  [--hessian exact|limited-memory] [solver options] [--out DIR]

Transcribes the task (README.md, "Task files") into a nonlinear program and solves it with
Ipopt or torq's own interior-point method, printing one line per iteration. Writes DIR/solution.json (FORMULATION.md) and
DIR/solver_log.csv, then prints a summary. Options given here override the task's
`solver:` section.

  --solver ipopt|torq          Ipopt (default), or torq's interior-point method on its
                               knot-structured KKT solver (it takes --hessian,
                               --tolerance, --max-iterations, --max-time, --max-cpu-time,
                               --print-level, --mu-strategy, --mu-oracle probing,
                               --corrector, --scaling, and
                               --linear-solver torq-pivoted or torq-riccati; the
                               Ipopt-only options are errors)
  --dynamics forward|inverse   dynamics defects from forward dynamics (velocity defects) or
                               inverse dynamics (torque defects); default: the task's, else
                               inverse
  --hessian exact|limited-memory
                               exact Hessian of the Lagrangian (default) or an L-BFGS
                               approximation of it (6 pairs), Ipopt's or torq's method's
  --tolerance TOL              Ipopt's tol (default 1e-8)
  --max-iterations N           Ipopt's max_iter (default 3000)
  --max-time SECONDS           wall-clock limit: the solve ends time_limit at the first
                               iteration past it (default 1e6)
  --max-cpu-time SECONDS       CPU-time limit (Ipopt's max_cpu_time; default 1e6), the
                               CPU time of every thread
  --mu-strategy monotone|adaptive
                               the barrier update; default: monotone for Ipopt, adaptive
                               (Mehrotra's probing) for torq's method
  --mu-oracle quality-function|probing|loqo   (with --mu-strategy adaptive; torq's
                               method has probing only)
  --corrector none|affine      affine: Mehrotra's corrector on the adaptive update's steps
                               (Ipopt's corrector_type); default: none for Ipopt, affine
                               for torq's method
  --scaling physical|gradient  scale the NLP by physical magnitudes (torques by their
                               limits, forces by the weight, then rows by their largest
                               derivative) or by Ipopt's gradient-based rule alone;
                               both solvers; default: the task's, else gradient
  --linear-solver NAME         torq (torq's knot-structured KKT solver, in Ipopt;
                               torq-pivoted and torq-riccati: one of its eliminations
                               alone) or one this Ipopt offers (here: mumps; HSL solvers
                               when a libhsl is installed)
  --print-level N              Ipopt's own console output, 0..12 (default 0)
  --threads N                  threads that evaluate the constraints, their Jacobian and
                               Hessian, split over the knots (default 0: one per core);
                               the solution is the same bit for bit for every N
  --ipopt-option NAME=VALUE    any other Ipopt option; repeatable (VALUE typed as an
                               integer, a number or a word)
  --initial-guess FILE         start from the trajectory in a solution.json of the same
                               task instead of the nominal configuration; a warm start
                               with its multipliers too where they are of a problem of
                               the same sizes and formulation
  --out DIR                    where to write the files (default: the current directory;
                               created if missing)
  --quiet                      no per-iteration lines
  --diagnose                   name the worst violated constraint rows and variable bounds
                               in the summary even when solved (an unsolved result always
                               names them; solution.json lists them either way)

exit codes: 0 solved (solved_to_acceptable_level too: Ipopt's acceptable tolerances,
printed as such, the violations named); 4 not solved (iteration or time limit, infeasible, ...: the status
is printed and written, with the least infeasible iterate); 1 bad input; 2 bad command
line.
)";
}

struct SolveSettings {
  std::optional<std::string> task_path;
  std::optional<SolverBackend> solver;
  std::optional<DynamicsFormulation> dynamics;
  std::optional<HessianApproximation> hessian;
  std::optional<double> tolerance, max_time, max_cpu_time;
  std::optional<int> max_iterations, print_level, threads;
  std::optional<MuStrategy> mu_strategy;
  std::optional<MuOracle> mu_oracle;
  std::optional<Corrector> corrector;
  std::optional<bool> physical_scaling;
  std::optional<std::string> linear_solver, initial_guess;
  std::vector<std::pair<std::string, std::string>> ipopt_options;
  std::string out = ".";
  bool quiet = false;
  bool diagnose = false;
};

double positive_number(ArgumentReader& args, const Option& option) {
  const std::string text = args.value_of(option);
  const std::optional<double> value = parse_finite_number(text);
  if (!value || *value <= 0)
    args.fail(option.name + ": expected a positive number, got '" + text + "'");
  return *value;
}

int nonnegative_integer(ArgumentReader& args, const Option& option, int largest) {
  const std::string text = args.value_of(option);
  const std::optional<double> value = parse_finite_number(text);
  if (!value || *value < 0 || *value > largest || *value != static_cast<int>(*value))
    args.fail(option.name + ": expected an integer in 0.." + std::to_string(largest) + ", got '" +
              text + "'");
  return static_cast<int>(*value);
}

/// The value of an option that takes one of `words`.
template <typename Value, std::size_t N>
Value word_of(ArgumentReader& args, const Option& option,
              const std::array<OptionWord<Value>, N>& words) {
  const std::string text = args.value_of(option);
  const std::optional<Value> value = parse_option_word(words, text);
  if (!value)
    args.fail(option.name + ": expected " + list_option_words(words) + ", got '" + text + "'");
  return *value;
}

SolveSettings parse_arguments(std::vector<std::string> arguments) {
  ArgumentReader args(std::move(arguments), kCommand);
  SolveSettings settings;
  while (!args.done()) {
    const std::string argument = args.next();
    if (!looks_like_option(argument)) {
      if (settings.task_path) args.fail("more than one task file: '" + argument + "'");
      settings.task_path = argument;
      continue;
    }
    const Option option = split_option(argument);
    const std::string& name = option.name;
    if (name == "--solver") {
      settings.solver = word_of(args, option, kSolverWords);
    } else if (name == "--dynamics") {
      settings.dynamics = word_of(args, option, kDynamicsWords);
    } else if (name == "--hessian") {
      settings.hessian = word_of(args, option, kHessianWords);
    } else if (name == "--tolerance") {
      settings.tolerance = positive_number(args, option);
    } else if (name == "--max-time") {
      settings.max_time = positive_number(args, option);
    } else if (name == "--max-cpu-time") {
      settings.max_cpu_time = positive_number(args, option);
    } else if (name == "--max-iterations") {
      settings.max_iterations = nonnegative_integer(args, option, 100000000);
    } else if (name == "--threads") {
      settings.threads = nonnegative_integer(args, option, kMaxThreads);
    } else if (name == "--print-level") {
      settings.print_level = nonnegative_integer(args, option, 12);
    } else if (name == "--mu-strategy") {
      settings.mu_strategy = word_of(args, option, kMuStrategyWords);
    } else if (name == "--mu-oracle") {
      settings.mu_oracle = word_of(args, option, kMuOracleWords);
    } else if (name == "--corrector") {
      settings.corrector = word_of(args, option, kCorrectorWords);
    } else if (name == "--scaling") {
      settings.physical_scaling = word_of(args, option, kScalingWords);
    } else if (name == "--linear-solver") {
      settings.linear_solver = args.value_of(option);
    } else if (name == "--ipopt-option") {
      const std::string value = args.value_of(option);
      const auto equals = value.find('=');
      if (equals == std::string::npos || equals == 0 || equals + 1 == value.size())
        args.fail("--ipopt-option: expected NAME=VALUE, got '" + value + "'");
      settings.ipopt_options.emplace_back(value.substr(0, equals), value.substr(equals + 1));
    } else if (name == "--initial-guess") {
      settings.initial_guess = args.value_of(option);
    } else if (name == "--out") {
      settings.out = args.value_of(option);
    } else if (name == "--quiet") {
      args.expect_no_value(option);
      settings.quiet = true;
    } else if (name == "--diagnose") {
      args.expect_no_value(option);
      settings.diagnose = true;
    } else {
      args.fail("unknown option '" + name + "'");
    }
  }
  if (!settings.task_path) args.fail("missing the task file");
  return settings;
}

void apply(const SolveSettings& settings, Task& task) {
  SolverSettings& options = task.solver;
  if (settings.solver) options.backend = *settings.solver;
  if (settings.dynamics) task.problem.dynamics = *settings.dynamics;
  if (settings.threads) task.threads = *settings.threads;
  if (settings.hessian) options.hessian = *settings.hessian;
  if (settings.tolerance) options.tolerance = *settings.tolerance;
  if (settings.max_time) options.max_wall_time_s = *settings.max_time;
  if (settings.max_cpu_time) options.max_cpu_time_s = *settings.max_cpu_time;
  if (settings.max_iterations) options.max_iterations = *settings.max_iterations;
  if (settings.print_level) options.print_level = *settings.print_level;
  if (settings.mu_strategy) options.mu_strategy = *settings.mu_strategy;
  if (settings.mu_oracle) options.ipopt.mu_oracle = *settings.mu_oracle;
  if (settings.corrector) options.corrector = *settings.corrector;
  if (settings.physical_scaling) options.physical_scaling = *settings.physical_scaling;
  if (settings.linear_solver) options.linear_solver = *settings.linear_solver;
  for (const auto& [name, value] : settings.ipopt_options)
    add_ipopt_option_from_text(options.ipopt, name, value);
}

std::string format_number(double value, int precision = 3) {
  std::ostringstream out;
  out << std::scientific << std::setprecision(precision) << value;
  return out.str();
}

/// Below this ratio |J^T c| / (|J| |c|) the violated rows' gradient counts as vanished.
constexpr double kVanishingGradient = 1e-4;

/// For a solve that ended infeasible: whether the violated rows' gradient vanishes there
/// (Transcription::violation_stationarity), and what to try.
void print_infeasibility_hint(Transcription& transcription, const SolveResult& result,
                              const Task& task) {
  const Transcription::ViolationStationarity stationarity =
      transcription.violation_stationarity(result.x, task.solver.tolerance);
  if (stationarity.rows == 0) return;
  const double ratio = stationarity.relative_gradient();
  std::cout << "  " << stationarity.rows << " rows stay violated (|c| "
            << format_number(stationarity.violation_norm) << "); their gradient |J^T c| "
            << format_number(stationarity.gradient_norm) << " is " << format_number(ratio, 1)
            << " of |J| |c| (bounds that stop it left out)\n";
  if (ratio < kVanishingGradient)
    std::cout << "  hint: the gradient vanishes: the violation is at a stationary point of "
                 "itself (a local minimum, or a symmetric pose), which need not mean the task "
                 "is infeasible; perturb the initial guess (--initial-guess) or add an "
                 "intermediate target\n";
  else
    std::cout << "  hint: the gradient does not vanish: the violated rows cannot shrink without "
                 "violating others (the dynamics, another target) or the bounds (torque, "
                 "velocity, joint limits); relax a limit or a target, or lengthen the motion\n";
}

}  // namespace

void print_solve_command_summary(std::ostream& out) {
  out << "  solve TASK.yaml         transcribe a task and solve it with Ipopt or torq's own\n"
      << "                          interior-point method (solution.json)\n";
}

int run_solve_command(std::vector<std::string> arguments) {
  for (const std::string& argument : arguments)
    if (is_help_flag(argument)) {
      print_solve_help(std::cout);
      return 0;
    }
  const SolveSettings settings = parse_arguments(std::move(arguments));
  Task task = load_task(*settings.task_path);
  apply(settings, task);
  Transcription transcription(task.model(), task.problem);
  const SolutionStart start =
      settings.initial_guess
          ? read_solution_start(*settings.initial_guess, transcription)
          : SolutionStart{transcription.initial_guess(task.nominal_configuration), {}, {}};
  check_solver_settings(task.solver);  // a bad option must not leave an --out directory behind
  const std::filesystem::path directory = create_output_directory(settings.out);

  std::cout << "task " << task.name << ": " << task.robot_model << ", " << task.problem.num_knots
            << " knots (" << task.duration << " s at " << task.rate << " Hz), "
            << dynamics_formulation_name(task.problem.dynamics) << " dynamics, "
            << option_word_text(kHessianWords, task.solver.hessian) << " Hessian, solver "
            << option_word_text(kSolverWords, task.solver.backend) << "\n"
            << "  " << transcription.num_variables() << " variables, "
            << transcription.num_constraints() << " constraints, "
            << transcription.jacobian_rows().size() << " Jacobian and "
            << transcription.hessian_rows().size() << " Hessian nonzeros\n";
  if (settings.initial_guess)
    std::cout << "  initial guess " << *settings.initial_guess
              << (start.warm_start ? ": a warm start from its trajectory and multipliers\n"
                                   : ": its trajectory only (" + start.no_warm_start + ")\n");
  if (!settings.quiet) {
    std::cout << "  iter   objective      infeasibility  time (s)\n" << std::flush;
    task.solver.on_iteration = [](const IterationRecord& record) {
      std::cout << "  " << std::setw(4) << record.iteration << "   " << std::setw(13)
                << format_number(record.objective, 5) << "  " << std::setw(13)
                << format_number(record.infeasibility) << "  " << std::fixed << std::setprecision(3)
                << record.time_s << std::defaultfloat << "\n"
                << std::flush;
      return true;
    };
  }
  // Until the files are written: a signal stops the solve at the end of an iteration.
  const StopOnSignal stop_on_signal(task.solver.on_iteration);
  const SolveResult result = solve_task(task, transcription, start.guess, start.warm_start);
  const double max_dynamics_defect = transcription.largest_dynamics_defect(result.x);
  const std::vector<Transcription::Violation> violations =
      reported_violations(task, transcription, result);

  const std::filesystem::path solution_path = directory / "solution.json";
  const std::filesystem::path log_path = directory / "solver_log.csv";
  write_file_atomically(solution_path.string(),
                        solution_json(task, transcription, task.solver.hessian, result,
                                      max_dynamics_defect, violations));
  write_file_atomically(log_path.string(), solver_log_csv(result));

  std::cout << "status: " << solve_status_name(result.status) << " (" << result.message << ")\n"
            << "  iterations " << result.iterations << ", solve time " << std::fixed
            << std::setprecision(3) << result.solve_time_s << " s";
  // A solve of no iteration has no time per iteration.
  if (result.iterations > 0)
    std::cout << " (" << result.solve_time_s / result.iterations * 1e3 << " ms per iteration)";
  std::cout << std::defaultfloat << "\n";
  if (result.factorizations)
    std::cout << "  torq's KKT solver: " << *result.factorizations << " factorizations, "
              << std::fixed << std::setprecision(3) << result.factorization_time_s << " s in them"
              << std::defaultfloat << "\n";
  std::cout << "  objective " << format_number(result.objective) << ", constraint violation "
            << format_number(result.constraint_violation) << ", max dynamics defect "
            << format_number(max_dynamics_defect) << "\n";
  if (!result.solved() || settings.diagnose) {
    constexpr int kPrinted = 5;  // of each kind; solution.json has kReportedViolations
    int rows = 0, bounds = 0;
    for (const Transcription::Violation& violation : violations)
      if ((violation.bound ? bounds : rows)++ < kPrinted)
        std::cout << (violation.bound ? "  bound violated: " : "  constraint violated: ")
                  << violation_text(violation) << "\n";
    if (violations.empty())
      std::cout << "  no constraint row or bound violated beyond the tolerance "
                << format_number(task.solver.tolerance) << "\n";
  }
  if (result.status == SolveStatus::Infeasible)
    print_infeasibility_hint(transcription, result, task);
  std::cout << "  wrote " << solution_path.string() << " and " << log_path.string() << "\n";
  // A solve that reached Ipopt's acceptable level converged (less accurately): its point is
  // the one it converged to, and the summary above names what it leaves violated.
  return result.converged() ? 0 : kNotSolved;
}

}  // namespace torq::cli
