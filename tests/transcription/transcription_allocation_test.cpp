// Ipopt asks for the constraints, their Jacobian and the Hessian of the Lagrangian at every
// iteration: after a first evaluation has sized the work space, evaluating at a new point
// allocates nothing (support/allocation_count.hpp), with either formulation, point and
// surface contacts, knots in flight and a pose target, on one thread or split over three.
#include <gtest/gtest.h>

#include "support/allocation_count.hpp"
#include "torq/transcription/transcription.hpp"
#include "transcription/test_problems.hpp"

namespace torq {
namespace {

// (formulation, evaluation threads)
class TranscriptionAllocation
    : public ::testing::TestWithParam<std::tuple<DynamicsFormulation, int>> {};

TEST_P(TranscriptionAllocation, EvaluatingAtANewPointAllocatesNothing) {
  if (!test::allocations_counted()) GTEST_SKIP() << "malloc is AddressSanitizer's here";
  const Robot anymal = load_robot("anymal_b");
  const VectorX<double> nominal = test::anymal_standing(anymal);
  TrajectoryProblem problem;
  problem.dynamics = std::get<0>(GetParam());
  problem.time_step = 0.05;
  problem.num_knots = 5;
  problem.minimize_effort = true;
  for (const char* foot : test::kAnymalFeet)  // in flight at knot 2
    problem.contacts.push_back(test::point_contact_at(anymal.model, nominal, foot, {0, 1, 3, 4}));
  ContactSchedule shank;
  shank.frame = "LH_SHANK";
  shank.type = ContactType::Surface;
  shank.stances = {{{1},
                    test::frame_position(anymal.model, nominal, "LH_SHANK"),
                    test::frame_rotation(anymal.model, nominal, "LH_SHANK")}};
  problem.contacts.push_back(shank);
  problem.frame_targets.push_back(
      {"base", 2, Vector3<double>(0, 0, 0.6),
       Matrix3<double>(Eigen::AngleAxisd(0.2, Vector3<double>::UnitZ()))});
  Transcription transcription(anymal.model, problem);
  transcription.set_threads(std::get<1>(GetParam()));

  VectorX<double> x = transcription.initial_guess(nominal);
  x += 0.05 * VectorX<double>::Random(x.size());
  const VectorX<double> multipliers = VectorX<double>::Random(transcription.num_constraints());
  const auto evaluate = [&] {
    transcription.set_point(x);
    transcription.objective();
    transcription.objective_gradient();
    transcription.constraint_values();
    transcription.jacobian_values();
    transcription.hessian_values(1.0, multipliers);
    transcription.set_point(x);
    transcription.constraint_values();  // without the Jacobian pass
  };
  evaluate();
  x += 0.01 * VectorX<double>::Random(x.size());
  const long before = test::allocation_count();
  evaluate();
  EXPECT_EQ(test::allocation_count() - before, 0);
}

INSTANTIATE_TEST_SUITE_P(BothFormulationsOnOneAndThreeThreads, TranscriptionAllocation,
                         ::testing::Combine(::testing::Values(DynamicsFormulation::Forward,
                                                              DynamicsFormulation::Inverse),
                                            ::testing::Values(1, 3)),
                         [](const auto& info) {
                           return std::string(std::get<0>(info.param) ==
                                                      DynamicsFormulation::Forward
                                                  ? "forward"
                                                  : "inverse") +
                                  "_" + std::to_string(std::get<1>(info.param)) + "_threads";
                         });

}  // namespace
}  // namespace torq
