#pragma once
// A dense, partial LDL^T factorization of a symmetric "front" with threshold pivoting, for
// the knot-structured KKT solver: pivots (1 x 1 or 2 x 2, as Bunch and Kaufman's) are chosen
// among the leading `fully_summed` positions only, and a pivot is taken only when it is
// large against every other entry of its column(s), the rows of the trailing part included
// (Duff and Reid's threshold test, as MA27 and MUMPS apply it). Positions that no such pivot
// can eliminate are left, with the trailing part, in the Schur complement: the caller delays
// them to the next front. Eliminating the stage's controls in a fixed order (the plain
// Riccati recursion) cancels catastrophically when a control's coupling to the state dwarfs
// its own curvature (TALOS's iterates: couplings of 1e8 against reduced curvatures of 0.07);
// the threshold test refuses exactly those pivots.
//
// Works in place on views of buffers sized once: a factorization allocates nothing once the
// buffers have grown to the largest front.
#include <Eigen/Core>
#include <vector>

namespace torq::detail {

struct FrontFactorization {
  int eliminated = 0;      // positions [0, eliminated) hold pivots
  std::vector<int> order;  // position -> the front's variable now there
  std::vector<int> size;   // per position < eliminated: 1 (1 x 1), 2 (first of a 2 x 2), 0
  Eigen::VectorXd inverse_diagonal;  // D^-1 per pivot: a, or [a b; b c] at p, p + 1
  Eigen::VectorXd inverse_off;       // the off-diagonal b of a 2 x 2 inverse at its first
  int positive = 0, negative = 0;    // inertia of D
  double smallest_pivot = 0;         // |pivot| relative to the front's largest entry
  Eigen::Matrix<double, Eigen::Dynamic, 2> work;  // L's two columns of a 2 x 2 pivot
  Eigen::MatrixXd scaled;  // L D over the trailing rows, for their one update at the end

  void reserve(int dimension);
};

/// Factorizes the leading `fully_summed` positions of the symmetric matrix `a` (both
/// triangles valid) as far as `threshold` (in (0, 0.5]) allows, or all of them when `force`
/// (then the best available pivot is taken; an exactly zero one stops it). On return, with
/// P the permutation of `f.order`: columns [0, eliminated) below the pivots hold L = C D^-1,
/// and a(eliminated:, eliminated:) the Schur complement of the rest, both in permuted order.
void partial_ldlt(Eigen::Ref<Eigen::MatrixXd> a, int fully_summed, double threshold, bool force,
                  FrontFactorization& f);

/// y <- L^-1 y over the eliminated pivots (y in permuted order, of a's dimension): the
/// eliminated part becomes z, the rest is reduced.
void front_forward(const Eigen::Ref<const Eigen::MatrixXd>& a, const FrontFactorization& f,
                   Eigen::Ref<Eigen::VectorXd> y);

/// With y's rest holding the solution of the remaining variables and its eliminated part
/// the z of front_forward: the eliminated part becomes D^-1 z - L^T x_rest.
void front_backward(const Eigen::Ref<const Eigen::MatrixXd>& a, const FrontFactorization& f,
                    Eigen::Ref<Eigen::VectorXd> y);

}  // namespace torq::detail
