// A task solved through the installed torq::tasks (task files, the transcription, either
// solver): the iiwa holds its end effector at a point for 0.5 s, solved with Ipopt and then
// with torq's own interior-point method through the one entry, torq::solve.
#include <cstdio>

#include "torq/solvers/solve.hpp"
#include "torq/tasks/task.hpp"

int main() {
  const char* task_text = R"(name: hold
robot: {model: iiwa14}
duration: 0.5
rate: 10
nominal: {configuration: [0.0, 0.0, 0.0, -1.34, 0.0, 0.8, 0.0]}
targets:
  - {frame: iiwa_link_ee, at: all, position: [0.5, 0.0, 0.8]}
)";
  torq::Task task = torq::parse_task(task_text, "hold.yaml", ".");
  torq::Transcription transcription(task.model(), task.problem);
  const Eigen::VectorXd guess = transcription.initial_guess(task.nominal_configuration);
  torq::SolverSettings settings = task.solver;  // the task file's solver: section
  bool solved = true;
  for (const torq::SolverBackend backend :
       {torq::SolverBackend::Ipopt, torq::SolverBackend::Torq}) {
    settings.backend = backend;
    const torq::SolveResult result = torq::solve(transcription, guess, settings);
    std::printf("%s: status %s after %d iterations, constraint violation %.3g\n",
                backend == torq::SolverBackend::Ipopt ? "ipopt" : "torq",
                std::string(torq::solve_status_name(result.status)).c_str(), result.iterations,
                result.constraint_violation);
    solved = solved && result.solved();
  }
  return solved ? 0 : 1;
}
