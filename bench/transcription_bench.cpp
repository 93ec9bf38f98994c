// Wall time of one evaluation pass of the shipped reference tasks' transcriptions at the
// paper's resolutions, on one thread and on two (Transcription::set_threads): the constraint
// values with their Jacobian (one pass), and the Hessian of the Lagrangian with random
// multipliers, at a point near the task's initial guess. Each iteration moves the point, so
// no cached result is returned. The `scale` benchmarks evaluate the iiwa circle at 301 and
// at 5001 knots, to show the cost per knot staying flat (the `per_knot` counter), and the
// memory the transcription holds (`heap_MB`, `heap_kB_per_knot`).
//
//   build/bin/torq_bench --benchmark_filter=transcription --benchmark_repetitions=5
//
// Names: transcription/TASK/PASS/threads:N, with PASS jacobian, hessian or
// jacobian_then_hessian (both at the same point, as an interior-point iteration asks for
// them), TASK a shipped task with its own dynamics or TASK_forward with forward dynamics.
#include <benchmark/benchmark.h>
#include <malloc.h>

#include <filesystem>
#include <memory>
#include <optional>
#include <regex>
#include <string>

#include "torq/common/text_file.hpp"
#include "torq/tasks/task.hpp"
#include "torq/transcription/transcription.hpp"

#ifndef TORQ_SOURCE_DIR
#error "TORQ_SOURCE_DIR must name the repository root (bench/CMakeLists.txt defines it)"
#endif

namespace {

using torq::Task;
using torq::Transcription;
using torq::VectorX;

/// A shipped task, at `rate` knots per second if given.
Task shipped_task(const std::string& name, int rate = 0) {
  const std::filesystem::path path =
      std::filesystem::path(TORQ_SOURCE_DIR) / "tasks" / (name + ".yaml");
  std::string text = torq::read_text_file(path.string(), "task file");
  if (rate > 0)
    text = std::regex_replace(text, std::regex("^rate:[^\n]*$", std::regex::multiline),
                              "rate: " + std::to_string(rate));
  return torq::parse_task(text, path.string(), path.parent_path().string());
}

/// A task's transcription with a point and multipliers to evaluate at, built once per
/// benchmark (a TALOS transcription takes a second to build).
struct Evaluation {
  Task task;
  std::unique_ptr<Transcription> transcription;
  VectorX<double> x, multipliers;
  double heap_bytes = 0;  // what the transcription holds (glibc's heap in use, before/after)

  explicit Evaluation(Task loaded) : task(std::move(loaded)) {
    const auto in_use = [] {
      const struct mallinfo2 info = mallinfo2();
      return static_cast<double>(info.uordblks + info.hblkhd);
    };
    const double before = in_use();
    transcription = std::make_unique<Transcription>(task.model(), task.problem);
    heap_bytes = in_use() - before;
    x = transcription->initial_guess(task.nominal_configuration);
    x += 1e-2 * VectorX<double>::Random(x.size());
    multipliers = VectorX<double>::Random(transcription->num_constraints());
  }
};

// Iteration: the Jacobian and then the Hessian at the same point, as an interior-point
// iteration asks for them (a block may reuse the first pass's work in the second).
enum class Pass { Jacobian, Hessian, Iteration };

void run_pass(benchmark::State& state, Evaluation& evaluation, Pass pass) {
  Transcription& transcription = *evaluation.transcription;
  transcription.set_threads(static_cast<int>(state.range(0)));
  double nudge = 1e-9;
  for (auto _ : state) {
    evaluation.x.array() += nudge;  // a new point at every knot: nothing cached
    nudge = -nudge;
    transcription.set_point(evaluation.x);
    if (pass != Pass::Hessian) benchmark::DoNotOptimize(transcription.jacobian_values().data());
    if (pass != Pass::Jacobian)
      benchmark::DoNotOptimize(transcription.hessian_values(1.0, evaluation.multipliers).data());
    benchmark::ClobberMemory();
  }
  const int knots = evaluation.task.problem.num_knots;
  state.counters["knots"] = knots;
  state.counters["heap_MB"] = evaluation.heap_bytes / 1e6;
  state.counters["heap_kB_per_knot"] = evaluation.heap_bytes / 1e3 / knots;
  state.counters["per_knot"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * knots,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

/// The benchmarks of a shipped task, with its own dynamics formulation or `dynamics`.
void register_task(const std::string& label, const std::string& name, int rate,
                   std::optional<torq::DynamicsFormulation> dynamics = std::nullopt) {
  // Shared by the six benchmarks of the task, built at the first that runs.
  auto evaluation = std::make_shared<std::unique_ptr<Evaluation>>();
  for (const auto& [pass, pass_name] :
       {std::pair{Pass::Jacobian, "jacobian"}, std::pair{Pass::Hessian, "hessian"},
        std::pair{Pass::Iteration, "jacobian_then_hessian"}})
    benchmark::RegisterBenchmark(("transcription/" + label + "/" + pass_name).c_str(),
                                 [=](benchmark::State& state) {
                                   if (!*evaluation) {
                                     Task task = shipped_task(name, rate);
                                     if (dynamics) task.problem.dynamics = *dynamics;
                                     *evaluation = std::make_unique<Evaluation>(std::move(task));
                                   }
                                   run_pass(state, **evaluation, pass);
                                 })
        ->ArgName("threads")
        ->Arg(1)
        ->Arg(2)
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
}

const bool registered = [] {
  register_task("iiwa_circle", "iiwa_circle", 0);
  register_task("anymal_jump", "anymal_jump", 0);
  register_task("talos_jump", "talos_jump", 0);
  for (const char* name : {"iiwa_circle", "anymal_jump", "talos_jump"})
    register_task(std::string(name) + "_forward", name, 0, torq::DynamicsFormulation::Forward);
  // 2 s at 2500 Hz: 5001 knots.
  register_task("scale/iiwa_circle_5001_knots", "iiwa_circle", 2500);
  return true;
}();

}  // namespace
