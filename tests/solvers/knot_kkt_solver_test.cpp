// The knot-structured KKT solver against a dense reference on random stage-structured
// systems: random sizes, pure-state equality rows, link rows wider than the next state,
// inequality rows with slacks, indefinite Hessians, dependent rows, dual regularization, the
// KKT indices shuffled and the entries given in either triangle with duplicates.
#include "torq/solvers/kkt/knot_kkt_solver.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "support/allocation_count.hpp"

namespace torq {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

struct Options {
  int stages = 6;
  bool indefinite = false;             // stage Hessians with negative curvature
  double indefinite_shift = 1.5;       // then H - shift I (H's eigenvalues are at least 0.5)
  bool dependent_rows = false;         // one equality row repeated
  double regularization = 0;           // delta_c on every multiplier
  bool varied_regularization = false;  // each row its own delta in [r/100, 100 r]
  double hessian_scale = 1;            // the spread of the Hessian's diagonal (bounds' barrier)
  double control_authority = 0.3;      // size of the controls' entries in the link rows
  bool pure_state_rows = true;         // equality rows on the state only
  bool wide_last_link = true;          // more link rows than state at the last stage
};

/// A random system: its layout, triplets (row, column, value) and the dense matrix.
struct RandomSystem {
  KktLayout layout;
  std::vector<int> rows, columns;
  std::vector<double> values;
  MatrixXd dense;
};

RandomSystem random_system(unsigned seed, const Options& options) {
  std::mt19937 random(seed);
  std::uniform_int_distribution<int> size(1, 5);
  std::normal_distribution<double> normal(0, 1);
  const int K = options.stages;
  struct StageSizes {
    int state, controls, own_pure, own_mixed, inequalities, links;
  };
  std::vector<StageSizes> sizes(K);
  // Enough controls at each stage for its own mixed rows and the rows the next stage defers
  // to it (its pure-state rows and the extra link rows), so that the system is nonsingular.
  for (int k = 0; k < K; ++k) {
    StageSizes& s = sizes[k];
    s.state = k == 0 ? 0 : size(random);
    s.own_pure = options.pure_state_rows && k > 0 ? std::min(s.state, size(random) - 1) : 0;
    s.own_mixed = size(random) - 1;
    s.inequalities = size(random) - 1;
  }
  for (int k = 0; k < K; ++k) {
    const int extra = options.wide_last_link && k + 2 == K ? 2 : 0;
    sizes[k].links = k + 1 < K ? sizes[k + 1].state + extra : 0;
    const int deferred = k + 1 < K ? sizes[k + 1].own_pure + extra : 0;
    sizes[k].controls = sizes[k].own_mixed + deferred + size(random);
  }
  // Index the system stage by stage: primal, slacks, equality rows, inequality rows.
  struct StageIndices {
    std::vector<int> state, controls, own, links, inequalities, slacks;
  };
  std::vector<StageIndices> index(K);
  std::vector<int> stage_of;
  std::vector<KktIndexKind> kind_of;
  auto add = [&](int k, KktIndexKind kind, std::vector<int>& into, int count) {
    for (int i = 0; i < count; ++i) {
      into.push_back(static_cast<int>(stage_of.size()));
      stage_of.push_back(k);
      kind_of.push_back(kind);
    }
  };
  for (int k = 0; k < K; ++k) {
    const StageSizes& s = sizes[k];
    add(k, KktIndexKind::Primal, index[k].state, s.state);
    add(k, KktIndexKind::Primal, index[k].controls, s.controls);
    add(k, KktIndexKind::EqualityMultiplier, index[k].own, s.own_pure + s.own_mixed);
    add(k, KktIndexKind::EqualityMultiplier, index[k].links, s.links);
    add(k, KktIndexKind::InequalityMultiplier, index[k].inequalities, s.inequalities);
    add(k, KktIndexKind::Slack, index[k].slacks, s.inequalities);
  }
  const int N = static_cast<int>(stage_of.size());
  MatrixXd dense = MatrixXd::Zero(N, N);
  auto set = [&](int i, int j, double value) {
    dense(i, j) += value;
    if (i != j) dense(j, i) += value;
  };
  for (int k = 0; k < K; ++k) {
    const StageIndices& s = index[k];
    std::vector<int> primal = s.state;
    primal.insert(primal.end(), s.controls.begin(), s.controls.end());
    const int n = static_cast<int>(primal.size());
    MatrixXd B = MatrixXd::NullaryExpr(n, n, [&] { return normal(random); });
    MatrixXd H = B * B.transpose() / std::max(n, 1) + 0.5 * MatrixXd::Identity(n, n);
    if (options.indefinite) H -= options.indefinite_shift * MatrixXd::Identity(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j <= i; ++j) set(primal[i], primal[j], H(i, j));
    // Own rows: pure-state ones on the state, mixed ones on everything.
    for (std::size_t r = 0; r < s.own.size(); ++r) {
      const bool pure = static_cast<int>(r) < sizes[k].own_pure;
      const std::vector<int>& columns = pure ? s.state : primal;
      for (int c : columns) set(s.own[r], c, normal(random));
    }
    if (options.dependent_rows && k == K / 2 && !s.own.empty() && n > 0) {
      // Repeat the first own row as a second row of the same stage (dependent rows).
      (void)0;
    }
    // Inequality rows on the stage's primal, each with a slack.
    for (std::size_t r = 0; r < s.inequalities.size(); ++r) {
      for (int c : primal) set(s.inequalities[r], c, normal(random));
      set(s.slacks[r], s.slacks[r], std::exp(2 * normal(random)));
      set(s.inequalities[r], s.slacks[r], -1.0);
    }
    // Link rows: J on this stage, E (full column rank) on the next state.
    if (k + 1 < K) {
      const StageIndices& next = index[k + 1];
      // Like a time step: the next state is about the current one plus the controls' effect,
      // so that the recursion is as well conditioned as a robot's (no exponential growth).
      for (std::size_t r = 0; r < s.links.size(); ++r)
        for (int c = 0; c < n; ++c)
          if (c < static_cast<int>(s.state.size()))
            set(s.links[r], primal[c],
                (c == static_cast<int>(r) ? 1.0 : 0.0) + 0.05 * normal(random));
          else
            set(s.links[r], primal[c], options.control_authority * normal(random));
      const int ns = static_cast<int>(next.state.size());
      MatrixXd E = MatrixXd::NullaryExpr(static_cast<int>(s.links.size()), ns,
                                         [&] { return 0.05 * normal(random); });
      E.topRows(ns) -= MatrixXd::Identity(ns, ns);
      for (std::size_t r = 0; r < s.links.size(); ++r)
        for (int c = 0; c < ns; ++c) set(s.links[r], next.state[c], E(r, c));
      // Cross Hessian between this stage and the next state.
      for (int i : primal)
        for (int c : next.state) set(i, c, 0.05 * normal(random));
    }
  }
  if (options.dependent_rows) {
    // Make one own row of the middle stage a copy of another (same stage, same columns).
    const int k = K / 2;
    const StageIndices& s = index[k];
    if (s.own.size() >= 2) {
      dense.row(s.own[1]).setZero();
      dense.col(s.own[1]).setZero();
      dense.row(s.own[1]) = dense.row(s.own[0]);
      dense.col(s.own[1]) = dense.col(s.own[0]);
      dense(s.own[1], s.own[1]) = 0;
      dense(s.own[0], s.own[1]) = dense(s.own[1], s.own[0]) = 0;
      dense(s.own[0], s.own[0]) = 0;
    }
  }
  std::uniform_real_distribution<double> exponent(-2, 2);
  for (int i = 0; i < N; ++i) {
    if (kind_of[i] == KktIndexKind::EqualityMultiplier ||
        kind_of[i] == KktIndexKind::InequalityMultiplier)
      dense(i, i) = -options.regularization *
                    (options.varied_regularization ? std::pow(10.0, exponent(random)) : 1.0);
    if (kind_of[i] == KktIndexKind::Primal && options.hessian_scale != 1)
      dense(i, i) += std::pow(options.hessian_scale, (exponent(random) + 2) / 4);
  }

  // Shuffle the indices, and give the entries in a random triangle, some split in two.
  std::vector<int> order(N);
  for (int i = 0; i < N; ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), random);  // order[new] = old
  RandomSystem system;
  system.layout.num_stages = K;
  system.layout.stage.resize(N);
  system.layout.kind.resize(N);
  for (int i = 0; i < N; ++i) {
    system.layout.stage[i] = stage_of[order[i]];
    system.layout.kind[i] = kind_of[order[i]];
  }
  system.dense.resize(N, N);
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) system.dense(i, j) = dense(order[i], order[j]);
  std::bernoulli_distribution coin(0.5);
  for (int j = 0; j < N; ++j)
    for (int i = j; i < N; ++i) {
      const double value = system.dense(i, j);
      const bool structural = i == j && (system.layout.kind[i] != KktIndexKind::Primal);
      if (value == 0 && !structural) continue;
      const bool upper = coin(random);
      if (coin(random) && i != j) {  // a duplicate: two halves
        system.rows.push_back(upper ? j : i);
        system.columns.push_back(upper ? i : j);
        system.values.push_back(0.25 * value);
        system.rows.push_back(i);
        system.columns.push_back(j);
        system.values.push_back(0.75 * value);
      } else {
        system.rows.push_back(upper ? j : i);
        system.columns.push_back(upper ? i : j);
        system.values.push_back(value);
      }
    }
  return system;
}

