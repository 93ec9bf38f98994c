#include "solution_argument.hpp"

#include "solution_record.hpp"

namespace py = pybind11;

namespace torq::python {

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
  if (py::isinstance<py::str>(solution) || py::hasattr(solution, "__fspath__")) {
    const std::string path = py::module_::import("os").attr("fspath")(solution).cast<std::string>();
    return {io::read_solution_file(path), path};
  }
  throw py::type_error(std::string(keyword) + ": expected a torq.Solution or the path of a " +
                       "solution file, got " +
                       py::str(py::type::of(solution).attr("__name__")).cast<std::string>());
}

}  // namespace torq::python
