#include "newton_system.hpp"

#include <chrono>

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

NewtonSystem::NewtonSystem(const InteriorPointNlp& nlp, KktElimination elimination)
    : num_variables_(nlp.num_variables()),
      num_inequalities_(nlp.num_inequalities()),
      num_rows_(nlp.num_rows()),
      dimension_(num_variables_ + num_inequalities_ + num_rows_),
      num_hessian_(static_cast<int>(nlp.hessian_rows().size())),
      num_jacobian_(static_cast<int>(nlp.jacobian_rows().size())) {
  // The pattern, in the order factorize() fills the values: Hessian, primal diagonal,
  // Jacobian, the slacks' -I, the row diagonal.
  std::vector<int> rows, columns;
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
  values_.resize(static_cast<Eigen::Index>(rows.size()));
  solver_ = std::make_unique<KnotKktSolver>(newton_layout(nlp), rows, columns, elimination);
}

KktFactorizationStatus NewtonSystem::factorize(const VectorX<double>& hessian,
                                               const VectorX<double>& jacobian,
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
  const auto start = std::chrono::steady_clock::now();
  const KktFactorizationStatus status = solver_->factorize(values_.data());
  factorization_seconds_ +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ++factorizations_;
  return status;
}

double NewtonSystem::solve(VectorX<double>& rhs) { return solver_->solve(rhs.data(), 1e-10, 10); }

}  // namespace torq::detail