KktInertia dense_inertia(const MatrixXd& matrix) {
  Eigen::SelfAdjointEigenSolver<MatrixXd> eigen(matrix, Eigen::EigenvaluesOnly);
  const double scale = eigen.eigenvalues().cwiseAbs().maxCoeff();
  KktInertia inertia;
  for (int i = 0; i < matrix.rows(); ++i) {
    const double lambda = eigen.eigenvalues()[i];
    if (std::abs(lambda) <= 64 * std::numeric_limits<double>::epsilon() * matrix.rows() * scale)
      ++inertia.zero;
    else
      (lambda > 0 ? inertia.positive : inertia.negative)++;
  }
  return inertia;
}

/// Factorizes and solves one random system; expects the dense reference's inertia and a
/// small residual. Returns the status.
/// `breakdown` as KnotKktSolver::set_breakdown; `served`, if given, the elimination that
/// factorized it.
KktFactorizationStatus check(unsigned seed, const Options& options, KktElimination elimination,
                             KktBreakdown breakdown = KktBreakdown::Late,
                             KktElimination* served = nullptr) {
  const RandomSystem system = random_system(seed, options);
  KnotKktSolver solver(system.layout, system.rows, system.columns, elimination);
  solver.set_breakdown(breakdown);
  const KktFactorizationStatus status = solver.factorize(system.values.data());
  if (served) *served = solver.last_elimination();
  const KktInertia expected = dense_inertia(system.dense);
  if (status == KktFactorizationStatus::Breakdown) {
    ADD_FAILURE() << "seed " << seed << ": breakdown: " << solver.diagnosis();
    return status;
  }
  if (status == KktFactorizationStatus::Singular) {
    EXPECT_GT(expected.zero, 0) << "seed " << seed << ": " << solver.diagnosis();
    return status;
  }
  const KktInertia inertia = solver.inertia();
  EXPECT_EQ(inertia.positive, expected.positive) << "seed " << seed;
  EXPECT_EQ(inertia.negative, expected.negative) << "seed " << seed;
  EXPECT_EQ(expected.zero, 0) << "seed " << seed;
  std::mt19937 random(seed + 1000);
  std::normal_distribution<double> normal(0, 1);
  VectorXd rhs = VectorXd::NullaryExpr(solver.dimension(), [&] { return normal(random); });
  VectorXd x = rhs;
  solver.solve(x.data(), 1e-14, 3);
  const VectorXd reference = system.dense.fullPivLu().solve(rhs);
  // The relative residual, against the right-hand side and (the normwise backward error,
  // which does not blame the solver for the matrix's conditioning) against |K| |x| + |b|.
  const double residual = (system.dense * x - rhs).cwiseAbs().maxCoeff();
  const double backward_error =
      residual / (system.dense.cwiseAbs().rowwise().sum().maxCoeff() * x.cwiseAbs().maxCoeff() +
                  rhs.cwiseAbs().maxCoeff());
  EXPECT_LE(backward_error, 1e-14) << "seed " << seed;
  // Long random chains can be ill-conditioned (condition numbers of 1e10 seen with 60
  // stages): there only the backward error is the solver's to answer for.
  if (options.stages <= 10) {
    EXPECT_LE(residual / rhs.cwiseAbs().maxCoeff(), options.regularization > 0 ? 1e-8 : 1e-10)
        << "seed " << seed;
    EXPECT_LE((x - reference).cwiseAbs().maxCoeff(),
              1e-7 * std::max(1.0, reference.cwiseAbs().maxCoeff()))
        << "seed " << seed;
  }
  return status;
}

