#pragma once
// Ctrl-C (SIGINT) and SIGTERM during a solve: the first asks the solver to stop at the end of
// the current iteration, so that the least infeasible iterate is written with the status
// user_stop; a second one ends the process at once (by that signal, as if torq had not
// caught it), leaving no temporary output file behind.
#include <functional>

#include "torq/solvers/solve_result.hpp"

namespace torq::cli {

class StopOnSignal {
 public:
  /// Installs the handlers, and wraps `on_iteration` (which may be empty) so that it returns
  /// false, stopping the solve, once a signal has come. Both last as long as this object.
  explicit StopOnSignal(std::function<bool(const IterationRecord&)>& on_iteration);
  ~StopOnSignal();
  StopOnSignal(const StopOnSignal&) = delete;
  StopOnSignal& operator=(const StopOnSignal&) = delete;

  /// The signal that asked to stop, or 0.
  static int received();
};

}  // namespace torq::cli
