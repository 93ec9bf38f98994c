#include "solution_argument.hpp"

#include "solution_record.hpp"

namespace py = pybind11;

namespace torq::python {

std::optional<std::string> path_argument(const py::handle& value) {
  if (!py::isinstance<py::str>(value) && !py::hasattr(value, "__fspath__")) return std::nullopt;
  return py::module_::import("os").attr("fspath")(value).cast<std::string>();
}

std::string python_type_name(const py::handle& value) {
  return py::str(py::type::of(value).attr("__name__")).cast<std::string>();
}

SolutionArgument solution_argument(const py::handle& solution, const char* keyword) {
  if (py::isinstance<SolutionRecord>(solution)) {
    const SolutionRecord& record = solution.cast<const SolutionRecord&>();
    // A solve's result was never a file: it is checked as one (its robot loaded again), so
    // that what follows sees exactly what the file it would save reads back as.
    const std::string source =
        record.source.empty()
            ? "solution of task " + record.document.value("task", std::string("?"))
            : record.source;
    return {io::read_solution_text(io::to_text(record.document), source), source};
  }
  if (const std::optional<std::string> path = path_argument(solution))
    return {io::read_solution_file(*path), *path};
  throw py::type_error(std::string(keyword) + ": expected a torq.Solution or the path of a " +
                       "solution file, got " + python_type_name(solution));
}

}  // namespace torq::python