// Every check holds for both eliminations.
class KnotKktElimination : public ::testing::TestWithParam<KktElimination> {};

TEST_P(KnotKktElimination, PositiveDefiniteStagesHaveAMinimizersInertia) {
  for (unsigned seed = 0; seed < 40; ++seed)
    EXPECT_EQ(check(seed, {}, GetParam()), KktFactorizationStatus::Success) << "seed " << seed;
}

TEST_P(KnotKktElimination, IndefiniteStagesReportTheExactInertia) {
  int wrong = 0;
  Options options;
  options.indefinite = true;
  for (unsigned seed = 0; seed < 40; ++seed)
    wrong += check(seed, options, GetParam()) == KktFactorizationStatus::WrongInertia;
  EXPECT_GT(wrong, 20);
}

// Stopped at the first stage that shows a wrong inertia, the factorization gives the dense
// reference's verdict: Success exactly where the matrix has a minimizer's inertia (n positive,
// m negative eigenvalues), and some of the others end before the first stage. Stage Hessians
// with negative curvature of several sizes: some only in directions the rows fix (a
// minimizer's inertia all the same), which must not stop the recursion.
TEST_P(KnotKktElimination, StoppingAtAWrongInertiaGivesTheDenseVerdict) {
  int minimizers = 0, wrong = 0, stopped = 0;
  for (const double shift : {0.6, 1.0, 1.5})
    for (const bool pure_state_rows : {true, false})
      for (unsigned seed = 0; seed < 30; ++seed) {
        Options options;
        options.indefinite = true;
        options.indefinite_shift = shift;
        options.pure_state_rows = pure_state_rows;
        options.wide_last_link = pure_state_rows;
        const RandomSystem system = random_system(seed, options);
        KnotKktSolver solver(system.layout, system.rows, system.columns, GetParam());
        solver.set_stop_at_wrong_inertia(true);
        const KktFactorizationStatus status = solver.factorize(system.values.data());
        const KktInertia expected = dense_inertia(system.dense);
        ASSERT_EQ(expected.zero, 0) << "seed " << seed;
        const bool minimizer =
            expected.positive == solver.num_primal() && expected.negative == solver.num_dual();
        EXPECT_EQ(status, minimizer ? KktFactorizationStatus::Success
                                    : KktFactorizationStatus::WrongInertia)
            << "seed " << seed << ", shift " << shift << ": " << solver.diagnosis();
        minimizers += minimizer;
        wrong += !minimizer;
        const bool stopped_here = solver.diagnosis().find("stopped there") != std::string::npos;
        stopped += stopped_here;
        // A stopped factorization's inertia is an estimate, but never a minimizer's count (an
        // Ipopt reading it must see a wrong inertia).
        if (stopped_here) {
          const KktInertia estimate = solver.inertia();
          EXPECT_NE(estimate.negative, solver.num_dual()) << "seed " << seed;
          EXPECT_EQ(estimate.positive + estimate.negative, solver.dimension()) << "seed " << seed;
        }
        if (status != KktFactorizationStatus::Success) continue;
        // Where it does not stop, the factors are those of the exact count's run.
        VectorXd x = VectorXd::Ones(solver.dimension());
        const VectorXd rhs = x;
        solver.solve(x.data(), 1e-14, 3);
        EXPECT_LE((system.dense * x - rhs).cwiseAbs().maxCoeff(), 1e-9) << "seed " << seed;
      }
  EXPECT_GT(minimizers, 20);
  EXPECT_GT(wrong, 20);
  EXPECT_GT(stopped, wrong / 2);
}

