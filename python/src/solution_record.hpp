#pragma once
// What a Python `torq.Solution` holds: the solution file's document (FORMULATION.md), as a
// solve made it or a file gave it, and its trajectory as matrices that NumPy views in place.
#include <optional>
#include <string>

#include "torq/io/json.hpp"

namespace torq::python {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct SolutionRecord {
  /// Reads the trajectory out of a document that is a valid solution file (one a solve wrote,
  /// or one io::read_solution_file has checked).
  explicit SolutionRecord(io::Json solution_document, std::string source_file = "");

  io::Json document;
  /// The file it was read from (Solution.load), empty for a solve's result.
  std::string source;
  VectorX<double> times;
  RowMatrix q, v, tau, lambda;  // one row per knot (q, v) or per interval (tau, lambda)
};

}  // namespace torq::python
