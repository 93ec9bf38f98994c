#pragma once
// The Newton (KKT) system of the interior-point method over the free variables x, the
// slacks s of the inequality rows and the multipliers y of g (internal to the solver):
//
//   [ W + D_x   0     J_c^T   J_d^T ]
//   [ 0         D_s   0       -I    ]
//   [ J_c       0     D_c     0     ]
//   [ J_d       -I    0       D_d   ]
//
// with diagonals D_x, D_s (barrier terms plus the primal regularization) and D_c, D_d (the
// dual regularization, negative), factorized knot by knot by torq's KKT solver.
//
// With a limited-memory Hessian W = B = sigma I - U N^-1 U^T (limited_memory_bfgs.hpp) the
// matrix is K = K0 + P U C U^T P^T, C = -N^-1, P the embedding of x: K0, of W = sigma I,
// is diagonal in W and keeps the knot structure, so the KKT solver factorizes it, and the
// rank-2k rest is added by Sherman-Morrison-Woodbury: with Z = K0^-1 P U (2k solves) and the
// small matrix T = C^-1 + U^T P^T Z = -N + U^T Z_x,
//
//   K^-1 r = K0^-1 r - Z T^-1 U^T (K0^-1 r)_x.
//
// The inertia follows from the bordered matrix [[K0, PU], [U^T P^T, -C^-1]], whose Schur
// complements are K (on the first block) and -C^-1 - U^T P^T K0^-1 P U = -T (on the second):
// by Sylvester's law and Haynsworth's inertia additivity,
//
//   inertia(K) = inertia(K0) + inertia(-T) - inertia(N),
//
// so the inertia correction works as with the exact Hessian.
#include <Eigen/Eigenvalues>
#include <memory>

#include "interior_point_nlp.hpp"
#include "limited_memory_bfgs.hpp"
#include "torq/solvers/kkt/knot_kkt_solver.hpp"

namespace torq::detail {

class NewtonSystem {
 public:
  /// `limited_memory_history` > 0: the Hessian is a limited-memory one of that many pairs,
  /// and the pattern has no Hessian entries (factorize() then takes an empty `hessian`).
  NewtonSystem(const InteriorPointNlp& nlp, KktElimination elimination,
               int limited_memory_history = 0);

  /// n + m_d + m: x, then s, then y.
  int dimension() const { return dimension_; }

  /// Factorizes the matrix of the Hessian and Jacobian values (in the NLP's orders) and the
  /// diagonals: `primal_diagonal` over x and s, `row_diagonal` over the rows of g.
  KktFactorizationStatus factorize(const VectorX<double>& hessian, const VectorX<double>& jacobian,
                                   const VectorX<double>& primal_diagonal,
                                   const VectorX<double>& row_diagonal);
  /// The same with W = B of `hessian`: K0 (sigma added to the primal diagonal over x) is
  /// factorized, then the low-rank part is added (above). Success when K has a minimizer's
  /// inertia; where K0 has not, its status (the KKT solver cannot solve with a K0 that
  /// failed; with a positive semidefinite primal diagonal both Hessian blocks are positive
  /// definite, so K0 and K have the same inertia there anyway). `hessian` must outlive the
  /// solves with this factorization.
  KktFactorizationStatus factorize(const LimitedMemoryBfgs& hessian,
                                   const VectorX<double>& jacobian,
                                   const VectorX<double>& primal_diagonal,
                                   const VectorX<double>& row_diagonal);
  const KnotKktSolver& solver() const { return *solver_; }
  /// KnotKktSolver::set_breakdown (KktBreakdown::Early unless set).
  void set_breakdown(KktBreakdown breakdown) { solver_->set_breakdown(breakdown); }
  /// The number of Hessian values factorize() takes: none with a limited-memory Hessian.
  int num_hessian_values() const { return num_hessian_; }
  /// The inertia of the last factorized matrix, the low-rank part included.
  KktInertia inertia() const { return low_rank_ ? inertia_ : solver_->inertia(); }

  /// Solves with the last factorization in place, refining iteratively against the residual
  /// of the whole matrix (the low-rank part included); returns the relative residual.
  double solve(VectorX<double>& rhs);
  /// solve() of each column of `rhs`, in one pass over the factors for all of them
  /// (KnotKktSolver's several right-hand sides; with a low-rank part, column by column);
  /// their relative residuals into `relative`.
  void solve(MatrixX<double>& rhs, VectorX<double>& relative);
  /// out = K x, the matrix of the last factorization (the low-rank part included).
  void multiply(const VectorX<double>& x, VectorX<double>& out) const;

  int factorizations() const { return factorizations_; }
  double factorization_seconds() const { return factorization_seconds_; }

 private:
  int num_variables_ = 0, num_inequalities_ = 0, num_rows_ = 0, dimension_ = 0;
  int num_hessian_ = 0, num_jacobian_ = 0;
  std::unique_ptr<KnotKktSolver> solver_;
  // The matrix's values, in torq's KKT solver's own buffer (KnotKktSolver::value_buffer).
  Eigen::Map<VectorX<double>> values_{nullptr, 0};
  // The low-rank part of the last factorization (null: none), and its work space, all
  // allocated by the constructor: Z, T and its decomposition, the right-hand side and
  // residual of the refinement.
  void fill(const VectorX<double>& hessian, const VectorX<double>& jacobian,
            const VectorX<double>& primal_diagonal, const VectorX<double>& row_diagonal);
  KktFactorizationStatus factorize_values();
  /// v := K^-1 v by Sherman-Morrison-Woodbury (one solve with K0).
  void apply_inverse(double* v);
  const LimitedMemoryBfgs* low_rank_ = nullptr;
  KktInertia inertia_;
  struct LowRankWork {
    MatrixX<double> solves;  // Z
    SmallMatrix small;       // T
    Eigen::SelfAdjointEigenSolver<SmallMatrix> small_eigen;
    SmallVector small_rhs, small_solution;
    VectorX<double> original_rhs, residual;
  };
  std::unique_ptr<LowRankWork> work_;  // on the heap: the small matrices are fixed-capacity
  int factorizations_ = 0;
  double factorization_seconds_ = 0;
};

}  // namespace torq::detail