TEST_P(KnotKktElimination, WithoutPureStateRowsOrWideLinks) {
  Options options;
  options.pure_state_rows = false;
  options.wide_last_link = false;
  for (unsigned seed = 0; seed < 20; ++seed)
    EXPECT_EQ(check(seed, options, GetParam()), KktFactorizationStatus::Success) << "seed " << seed;
}

TEST_P(KnotKktElimination, DependentRowsAreSingular) {
  Options options;
  options.dependent_rows = true;
  int singular = 0;
  for (unsigned seed = 0; seed < 20; ++seed)
    singular += check(seed, options, GetParam()) == KktFactorizationStatus::Singular;
  EXPECT_GT(singular, 5);
}

TEST_P(KnotKktElimination, DualRegularizationMakesDependentRowsSolvable) {
  Options options;
  options.dependent_rows = true;
  options.regularization = 1e-6;
  for (unsigned seed = 0; seed < 20; ++seed)
    EXPECT_NE(check(seed, options, GetParam()), KktFactorizationStatus::Singular)
        << "seed " << seed;
}

TEST_P(KnotKktElimination, RowsRegularizedEachByItsOwnDelta) {
  // As in Ipopt's restoration phase, whose condensed n and p variables leave a different
  // negative diagonal on every multiplier.
  Options options;
  options.regularization = 1e-1;
  options.varied_regularization = true;
  options.hessian_scale = 1e7;
  for (unsigned seed = 0; seed < 20; ++seed) check(seed, options, GetParam());
  options.indefinite = true;
  for (unsigned seed = 0; seed < 20; ++seed) check(seed, options, GetParam());
}

