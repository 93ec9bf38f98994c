#pragma once
// torq's knot-structured KKT solver as Ipopt's linear solver (internal to the adapter).
//
// Debian's Ipopt 3.11.9 has no public interface for a new linear solver, but its loader of
// the HSL routines takes function pointers (LSL_setMA27): torq offers its solver through the
// four MA27 entry points, and Ipopt runs with linear_solver=ma27. Ipopt hands them its
// augmented system as triplets over its own order of indices: the free variables (it removes
// the ones whose bounds are equal), a slack per inequality row, then the multipliers of the
// equality rows and of the inequality rows. The restoration phase adds, before the slacks,
// two variables per equality row and two per inequality row (n_c, p_c, n_d, p_d). The knot
// of each index follows from the transcription's KnotLayout. While a solve runs, a scope of
// this class is the MA27 routines' context (one per thread).
#include <functional>
#include <memory>
#include <string>

#include "torq/solvers/ipopt/ipopt_solver.hpp"
#include "torq/solvers/kkt/knot_kkt_solver.hpp"
#include "torq/transcription/transcription.hpp"

namespace torq::detail {

/// The layout of Ipopt's augmented system for `transcription`; with `restoration`, that of
/// its restoration phase.
KktLayout ipopt_kkt_layout(const Transcription& transcription, bool restoration);

class KnotLinearSolverScope {
 public:
  /// Makes torq's solver Ipopt's MA27 for this thread until the scope ends.
  KnotLinearSolverScope(const Transcription& transcription, KktElimination elimination,
                        std::function<void(const KktMatrixView&)> on_factorization = {});
  ~KnotLinearSolverScope();
  KnotLinearSolverScope(const KnotLinearSolverScope&) = delete;
  KnotLinearSolverScope& operator=(const KnotLinearSolverScope&) = delete;

  /// Why the last analysis failed (empty if none did): Ipopt only sees an error code.
  const std::string& error() const;
  /// Factorizations so far, and their total time in seconds (for the benchmarks).
  int factorizations() const;
  double factorization_seconds() const;

  struct Context;

 private:
  std::unique_ptr<Context> context_;
};

}  // namespace torq::detail
