// Solution: a solve's result, saved and loaded in the solution file format.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <limits>

#include "bindings.hpp"
#include "solution_record.hpp"
#include "torq/io/solution_file.hpp"

namespace py = pybind11;

namespace torq::python {
namespace {

/// A number of the document; null (JSON's stand-in for a non-finite number) is NaN.
double number_or_nan(const io::Json& value) {
  return value.is_number() ? value.get<double>() : std::numeric_limits<double>::quiet_NaN();
}

/// An array of equally long rows of numbers as a matrix; `columns` for an empty array.
RowMatrix rows_of(const io::Json& rows, Eigen::Index columns) {
  if (!rows.empty()) columns = static_cast<Eigen::Index>(rows.front().size());
  RowMatrix matrix(static_cast<Eigen::Index>(rows.size()), columns);
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t j = 0; j < rows[i].size(); ++j)
      matrix(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
          number_or_nan(rows[i][j]);
  return matrix;
}

/// The document's value at `key`, or None when the file has no such field (a file that
/// `torq simulate` wrote has no solver status, say).
py::object field(const SolutionRecord& solution, const char* key) {
  if (!solution.document.contains(key)) return py::none();
  const io::Json& value = solution.document.at(key);
  if (value.is_null()) return py::float_(std::numeric_limits<double>::quiet_NaN());
  if (value.is_string()) return py::str(value.get<std::string>());
  if (value.is_number_integer()) return py::int_(value.get<long long>());
  if (value.is_number()) return py::float_(value.get<double>());
  throw std::logic_error(std::string("solution field '") + key + "' is not a scalar");
}

/// The per-iteration log as a dict of arrays (iteration, objective, infeasibility, time_s).
py::dict log_of(const SolutionRecord& solution) {
  const io::Json empty = io::Json::array();
  const io::Json& log = solution.document.contains("log") ? solution.document.at("log") : empty;
  Eigen::VectorXi iteration(static_cast<Eigen::Index>(log.size()));
  VectorX<double> objective(iteration.size()), infeasibility(iteration.size()),
      time_s(iteration.size());
  for (std::size_t k = 0; k < log.size(); ++k) {
    const auto i = static_cast<Eigen::Index>(k);
    iteration[i] = log[k].at("iter").get<int>();
    objective[i] = number_or_nan(log[k].at("objective"));
    infeasibility[i] = number_or_nan(log[k].at("infeasibility"));
    time_s[i] = number_or_nan(log[k].at("time_s"));
  }
  py::dict out;
  out["iteration"] = iteration;
  out["objective"] = objective;
  out["infeasibility"] = infeasibility;
  out["time_s"] = time_s;
  return out;
}

std::vector<std::string> contact_frames(const SolutionRecord& solution) {
  std::vector<std::string> frames;
  for (const io::Json& contact : solution.document.at("contacts"))
    frames.push_back(contact.at("frame").get<std::string>());
  return frames;
}

template <typename Matrix>
auto view_of(Matrix SolutionRecord::*member) {
  return [member](const SolutionRecord& solution) -> const Matrix& { return solution.*member; };
}

}  // namespace

SolutionRecord::SolutionRecord(io::Json solution_document, std::string source_file)
    : document(std::move(solution_document)), source(std::move(source_file)) {
  const io::Json& times_json = document.at("times");
  times.resize(static_cast<Eigen::Index>(times_json.size()));
  for (std::size_t k = 0; k < times_json.size(); ++k)
    times[static_cast<Eigen::Index>(k)] = number_or_nan(times_json[k]);
  q = rows_of(document.at("q"), 0);
  v = rows_of(document.at("v"), 0);
  tau = rows_of(document.at("tau"), 0);
  lambda = rows_of(document.at("lambda"), 0);
}

void bind_solution(py::module_& module) {
  const auto read_only = py::return_value_policy::reference_internal;
  py::class_<SolutionRecord, std::shared_ptr<SolutionRecord>>(
      module, "Solution",
      "A trajectory in the solution file format (FORMULATION.md): the result of solve(), or a "
      "file read by Solution.load. Arrays are read-only views, one row per knot (q, v) or per "
      "interval between knots (tau, lambda).")
      .def_property_readonly("times", view_of(&SolutionRecord::times), read_only,
                             "Time of every knot, s (num_knots).")
      .def_property_readonly("q", view_of(&SolutionRecord::q), read_only,
                             "Configurations, num_knots x nq.")
      .def_property_readonly("v", view_of(&SolutionRecord::v), read_only,
                             "Velocities, num_knots x nv.")
      .def_property_readonly("tau", view_of(&SolutionRecord::tau), read_only,
                             "Actuated joint torques, (num_knots - 1) x num_actuated.")
      .def_property_readonly("lambda_", view_of(&SolutionRecord::lambda), read_only,
                             "Contact forces stacked in the order of contact_frames, "
                             "(num_knots - 1) x their dimension (`lambda` is a Python keyword).")
      .def_property_readonly(
          "num_knots", [](const SolutionRecord& s) { return s.times.size(); }, "Knots.")
      .def_property_readonly(
          "status", [](const SolutionRecord& s) { return field(s, "status"); },
          "The solver's status (FORMULATION.md: solved, iteration_limit, user_stop, ...), or "
          "None for a file without one.")
      .def_property_readonly(
          "message", [](const SolutionRecord& s) { return field(s, "message"); },
          "The solver's words for the status, or None.")
      .def_property_readonly(
          "iterations", [](const SolutionRecord& s) { return field(s, "iterations"); },
          "Iterations of the solve, or None.")
      .def_property_readonly(
          "objective", [](const SolutionRecord& s) { return field(s, "objective"); },
          "The final objective, or None.")
      .def_property_readonly(
          "solve_time_s", [](const SolutionRecord& s) { return field(s, "solve_time_s"); },
          "Wall time of the solve, s, or None.")
      .def_property_readonly(
          "constraint_violation",
          [](const SolutionRecord& s) { return field(s, "constraint_violation"); },
          "Largest violation of a constraint or bound at the final point, or None.")
      .def_property_readonly(
          "max_dynamics_defect",
          [](const SolutionRecord& s) { return field(s, "max_dynamics_defect"); },
          "Largest dynamics defect at the final point, or None.")
      .def_property_readonly(
          "task", [](const SolutionRecord& s) { return field(s, "task"); }, "The task's name.")
      .def_property_readonly(
          "dynamics", [](const SolutionRecord& s) { return field(s, "dynamics"); },
          "\"inverse\" or \"forward\": the defects the solve used.")
      .def_property_readonly(
          "hessian", [](const SolutionRecord& s) { return field(s, "hessian"); },
          "\"exact\" or \"limited-memory\".")
      .def_property_readonly(
          "time_step", [](const SolutionRecord& s) { return field(s, "time_step"); },
          "Time between knots, s.")
      .def_property_readonly(
          "joint_names",
          [](const SolutionRecord& s) {
            return s.document.at("joint_names").get<std::vector<std::string>>();
          },
          "The actuated joints, in the order of the columns of tau.")
      .def_property_readonly("contact_frames", &contact_frames,
                             "The contact frames, in the order of the columns of lambda_.")
      .def_property_readonly("log", &log_of,
                             "Per-iteration log: a dict of arrays iteration, objective, "
                             "infeasibility, time_s.")
      .def(
          "save",
          [](const SolutionRecord& s, const std::string& path) {
            io::write_file_atomically(path, io::to_text(s.document));
          },
          py::arg("path"),
          "Writes the solution file (what `torq solve` writes as solution.json), atomically.")
      .def_static(
          "load",
          [](const std::string& path) {
            return std::make_shared<SolutionRecord>(io::read_solution_file(path).document, path);
          },
          py::arg("path"),
          "Reads a solution file, checking it against the robot it names. Raises "
          "FileNotFoundError for a missing file, ValueError for a malformed one.")
      .def(
          "to_json", [](const SolutionRecord& s) { return io::to_text(s.document); },
          "The solution file's text.")
      .def("__repr__", [](const SolutionRecord& s) {
        const py::object status = field(s, "status");
        return "<torq.Solution " + std::to_string(s.times.size()) + " knots, status " +
               py::str(status).cast<std::string>() + ">";
      });
}

}  // namespace torq::python
