// Full solves of the three reference tasks (FORMULATION.md, paper sec. V-A) at the paper's
// resolutions, as shipped in tasks/: each task with both dynamics formulations, with Ipopt
// and with torq's interior-point method (both Hessian options each), with the evaluations
// on one thread (as the paper's) and, for the exact Hessians, on every core
// (Transcription::set_threads), the variants interleaved within each repetition, timed, and
// printed as one table beside the paper's best times
// (Table I: Knitro, the best of three linear solvers and three barrier rules, on a 4 GHz
// i7-6700K). Not a test: it takes minutes, and its figures depend on the machine.
//
//   torq_solve_bench [--repetitions N] [--task NAME]... [--solver ipopt|torq]...
//                    [--max-time SECONDS]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "torq/common/heap_pages.hpp"
#include "torq/common/worker_pool.hpp"
#include "torq/solvers/ipopt/ipopt_solver.hpp"
#include "torq/tasks/option_words.hpp"
#include "torq/tasks/solve_task.hpp"
#include "torq/tasks/task.hpp"
#include "torq/transcription/transcription.hpp"

#ifndef TORQ_SOURCE_DIR
#error "TORQ_SOURCE_DIR must name the repository root (bench/CMakeLists.txt defines it)"
#endif
#ifndef TORQ_BUILD_FLAGS
#define TORQ_BUILD_FLAGS "unknown"
#endif

namespace torq {
namespace {

struct ReferenceTask {
  const char* name;  // tasks/<name>.yaml
  // The paper's best solve time (Table I), seconds.
  double paper_forward_s, paper_inverse_s;
};

constexpr ReferenceTask kReferenceTasks[] = {
    {"iiwa_circle", 0.40, 0.20},
    {"anymal_jump", 2.21, 2.10},
    {"talos_jump", 11.48, 6.59},
};

struct Settings {
  int repetitions = 3;
  std::vector<std::string> tasks;      // empty: all
  std::vector<SolverBackend> solvers;  // empty: both
  double max_time_s = 600;
};

/// A solver, Hessian option and thread count measured on every task: both solvers with
/// both Hessians on one thread, and (exact Hessians, whose evaluation is the larger share)
/// on every core.
struct Variant {
  SolverBackend solver;
  HessianApproximation hessian;
  int threads;  // 0: one per core
};
constexpr Variant kVariants[] = {
    {SolverBackend::Ipopt, HessianApproximation::Exact, 1},
    {SolverBackend::Ipopt, HessianApproximation::Exact, 0},
    {SolverBackend::Ipopt, HessianApproximation::LimitedMemory, 1},
    {SolverBackend::Torq, HessianApproximation::Exact, 1},
    {SolverBackend::Torq, HessianApproximation::Exact, 0},
    {SolverBackend::Torq, HessianApproximation::LimitedMemory, 1},
};

void print_usage(std::ostream& out) {
  out << "usage: torq_solve_bench [--repetitions N] [--task NAME]... [--solver NAME]...\n"
      << "                        [--max-time SECONDS]\n"
      << "Solves the reference tasks of tasks/ at the paper's resolutions, with both dynamics\n"
      << "formulations, with Ipopt and torq's interior-point method (both Hessian options),\n"
      << "on one thread and on every core, interleaved, and prints a table of times.\n"
      << "  --repetitions N     solves per case (default 3)\n"
      << "  --task NAME         only this task (iiwa_circle, anymal_jump, talos_jump);\n"
      << "                      repeatable\n"
      << "  --solver NAME       only this solver (ipopt, torq); repeatable\n"
      << "  --max-time SECONDS  time limit per solve (default 600; Ipopt's is CPU time,\n"
      << "                      torq's wall time)\n";
}

[[noreturn]] void usage_error(const std::string& message) {
  std::cerr << "torq_solve_bench: " << message << "\n";
  print_usage(std::cerr);
  std::exit(2);
}

Settings parse_arguments(int argc, char** argv) {
  Settings settings;
  for (int i = 1; i < argc; ++i) {
    const std::string argument = argv[i];
    if (argument == "--help" || argument == "-h") {
      print_usage(std::cout);
      std::exit(0);
    }
    if (i + 1 >= argc) usage_error(argument + ": expected a value after it");
    const std::string value = argv[++i];
    try {
      std::size_t used = 0;
      if (argument == "--repetitions") {
        settings.repetitions = std::stoi(value, &used);
        if (used != value.size() || settings.repetitions < 1) throw std::invalid_argument(value);
      } else if (argument == "--max-time") {
        settings.max_time_s = std::stod(value, &used);
        if (used != value.size() || !(settings.max_time_s > 0)) throw std::invalid_argument(value);
      } else if (argument == "--task") {
        const bool known = std::any_of(std::begin(kReferenceTasks), std::end(kReferenceTasks),
                                       [&](const ReferenceTask& t) { return value == t.name; });
        if (!known) usage_error("--task: unknown task '" + value + "'");
        settings.tasks.push_back(value);
      } else if (argument == "--solver") {
        const std::optional<SolverBackend> solver = parse_option_word(kSolverWords, value);
        if (!solver)
          usage_error("--solver: expected " + list_option_words(kSolverWords) + ", got '" + value +
                      "'");
        settings.solvers.push_back(*solver);
      } else {
        usage_error("unknown option '" + argument + "'");
      }
    } catch (const std::logic_error&) {
      usage_error(argument + ": expected a positive number, got '" + value + "'");
    }
  }
  return settings;
}

std::string cpu_model() {
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpuinfo, line))
    if (line.rfind("model name", 0) == 0) {
      const std::size_t colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(" \t", colon + 1));
    }
  return "unknown";
}

