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
#include <memory>

#include "interior_point_nlp.hpp"
#include "torq/solvers/kkt/knot_kkt_solver.hpp"

namespace torq::detail {

class NewtonSystem {
 public:
  NewtonSystem(const InteriorPointNlp& nlp, KktElimination elimination);

  /// n + m_d + m: x, then s, then y.
  int dimension() const { return dimension_; }

  /// Factorizes the matrix of the Hessian and Jacobian values (in the NLP's orders) and the
  /// diagonals: `primal_diagonal` over x and s, `row_diagonal` over the rows of g.
  KktFactorizationStatus factorize(const VectorX<double>& hessian, const VectorX<double>& jacobian,
                                   const VectorX<double>& primal_diagonal,
                                   const VectorX<double>& row_diagonal);
  const KnotKktSolver& solver() const { return *solver_; }

  /// Solves with the last factorization in place; returns the relative residual.
  double solve(VectorX<double>& rhs);

  int factorizations() const { return factorizations_; }
  double factorization_seconds() const { return factorization_seconds_; }

 private:
  int num_variables_ = 0, num_inequalities_ = 0, num_rows_ = 0, dimension_ = 0;
  int num_hessian_ = 0, num_jacobian_ = 0;
  std::unique_ptr<KnotKktSolver> solver_;
  VectorX<double> values_;
  int factorizations_ = 0;
  double factorization_seconds_ = 0;
};

}  // namespace torq::detail
