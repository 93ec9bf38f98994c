#include "torq/transcription/memory_estimate.hpp"

#include <fstream>
#include <sstream>
#include <string>

#include "torq/common/error.hpp"
#include "torq/transcription/transcription.hpp"

namespace torq {

namespace {

constexpr int kMeasuredKnots = 3;  // and one more: the difference is one knot's share

/// The problem's dynamics, bounds and cost over `num_knots`, without anything placed at
/// knots (contacts, targets, clearances) that would have to be moved to fewer knots.
TrajectoryProblem bare_problem(const TrajectoryProblem& problem, int num_knots) {
  TrajectoryProblem bare;
  bare.dynamics = problem.dynamics;
  bare.num_knots = num_knots;
  bare.time_step = problem.time_step;
  bare.initial_configuration = problem.initial_configuration;
  bare.final_configuration = problem.final_configuration;
  bare.bounds = problem.bounds;
  bare.minimize_effort = problem.minimize_effort;
  return bare;
}

TranscriptionSizes sizes_of(const Transcription& transcription) {
  return {double(transcription.num_variables()), double(transcription.num_constraints()),
          double(transcription.jacobian_rows().size()),
          double(transcription.hessian_rows().size())};
}

std::string gigabytes(double bytes) {
  std::ostringstream text;
  text.precision(3);
  text << bytes / (1024.0 * 1024.0 * 1024.0) << " GiB";
  return text.str();
}

}  // namespace

TranscriptionSizes minimum_transcription_sizes(const Model<double>& model,
                                               const TrajectoryProblem& problem) {
  const Transcription few(model, bare_problem(problem, kMeasuredKnots));
  const Transcription more(model, bare_problem(problem, kMeasuredKnots + 1));
  const TranscriptionSizes a = sizes_of(few), b = sizes_of(more);
  const double extra_knots = double(problem.num_knots) - kMeasuredKnots;
  return {a.variables + extra_knots * (b.variables - a.variables),
          a.constraints + extra_knots * (b.constraints - a.constraints),
          a.jacobian_nonzeros + extra_knots * (b.jacobian_nonzeros - a.jacobian_nonzeros),
          a.hessian_nonzeros + extra_knots * (b.hessian_nonzeros - a.hessian_nonzeros)};
}

double minimum_solve_bytes(const TranscriptionSizes& sizes) {
  constexpr double kBytesPerNonzero = 16 + 8 + 16, kVectors = 20;
  return kBytesPerNonzero * (sizes.jacobian_nonzeros + sizes.hessian_nonzeros) +
         kVectors * 8 * (sizes.variables + sizes.constraints);
}

double physical_memory_bytes() {
  std::ifstream meminfo("/proc/meminfo");
  for (std::string key; meminfo >> key;) {
    double kilobytes = 0;
    std::string unit;
    meminfo >> kilobytes >> unit;
    if (key == "MemTotal:") return kilobytes * 1024;
  }
  return 0;
}

void check_memory_need(const Model<double>& model, const TrajectoryProblem& problem) {
  if (problem.num_knots <= kMeasuredKnots + 1) return;
  const double machine = physical_memory_bytes();
  if (machine <= 0) return;
  const TranscriptionSizes sizes = minimum_transcription_sizes(model, problem);
  const double need = minimum_solve_bytes(sizes);
  if (need <= machine) return;
  std::ostringstream text;
  text.precision(3);
  text << "trajectory problem: num_knots: " << problem.num_knots << " knots need at least "
       << gigabytes(need) << " to solve (" << sizes.variables << " variables, " << sizes.constraints
       << " constraints, " << sizes.jacobian_nonzeros + sizes.hessian_nonzeros
       << " Jacobian and Hessian nonzeros before contacts and targets), more than this "
          "machine's "
       << gigabytes(machine) << "; use fewer knots (a lower rate or a shorter duration)";
  throw InputError(text.str());
}

}  // namespace torq
