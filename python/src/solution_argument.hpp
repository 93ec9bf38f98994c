#pragma once
// The solution argument of torq.view, torq.simulate and solve(initial_guess=...): a
// torq.Solution or the path of a solution file, read and checked against its robot as the
// command line reads its files.
#include <pybind11/pybind11.h>

#include <optional>
#include <string>

#include "torq/io/solution_file.hpp"

namespace torq::python {

struct SolutionArgument {
  io::SolutionFile file;
  /// What names it on a page and in messages: the file's path, or for a solve's result
  /// "solution of task NAME".
  std::string source;
};

/// The path a str or an os.PathLike names; nullopt for anything else.
std::optional<std::string> path_argument(const pybind11::handle& value);

/// The name of a value's Python type, for TypeError's messages.
std::string python_type_name(const pybind11::handle& value);

/// Raises TypeError for anything but a Solution, a str or an os.PathLike; FileNotFoundError
/// or ValueError (naming the file and field) for a missing or malformed file.
SolutionArgument solution_argument(const pybind11::handle& solution, const char* keyword);

}  // namespace torq::python
