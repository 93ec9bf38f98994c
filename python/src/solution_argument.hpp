#pragma once
// The solution argument of torq.view, torq.simulate and solve(initial_guess=...): a
// torq.Solution or the path of a solution file, read and checked against its robot as the
// command line reads its files.
#include <pybind11/pybind11.h>

#include <string>

#include "torq/io/solution_file.hpp"

namespace torq::python {

struct SolutionArgument {
  io::SolutionFile file;
  /// What names it on a page and in messages: the file's path, or for a solve's result
  /// "solution of task NAME".
  std::string source;
};

/// Raises TypeError for anything but a Solution, a str or an os.PathLike; FileNotFoundError
/// or ValueError (naming the file and field) for a missing or malformed file.
SolutionArgument solution_argument(const pybind11::handle& solution, const char* keyword);

}  // namespace torq::python
