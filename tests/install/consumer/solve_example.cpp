// A task solved through the installed torq::tasks (task files, the transcription, Ipopt):
// the iiwa holds its end effector at a point for 0.5 s.
#include <cstdio>

#include "torq/solvers/ipopt/ipopt_solver.hpp"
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
  const torq::SolveResult result = torq::solve_with_ipopt(
      transcription, transcription.initial_guess(task.nominal_configuration), task.solver);
  std::printf("status %s after %d iterations, constraint violation %.3g\n",
              std::string(torq::solve_status_name(result.status)).c_str(), result.iterations,
              result.constraint_violation);
  return result.solved() ? 0 : 1;
}
