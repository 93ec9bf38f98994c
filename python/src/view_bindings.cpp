// torq.view: the page of `torq view` for solutions in memory or in files.
#include <pybind11/stl.h>

#include <vector>

#include "bindings.hpp"
#include "solution_argument.hpp"
#include "torq/io/json.hpp"
#include "torq/viewer/view_data.hpp"

namespace py = pybind11;

namespace torq::python {
namespace {

/// One solution or a list (or tuple) of them: the first is animated, the others are ghosts.
std::vector<py::handle> solutions_of(const py::handle& solutions) {
  if (py::isinstance<py::list>(solutions) || py::isinstance<py::tuple>(solutions)) {
    std::vector<py::handle> items;
    for (const py::handle& item : solutions) items.push_back(item);
    if (items.empty()) throw py::value_error("view: expected at least one solution");
    return items;
  }
  return {solutions};
}

void view(const py::object& solutions, const py::object& path) {
  const std::optional<std::string> out = path_argument(path);
  if (!out)
    throw py::type_error("view: path: expected a str or os.PathLike, got " +
                         python_type_name(path));
  if (out->empty()) throw py::value_error("view: the page's path is empty");
  // Every solution is read and checked before anything is written: a bad one leaves no page.
  std::vector<io::Json> data;
  for (const py::handle& solution : solutions_of(solutions)) {
    const SolutionArgument argument = solution_argument(solution, "view");
    data.push_back(viewer::view_data(argument.file, argument.source));
  }
  io::write_file_atomically(*out, viewer::view_page_of_solutions(data));
}

}  // namespace

void bind_view(py::module_& module) {
  module.def("view", &view, py::arg("solutions"), py::arg("path"),
             "Writes the page `torq view` writes (one self-contained HTML file: the robot "
             "animated with its contact forces and targets, plots of q, v, tau and lambda with "
             "their limits, the solver's convergence) for a Solution or the path of a solution "
             "file, or a list of them (the first animated, the others as ghosts), to path, "
             "atomically. Raises TypeError for another kind of argument, FileNotFoundError or "
             "ValueError for a missing or malformed solution file; nothing is written then.");
}

}  // namespace torq::python
