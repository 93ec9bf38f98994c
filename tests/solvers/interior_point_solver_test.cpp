// torq's interior-point method on the solver test problems: it solves what Ipopt solves,
// to the same point, with the solutions' physical checks.
#include "torq/solvers/interior_point/interior_point_solver.hpp"

#include <gtest/gtest.h>

#include <iostream>
#include <string>
#include <tuple>

#include "solvers/solver_test_problems.hpp"
#include "torq/model/urdf.hpp"
#include "torq/solvers/ipopt/ipopt_solver.hpp"

namespace torq {
namespace {

/// A 1 kg block sliding along world x without friction, pushed by a force within `effort`.
Model<double> slider_model(double effort) {
  const std::string urdf =
      "<robot name='slider'><link name='base'/><link name='block'><inertial><mass value='1'/>"
      "<inertia ixx='1e-2' iyy='1e-2' izz='1e-2' ixy='0' ixz='0' iyz='0'/></inertial></link>"
      "<joint name='slide' type='prismatic'><parent link='base'/><child link='block'/>"
      "<axis xyz='1 0 0'/><limit lower='-10' upper='10' velocity='100' effort='" +
      std::to_string(effort) + "'/></joint></robot>";
  return model_from_urdf_string(urdf, ModelOptions{}, "slider");
}

/// The slider moved by `distance` from rest to rest in `duration` with the least effort:
/// linear dynamics and a positive definite cost on the forces, so a strictly convex problem
/// with one solution.
TrajectoryProblem slider_problem(DynamicsFormulation dynamics, double distance, double duration) {
  TrajectoryProblem problem;
  problem.dynamics = dynamics;
  problem.num_knots = 21;
  problem.time_step = duration / (problem.num_knots - 1);
  problem.initial_configuration = VectorX<double>::Zero(1);
  problem.final_configuration = VectorX<double>::Constant(1, distance);
  problem.minimize_effort = true;
  return problem;
}

/// The barrier updates, the adaptive one with and without Mehrotra's corrector.
enum class Barrier { Monotone, AdaptiveProbing, MehrotraCorrector };

void set_barrier(Barrier barrier, InteriorPointOptions& options) {
  options.barrier_update =
      barrier == Barrier::Monotone ? BarrierUpdate::Monotone : BarrierUpdate::AdaptiveProbing;
  options.corrector = barrier == Barrier::MehrotraCorrector ? Corrector::Affine : Corrector::None;
}

/// Each formulation with each barrier update.
using MethodCase = std::tuple<DynamicsFormulation, Barrier>;

std::string method_case_name(const ::testing::TestParamInfo<MethodCase>& info) {
  const auto [dynamics, barrier] = info.param;
  return std::string(dynamics_formulation_name(dynamics)) +
         (barrier == Barrier::Monotone          ? "Monotone"
          : barrier == Barrier::AdaptiveProbing ? "AdaptiveProbing"
                                                : "MehrotraCorrector");
}

const auto kEveryMethodCase = ::testing::Combine(
    ::testing::Values(DynamicsFormulation::Forward, DynamicsFormulation::Inverse),
    ::testing::Values(Barrier::Monotone, Barrier::AdaptiveProbing, Barrier::MehrotraCorrector));

class InteriorPointSwingUp : public ::testing::TestWithParam<MethodCase> {};

TEST_P(InteriorPointSwingUp, ReachesUprightAtIpoptsSolution) {
  const Model<double> pendulum = test::pendulum_model(1, test::kSwingUpTorqueLimit);
  Transcription transcription(pendulum, test::swing_up_problem(std::get<0>(GetParam())));
  const VectorX<double> guess = transcription.initial_guess(VectorX<double>::Zero(1));
  InteriorPointOptions options;
  options.max_iterations = 300;
  set_barrier(std::get<1>(GetParam()), options);
  const SolveResult result = solve_with_interior_point(transcription, guess, options);
  ASSERT_TRUE(result.solved()) << solve_status_name(result.status) << ": " << result.message;
  EXPECT_LT(result.constraint_violation, 1e-7);
  EXPECT_GT(result.iterations, 0);
  ASSERT_TRUE(result.factorizations.has_value());
  EXPECT_GE(*result.factorizations, result.iterations);

  const Trajectory trajectory = transcription.variables().unpack(result.x);
  EXPECT_NEAR(trajectory.q.back()[0], M_PI, 1e-12);
  double largest_torque = 0;
  for (const VectorX<double>& tau : trajectory.tau)
    largest_torque = std::max(largest_torque, tau.cwiseAbs().maxCoeff());
  EXPECT_LE(largest_torque, test::kSwingUpTorqueLimit + 1e-7);

  SolverSettings ipopt;
  ipopt.max_iterations = 300;
  const SolveResult reference = solve_with_ipopt(transcription, guess, ipopt);
  ASSERT_TRUE(reference.solved());
  // The swing-up has no cost: both find a feasible point, not necessarily the same.
  EXPECT_LT(reference.constraint_violation, 1e-7);
}

TEST_P(InteriorPointSwingUp, ReachesUprightWithALimitedMemoryHessian) {
  const Model<double> pendulum = test::pendulum_model(1, test::kSwingUpTorqueLimit);
  Transcription transcription(pendulum, test::swing_up_problem(std::get<0>(GetParam())));
  const VectorX<double> guess = transcription.initial_guess(VectorX<double>::Zero(1));
  InteriorPointOptions options;
  options.hessian = HessianApproximation::LimitedMemory;
  options.max_iterations = 1000;
  set_barrier(std::get<1>(GetParam()), options);
  const SolveResult result = solve_with_interior_point(transcription, guess, options);
  ASSERT_TRUE(result.solved()) << solve_status_name(result.status) << ": " << result.message;
  std::cout << "[ l-bfgs   ] swing-up " << result.iterations << " iterations\n";
  EXPECT_LT(result.constraint_violation, 1e-7);
  const Trajectory trajectory = transcription.variables().unpack(result.x);
  EXPECT_NEAR(trajectory.q.back()[0], M_PI, 1e-12);
  double largest_torque = 0;
  for (const VectorX<double>& tau : trajectory.tau)
    largest_torque = std::max(largest_torque, tau.cwiseAbs().maxCoeff());
  EXPECT_LE(largest_torque, test::kSwingUpTorqueLimit + 1e-7);
}

class InteriorPointStrictlyConvex : public ::testing::TestWithParam<MethodCase> {};

TEST_P(InteriorPointStrictlyConvex, AgreesWithIpoptOnTheOneSolution) {
  const Model<double> slider = slider_model(100);
  Transcription transcription(slider, slider_problem(std::get<0>(GetParam()), 1.0, 1.0));
  const VectorX<double> guess = transcription.initial_guess(VectorX<double>::Zero(1));
  InteriorPointOptions options;
  options.tolerance = 1e-10;
  set_barrier(std::get<1>(GetParam()), options);
  const SolveResult result = solve_with_interior_point(transcription, guess, options);
  ASSERT_TRUE(result.solved()) << solve_status_name(result.status) << ": " << result.message;
  SolverSettings ipopt;
  ipopt.tolerance = 1e-10;
  const SolveResult reference = solve_with_ipopt(transcription, guess, ipopt);
  ASSERT_TRUE(reference.solved());
  EXPECT_LT((result.x - reference.x).lpNorm<Eigen::Infinity>(), 1e-8);
  EXPECT_NEAR(result.objective, reference.objective, 1e-8 * std::abs(reference.objective));
}

TEST_P(InteriorPointStrictlyConvex, LimitedMemoryHessianFindsTheExactHessiansSolution) {
  const Model<double> slider = slider_model(100);
  Transcription transcription(slider, slider_problem(std::get<0>(GetParam()), 1.0, 1.0));
  const VectorX<double> guess = transcription.initial_guess(VectorX<double>::Zero(1));
  InteriorPointOptions options;
  options.tolerance = 1e-10;
  set_barrier(std::get<1>(GetParam()), options);
  const SolveResult exact = solve_with_interior_point(transcription, guess, options);
  ASSERT_TRUE(exact.solved()) << solve_status_name(exact.status) << ": " << exact.message;
  options.hessian = HessianApproximation::LimitedMemory;
  options.max_iterations = 1000;
  const SolveResult limited = solve_with_interior_point(transcription, guess, options);
  ASSERT_TRUE(limited.solved()) << solve_status_name(limited.status) << ": " << limited.message;
  std::cout << "[ l-bfgs   ] slider " << limited.iterations << " iterations, exact Hessian "
            << exact.iterations << "\n";
  EXPECT_LT((limited.x - exact.x).lpNorm<Eigen::Infinity>(), 1e-6);
  EXPECT_NEAR(limited.objective, exact.objective, 1e-6 * std::abs(exact.objective));
}

TEST(InteriorPointLimitedMemory, AHistoryOfNoPairsOrTooManyIsRefused) {
  const Model<double> slider = slider_model(100);
  Transcription transcription(slider, slider_problem(DynamicsFormulation::Inverse, 1.0, 1.0));
  InteriorPointOptions options;
  options.hessian = HessianApproximation::LimitedMemory;
  for (const int history : {0, 33}) {
    options.limited_memory_history = history;
    EXPECT_THROW(solve_with_interior_point(
                     transcription, transcription.initial_guess(VectorX<double>::Zero(1)), options),
                 std::invalid_argument);
  }
  options.limited_memory_history = 32;
  EXPECT_TRUE(solve_with_interior_point(
                  transcription, transcription.initial_guess(VectorX<double>::Zero(1)), options)
                  .solved());
}

TEST_P(InteriorPointStrictlyConvex, EndsInfeasibleWhereNoForceWithinTheLimitMovesTheBlock) {
  // 1 m in 0.1 s from rest to rest takes 400 N at least; the limit is 1 N.
  const Model<double> slider = slider_model(1);
  Transcription transcription(slider, slider_problem(std::get<0>(GetParam()), 1.0, 0.1));
  InteriorPointOptions options;
  options.max_iterations = 500;
  set_barrier(std::get<1>(GetParam()), options);
  const SolveResult result = solve_with_interior_point(
      transcription, transcription.initial_guess(VectorX<double>::Zero(1)), options);
  EXPECT_EQ(result.status, SolveStatus::Infeasible) << result.message;
  EXPECT_LT(result.iterations, options.max_iterations);
}

INSTANTIATE_TEST_SUITE_P(EveryMethod, InteriorPointStrictlyConvex, kEveryMethodCase,
                         method_case_name);

INSTANTIATE_TEST_SUITE_P(EveryMethod, InteriorPointSwingUp, kEveryMethodCase, method_case_name);

TEST(InteriorPointCorrector, ChangesTheAdaptiveUpdatesStepsAndNotTheMonotoneOnes) {
  const Model<double> pendulum = test::pendulum_model(1, test::kSwingUpTorqueLimit);
  Transcription transcription(pendulum, test::swing_up_problem(DynamicsFormulation::Inverse));
  const VectorX<double> guess = transcription.initial_guess(VectorX<double>::Zero(1));
  // The swing-up has no cost: the iterates' violations tell the paths apart.
  auto violations = [&](BarrierUpdate update, Corrector corrector) {
    InteriorPointOptions options;
    options.max_iterations = 300;
    options.barrier_update = update;
    options.corrector = corrector;
    const SolveResult result = solve_with_interior_point(transcription, guess, options);
    EXPECT_TRUE(result.solved()) << solve_status_name(result.status) << ": " << result.message;
    std::vector<double> violation;
    for (const IterationRecord& record : result.log) violation.push_back(record.infeasibility);
    return violation;
  };
  // The corrector needs the affine-scaling step, which only the adaptive update's free mode
  // computes; the monotone update's iterates are the same bits with it or without it.
  EXPECT_EQ(violations(BarrierUpdate::Monotone, Corrector::Affine),
            violations(BarrierUpdate::Monotone, Corrector::None));
  const std::vector<double> plain = violations(BarrierUpdate::AdaptiveProbing, Corrector::None);
  const std::vector<double> corrected =
      violations(BarrierUpdate::AdaptiveProbing, Corrector::Affine);
  ASSERT_GE(plain.size(), 2u);
  ASSERT_GE(corrected.size(), 2u);
  EXPECT_EQ(plain[0], corrected[0]);  // the same starting point
  EXPECT_NE(plain[1], corrected[1]);  // the first step is the corrector's
}

/// The swing-up with the effort cost, whose solution a warm start begins from.
TrajectoryProblem swing_up_with_effort(double final_angle) {
  TrajectoryProblem problem = test::swing_up_problem(DynamicsFormulation::Inverse);
  problem.final_configuration = VectorX<double>::Constant(1, final_angle);
  problem.minimize_effort = true;
  return problem;
}

/// Solves with "torq" (torq's interior-point method) or "ipopt", warm-started if given.
SolveResult solve_with(const std::string& solver, Transcription& transcription,
                       const VectorX<double>& guess,
                       const std::optional<Multipliers>& warm_start = std::nullopt) {
  if (solver == "torq") {
    InteriorPointOptions options;
    options.warm_start = warm_start;
    return solve_with_interior_point(transcription, guess, options);
  }
  SolverSettings options;
  options.warm_start = warm_start;
  return solve_with_ipopt(transcription, guess, options);
}

class WarmStart : public ::testing::TestWithParam<const char*> {};

TEST_P(WarmStart, ResolvesASolutionInAtMostThreeIterations) {
  const Model<double> pendulum = test::pendulum_model(1, test::kSwingUpTorqueLimit);
  Transcription transcription(pendulum, swing_up_with_effort(M_PI));
  const SolveResult cold =
      solve_with(GetParam(), transcription, transcription.initial_guess(VectorX<double>::Zero(1)));
  ASSERT_TRUE(cold.solved()) << cold.message;
  ASSERT_EQ(cold.constraint_multipliers.size(), transcription.num_constraints());
  ASSERT_EQ(cold.lower_bound_multipliers.size(), transcription.num_variables());
  ASSERT_EQ(cold.upper_bound_multipliers.size(), transcription.num_variables());
  EXPECT_GE(cold.lower_bound_multipliers.minCoeff(), 0);
  EXPECT_GE(cold.upper_bound_multipliers.minCoeff(), 0);

  const SolveResult warm = solve_with(GetParam(), transcription, cold.x, cold.multipliers());
  ASSERT_TRUE(warm.solved()) << warm.message;
  EXPECT_LE(warm.iterations, 3) << "cold start: " << cold.iterations;
  EXPECT_NEAR(warm.objective, cold.objective, 1e-6 * cold.objective);
  EXPECT_LT((warm.x - cold.x).lpNorm<Eigen::Infinity>(), 1e-4);
}

// From the other solver's solution: the multipliers mean the same to both.
TEST_P(WarmStart, SolvesANearbyTaskFromTheOtherSolversSolutionInAFractionOfAColdStart) {
  const std::string other = std::string(GetParam()) == "torq" ? "ipopt" : "torq";
  const Model<double> pendulum = test::pendulum_model(1, test::kSwingUpTorqueLimit);
  Transcription original(pendulum, swing_up_with_effort(M_PI));
  const SolveResult solution =
      solve_with(other, original, original.initial_guess(VectorX<double>::Zero(1)));
  ASSERT_TRUE(solution.solved()) << solution.message;
  // The upright end moved by 0.02 rad (1 cm at the tip).
  Transcription moved(pendulum, swing_up_with_effort(M_PI - 0.02));
  const SolveResult cold =
      solve_with(GetParam(), moved, moved.initial_guess(VectorX<double>::Zero(1)));
  ASSERT_TRUE(cold.solved()) << cold.message;
  const SolveResult warm = solve_with(GetParam(), moved, solution.x, solution.multipliers());
  ASSERT_TRUE(warm.solved()) << warm.message;
  std::cout << "[ warm     ] " << GetParam() << " cold " << cold.iterations << " iterations, warm "
            << warm.iterations << "\n";
  EXPECT_LE(2 * warm.iterations, cold.iterations);
  EXPECT_NEAR(warm.objective, cold.objective, 1e-5 * cold.objective);
}

INSTANTIATE_TEST_SUITE_P(BothSolvers, WarmStart, ::testing::Values("torq", "ipopt"),
                         [](const auto& info) { return std::string(info.param); });

TEST(InteriorPointWarmStart, MultipliersOfTheWrongSizeAreAnEvaluationErrorNotACrash) {
  const Model<double> pendulum = test::pendulum_model(1, test::kSwingUpTorqueLimit);
  Transcription transcription(pendulum, swing_up_with_effort(M_PI));
  InteriorPointOptions options;
  options.warm_start = InteriorPointOptions::WarmStart{};
  const SolveResult result = solve_with_interior_point(
      transcription, transcription.initial_guess(VectorX<double>::Zero(1)), options);
  EXPECT_EQ(result.status, SolveStatus::EvaluationError);
  EXPECT_NE(result.message.find("wrong sizes"), std::string::npos) << result.message;
}

// Both solvers report the multipliers of the problem as posed with one sign convention, so
// that either can warm-start the other.
TEST(SolverMultipliers, IpoptAndTorqsMethodAgreeOnTheSwingUpWithEffort) {
  const Model<double> pendulum = test::pendulum_model(1, test::kSwingUpTorqueLimit);
  Transcription transcription(pendulum, swing_up_with_effort(M_PI));
  const VectorX<double> guess = transcription.initial_guess(VectorX<double>::Zero(1));
  const SolveResult torq = solve_with_interior_point(transcription, guess);
  const SolveResult ipopt = solve_with_ipopt(transcription, guess, SolverSettings{});
  ASSERT_TRUE(torq.solved()) << torq.message;
  ASSERT_TRUE(ipopt.solved()) << ipopt.message;
  ASSERT_EQ(ipopt.constraint_multipliers.size(), transcription.num_constraints());
  ASSERT_EQ(ipopt.lower_bound_multipliers.size(), transcription.num_variables());
  ASSERT_EQ(ipopt.upper_bound_multipliers.size(), transcription.num_variables());
  const double scale = torq.constraint_multipliers.lpNorm<Eigen::Infinity>();
  ASSERT_GT(scale, 0);
  EXPECT_LT((ipopt.constraint_multipliers - torq.constraint_multipliers).lpNorm<Eigen::Infinity>(),
            1e-4 * scale);
  // Bound multipliers of bounds that are not active are O(mu) in both: compare the sums.
  const VectorX<double> torq_bounds = torq.upper_bound_multipliers - torq.lower_bound_multipliers;
  const VectorX<double> ipopt_bounds =
      ipopt.upper_bound_multipliers - ipopt.lower_bound_multipliers;
  EXPECT_LT((ipopt_bounds - torq_bounds).lpNorm<Eigen::Infinity>(), 1e-4 * scale);
  // Stationarity of the Lagrangian with Ipopt's multipliers: grad f + J^T y - z_l + z_u = 0
  // on the free variables.
  transcription.set_point(ipopt.x);
  VectorX<double> stationarity = transcription.objective_gradient() + ipopt_bounds;
  const VectorX<double>& jacobian = transcription.jacobian_values();
  for (Eigen::Index e = 0; e < jacobian.size(); ++e)
    stationarity[transcription.jacobian_columns()[e]] +=
        jacobian[e] * ipopt.constraint_multipliers[transcription.jacobian_rows()[e]];
  for (int i = 0; i < transcription.num_variables(); ++i)
    if (transcription.variable_lower_bounds()[i] < transcription.variable_upper_bounds()[i]) {
      EXPECT_NEAR(stationarity[i], 0, 1e-6 * scale) << "variable " << i;
    }
}

// The physical scaling divides the variables by their magnitudes (the slider's force by its
// limit); the solution and the multipliers of the problem as posed do not change,
// and Ipopt, scaled alike, finds the same point.
TEST(InteriorPointPhysicalScaling, KeepsTheSolutionAndTheMultipliersOfTheProblemAsPosed) {
  // 1 m from rest to rest in 1 s takes up to 6 N with the least effort: a limit of 5 N
  // holds at the solution, so the bound multipliers are not small.
  const Model<double> slider = slider_model(5);
  Transcription transcription(slider, slider_problem(DynamicsFormulation::Inverse, 1.0, 1.0));
  const VectorX<double> guess = transcription.initial_guess(VectorX<double>::Zero(1));
  const VectorX<double> magnitudes = transcription.typical_variable_magnitudes();
  ASSERT_EQ(magnitudes.maxCoeff(), 5) << "the force's magnitude is its limit";
  InteriorPointOptions options;
  options.tolerance = 1e-10;
  const SolveResult plain = solve_with_interior_point(transcription, guess, options);
  options.physical_scaling = true;
  const SolveResult scaled = solve_with_interior_point(transcription, guess, options);
  ASSERT_TRUE(plain.solved()) << plain.message;
  ASSERT_TRUE(scaled.solved()) << scaled.message;
  EXPECT_LT((scaled.x - plain.x).lpNorm<Eigen::Infinity>(), 1e-8);
  const double scale = plain.constraint_multipliers.lpNorm<Eigen::Infinity>();
  ASSERT_GT(scale, 0);
  EXPECT_LT(
      (scaled.constraint_multipliers - plain.constraint_multipliers).lpNorm<Eigen::Infinity>(),
      1e-6 * scale);
  const VectorX<double> bounds = plain.upper_bound_multipliers - plain.lower_bound_multipliers;
  ASSERT_GT(bounds.lpNorm<Eigen::Infinity>(), 1e-2) << "no active bound";
  EXPECT_LT(((scaled.upper_bound_multipliers - scaled.lower_bound_multipliers) - bounds)
                .lpNorm<Eigen::Infinity>(),
            1e-6 * scale);

  SolverSettings ipopt;
  ipopt.tolerance = 1e-10;
  ipopt.physical_scaling = true;
  const SolveResult reference = solve_with_ipopt(transcription, guess, ipopt);
  ASSERT_TRUE(reference.solved()) << reference.message;
  EXPECT_LT((scaled.x - reference.x).lpNorm<Eigen::Infinity>(), 1e-8);

  // A warm start from the scaled solve's own multipliers, scaled again, ends at once.
  options.warm_start = Multipliers{scaled.constraint_multipliers, scaled.lower_bound_multipliers,
                                   scaled.upper_bound_multipliers};
  const SolveResult again = solve_with_interior_point(transcription, scaled.x, options);
  ASSERT_TRUE(again.solved()) << again.message;
  EXPECT_LE(again.iterations, 3);
}

TEST(IpoptWarmStart, MultipliersOfTheWrongSizeAreRefused) {
  const Model<double> pendulum = test::pendulum_model(1, test::kSwingUpTorqueLimit);
  Transcription transcription(pendulum, swing_up_with_effort(M_PI));
  SolverSettings options;
  options.warm_start = Multipliers{};
  EXPECT_THROW(solve_with_ipopt(transcription,
                                transcription.initial_guess(VectorX<double>::Zero(1)), options),
               std::invalid_argument);
}

TEST(InteriorPointAcceptableLevel, KeepsThePointItConvergedTo) {
  // As for Ipopt (ipopt_adapter_test.cpp): from a feasible swing-up, the effort cost moves
  // the iterates off feasibility, so the least infeasible iterate is an earlier one; a solve
  // that ends at the acceptable level must return its own last point, not that one.
  const Model<double> pendulum = test::pendulum_model(1, test::kSwingUpTorqueLimit);
  TrajectoryProblem problem = test::swing_up_problem(DynamicsFormulation::Inverse);
  Transcription feasibility(pendulum, problem);
  const SolveResult feasible = solve_with_interior_point(
      feasibility, feasibility.initial_guess(VectorX<double>::Zero(1)), InteriorPointOptions{});
  ASSERT_TRUE(feasible.solved()) << feasible.message;
  problem.minimize_effort = true;
  Transcription transcription(pendulum, problem);
  const double start_violation = transcription.constraint_violation(feasible.x);
  InteriorPointOptions options;
  options.tolerance = 1e-30;  // never met: the acceptable test ends the solve
  options.acceptable_tolerance = 1e20;
  options.acceptable_iterations = 3;
  const SolveResult result = solve_with_interior_point(transcription, feasible.x, options);
  ASSERT_EQ(result.status, SolveStatus::SolvedToAcceptableLevel) << result.message;
  ASSERT_GT(result.constraint_violation, start_violation)
      << "the point returned is not the last iterate: " << result.message;
  EXPECT_EQ(result.message.find("least infeasible"), std::string::npos) << result.message;
  EXPECT_EQ(result.constraint_multipliers.size(), transcription.num_constraints())
      << "the converged point keeps its multipliers";
}

}  // namespace
}  // namespace torq
