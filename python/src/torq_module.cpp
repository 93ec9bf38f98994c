// `import torq`: the library's robots, dynamics, tasks and solver from Python.
#include "bindings.hpp"

PYBIND11_MODULE(torq, module) {
  module.doc() =
      "torq: robot trajectory optimization by direct transcription, for robots with rigid "
      "contacts. Robots and their dynamics (load_robot, Data, inverse_dynamics, ...), task "
      "files (Task) and their solution with Ipopt or torq's own method (solve, Solution), the "
      "page of torq view (view) and playback in MuJoCo (simulate, Simulation). Arrays are NumPy "
      "float64; "
      "bad input raises ValueError, a missing file FileNotFoundError.";
  torq::python::bind_errors(module);
  torq::python::bind_model(module);
  torq::python::bind_dynamics(module);
  torq::python::bind_solution(module);
  torq::python::bind_task(module);
  torq::python::bind_view(module);
  torq::python::bind_simulation(module);
}
