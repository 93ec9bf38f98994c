// Task files and their solution: Task.from_file, Task.from_dict, solve.
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <filesystem>
#include <optional>
#include <variant>

#include "bindings.hpp"
#include "solution_argument.hpp"
#include "solution_record.hpp"
#include "torq/common/error.hpp"
#include "torq/tasks/option_words.hpp"
#include "torq/tasks/solution_guess.hpp"
#include "torq/tasks/solve_task.hpp"
#include "torq/tasks/task.hpp"
#include "torq/tasks/task_solution.hpp"

namespace py = pybind11;

namespace torq::python {
namespace {

using IpoptOptionValue = std::variant<int, double, std::string>;

/// The task's YAML text from a dict with the task file's keys: JSON text, which is YAML, with
/// NumPy arrays and scalars written as lists and numbers.
std::string task_text_of(const py::dict& task) {
  const py::object json = py::module_::import("json");
  const py::cpp_function plain = [](const py::object& value) -> py::object {
    if (py::hasattr(value, "tolist")) return value.attr("tolist")();
    throw py::type_error("task: a value of type " +
                         py::str(py::type::of(value).attr("__name__")).cast<std::string>() +
                         " is not a number, string, list or dict");
  };
  return json.attr("dumps")(task, py::arg("indent") = 1, py::arg("default") = plain)
      .cast<std::string>();
}

std::shared_ptr<Task> task_from_dict(const py::dict& task,
                                     const std::optional<std::string>& base_directory) {
  const std::string text = task_text_of(task);
  const std::string base = base_directory.value_or(std::filesystem::current_path().string());
  return std::make_shared<Task>(parse_task(text, "task dict", base));
}

/// The value of a keyword that takes one of `words`, or InputError naming the keyword.
template <typename Value, std::size_t N>
Value word_of(const char* keyword, const std::string& text,
              const std::array<OptionWord<Value>, N>& words) {
  const std::optional<Value> value = parse_option_word(words, text);
  if (!value)
    throw InputError(std::string(keyword) + ": expected " + list_option_words(words, "\"") +
                     ", got \"" + text + "\"");
  return *value;
}

/// solve()'s keywords, each overriding the task's `solver:` section when given (the same
/// options as `torq solve`'s).
struct SolveKeywords {
  std::optional<std::string> dynamics, hessian, solver, mu_strategy, mu_oracle, corrector, scaling,
      linear_solver;
  std::optional<double> tolerance, max_time;
  std::optional<int> max_iterations, print_level;
  std::map<std::string, IpoptOptionValue> ipopt_options;
  std::optional<int> threads;
};

void apply(const SolveKeywords& keywords, Task& task) {
  SolverSettings& options = task.solver;
  if (keywords.solver) options.backend = word_of("solver", *keywords.solver, kSolverWords);
  if (keywords.dynamics)
    task.problem.dynamics = word_of("dynamics", *keywords.dynamics, kDynamicsWords);
  if (keywords.hessian) options.hessian = word_of("hessian", *keywords.hessian, kHessianWords);
  if (keywords.mu_strategy)
    options.mu_strategy = word_of("mu_strategy", *keywords.mu_strategy, kMuStrategyWords);
  if (keywords.mu_oracle)
    options.ipopt.mu_oracle = word_of("mu_oracle", *keywords.mu_oracle, kMuOracleWords);
  if (keywords.corrector)
    options.corrector = word_of("corrector", *keywords.corrector, kCorrectorWords);
  if (keywords.scaling)
    options.physical_scaling = word_of("scaling", *keywords.scaling, kScalingWords);
  if (keywords.linear_solver) options.linear_solver = *keywords.linear_solver;
  if (keywords.tolerance) {
    if (!(*keywords.tolerance > 0))
      throw InputError("tolerance: expected a positive number, got " +
                       std::to_string(*keywords.tolerance));
    options.tolerance = *keywords.tolerance;
  }
  if (keywords.max_time) {
    if (!(*keywords.max_time > 0))
      throw InputError("max_time: expected a positive number of seconds, got " +
                       std::to_string(*keywords.max_time));
    options.max_wall_time_s = *keywords.max_time;  // wall time, as --max-time
  }
  if (keywords.max_iterations) {
    if (*keywords.max_iterations < 0)
      throw InputError("max_iterations: expected a nonnegative integer, got " +
                       std::to_string(*keywords.max_iterations));
    options.max_iterations = *keywords.max_iterations;
  }
  if (keywords.threads) {
    if (*keywords.threads < 0 || *keywords.threads > kMaxThreads)
      throw InputError("threads: expected 0 (one per core) or a count of threads up to " +
                       std::to_string(kMaxThreads) + ", got " + std::to_string(*keywords.threads));
    task.threads = *keywords.threads;
  }
  if (keywords.print_level) {
    if (*keywords.print_level < 0 || *keywords.print_level > 12)
      throw InputError("print_level: expected an integer in 0..12, got " +
                       std::to_string(*keywords.print_level));
    options.print_level = *keywords.print_level;
  }
  for (const auto& [name, value] : keywords.ipopt_options) {
    if (const int* integer = std::get_if<int>(&value))
      options.ipopt.integer_options[name] = *integer;
    else if (const double* number = std::get_if<double>(&value))
      options.ipopt.numeric_options[name] = *number;
    else
      options.ipopt.string_options[name] = std::get<std::string>(value);
  }
}

/// The initial guess: the task's nominal configuration at every knot, or the trajectory of a
/// Solution or a solution file (as `torq solve --initial-guess` reads it: sizes checked), with
/// its multipliers for a warm start where they are of this problem's sizes and formulation.
SolutionStart guess_of(const py::object& initial_guess, const Task& task,
                       const Transcription& transcription) {
  if (initial_guess.is_none())
    return {transcription.initial_guess(task.nominal_configuration), {}, {}};
  if (py::isinstance<SolutionRecord>(initial_guess)) {
    const SolutionRecord& solution = initial_guess.cast<const SolutionRecord&>();
    return solution_start(solution.document,
                          solution.source.empty() ? "initial_guess" : solution.source,
                          transcription);
  }
  if (const std::optional<std::string> path = path_argument(initial_guess))
    return read_solution_start(*path, transcription);
  throw py::type_error(
      "initial_guess: expected a torq.Solution or the path of a solution file, got " +
      python_type_name(initial_guess));
}

std::shared_ptr<SolutionRecord> solve_for_python(const Task& given, const SolveKeywords& keywords,
                                                 const py::object& initial_guess,
                                                 const py::object& callback) {
  Task task = given;  // the keywords apply to this solve, not to the Task object
  apply(keywords, task);
  Transcription transcription(task.model(), task.problem);
  const SolutionStart start = guess_of(initial_guess, task, transcription);
  check_solver_settings(task.solver);

  // Ipopt calls back from this thread with the GIL released: each iteration takes it back to
  // look for Ctrl-C and to call the user's callback. A Python exception from either stops the
  // solve and is raised once Ipopt has returned.
  std::optional<py::error_already_set> python_error;
  task.solver.on_iteration = [&](const IterationRecord& record) {
    py::gil_scoped_acquire gil;
    try {
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      if (callback.is_none()) return true;
      const py::object answer = callback(IterationRecord(record));
      return answer.is_none() || PyObject_IsTrue(answer.ptr()) == 1;
    } catch (py::error_already_set& error) {
      python_error.emplace(std::move(error));
      return false;
    }
  };
  SolveResult result;
  {
    py::gil_scoped_release release;
    result = solve_task(task, transcription, start.guess, start.warm_start);
  }
  if (python_error) throw std::move(*python_error);
  const double max_dynamics_defect = transcription.largest_dynamics_defect(result.x);
  return std::make_shared<SolutionRecord>(
      solution_document(task, transcription, task.solver.hessian, result, max_dynamics_defect,
                        reported_violations(task, transcription, result)));
}

void bind_iteration_record(py::module_& module) {
  py::class_<IterationRecord>(module, "IterationRecord",
                              "One iteration of a solve, as solve()'s callback receives it.")
      .def_readonly("iteration", &IterationRecord::iteration)
      .def_readonly("objective", &IterationRecord::objective)
      .def_readonly("infeasibility", &IterationRecord::infeasibility,
                    "The solver's primal infeasibility.")
      .def_readonly("time_s", &IterationRecord::time_s, "Wall time since the solve started, s.")
      .def("__repr__", [](const IterationRecord& r) {
        return "<torq.IterationRecord " + std::to_string(r.iteration) + ": objective " +
               std::to_string(r.objective) + ", infeasibility " + std::to_string(r.infeasibility) +
               ">";
      });
}

void bind_task_class(py::module_& module) {
  py::class_<Task, std::shared_ptr<Task>>(
      module, "Task",
      "A trajectory-optimization task (README.md, \"Task files\"): robot, horizon, nominal "
      "configuration, contacts, targets, bounds, cost and solver options.")
      .def_static("from_file", &load_task, py::arg("path"),
                  "Loads a task file (YAML). Raises FileNotFoundError for a missing file, "
                  "ValueError naming the line and field for a bad one.")
      .def_static("from_dict", &task_from_dict, py::arg("task"),
                  py::arg("base_directory") = py::none(),
                  "A task from a dict with the task file's keys (NumPy arrays allowed as "
                  "lists). base_directory resolves relative URDF paths (default: the current "
                  "directory). Raises ValueError naming the field for bad input.")
      .def_readonly("name", &Task::name)
      .def_readonly("path", &Task::path, "The task file, as given (empty for a dict).")
      .def_property_readonly(
          "robot", [](const Task& task) -> const Robot& { return task.robot; },
          py::return_value_policy::reference_internal, "The loaded robot.")
      .def_property_readonly(
          "model", [](const Task& task) -> const Model<double>& { return task.model(); },
          py::return_value_policy::reference_internal, "The robot's model.")
      .def_readonly("duration", &Task::duration, "Horizon, s.")
      .def_readonly("rate", &Task::rate, "Knots per second.")
      .def_property_readonly(
          "num_knots", [](const Task& task) { return task.problem.num_knots; },
          "duration * rate + 1.")
      .def_property_readonly(
          "time_step", [](const Task& task) { return task.problem.time_step; }, "s.")
      .def_property_readonly(
          "dynamics",
          [](const Task& task) { return option_word_text(kDynamicsWords, task.problem.dynamics); },
          "The task's dynamics defects: \"inverse\" or \"forward\".")
      .def_property_readonly(
          "hessian",
          [](const Task& task) { return option_word_text(kHessianWords, task.solver.hessian); },
          "\"exact\" or \"limited-memory\".")
      .def_readonly("nominal_configuration", &Task::nominal_configuration,
                    "The initial guess at every knot (nq).")
      .def("__repr__", [](const Task& task) {
        return "<torq.Task '" + task.name + "' " + task.robot_model + ", " +
               std::to_string(task.problem.num_knots) + " knots>";
      });
}

}  // namespace

void bind_task(py::module_& module) {
  bind_iteration_record(module);
  bind_task_class(module);
  module.def(
      "solve",
      [](const Task& task, std::optional<std::string> dynamics, std::optional<std::string> hessian,
         std::optional<std::string> solver, const py::object& initial_guess,
         const py::object& callback, std::optional<double> tolerance,
         std::optional<int> max_iterations, std::optional<double> max_time,
         std::optional<std::string> mu_strategy, std::optional<std::string> mu_oracle,
         std::optional<std::string> corrector, std::optional<std::string> scaling,
         std::optional<std::string> linear_solver, std::optional<int> print_level,
         std::map<std::string, IpoptOptionValue> ipopt_options, std::optional<int> threads) {
        SolveKeywords keywords{dynamics,
                               hessian,
                               solver,
                               mu_strategy,
                               mu_oracle,
                               corrector,
                               scaling,
                               linear_solver,
                               tolerance,
                               max_time,
                               max_iterations,
                               print_level,
                               std::move(ipopt_options),
                               threads};
        return solve_for_python(task, keywords, initial_guess, callback);
      },
      py::arg("task"), py::kw_only(), py::arg("dynamics") = py::none(),
      py::arg("hessian") = py::none(), py::arg("solver") = py::none(),
      py::arg("initial_guess") = py::none(), py::arg("callback") = py::none(),
      py::arg("tolerance") = py::none(), py::arg("max_iterations") = py::none(),
      py::arg("max_time") = py::none(), py::arg("mu_strategy") = py::none(),
      py::arg("mu_oracle") = py::none(), py::arg("corrector") = py::none(),
      py::arg("scaling") = py::none(), py::arg("linear_solver") = py::none(),
      py::arg("print_level") = py::none(),
      py::arg("ipopt_options") = std::map<std::string, IpoptOptionValue>{},
      py::arg("threads") = py::none(),
      "Transcribes the task and solves it with Ipopt or torq's own interior-point method, as "
      "`torq solve` does; returns a Solution (any status: check solution.status).\n\n"
      "initial_guess: None (the task's nominal configuration at every knot, zero velocities, "
      "torques and forces), or a Solution or the path of a solution file of the same task's "
      "sizes (knots, joints, contacts), whose q, v, tau and lambda the solve starts from, and, "
      "where its multipliers are of a problem of the same sizes and formulation, a warm start "
      "from them too, as `torq solve --initial-guess FILE` does.\n\n"
      "Keywords override the task's solver section, as torq solve's options do: dynamics "
      "(\"inverse\" | \"forward\"), hessian (\"exact\" | \"limited-memory\"), solver "
      "(\"ipopt\" | \"torq\": torq's interior-point method, which takes hessian, tolerance, "
      "max_iterations, max_time, print_level, mu_strategy, mu_oracle \"probing\", corrector, "
      "scaling and a torq linear solver), tolerance, max_iterations, "
      "max_time (s of wall time; max_cpu_time in ipopt_options), mu_strategy (\"monotone\" | "
      "\"adaptive\"; default: monotone for Ipopt, adaptive for torq's method), mu_oracle "
      "(\"quality-function\" | \"probing\" | \"loqo\"), corrector "
      "(\"none\" | \"affine\": Mehrotra's corrector, Ipopt's corrector_type; default: none for "
      "Ipopt, affine for torq's method), scaling "
      "(\"physical\" | \"gradient\"), linear_solver (\"mumps\", \"torq\", ...), print_level "
      "(0..12), ipopt_options (any other Ipopt option: name -> int, float or str), threads "
      "(threads that evaluate the constraints and derivatives, split over the knots; 0: one "
      "per core, the default; the solution does not depend on it).\n\n"
      "callback(record: IterationRecord) is called after every iteration; returning False "
      "stops the solve with the status user_stop, and an exception it raises stops it and is "
      "raised. The GIL is released while the solver works. Raises ValueError for a bad option.");
}

}  // namespace torq::python
