#pragma once
// A direct solver for the Newton (KKT) systems of an interior-point method on a
// transcription, working knot by knot in time proportional to the number of knots.
//
// The system is symmetric, over primal variables, slacks of inequality rows and multipliers:
//
//   [ W + Sigma_x + delta_w   0                J_c^T      J_d^T    ]
//   [ 0                       Sigma_s + dw    0          -I       ]
//   [ J_c                     0               -delta_c   0        ]
//   [ J_d                    -I                0         -delta_c ]
//
// given as triplets in any order of its indices (Ipopt's: x, s, y_c, y_d), with a layout that
// tells each index's knot ("stage") and kind. The pattern must have the structure of a
// transcription: the Hessian couples a stage with itself and the next; an equality row of
// stage k depends on the primal variables of stage k and possibly of stage k + 1 (then it is a
// dynamics "link" row, whose block in stage k + 1's variables must have full column rank);
// an inequality row depends on stage k only and has one slack.
//
// The factorization is a backward elimination, stage by stage from the last, chosen by
// `KktElimination`:
// - Pivoted: each stage's inequality rows and slacks are condensed into its
//   Hessian (2 x 2 pivots); the incoming link rows (block E in this stage's state, of full
//   column rank) are paired with the state by a QR of E, which makes the state an affine
//   function of the previous stage's variables. The stage's "front" (its controls, its own
//   equality rows, the variables the next front delayed, and the previous stage's primal
//   variables) is factored by a partial LDL^T with threshold 1 x 1 and 2 x 2 pivoting
//   (Duff and Reid; as MA57 and MUMPS do within a front) over all but the previous stage's
//   variables; a pivot that fails the threshold is delayed to the previous front with the
//   link rows the QR did not pair. The Schur complement on the previous stage's variables is
//   its cost-to-go. No pivot is smaller than the threshold allows, so the recursion does not
//   lose the inertia or the accuracy when the cost-to-go grows large.
// - Riccati: the generalized Riccati recursion (Vanroye et al., FATROP, IROS 2023), as an
//   exact block elimination: the stage's equality rows and the rows deferred to it are split
//   by a rank-revealing QR of their block in the controls, the rows of full rank there are
//   eliminated with a null-space basis, the rest (pure-state rows: contact placements depend
//   on q alone) are kept; the remaining controls are eliminated with the reduced Hessian's
//   Cholesky factor, which exists when the matrix has a minimizer's inertia (the
//   certificate; otherwise its eigen-decomposition counts the inertia); the link rows then
//   substitute the state. Faster (Cholesky and no pivot search), but on ill-conditioned
//   iterates (TALOS: cost-to-go of 1e8-1e9 against reduced Hessians with eigenvalues near
//   0.1) its updates cancel and the inertia and the residual go wrong. The pivoted
//   elimination's weakness is the converse: a pure-state row (a contact placement, q only)
//   has no pivot among a front's controls, since the state is substituted, not pivoted on;
//   at the paper's resolutions such rows are delayed from front to front and the fronts grow
//   to a thousand variables.
// - Automatic (the default): pivoted, and where it stops, Riccati if it certifies a
//   minimizer's inertia (below).
// Rows that remain at the first stage are dependent: the matrix is singular. Every step is a
// congruence with an invertible pivot block, so the inertia is the sum of the pivots'.
#include <Eigen/Core>
#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "torq/solvers/solver_settings.hpp"

namespace torq {

enum class KktIndexKind {
  Primal,                // a decision variable
  Slack,                 // the slack of an inequality row
  EqualityMultiplier,    // the multiplier of an equality row
  InequalityMultiplier,  // the multiplier of an inequality row
};

/// The knot (stage) and kind of every index of the KKT system.
struct KktLayout {
  int num_stages = 0;
  std::vector<int> stage;
  std::vector<KktIndexKind> kind;
};

struct KktInertia {
  int positive = 0, negative = 0, zero = 0;
};

enum class KktFactorizationStatus {
  Success,       // the matrix has the inertia of a minimizer's KKT matrix
  WrongInertia,  // nonsingular, but not with a minimizer's inertia
  Singular,      // dependent rows, or a singular reduced Hessian
  // The pivoted elimination delayed more rows than a front can carry (pure-state rows with
  // no acceptable pivot) and the Riccati elimination certifies no minimizer's inertia
  // either: the matrix may be nonsingular, but neither its inertia nor a solve is known. A
  // larger primal regularization makes it worse (it outweighs the rows' small couplings to
  // the controls), so an interior-point method should take another step instead.
  Breakdown,
};

/// How the stages are eliminated (see above). Automatic: pivoted, and where the pivoted
/// elimination stops (a row with no acceptable pivot down to the first stage), Riccati if
/// it certifies a minimizer's inertia; otherwise the matrix is reported singular.
enum class KktElimination { Pivoted, Riccati, Automatic };

/// How soon the pivoted elimination gives up when its fronts' delays grow (Breakdown).
/// Late: only where a front would carry eight delayed variables per variable and row of its
/// stage, for a caller that can only regularize and factorize again (Ipopt, through its
/// linear-solver interface, which reports a breakdown as a singular matrix). Early: at one
/// per variable and row, for a caller that answers a breakdown with another kind of step
/// (torq's interior-point method: its restoration phase). Only the automatic elimination
/// stops early, which then tries the Riccati elimination on the matrix at once instead of
/// growing the fronts.
enum class KktBreakdown { Late, Early };

/// What a solve's iterative refinement drives below its tolerance.
/// RightHandSide: max |b - K x| / max |b|. SolutionAndRightHandSide: Ipopt's residual ratio,
/// max |b - K x| / (min(max |x|, 1e6 max |b|) + max |b|), which counts a long step with a
/// small error as accurate (an interior-point method's steps are often much longer than
/// their right-hand sides).
enum class KktResidualTest { RightHandSide, SolutionAndRightHandSide };

/// Ipopt's residual ratio of a solve: the largest residual entry against the solution's and
/// the right-hand side's largest entries (KktResidualTest::SolutionAndRightHandSide).
inline double kkt_residual_ratio(double largest_residual, double solution_norm, double rhs_norm) {
  return largest_residual / std::max(std::min(solution_norm, 1e6 * rhs_norm) + rhs_norm, 1e-300);
}

/// The elimination a torq linear solver name (solver_settings.hpp) selects.
inline KktElimination torq_elimination(const std::string& name) {
  return name == kTorqPivotedLinearSolver   ? KktElimination::Pivoted
         : name == kTorqRiccatiLinearSolver ? KktElimination::Riccati
                                            : KktElimination::Automatic;
}

/// "Pivoted", "Riccati" or "Automatic".
const char* kkt_elimination_name(KktElimination elimination);

class KnotKktSolver {
 public:
  /// Analyses the pattern: `rows[e], columns[e]` (0-based; either triangle, duplicates are
  /// summed) of a matrix of dimension layout.stage.size(). Throws std::invalid_argument,
  /// naming the entry, if the pattern does not have the structure described above.
  /// The pattern is taken by value: a caller done with its own copy moves it in.
  KnotKktSolver(const KktLayout& layout, std::vector<int> rows, std::vector<int> columns,
                KktElimination elimination = KktElimination::Automatic);
  ~KnotKktSolver();
  KnotKktSolver(const KnotKktSolver&) = delete;
  KnotKktSolver& operator=(const KnotKktSolver&) = delete;

