// Evaluations split over threads (Transcription::set_threads) give the constraint values,
// the Jacobian and the Hessian of the Lagrangian of one thread bit for bit, for any count
// (more threads than knots too), with either formulation, contacts in stance and in flight,
// a surface contact, a pose target, clearance rows and the effort cost; a negative thread
// count is refused. (transcription_allocation_test.cpp: evaluating on threads allocates
// nothing either.)
#include <gtest/gtest.h>

#include "torq/common/error.hpp"
#include "torq/transcription/transcription.hpp"
#include "transcription/test_problems.hpp"

namespace torq {
namespace {

TrajectoryProblem anymal_problem(const Robot& anymal, DynamicsFormulation dynamics) {
  const VectorX<double> nominal = test::anymal_standing(anymal);
  TrajectoryProblem problem;
  problem.dynamics = dynamics;
  problem.time_step = 0.05;
  problem.num_knots = 9;
  problem.minimize_effort = true;
  for (const char* foot : test::kAnymalFeet)  // in flight at knots 3 and 4
    problem.contacts.push_back(
        test::point_contact_at(anymal.model, nominal, foot, {0, 1, 2, 5, 6, 7, 8}));
  ContactSchedule shank;
  shank.frame = "LH_SHANK";
  shank.type = ContactType::Surface;
  shank.stances = {{{1, 2},
                    test::frame_position(anymal.model, nominal, "LH_SHANK"),
                    test::frame_rotation(anymal.model, nominal, "LH_SHANK")}};
  problem.contacts.push_back(shank);
  problem.frame_targets.push_back(
      {"base", 4, Vector3<double>(0, 0, 0.6),
       Matrix3<double>(Eigen::AngleAxisd(0.2, Vector3<double>::UnitZ()))});
  LinkClearance clearance;  // the base's origin
  clearance.frame = "base";
  clearance.knots = {2, 3, 4, 5};
  problem.clearances.push_back(clearance);
  return problem;
}

struct Evaluation {
  VectorX<double> values, jacobian, hessian;
};

Evaluation evaluate(Transcription& transcription, const VectorX<double>& x,
                    const VectorX<double>& multipliers) {
  transcription.set_point(x);
  Evaluation result;
  result.values = transcription.constraint_values();
  result.jacobian = transcription.jacobian_values();
  result.hessian = transcription.hessian_values(0.7, multipliers);
  return result;
}

void expect_bitwise_equal(const VectorX<double>& a, const VectorX<double>& b, const char* what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  EXPECT_TRUE((a.array() == b.array()).all())
      << what << ": largest difference " << (a - b).lpNorm<Eigen::Infinity>();
}

class TranscriptionThreads : public ::testing::TestWithParam<DynamicsFormulation> {};

TEST_P(TranscriptionThreads, GiveOneThreadsResultsBitForBit) {
  const Robot anymal = load_robot("anymal_b");
  const TrajectoryProblem problem = anymal_problem(anymal, GetParam());
  Transcription transcription(anymal.model, problem);
  ASSERT_EQ(transcription.threads(), 1);
  VectorX<double> x = transcription.initial_guess(test::anymal_standing(anymal));
  x += 0.05 * VectorX<double>::Random(x.size());
  const VectorX<double> multipliers = VectorX<double>::Random(transcription.num_constraints());
  const Evaluation one = evaluate(transcription, x, multipliers);
  for (int threads : {2, 3, 4, 20}) {  // 20 threads: more than the 9 knots
    transcription.set_threads(threads);
    EXPECT_EQ(transcription.threads(), threads);
    EXPECT_EQ(transcription.threads_with_work(), std::min(threads, 8)) << "a part per knot";
    const Evaluation many = evaluate(transcription, x, multipliers);
    expect_bitwise_equal(one.values, many.values, "constraint values");
    expect_bitwise_equal(one.jacobian, many.jacobian, "Jacobian");
    expect_bitwise_equal(one.hessian, many.hessian, "Hessian");
  }
  transcription.set_threads(0);  // one per core
  EXPECT_GE(transcription.threads(), 1);
  expect_bitwise_equal(one.hessian, evaluate(transcription, x, multipliers).hessian, "Hessian");
}

INSTANTIATE_TEST_SUITE_P(BothFormulations, TranscriptionThreads,
                         ::testing::Values(DynamicsFormulation::Forward,
                                           DynamicsFormulation::Inverse),
                         [](const ::testing::TestParamInfo<DynamicsFormulation>& info) {
                           return std::string(dynamics_formulation_name(info.param));
                         });

TEST(TranscriptionThreadCount, NegativeIsAnInputError) {
  const Robot anymal = load_robot("anymal_b");
  Transcription transcription(anymal.model, anymal_problem(anymal, DynamicsFormulation::Inverse));
  EXPECT_THROW(transcription.set_threads(-1), InputError);
}

}  // namespace
}  // namespace torq