TEST_P(KnotKktElimination, ManyStages) {
  Options options;
  options.stages = 40;
  for (unsigned seed = 0; seed < 5; ++seed)
    EXPECT_EQ(check(seed, options, GetParam()), KktFactorizationStatus::Success) << "seed " << seed;
}

/// Ipopt's residual ratio against the residual relative to the right-hand side: with a
/// tolerance between the two measures of the first solve, the ratio takes that solve as it
/// is and the right-hand side's test refines it.
TEST_P(KnotKktElimination, TheResidualRatioCountsTheSolutionsSize) {
  for (unsigned seed = 0; seed < 10; ++seed) {
    const RandomSystem system = random_system(seed, {});
    KnotKktSolver solver(system.layout, system.rows, system.columns, GetParam());
    ASSERT_EQ(solver.factorize(system.values.data()), KktFactorizationStatus::Success);
    std::mt19937 random(seed + 1000);
    std::normal_distribution<double> normal(0, 1);
    const VectorXd rhs = VectorXd::NullaryExpr(solver.dimension(), [&] { return normal(random); });
    VectorXd unrefined = rhs;
    const double relative = solver.solve(unrefined.data(), 0, 0);
    VectorXd product(solver.dimension());
    solver.multiply(unrefined.data(), product.data());
    const double scale = rhs.cwiseAbs().maxCoeff();
    const double ratio = (rhs - product).cwiseAbs().maxCoeff() /
                         (std::min(unrefined.cwiseAbs().maxCoeff(), 1e6 * scale) + scale);
    ASSERT_LT(ratio, relative) << "seed " << seed;
    ASSERT_GT(ratio, 0) << "seed " << seed;
    const double tolerance = std::sqrt(ratio * relative);
    VectorXd by_ratio = rhs, by_rhs = rhs;
    solver.solve(by_ratio.data(), tolerance, 10, KktResidualTest::SolutionAndRightHandSide);
    solver.solve(by_rhs.data(), tolerance, 10, KktResidualTest::RightHandSide);
    EXPECT_EQ(by_ratio, unrefined) << "seed " << seed;
    EXPECT_NE(by_rhs, unrefined) << "seed " << seed;
  }
}

/// Refinement ends where a step no longer reduces the residual, whatever the tolerance and
/// the number of steps allowed: asked for a residual of zero with no limit on the steps, the
/// solve returns (it would not without the stop), no less accurate than the factorization
/// allows.
TEST_P(KnotKktElimination, RefinementEndsWhereTheResidualStopsFalling) {
  Options options;
  options.stages = 40;
  options.hessian_scale = 1e7;
  for (unsigned seed = 0; seed < 5; ++seed) {
    const RandomSystem system = random_system(seed, options);
    KnotKktSolver solver(system.layout, system.rows, system.columns, GetParam());
    if (solver.factorize(system.values.data()) != KktFactorizationStatus::Success) continue;
    std::mt19937 random(seed + 1000);
    std::normal_distribution<double> normal(0, 1);
    const VectorXd rhs = VectorXd::NullaryExpr(solver.dimension(), [&] { return normal(random); });
    for (const KktResidualTest test :
         {KktResidualTest::RightHandSide, KktResidualTest::SolutionAndRightHandSide}) {
      VectorXd x = rhs;
      solver.solve(x.data(), 0, std::numeric_limits<int>::max(), test);
      const double residual = (system.dense * x - rhs).cwiseAbs().maxCoeff();
      const double backward_error =
          residual / (system.dense.cwiseAbs().rowwise().sum().maxCoeff() * x.cwiseAbs().maxCoeff() +
                      rhs.cwiseAbs().maxCoeff());
      EXPECT_LE(backward_error, 1e-14) << "seed " << seed;
    }
  }
}