struct CaseResult {
  std::string task, dynamics, solver, hessian, status;
  int threads = 1;
  int iterations = 0;  // of the last repetition (the solves are deterministic)
  bool same_iterations = true;
  double min_s = 0, median_s = 0, paper_s = 0;
};

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

/// Every variant of `settings` on one task and formulation, the variants interleaved in
/// each repetition so that a change of the machine's load affects them alike.
std::vector<CaseResult> run_cases(const ReferenceTask& reference, DynamicsFormulation dynamics,
                                  const Settings& settings) {
  const std::string path = std::string(TORQ_SOURCE_DIR) + "/tasks/" + reference.name + ".yaml";
  const Task loaded = load_task(path);
  std::vector<Variant> variants;
  for (const Variant& variant : kVariants) {
    // On one core the all-cores variant would repeat the one-thread one.
    if (variant.threads == 0 && WorkerPool::hardware_threads() == 1) continue;
    if (settings.solvers.empty() || std::find(settings.solvers.begin(), settings.solvers.end(),
                                              variant.solver) != settings.solvers.end())
      variants.push_back(variant);
  }
  std::vector<CaseResult> results(variants.size());
  std::vector<std::vector<double>> times(variants.size());
  std::vector<std::optional<int>> first_iterations(variants.size());
  std::vector<bool> timed_out(variants.size(), false);
  for (int r = 0; r < settings.repetitions; ++r)
    for (std::size_t v = 0; v < variants.size(); ++v) {
      if (timed_out[v]) continue;  // a solve that hit the time limit would only hit it again
      Task task = loaded;
      task.problem.dynamics = dynamics;
      task.solver.backend = variants[v].solver;
      task.solver.hessian = variants[v].hessian;
      task.threads = variants[v].threads;
      task.solver.max_cpu_time_s = settings.max_time_s;
      task.solver.print_level = 0;
      CaseResult& result = results[v];
      result.task = reference.name;
      result.dynamics = dynamics_formulation_name(dynamics);
      result.solver = option_word_text(kSolverWords, variants[v].solver);
      result.hessian = option_word_text(kHessianWords, variants[v].hessian);
      result.threads =
          variants[v].threads == 0 ? WorkerPool::hardware_threads() : variants[v].threads;
      result.paper_s = dynamics == DynamicsFormulation::Forward ? reference.paper_forward_s
                                                                : reference.paper_inverse_s;
      // A fresh transcription per solve: nothing carries over between repetitions.
      Transcription transcription(task.model(), task.problem);
      const SolveResult solve =
          solve_task(task, transcription, transcription.initial_guess(task.nominal_configuration));
      times[v].push_back(solve.solve_time_s);
      result.status = solve_status_name(solve.status);
      result.iterations = solve.iterations;
      if (first_iterations[v] && *first_iterations[v] != solve.iterations)
        result.same_iterations = false;
      first_iterations[v] = solve.iterations;
      std::fprintf(stderr, "  %s %s %s %s, %d thread(s) #%d: %s, %d iterations, %.3f s\n",
                   reference.name, result.dynamics.c_str(), result.solver.c_str(),
                   result.hessian.c_str(), result.threads, r + 1, result.status.c_str(),
                   solve.iterations, solve.solve_time_s);
      timed_out[v] = solve.status == SolveStatus::TimeLimit;
    }
  for (std::size_t v = 0; v < variants.size(); ++v) {
    results[v].min_s = *std::min_element(times[v].begin(), times[v].end());
    results[v].median_s = median(times[v]);
  }
  return results;
}