  int dimension() const;
  int num_primal() const;  // primal variables and slacks: the positive eigenvalues expected
  int num_dual() const;    // multipliers: the negative eigenvalues expected

  /// Factorizes the matrix with `values` in the order of the pattern. A value that is not
  /// finite makes it Singular, with the entry in the diagnosis.
  KktFactorizationStatus factorize(const double* values);
  /// The solver's own copy of the values (one per pattern entry), which the refinement's
  /// residuals read: a caller that writes the matrix there and passes it to factorize() saves
  /// the copy (and the memory of its own).
  double* value_buffer();
  /// KktBreakdown::Late unless set.
  void set_breakdown(KktBreakdown breakdown);
  /// Threads for the per-knot work of a factorization that does not depend on the
  /// recursion (each knot's incoming link rows paired with its state), split over the
  /// knots; the recursion itself runs knot after knot. The factors are the same bit for bit
  /// for any number. 1 (the calling thread alone) unless set.
  void set_threads(int threads);
  /// With equilibration the eliminations factorize D K D, D the diagonal that brings every
  /// row's largest entry near 1, instead of K: the same inertia (a congruence), and
  /// threshold pivots that mean something where an interior-point method's barrier terms
  /// spread the diagonal over 30 orders of magnitude (the paper's ANYmal jump minimizing
  /// effort: 1e-9 to 1e24, where K's computed inertia was wrong and D K D's is exact).
  /// Off unless set; it applies from the next factorize().
  void set_equilibration(bool equilibrate);
  /// With it, a factorization ends at the first stage that shows the matrix has not a
  /// minimizer's inertia (FATROP's way): WrongInertia and no solve, for a caller that only
  /// raises its regularization then (an interior-point method's inertia correction). The
  /// Riccati elimination knows it at an indefinite reduced Hessian; the pivoted one where the
  /// stages eliminated so far have more negative pivots than their rows (those a front
  /// delays included), or, where a front delays no row (the stages so far then form a KKT
  /// system of their own), not exactly their rows' number. inertia() is then an estimate: the
  /// Riccati elimination's one negative eigenvalue too many (it has at least that), the
  /// pivoted one's the count so far with the stages left counted as a minimizer's (Ipopt
  /// reads fewer negative eigenvalues than rows as a singular matrix, more as a wrong
  /// inertia). Off unless set (then the count is exact).
  void set_stop_at_wrong_inertia(bool stop);
  /// The elimination of the last factorization: Pivoted or Riccati (the automatic one tries
  /// both).
  KktElimination last_elimination() const;
  /// The inertia of the last factorized matrix (exact unless it was singular, or the
  /// factorization stopped at a wrong inertia: set_stop_at_wrong_inertia).
  KktInertia inertia() const;
  /// What went wrong in the last factorization, e.g. "stage 3: 2 dependent equality rows".
  const std::string& diagnosis() const;

  /// Solves in place with the last successful factorization, refining iteratively against
  /// the residual of the full matrix until the `test` is below `tolerance`, for at most
  /// `max_refinements` steps, and no longer once a step does not reduce it (as Ipopt's
  /// refinement stops). Returns the final residual relative to the right-hand side.
  double solve(double* rhs, double tolerance = 1e-12, int max_refinements = 3,
               KktResidualTest test = KktResidualTest::RightHandSide);
  /// solve() of `columns` right-hand sides at once, stored one after another (dimension()
  /// entries each): each pass over the factors serves all of them, where a pass's cost is
  /// mostly that of reading the factors. Each column is refined as solve() refines it, and
  /// its final relative residual goes to relative[column].
  void solve_columns(double* rhs, int columns, double* relative, double tolerance = 1e-12,
                     int max_refinements = 3,
                     KktResidualTest test = KktResidualTest::RightHandSide);
  /// out = K x with the values of the last factorize() call (the product that iterative
  /// refinement takes the residual of), both of dimension().
  void multiply(const double* x, double* out) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace torq