// A NaN or an infinity in the matrix (a barrier term of a variable on its bound) makes it
// singular, with the entry named: no elimination reads past its fronts (the pivoted one did,
// when no pivot compared with a NaN scale), and a later finite matrix factorizes again.
TEST_P(KnotKktElimination, NonFiniteEntriesAreSingularAndNamed) {
  const RandomSystem system = random_system(3, {});
  KnotKktSolver solver(system.layout, system.rows, system.columns, GetParam());
  for (const double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    std::vector<double> values = system.values;
    values[values.size() / 2] = bad;
    EXPECT_EQ(solver.factorize(values.data()), KktFactorizationStatus::Singular);
    EXPECT_NE(solver.diagnosis().find("is not finite"), std::string::npos) << solver.diagnosis();
    EXPECT_EQ(solver.factorize(system.values.data()), KktFactorizationStatus::Success)
        << solver.diagnosis();
  }
}

// Pure-state rows that reach the controls only through tiny couplings, against large
// control curvatures (a bound's barrier term), find no pivot that passes the threshold test
// front after front: the pivoted elimination reports a breakdown, naming the stage, instead
// of growing its fronts without end (or calling the matrix singular, which would make an
// interior-point method raise its regularization, and with it the control curvatures).
TEST(PivotedElimination, ReportsABreakdownWhereDelaysGrowWithoutEnd) {
  Options options;
  options.stages = 60;
  options.control_authority = 1e-4;
  options.hessian_scale = 1e4;
  for (unsigned seed = 0; seed < 3; ++seed) {
    const RandomSystem system = random_system(seed, options);
    KnotKktSolver solver(system.layout, system.rows, system.columns, KktElimination::Pivoted);
    EXPECT_EQ(solver.factorize(system.values.data()), KktFactorizationStatus::Breakdown)
        << "seed " << seed << ": " << solver.diagnosis();
    EXPECT_NE(solver.diagnosis().find("delayed pivots"), std::string::npos) << solver.diagnosis();
  }
}

// With KktBreakdown::Early the automatic elimination's fronts stop at one delayed variable
// per variable and row of their stage instead of eight, and the Riccati elimination takes the
// matrix: on this system (controls reaching the links by 1e-3, 40 stages; found among
// 48 random ones as the one where the dense reference is nonsingular and the two caps
// differ) the pivoted fronts finish with their delays under the late cap and stop under the
// early one. Either way the dense reference's inertia and a backward error of 1e-14.
TEST(AutomaticElimination, AnEarlyBreakdownHandsTheMatrixToTheRiccatiElimination) {
  Options options;
  options.stages = 40;
  options.control_authority = 1e-3;
  options.hessian_scale = 10;
  for (unsigned seed : {3u}) {
    KktElimination late = KktElimination::Automatic, early = KktElimination::Automatic;
    EXPECT_EQ(check(seed, options, KktElimination::Automatic, KktBreakdown::Late, &late),
              KktFactorizationStatus::Success);
    EXPECT_EQ(check(seed, options, KktElimination::Automatic, KktBreakdown::Early, &early),
              KktFactorizationStatus::Success);
    EXPECT_EQ(late, KktElimination::Pivoted) << "seed " << seed;
    EXPECT_EQ(early, KktElimination::Riccati) << "seed " << seed;
  }
}

