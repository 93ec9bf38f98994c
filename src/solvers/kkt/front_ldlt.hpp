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
// The pivots are taken in blocks: a candidate's column is brought up to date with the
// block's earlier pivots when the search examines it (a matrix-vector product), and the
// remaining fully summed columns once per block (a matrix product), as LAPACK's blocked
// Bunch-Kaufman (dsytrf) does; a rank-1 update per pivot over the whole front was most of
// the factorization's time where the fronts grow to hundreds of variables. A candidate
// that fails the test is examined again only in the next block (as a front that delays
// hundreds of variables would otherwise bring each up to date at every pivot), and the
// search ends only where a block's first scan finds nothing.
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

  void reserve(int dimension);
};

/// What a factorization works in while it runs, and no solve needs: one for all the fronts
/// that are factorized one after the other (a front per knot kept these as its own held
/// megabytes that only one front at a time used).
struct FrontWork {
  Eigen::MatrixXd pending;  // the block's pivot columns before their scaling (L D), by row
  Eigen::VectorXd candidate, partner;  // up-to-date columns of the candidates examined
  std::vector<char> rejected;          // per position: failed the test since the block began
  Eigen::Matrix<double, Eigen::Dynamic, 2> pair;  // L's two columns of a 2 x 2 pivot
  Eigen::MatrixXd scaled;  // L D over the trailing rows, for their one update at the end

  void reserve(int dimension);
};

/// Factorizes the leading `fully_summed` positions of the symmetric matrix `a` (both
/// triangles valid) as far as `threshold` (in (0, 0.5]) allows, or all of them when `force`
/// (then the best available pivot is taken; an exactly zero one stops it). On return, with
/// P the permutation of `f.order`: columns [0, eliminated) below the pivots hold L = C D^-1,
/// and a(eliminated:, eliminated:) the Schur complement of the rest, both in permuted order.
/// `f` and `work` grow to a's dimension where they are smaller.
void partial_ldlt(Eigen::Ref<Eigen::MatrixXd> a, int fully_summed, double threshold, bool force,
                  FrontFactorization& f, FrontWork& work);
/// The same with a work space of its own (which it allocates).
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
