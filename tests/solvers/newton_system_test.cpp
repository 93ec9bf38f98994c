// The Newton system with a limited-memory Hessian (K0 of sigma I factorized by the knot
// solver, the low-rank part by Sherman-Morrison-Woodbury) against a dense reference: the
// whole matrix with B explicit, on the pendulum swing-up's Jacobians.
#include "solvers/interior_point/newton_system.hpp"

#include <gtest/gtest.h>

#include <iostream>
#include <random>

#include "solvers/solver_test_problems.hpp"

namespace torq::detail {
namespace {

struct DenseInertia {
  int positive = 0, negative = 0, zero = 0;
};

DenseInertia dense_inertia(const MatrixX<double>& matrix) {
  const VectorX<double> eigenvalues =
      Eigen::SelfAdjointEigenSolver<MatrixX<double>>(matrix).eigenvalues();
  const double zero = 1e-12 * eigenvalues.cwiseAbs().maxCoeff();
  DenseInertia inertia;
  for (double value : eigenvalues)
    (value > zero ? inertia.positive : value < -zero ? inertia.negative : inertia.zero) += 1;
  return inertia;
}

class LimitedMemoryNewtonSystem : public ::testing::TestWithParam<DynamicsFormulation> {};

TEST_P(LimitedMemoryNewtonSystem, SolvesAndCountsTheInertiaAsTheDenseMatrixWithBExplicit) {
  const Model<double> pendulum = test::pendulum_model(1, test::kSwingUpTorqueLimit);
  Transcription transcription(pendulum, test::swing_up_problem(GetParam(), 11));
  const VectorX<double> guess = transcription.initial_guess(VectorX<double>::Zero(1));
  InteriorPointNlp nlp(transcription, guess);
  const int n = nlp.num_variables(), m_d = nlp.num_inequalities(), m = nlp.num_rows();
  const int dimension = n + m_d + m;
  constexpr int kHistory = 6;
  NewtonSystem system(nlp, KktElimination::Automatic, kHistory);
  ASSERT_EQ(system.num_hessian_values(), 0);
  ASSERT_EQ(system.dimension(), dimension);
  nlp.set_point(nlp.free_part(guess));
  const VectorX<double> jacobian = nlp.jacobian_values();

  std::mt19937 random(3);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uniform(0, 1);
  auto random_vector = [&](int size) {
    return VectorX<double>(VectorX<double>::NullaryExpr(size, [&] { return normal(random); }));
  };
  // Pairs of an indefinite "true" Hessian's curvature where it is positive, as the method
  // meets them: the BFGS matrix is positive definite, its eigenvalues spread.
  MatrixX<double> curvature = MatrixX<double>::Zero(n, n);
  for (int i = 0; i < n; ++i) curvature(i, i) = std::pow(10.0, -2 + 4 * uniform(random));
  const MatrixX<double> mixing = MatrixX<double>::NullaryExpr(n, 3, [&] { return normal(random); });
  curvature += mixing * mixing.transpose();
  LimitedMemoryBfgs bfgs(n, kHistory);

  int compared = 0, wrong_inertia = 0;
  for (int pairs = 0; pairs <= 8; ++pairs) {
    if (pairs > 0) {
      const VectorX<double> s = random_vector(n);
      ASSERT_TRUE(bfgs.update(s, curvature * s));
    }
    // A primal diagonal shifted down by up to sigma: K0 (with sigma I) stays a minimizer's,
    // while B - shift, whose eigenvalues reach below sigma, may not be.
    for (const double shift : {0.0, 0.5, 0.9, 0.99}) {
      VectorX<double> primal(n + m_d);
      for (int i = 0; i < n + m_d; ++i) primal[i] = 0.1 * uniform(random);
      primal.head(n).array() -= shift * bfgs.sigma();
      const VectorX<double> rows = VectorX<double>::Constant(m, -1e-8);
      const KktFactorizationStatus status = system.factorize(bfgs, jacobian, primal, rows);

      // The dense matrix, from the NLP's Jacobian pattern (not the system's).
      MatrixX<double> dense = MatrixX<double>::Zero(dimension, dimension);
      dense.topLeftCorner(n, n) = bfgs.dense();
      for (int i = 0; i < n + m_d; ++i) dense(i, i) += primal[i];
      for (std::size_t e = 0; e < nlp.jacobian_rows().size(); ++e) {
        const int row = n + m_d + nlp.jacobian_rows()[e], column = nlp.jacobian_columns()[e];
        dense(row, column) += jacobian[static_cast<Eigen::Index>(e)];
        dense(column, row) += jacobian[static_cast<Eigen::Index>(e)];
      }
      for (int i = 0; i < m_d; ++i) {
        const int row = n + m_d + nlp.num_equalities() + i;
        dense(row, n + i) = dense(n + i, row) = -1;
      }
      for (int r = 0; r < m; ++r) dense(n + m_d + r, n + m_d + r) += rows[r];

      const KktInertia k0 = system.solver().inertia();
      if (k0.positive != n + m_d || k0.negative != m) continue;  // K0 itself is not a minimizer's
      const DenseInertia expected = dense_inertia(dense);
      const KktInertia inertia = system.inertia();
      SCOPED_TRACE(testing::Message() << bfgs.size() << " pairs, shift " << shift);
      EXPECT_EQ(inertia.positive, expected.positive);
      EXPECT_EQ(inertia.negative, expected.negative);
      EXPECT_EQ(inertia.zero, expected.zero);
      const bool minimizer = expected.positive == n + m_d && expected.negative == m;
      EXPECT_EQ(status,
                minimizer ? KktFactorizationStatus::Success : KktFactorizationStatus::WrongInertia);
      wrong_inertia += !minimizer;
      ++compared;

      const VectorX<double> rhs = random_vector(dimension);
      const VectorX<double> reference = dense.partialPivLu().solve(rhs);
      VectorX<double> solution = rhs;
      const double residual = system.solve(solution);
      EXPECT_LT(residual, 1e-10);
      EXPECT_LT((solution - reference).lpNorm<Eigen::Infinity>(),
                1e-10 * std::max(1.0, reference.lpNorm<Eigen::Infinity>()));
      VectorX<double> product;
      system.multiply(reference, product);
      EXPECT_LT((product - dense * reference).lpNorm<Eigen::Infinity>(),
                1e-10 * dense.lpNorm<Eigen::Infinity>() * reference.lpNorm<Eigen::Infinity>());
    }
  }
  EXPECT_GE(compared, 20);
  // The low-rank part changes the inertia in some of them: the formula is tested, not K0's.
  EXPECT_GT(wrong_inertia, 0);
  std::cout << "[ newton   ] " << compared << " matrices compared, " << wrong_inertia
            << " without a minimizer's inertia\n";
}

INSTANTIATE_TEST_SUITE_P(BothFormulations, LimitedMemoryNewtonSystem,
                         ::testing::Values(DynamicsFormulation::Forward,
                                           DynamicsFormulation::Inverse),
                         test::formulation_name);

}  // namespace
}  // namespace torq::detail
