// The Ipopt adapter: options (typed, passed through, rejected with a message), the linear
// solvers this build has, statuses for limits and evaluation errors, the per-iteration log,
// and Ipopt's own derivative checker on small transcriptions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "solvers/solver_test_problems.hpp"
#include "torq/common/error.hpp"
#include "torq/solvers/ipopt/ipopt_solver.hpp"
#include "torq/transcription/clearance_constraint.hpp"

namespace torq {
namespace {

using test::SwingUp;

/// Expects solve_with_ipopt to throw an InputError whose message contains every `part`.
void expect_rejected(const SolverSettings& options, std::initializer_list<std::string> parts) {
  SwingUp swing_up;
  try {
    solve_with_ipopt(swing_up.transcription, swing_up.guess, options);
    ADD_FAILURE() << "options accepted";
  } catch (const InputError& error) {
    for (const std::string& part : parts)
      EXPECT_NE(std::string(error.what()).find(part), std::string::npos) << error.what();
  }
}

TEST(IpoptAdapter, ThisBuildHasMumps) {
  const std::vector<std::string>& available = available_linear_solvers();
  EXPECT_NE(std::find(available.begin(), available.end(), "mumps"), available.end());
}

TEST(IpoptAdapter, AnUnavailableLinearSolverIsAClearError) {
  const std::vector<std::string>& available = available_linear_solvers();
  for (const char* name : {"ma97", "ma27", "ma57", "ma77", "ma86", "pardiso", "wsmp"}) {
    if (std::find(available.begin(), available.end(), name) != available.end()) continue;
    SolverSettings options;
    options.linear_solver = name;
    expect_rejected(options, {"linear_solver", name, "not available", "mumps"});
  }
  SolverSettings options;
  options.linear_solver = "no_such_solver";
  expect_rejected(options, {"linear_solver", "no_such_solver"});
}

TEST(IpoptAdapter, UnknownOptionsAndWrongValuesAreInputErrorsNamingTheOption) {
  SolverSettings unknown;
  unknown.ipopt.string_options["no_such_option"] = "yes";
  expect_rejected(unknown, {"no_such_option"});
  SolverSettings wrong_type;
  wrong_type.ipopt.numeric_options["max_iter"] = 3.5;  // an integer option
  expect_rejected(wrong_type, {"max_iter"});
  SolverSettings out_of_range;
  out_of_range.tolerance = -1;
  expect_rejected(out_of_range, {"tol"});
  SolverSettings wrong_value;
  wrong_value.ipopt.string_options["nlp_scaling_method"] = "sideways";
  expect_rejected(wrong_value, {"nlp_scaling_method", "sideways"});
}

TEST(IpoptAdapter, PassThroughOptionsAreTypedByHowTheirValueIsWritten) {
  IpoptSettings options;
  add_ipopt_option_from_text(options, "acceptable_iter", "7");
  add_ipopt_option_from_text(options, "max_soc", "+4");
  add_ipopt_option_from_text(options, "bound_push", "1e-3");
  add_ipopt_option_from_text(options, "bound_frac", "1.0");  // a number, though whole
  add_ipopt_option_from_text(options, "mu_init", " 0.5 ");
  add_ipopt_option_from_text(options, "big", "3000000000");  // beyond int: a number
  add_ipopt_option_from_text(options, "nlp_scaling_method", "none");
  add_ipopt_option_from_text(options, "nan_word", "nan");
  add_ipopt_option_from_text(options, "empty", "");
  EXPECT_EQ(options.integer_options,
            (std::map<std::string, int>{{"acceptable_iter", 7}, {"max_soc", 4}}));
  EXPECT_EQ(options.numeric_options,
            (std::map<std::string, double>{
                {"bound_push", 1e-3}, {"bound_frac", 1.0}, {"mu_init", 0.5}, {"big", 3e9}}));
  EXPECT_EQ(options.string_options,
            (std::map<std::string, std::string>{
                {"nlp_scaling_method", "none"}, {"nan_word", "nan"}, {"empty", ""}}));
  // A later value replaces an earlier one of another type.
  add_ipopt_option_from_text(options, "acceptable_iter", "many");
  EXPECT_EQ(options.integer_options.count("acceptable_iter"), 0u);
  EXPECT_EQ(options.string_options.at("acceptable_iter"), "many");
}

TEST(IpoptAdapter, PassedThroughOptionsReachIpopt) {
  SwingUp swing_up;
  SolverSettings options;
  options.ipopt.integer_options["max_iter"] = 3;  // overrides max_iterations
  const SolveResult result = solve_with_ipopt(swing_up.transcription, swing_up.guess, options);
  EXPECT_EQ(result.status, SolveStatus::IterationLimit);
  EXPECT_EQ(result.iterations, 3);
}

TEST(IpoptAdapter, IterationAndTimeLimitsAreStatuses) {
  SwingUp swing_up;
  SolverSettings options;
  options.max_iterations = 2;
  SolveResult result = solve_with_ipopt(swing_up.transcription, swing_up.guess, options);
  EXPECT_EQ(result.status, SolveStatus::IterationLimit);
  EXPECT_EQ(solve_status_name(result.status), "iteration_limit");
  EXPECT_EQ(result.iterations, 2);
  EXPECT_GT(result.constraint_violation, 0);

  options = {};
  options.max_cpu_time_s = 1e-9;
  result = solve_with_ipopt(swing_up.transcription, swing_up.guess, options);
  EXPECT_EQ(result.status, SolveStatus::TimeLimit);
  EXPECT_EQ(solve_status_name(result.status), "time_limit");
}

TEST(IpoptAdapter, WallTimeIsALimitOfItsOwnBesideCpuTime) {
  SwingUp swing_up;
  SolverSettings options;
  options.max_wall_time_s = 1e-9;  // past after the first iteration
  const SolveResult result = solve_with_ipopt(swing_up.transcription, swing_up.guess, options);
  EXPECT_EQ(result.status, SolveStatus::TimeLimit);
  EXPECT_NE(result.message.find("wall time"), std::string::npos) << result.message;
  EXPECT_LE(result.iterations, 1);
}

/// Ipopt's acceptable test made to pass at any point: the solve stops as
/// solved_to_acceptable_level after `iterations` iterations.
SolverSettings acceptable_after(int iterations) {
  SolverSettings options;
  options.tolerance = 1e-30;  // never met: the acceptable test ends the solve
  options.ipopt.integer_options["acceptable_iter"] = iterations;
  for (const char* name : {"acceptable_tol", "acceptable_constr_viol_tol",
                           "acceptable_dual_inf_tol", "acceptable_compl_inf_tol"})
    options.ipopt.numeric_options[name] = 1e20;
  return options;
}

TEST(IpoptAdapter, ASolveAtTheAcceptableLevelKeepsThePointItConvergedTo) {
  // From a feasible point (a solved swing-up), minimizing the effort moves the iterates off
  // feasibility: the least infeasible iterate is an earlier one, and an unconverged solve
  // would return it. A converged one must not.
  const Model<double> pendulum = test::pendulum_model(1, test::kSwingUpTorqueLimit);
  TrajectoryProblem problem = test::swing_up_problem(DynamicsFormulation::Inverse);
  Transcription feasibility(pendulum, problem);
  const SolveResult feasible = solve_with_ipopt(
      feasibility, feasibility.initial_guess(VectorX<double>::Zero(1)), SolverSettings{});
  ASSERT_TRUE(feasible.solved()) << feasible.message;
  problem.minimize_effort = true;
  Transcription transcription(pendulum, problem);
  const double start_violation = transcription.constraint_violation(feasible.x);

  const SolveResult result = solve_with_ipopt(transcription, feasible.x, acceptable_after(3));
  ASSERT_EQ(result.status, SolveStatus::SolvedToAcceptableLevel) << result.message;
  EXPECT_TRUE(result.converged());
  // The last iterate is more infeasible than the start (else the test shows nothing); a
  // result below the start is an earlier iterate put in the converged point's place.
  ASSERT_GT(result.constraint_violation, start_violation)
      << "the point returned is not the last iterate: " << result.message;
  EXPECT_EQ(result.message.find("least infeasible"), std::string::npos) << result.message;
  EXPECT_GT(result.iterations, 0);
  // The point is Ipopt's last iterate: re-evaluated, its violation is the result's.
  EXPECT_EQ(transcription.constraint_violation(result.x), result.constraint_violation);
  EXPECT_NE(result.x, feasible.x);

  // The same solve stopped unconverged by the iteration limit at that iteration returns the
  // less infeasible earlier iterate, as before.
  SolverSettings limited = acceptable_after(1000);
  limited.max_iterations = result.iterations;
  const SolveResult unconverged = solve_with_ipopt(transcription, feasible.x, limited);
  ASSERT_EQ(unconverged.status, SolveStatus::IterationLimit) << unconverged.message;
  EXPECT_NE(unconverged.message.find("least infeasible"), std::string::npos) << unconverged.message;
  EXPECT_LT(unconverged.constraint_violation, result.constraint_violation);
}

TEST(IpoptAdapter, WarmStartInitPointSolves) {
  // Ipopt asks for multipliers with warm_start_init_point=yes; refusing them ended every
  // such solve as solver_error after 0 iterations.
  SwingUp swing_up;
  SolverSettings options;
  options.ipopt.string_options["warm_start_init_point"] = "yes";
  const SolveResult result = solve_with_ipopt(swing_up.transcription, swing_up.guess, options);
  ASSERT_TRUE(result.solved()) << solve_status_name(result.status) << ": " << result.message;
  EXPECT_GT(result.iterations, 0);
  EXPECT_LT(result.constraint_violation, 1e-6);
}

TEST(IpoptAdapter, LogHasEveryIterationWithObjectiveInfeasibilityAndTime) {
  const Model<double> pendulum = test::pendulum_model(1, test::kSwingUpTorqueLimit);
  TrajectoryProblem problem = test::swing_up_problem(DynamicsFormulation::Forward);
  problem.minimize_effort = true;  // a nonzero objective to log
  Transcription transcription(pendulum, problem);
  SolverSettings options;
  options.mu_strategy = MuStrategy::Adaptive;
  options.ipopt.mu_oracle = MuOracle::Probing;
  const SolveResult result = solve_with_ipopt(
      transcription, transcription.initial_guess(VectorX<double>::Zero(1)), options);
  ASSERT_TRUE(result.solved()) << result.message;
  ASSERT_EQ(static_cast<int>(result.log.size()), result.iterations + 1);  // iteration 0 too
  for (std::size_t i = 0; i < result.log.size(); ++i) {
    EXPECT_EQ(result.log[i].iteration, static_cast<int>(i));
    EXPECT_TRUE(std::isfinite(result.log[i].objective));
    if (i > 0) {
      EXPECT_GE(result.log[i].time_s, result.log[i - 1].time_s);
    }
  }
  EXPECT_GT(result.log.front().infeasibility, 1.0);  // hanging, far from the upright end
  EXPECT_LT(result.log.back().infeasibility, 1e-7);
  EXPECT_NEAR(result.log.back().objective, result.objective, 1e-9 * (1 + result.objective));
  EXPECT_GT(result.objective, 0);
  EXPECT_GE(result.solve_time_s, result.log.back().time_s);
}

TEST(IpoptAdapter, NonFiniteFunctionValuesAreAnEvaluationError) {
  SwingUp swing_up;
  VectorX<double> guess = swing_up.guess;
  guess.setConstant(std::nan(""));
  const SolveResult result = solve_with_ipopt(swing_up.transcription, guess);
  EXPECT_EQ(result.status, SolveStatus::EvaluationError) << solve_status_name(result.status);
}

/// Ipopt's derivative checker (first and second order) at a generic point.
class IpoptDerivativeChecker : public ::testing::TestWithParam<DynamicsFormulation> {};

TEST_P(IpoptDerivativeChecker, FindsNoErrorOnAPendulumWithContactsAndTargets) {
  const Model<double> pendulum = test::pendulum_model(2);
  const VectorX<double> nominal = VectorX<double>::Constant(2, 0.4);
  TrajectoryProblem problem;
  problem.dynamics = GetParam();
  problem.num_knots = 5;  // the target at knot 3 is not the last knot's
  problem.time_step = 0.05;
  problem.minimize_effort = true;
  problem.contacts.push_back(test::point_contact_at(pendulum, nominal, "tip", {1, 2}));
  ContactSchedule elbow;
  elbow.frame = "link2";
  elbow.type = ContactType::Surface;
  elbow.stances = {{{2, 3},
                    test::frame_position(pendulum, nominal, "link2"),
                    test::frame_rotation(pendulum, nominal, "link2")}};
  problem.contacts.push_back(elbow);
  problem.frame_targets.push_back({"tip", 3, Vector3<double>(0.3, 0, -0.8), {}});
  Transcription transcription(pendulum, problem);

  SolverSettings options;
  options.ipopt.derivative_test = DerivativeTest::SecondOrder;
  options.max_iterations = 0;  // the check runs before the first iteration
  options.ipopt.numeric_options["point_perturbation_radius"] = 0.1;
  const SolveResult result =
      solve_with_ipopt(transcription, transcription.initial_guess(nominal), options);
  ASSERT_TRUE(result.derivative_check_errors.has_value()) << result.derivative_check_report;
  EXPECT_EQ(*result.derivative_check_errors, 0) << result.derivative_check_report;
}

TEST_P(IpoptDerivativeChecker, FindsNoErrorOnAnymalInStanceWithLinksAboveTheGround) {
  const Robot anymal = load_robot("anymal_b");
  const VectorX<double> standing = test::anymal_standing(anymal);
  TrajectoryProblem problem;
  problem.dynamics = GetParam();
  problem.num_knots = 2;
  problem.time_step = 0.05;
  problem.minimize_effort = true;
  for (const char* foot : test::kAnymalFeet)
    problem.contacts.push_back(test::point_contact_at(anymal.model, standing, foot, {0, 1}));
  // Links above the ground: boxes and cylinders (the base), a box (a shank), a cylinder on a
  // link merged into its body (an adapter), a sphere (a foot).
  for (const char* link : {"base", "RF_SHANK", "LH_ADAPTER", "LF_FOOT"}) {
    LinkClearance clearance{link, {}, {0}, -0.1};
    for (const LinkVisual& shapes : anymal.collisions)
      if (shapes.link == link) clearance.points = clearance_points(shapes.shapes);
    problem.clearances.push_back(clearance);
  }
  Transcription transcription(anymal.model, problem);

  SolverSettings options;
  options.ipopt.derivative_test = DerivativeTest::SecondOrder;
  options.max_iterations = 0;
  options.ipopt.numeric_options["point_perturbation_radius"] = 0.1;
  const SolveResult result =
      solve_with_ipopt(transcription, transcription.initial_guess(standing), options);
  ASSERT_TRUE(result.derivative_check_errors.has_value()) << result.derivative_check_report;
  EXPECT_EQ(*result.derivative_check_errors, 0) << result.derivative_check_report;
}

INSTANTIATE_TEST_SUITE_P(ForwardAndInverse, IpoptDerivativeChecker,
                         ::testing::Values(DynamicsFormulation::Forward,
                                           DynamicsFormulation::Inverse),
                         test::formulation_name);

}  // namespace
}  // namespace torq