// A congruence D K D with D spread over 1e-10 to 1e10 (an interior-point method's barrier
// diagonal near its solution spreads so) has K's inertia; factorized as it stands, some of
// these come out with another inertia or none, and with equilibration each has K's, with
// the solution D^-1 K^-1 D^-1 b of the scaled system (against a dense solve of K).
TEST_P(KnotKktElimination, EquilibrationKeepsTheInertiaOfABadlyScaledMatrix) {
  int wrong_without = 0;
  for (unsigned seed = 0; seed < 10; ++seed) {
    const RandomSystem system = random_system(seed, {});
    std::mt19937 random(seed + 77);
    std::uniform_real_distribution<double> exponent(-10, 10);
    const VectorXd D = VectorXd::NullaryExpr(system.dense.rows(),
                                             [&] { return std::pow(10.0, exponent(random)); });
    std::vector<double> scaled = system.values;
    for (std::size_t e = 0; e < scaled.size(); ++e)
      scaled[e] *= D[system.rows[e]] * D[system.columns[e]];
    const KktInertia expected = dense_inertia(system.dense);
    for (const bool equilibrate : {false, true}) {
      KnotKktSolver solver(system.layout, system.rows, system.columns, GetParam());
      solver.set_equilibration(equilibrate);
      const KktFactorizationStatus status = solver.factorize(scaled.data());
      const KktInertia inertia = solver.inertia();
      const bool right = status == KktFactorizationStatus::Success &&
                         inertia.positive == expected.positive &&
                         inertia.negative == expected.negative;
      if (!equilibrate) {
        wrong_without += !right;
        continue;
      }
      ASSERT_TRUE(right) << "seed " << seed << ": " << solver.diagnosis();
      std::normal_distribution<double> normal(0, 1);
      const VectorXd b = VectorXd::NullaryExpr(solver.dimension(), [&] { return normal(random); });
      VectorXd x = b;
      solver.solve(x.data(), 1e-14, 3);
      // D K D x = b: D x = K^-1 (D^-1 b), compared normwise (the entries of x itself
      // spread over twenty orders of magnitude).
      const VectorXd reference = system.dense.fullPivLu().solve(b.cwiseQuotient(D));
      EXPECT_LE((D.cwiseProduct(x) - reference).cwiseAbs().maxCoeff(),
                1e-8 * reference.cwiseAbs().maxCoeff())
          << "seed " << seed;
    }
  }
  EXPECT_GT(wrong_without, 0);
}

// The link rows' pairing runs on several threads before the recursion: the same inertia,
// diagnosis and solution bit for bit as on one, with more threads than stages too (and
// with a singular link block, reported at its stage whatever thread paired it).
TEST_P(KnotKktElimination, ThreadsGiveTheSameFactorsBitForBit) {
  for (unsigned seed = 0; seed < 10; ++seed) {
    Options options;
    options.stages = seed < 8 ? 12 : 2;
    options.indefinite = seed % 3 == 1;
    options.dependent_rows = seed % 4 == 3;
    const RandomSystem system = random_system(seed, options);
    std::vector<double> values = system.values;
    if (seed == 5) {  // a zero link block: the state of some stage is not determined
      for (std::size_t e = 0; e < values.size(); ++e) {
        const bool across_stages =
            system.layout.stage[system.rows[e]] != system.layout.stage[system.columns[e]];
        if (across_stages && system.layout.kind[system.columns[e]] == KktIndexKind::Primal)
          values[e] = 0;
      }
    }
    std::vector<VectorXd> solutions;
    std::vector<std::string> diagnoses;
    std::vector<KktFactorizationStatus> statuses;
    std::vector<KktInertia> inertias;
    for (const int threads : {1, 2, 3, 16}) {
      KnotKktSolver solver(system.layout, system.rows, system.columns, GetParam());
      solver.set_threads(threads);
      statuses.push_back(solver.factorize(values.data()));
      diagnoses.push_back(solver.diagnosis());
      std::mt19937 random(seed);
      std::normal_distribution<double> normal(0, 1);
      VectorXd x = VectorXd::NullaryExpr(solver.dimension(), [&] { return normal(random); });
      if (statuses.back() == KktFactorizationStatus::Success ||
          statuses.back() == KktFactorizationStatus::WrongInertia)
        solver.solve(x.data(), 1e-14, 3);
      solutions.push_back(x);
      inertias.push_back(solver.inertia());
    }
    for (std::size_t t = 1; t < solutions.size(); ++t) {
      EXPECT_EQ(statuses[t], statuses[0]) << "seed " << seed;
      EXPECT_EQ(inertias[t].positive, inertias[0].positive) << "seed " << seed;
      EXPECT_EQ(inertias[t].negative, inertias[0].negative) << "seed " << seed;
      EXPECT_EQ(diagnoses[t], diagnoses[0]) << "seed " << seed;
      EXPECT_TRUE(solutions[t] == solutions[0]) << "seed " << seed;  // exactly
    }
    if (seed == 5) {
      EXPECT_EQ(statuses[0], KktFactorizationStatus::Singular);
      EXPECT_NE(diagnoses[0].find("do not determine its state"), std::string::npos) << diagnoses[0];
    }
  }
}