void print_table(const std::vector<CaseResult>& results, const Settings& settings) {
  std::printf("\nmachine:     %s, %u logical CPU(s)\n", cpu_model().c_str(),
              std::thread::hardware_concurrency());
#if defined(__clang__)
  std::printf("compiler:    clang %s\n", __clang_version__);
#elif defined(__GNUC__)
  std::printf("compiler:    GCC %s\n", __VERSION__);
#else
  std::printf("compiler:    %s\n", __VERSION__);
#endif
  std::printf("flags:       %s\n", TORQ_BUILD_FLAGS);
  std::printf(
      "solvers:     Ipopt (MUMPS) and torq's interior-point method (torq's KKT solver), "
      "options of the task files;\n             %d repetition(s), max %.0f s per solve\n",
      settings.repetitions, settings.max_time_s);
  std::printf(
      "paper:       best of Table I (Knitro, MA27/57/97, 3 barrier rules; "
      "i7-6700K at 4.0 GHz)\n\n");
  std::printf("%-12s %-8s %-6s %-15s %7s %-27s %6s %10s %10s %10s %9s\n", "task", "dynamics",
              "solver", "hessian", "threads", "status", "iters", "min (s)", "median (s)", "s/iter",
              "paper (s)");
  for (const CaseResult& r : results) {
    const std::string iterations = std::to_string(r.iterations) + (r.same_iterations ? "" : "*");
    std::printf("%-12s %-8s %-6s %-15s %7d %-27s %6s %10.3f %10.3f %10.4f %9.2f\n", r.task.c_str(),
                r.dynamics.c_str(), r.solver.c_str(), r.hessian.c_str(), r.threads,
                r.status.c_str(), iterations.c_str(), r.min_s, r.median_s,
                r.iterations > 0 ? r.min_s / r.iterations : 0.0, r.paper_s);
  }
  if (std::any_of(results.begin(), results.end(),
                  [](const CaseResult& r) { return !r.same_iterations; }))
    std::printf("* the repetitions took different numbers of iterations (the last is shown)\n");
  std::printf("s/iter: min time / iterations. Times are wall time of the solve alone.\n");
}

}  // namespace
}  // namespace torq

int main(int argc, char** argv) {
  using namespace torq;
  retain_freed_memory();                // as the torq command line does
  back_heap_with_huge_pages(1L << 30);  // as the torq command line does
  const Settings settings = parse_arguments(argc, argv);
  std::vector<CaseResult> results;
  try {
    for (const ReferenceTask& reference : kReferenceTasks) {
      if (!settings.tasks.empty() && std::find(settings.tasks.begin(), settings.tasks.end(),
                                               reference.name) == settings.tasks.end())
        continue;
      for (DynamicsFormulation dynamics :
           {DynamicsFormulation::Forward, DynamicsFormulation::Inverse})
        for (CaseResult& result : run_cases(reference, dynamics, settings))
          results.push_back(std::move(result));
    }
  } catch (const std::exception& error) {
    std::cerr << "torq_solve_bench: " << error.what() << "\n";
    return 1;
  }
  print_table(results, settings);
  return 0;
}
