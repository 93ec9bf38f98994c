#include "newton_system.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "torq/common/error.hpp"

namespace torq::detail {

namespace {

/// The knot and kind of every index of the system: x, then s, then y (equalities first).
KktLayout newton_layout(const InteriorPointNlp& nlp) {
  const KnotLayout& knots = nlp.knot_layout();
  KktLayout layout;
  layout.num_stages = knots.num_knots;
  auto add = [&](int stage, KktIndexKind kind) {
    layout.stage.push_back(stage);
    layout.kind.push_back(kind);
  };
  for (int j : nlp.free_variables()) add(knots.variable_knot[j], KktIndexKind::Primal);
  for (int i = 0; i < nlp.num_inequalities(); ++i)
    add(knots.row_knot[nlp.rows()[nlp.num_equalities() + i]], KktIndexKind::Slack);
  for (int r = 0; r < nlp.num_rows(); ++r)
    add(knots.row_knot[nlp.rows()[r]], r < nlp.num_equalities()
                                           ? KktIndexKind::EqualityMultiplier
                                           : KktIndexKind::InequalityMultiplier);
  return layout;
}

}  // namespace

namespace {

// The refinement of a solve (Ipopt's residual ratio below kSolveTolerance, as Ipopt's
// residual_ratio_max): as the exact Hessian's solve refines. With a low-rank part the
// refinement is against the whole matrix, and the K0 solves inside it are not refined on
// their own: the outer residual corrects their error too, and refining both (up to 10 x 10
// solves where the residual stays above the tolerance) made the iiwa circle's iterations at
// 30 Hz (inverse) four times as expensive, 12.7 against 3.3 ms.
constexpr double kSolveTolerance = 1e-10;
constexpr int kMostRefinements = 10;
// Eigenvalues of T below this, relative to its largest, count as zero: K is singular.
constexpr double kZeroEigenvalue = 1e-13;

}  // namespace

NewtonSystem::NewtonSystem(const InteriorPointNlp& nlp, KktElimination elimination,
                           int limited_memory_history)
    : num_variables_(nlp.num_variables()),
      num_inequalities_(nlp.num_inequalities()),
      num_rows_(nlp.num_rows()),
      dimension_(num_variables_ + num_inequalities_ + num_rows_),
      num_hessian_(limited_memory_history > 0 ? 0 : static_cast<int>(nlp.hessian_rows().size())),
      num_jacobian_(static_cast<int>(nlp.jacobian_rows().size())) {
  // The pattern, in the order factorize() fills the values: Hessian, primal diagonal,
  // Jacobian, the slacks' -I, the row diagonal. A limited-memory Hessian has no entries in
  // it: its diagonal sigma I goes into the primal diagonal.
  std::vector<int> rows, columns;
  const std::size_t entries = num_hessian_ + num_variables_ + num_inequalities_ + num_jacobian_ +
                              num_inequalities_ + num_rows_;
  rows.reserve(entries);
  columns.reserve(entries);
  auto add = [&](int row, int column) {
    rows.push_back(row);
    columns.push_back(column);
  };
  for (int e = 0; e < num_hessian_; ++e) add(nlp.hessian_rows()[e], nlp.hessian_columns()[e]);
  for (int i = 0; i < num_variables_ + num_inequalities_; ++i) add(i, i);
  const int first_row = num_variables_ + num_inequalities_;
  for (int e = 0; e < num_jacobian_; ++e)
    add(first_row + nlp.jacobian_rows()[e], nlp.jacobian_columns()[e]);
  for (int i = 0; i < num_inequalities_; ++i)
    add(first_row + nlp.num_equalities() + i, num_variables_ + i);
  for (int r = 0; r < num_rows_; ++r) add(first_row + r, first_row + r);
  const auto entries_made = static_cast<Eigen::Index>(rows.size());
  solver_ = std::make_unique<KnotKktSolver>(newton_layout(nlp), std::move(rows), std::move(columns),
                                            elimination);
  // The method answers a breakdown with its restoration phase, not a regularization.
  solver_->set_breakdown(KktBreakdown::Early);
  // Its inertia correction only solves with a minimizer's inertia (the limited-memory
  // Hessian's base matrix included): any other ends the factorization where it shows.
  solver_->set_stop_at_wrong_inertia(true);
  solver_->set_threads(nlp.threads());
  new (&values_) Eigen::Map<VectorX<double>>(solver_->value_buffer(), entries_made);
  if (limited_memory_history > 0) {
    if (limited_memory_history > kMostLimitedMemoryPairs)
      throw InternalError("NewtonSystem: a history of " + std::to_string(limited_memory_history) +
                          " pairs");
    const int low_rank = 2 * limited_memory_history;
    work_ = std::make_unique<LowRankWork>();
    work_->solves.resize(dimension_, low_rank);
    work_->small.resize(low_rank, low_rank);
    work_->small_eigen = Eigen::SelfAdjointEigenSolver<SmallMatrix>(low_rank);
    work_->small_rhs.resize(low_rank);
    work_->small_solution.resize(low_rank);
    work_->original_rhs.resize(dimension_);
    work_->residual.resize(dimension_);
  }
}

void NewtonSystem::fill(const VectorX<double>& hessian, const VectorX<double>& jacobian,
                        const VectorX<double>& primal_diagonal,
                        const VectorX<double>& row_diagonal) {
  Eigen::Index at = 0;
  values_.segment(at, num_hessian_) = hessian;
  at += num_hessian_;
  values_.segment(at, primal_diagonal.size()) = primal_diagonal;
  at += primal_diagonal.size();
  values_.segment(at, num_jacobian_) = jacobian;
  at += num_jacobian_;
  values_.segment(at, num_inequalities_).setConstant(-1);
  at += num_inequalities_;
  values_.segment(at, num_rows_) = row_diagonal;
}

KktFactorizationStatus NewtonSystem::factorize_values() {
  const auto start = std::chrono::steady_clock::now();
  const KktFactorizationStatus status = solver_->factorize(values_.data());
  factorization_seconds_ +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ++factorizations_;
  return status;
}

KktFactorizationStatus NewtonSystem::factorize(const VectorX<double>& hessian,
                                               const VectorX<double>& jacobian,
                                               const VectorX<double>& primal_diagonal,
                                               const VectorX<double>& row_diagonal) {
  low_rank_ = nullptr;
  fill(hessian, jacobian, primal_diagonal, row_diagonal);
  return factorize_values();
}

KktFactorizationStatus NewtonSystem::factorize(const LimitedMemoryBfgs& hessian,
                                               const VectorX<double>& jacobian,
                                               const VectorX<double>& primal_diagonal,
                                               const VectorX<double>& row_diagonal) {
  if (!work_ || 2 * hessian.history() > work_->solves.cols() ||
      hessian.dimension() != num_variables_)
    throw InternalError("NewtonSystem: a limited-memory Hessian it was not made for");
  low_rank_ = nullptr;
  fill(VectorX<double>(), jacobian, primal_diagonal, row_diagonal);
  values_.segment(0, num_variables_).array() += hessian.sigma();
  const KktFactorizationStatus status = factorize_values();
  if (status != KktFactorizationStatus::Success || hessian.size() == 0) return status;

  // Z = K0^-1 P U, column by column, and T = -N + U^T Z_x (symmetric but for round-off).
  const int k2 = 2 * hessian.size();
  const auto columns = hessian.columns();
  for (int j = 0; j < k2; ++j) {
    auto z = work_->solves.col(j);
    z.setZero();
    z.head(num_variables_) = columns.col(j);
    solver_->solve(z.data(), kSolveTolerance, 0);
  }
  work_->small.resize(k2, k2);  // within the type's capacity: no allocation
  for (int i = 0; i < k2; ++i)
    for (int j = 0; j <= i; ++j) {
      const double value = -hessian.middle()(i, j) +
                           0.5 * (columns.col(i).dot(work_->solves.col(j).head(num_variables_)) +
                                  columns.col(j).dot(work_->solves.col(i).head(num_variables_)));
      work_->small(i, j) = work_->small(j, i) = value;
    }
  work_->small_eigen.compute(work_->small);

  // inertia(K) = inertia(K0) + inertia(-T) - inertia(N).
  KktInertia minus_t = eigenvalue_inertia(work_->small_eigen.eigenvalues(), kZeroEigenvalue);
  std::swap(minus_t.positive, minus_t.negative);  // T's eigenvalues, counted for -T
  const KktInertia k0 = solver_->inertia(), middle = hessian.middle_inertia();
  inertia_.positive = k0.positive + minus_t.positive - middle.positive;
  inertia_.negative = k0.negative + minus_t.negative - middle.negative;
  inertia_.zero = k0.zero + minus_t.zero - middle.zero;
  low_rank_ = &hessian;
  if (minus_t.zero > 0 || middle.zero > 0) return KktFactorizationStatus::Singular;
  return inertia_.positive == solver_->num_primal() && inertia_.negative == solver_->num_dual()
             ? KktFactorizationStatus::Success
             : KktFactorizationStatus::WrongInertia;
}

void NewtonSystem::apply_inverse(double* v) {
  solver_->solve(v, kSolveTolerance, 0);
  const int k2 = 2 * low_rank_->size();
  const Eigen::Map<VectorX<double>> x(v, dimension_);
  const auto columns = low_rank_->columns();
  work_->small_rhs.resize(k2);
  for (int j = 0; j < k2; ++j) work_->small_rhs[j] = columns.col(j).dot(x.head(num_variables_));
  // T^-1 through its eigen-decomposition.
  const auto& vectors = work_->small_eigen.eigenvectors();
  work_->small_solution.noalias() = vectors.transpose() * work_->small_rhs;
  work_->small_solution.array() /= work_->small_eigen.eigenvalues().array();
  work_->small_rhs.noalias() = vectors * work_->small_solution;
  Eigen::Map<VectorX<double>> result(v, dimension_);
  for (int j = 0; j < k2; ++j) result -= work_->small_rhs[j] * work_->solves.col(j);
}

void NewtonSystem::multiply(const VectorX<double>& x, VectorX<double>& out) const {
  out.resize(dimension_);
  solver_->multiply(x.data(), out.data());
  if (low_rank_) low_rank_->add_low_rank_product(x.data(), out.data());
}

double NewtonSystem::solve(VectorX<double>& rhs) {
  if (!low_rank_)
    return solver_->solve(rhs.data(), kSolveTolerance, kMostRefinements,
                          KktResidualTest::SolutionAndRightHandSide);
  // The refinement as KnotKktSolver::solve's, against the whole matrix: Ipopt's residual
  // ratio, no further once a step does not reduce it.
  work_->original_rhs = rhs;
  const double scale = std::max(work_->original_rhs.lpNorm<Eigen::Infinity>(), 1e-300);
  apply_inverse(rhs.data());
  double previous = std::numeric_limits<double>::infinity();
  for (int step = 0;; ++step) {
    multiply(rhs, work_->residual);
    work_->residual = work_->original_rhs - work_->residual;
    const double largest = work_->residual.lpNorm<Eigen::Infinity>();
    const double ratio = kkt_residual_ratio(largest, rhs.lpNorm<Eigen::Infinity>(), scale);
    if (ratio <= kSolveTolerance || step >= kMostRefinements || !(ratio < previous))
      return largest / scale;
    previous = ratio;
    apply_inverse(work_->residual.data());
    rhs += work_->residual;
  }
}

void NewtonSystem::solve(MatrixX<double>& rhs, VectorX<double>& relative) {
  const auto columns = static_cast<int>(rhs.cols());
  relative.resize(columns);
  if (!low_rank_) {
    solver_->solve_columns(rhs.data(), columns, relative.data(), kSolveTolerance, kMostRefinements,
                           KktResidualTest::SolutionAndRightHandSide);
    return;
  }
  VectorX<double> column;
  for (int c = 0; c < columns; ++c) {
    column = rhs.col(c);
    relative[c] = solve(column);
    rhs.col(c) = column;
  }
}

}  // namespace torq::detail