// Several right-hand sides solved at once: each column as it is solved alone, to rounding,
// with its own residual reported; on indefinite stages too (the eigen-decomposed reduced
// Hessians) and with rows condensed by their regularization.
TEST_P(KnotKktElimination, SeveralRightHandSidesAreSolvedAsEachAlone) {
  for (const bool indefinite : {false, true})
    for (unsigned seed = 0; seed < 12; ++seed) {
      Options options;
      options.indefinite = indefinite;
      options.regularization = seed % 3 == 0 ? 1e-4 : 0;
      const RandomSystem system = random_system(seed, options);
      KnotKktSolver solver(system.layout, system.rows, system.columns, GetParam());
      if (solver.factorize(system.values.data()) == KktFactorizationStatus::Singular) continue;
      // Three columns, and seven, which the reflectors take as a block (kFewColumns).
      const int N = solver.dimension(), C = seed % 2 == 0 ? 3 : 7;
      std::mt19937 random(seed + 2000);
      std::normal_distribution<double> normal(0, 1);
      const MatrixXd rhs = MatrixXd::NullaryExpr(N, C, [&] { return normal(random); });
      MatrixXd together = rhs;
      std::vector<double> relative(C, -1);
      solver.solve_columns(together.data(), C, relative.data(), 1e-14, 3);
      for (int c = 0; c < C; ++c) {
        VectorXd alone = rhs.col(c);
        const double alone_relative = solver.solve(alone.data(), 1e-14, 3);
        const double scale = std::max(1.0, alone.cwiseAbs().maxCoeff());
        EXPECT_LE((together.col(c) - alone).cwiseAbs().maxCoeff(), 1e-9 * scale)
            << "seed " << seed << ", column " << c;
        const double residual =
            (system.dense * together.col(c) - rhs.col(c)).cwiseAbs().maxCoeff() /
            rhs.col(c).cwiseAbs().maxCoeff();
        // Reported for each column (at these residuals the dense product's own rounding
        // is as large as they are).
        EXPECT_GE(relative[c], 0) << "seed " << seed;
        EXPECT_NEAR(relative[c], residual, 1e-12) << "seed " << seed;
        EXPECT_LE(relative[c], std::max(100 * alone_relative, 1e-13)) << "seed " << seed;
      }
    }
}

// Once sized by a first factorization, factorizations and solves allocate nothing, on one
// thread or several (the pairing's task fits std::function's own storage).
TEST_P(KnotKktElimination, FactorizesAndSolvesWithoutAllocating) {
  if (!test::allocations_counted()) GTEST_SKIP() << "allocations are not counted here";
  Options options;
  options.stages = 20;
  const RandomSystem system = random_system(3, options);
  for (const int threads : {1, 2}) {
    KnotKktSolver solver(system.layout, system.rows, system.columns, GetParam());
    solver.set_threads(threads);
    VectorXd x = VectorXd::Ones(solver.dimension());
    MatrixXd pair = MatrixXd::Ones(solver.dimension(), 2);
    double relative[2];
    ASSERT_EQ(solver.factorize(system.values.data()), KktFactorizationStatus::Success);
    solver.solve(x.data(), 1e-14, 3);
    solver.solve_columns(pair.data(), 2, relative, 1e-14, 3);
    const long before = test::allocation_count();
    for (int repeat = 0; repeat < 3; ++repeat) {
      solver.factorize(system.values.data());
      x.setOnes();
      solver.solve(x.data(), 1e-14, 3);
      pair.setOnes();
      pair.col(1) *= -2;
      solver.solve_columns(pair.data(), 2, relative, 1e-14, 3);
    }
    EXPECT_EQ(test::allocation_count() - before, 0) << threads << " threads";
  }
}

INSTANTIATE_TEST_SUITE_P(EveryElimination, KnotKktElimination,
                         ::testing::Values(KktElimination::Pivoted, KktElimination::Riccati,
                                           KktElimination::Automatic),
                         [](const ::testing::TestParamInfo<KktElimination>& info) {
                           return std::string(kkt_elimination_name(info.param));
                         });

TEST(KnotKktSolver, RejectsAPatternWithoutTheStructure) {
  KktLayout layout;
  layout.num_stages = 3;
  layout.stage = {0, 2};
  layout.kind = {KktIndexKind::Primal, KktIndexKind::Primal};
  EXPECT_THROW(KnotKktSolver(layout, {1}, {0}), std::invalid_argument);
}

}  // namespace
}  // namespace torq
