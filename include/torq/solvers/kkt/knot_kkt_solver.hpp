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
// The factorization is a backward recursion in the spirit of the generalized Riccati
// recursion (Vanroye et al., FATROP, IROS 2023), written as an exact block elimination:
// - each inequality row and its slack are condensed into the stage Hessian (a 2 x 2 pivot);
// - the stage's equality rows, with the rows deferred to it by the next stage, are split by
//   a rank-revealing QR of their block in the stage's "controls" (variables no incoming link
//   row touches): the rows of full rank in the controls are eliminated with them, the rest
//   (pure-state constraints, such as contact placements, which depend on q alone) are kept;
// - the remaining controls are eliminated with the reduced Hessian, which must be positive
//   definite for the matrix to have a minimizer's inertia (the certificate);
// - the incoming link rows are paired with the stage's state variables and eliminated,
//   which substitutes the state by an affine function of the previous stage's variables:
//   the cost-to-go and the kept pure-state constraints move to the previous stage.
// Rows that remain at the first stage are dependent: the matrix is singular. Every step is a
// congruence with an invertible pivot block, so the inertia is the sum of the pivots'.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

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
  WrongInertia,  // nonsingular, but some reduced stage Hessian is not positive definite
  Singular,      // dependent rows, or a singular reduced Hessian
};

class KnotKktSolver {
 public:
  /// Analyses the pattern: `rows[e], columns[e]` (0-based; either triangle, duplicates are
  /// summed) of a matrix of dimension layout.stage.size(). Throws std::invalid_argument,
  /// naming the entry, if the pattern does not have the structure described above.
  KnotKktSolver(const KktLayout& layout, const std::vector<int>& rows,
                const std::vector<int>& columns);
  ~KnotKktSolver();
  KnotKktSolver(const KnotKktSolver&) = delete;
  KnotKktSolver& operator=(const KnotKktSolver&) = delete;

  int dimension() const;
  int num_primal() const;  // primal variables and slacks: the positive eigenvalues expected
  int num_dual() const;    // multipliers: the negative eigenvalues expected

  /// Factorizes the matrix with `values` in the order of the pattern.
  KktFactorizationStatus factorize(const double* values);
  /// The inertia of the last factorized matrix (exact unless it was singular).
  KktInertia inertia() const;
  /// What went wrong in the last factorization, e.g. "stage 3: 2 dependent equality rows".
  const std::string& diagnosis() const;

  /// Solves in place with the last successful factorization, refining iteratively against
  /// the residual of the full matrix until it is below `tolerance` relative to the
  /// right-hand side (or `max_refinements` steps). Returns the final relative residual.
  double solve(double* rhs, double tolerance = 1e-12, int max_refinements = 3);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace torq
