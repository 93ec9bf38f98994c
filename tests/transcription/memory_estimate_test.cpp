// The memory a solve needs at least, from the problem's sizes before it is built: the
// extrapolated sizes are those of the built transcription (exact without contacts, a lower
// bound with them), and a problem the machine cannot hold is an InputError naming the sizes.
#include "torq/transcription/memory_estimate.hpp"

#include <gtest/gtest.h>

#include "torq/common/error.hpp"
#include "torq/model/robot_library.hpp"
#include "torq/transcription/transcription.hpp"
#include "transcription/test_problems.hpp"

namespace torq {
namespace {

TEST(MemoryEstimate, ExtrapolatedSizesAreThoseOfTheBuiltTranscription) {
  const Model<double> pendulum = test::pendulum_model(2);
  for (DynamicsFormulation dynamics :
       {DynamicsFormulation::Forward, DynamicsFormulation::Inverse}) {
    TrajectoryProblem problem;
    problem.dynamics = dynamics;
    problem.num_knots = 57;
    problem.time_step = 0.02;
    problem.initial_configuration = VectorX<double>::Zero(2);
    problem.minimize_effort = true;
    const TranscriptionSizes estimate = minimum_transcription_sizes(pendulum, problem);
    const Transcription built(pendulum, problem);
    EXPECT_EQ(estimate.variables, built.num_variables());
    EXPECT_EQ(estimate.constraints, built.num_constraints());
    EXPECT_EQ(estimate.jacobian_nonzeros, double(built.jacobian_rows().size()));
    EXPECT_EQ(estimate.hessian_nonzeros, double(built.hessian_rows().size()));
  }
}

TEST(MemoryEstimate, IsALowerBoundWithContacts) {
  const Robot anymal = load_robot("anymal_b");
  const VectorX<double> standing = test::anymal_standing(anymal);
  TrajectoryProblem problem;
  problem.num_knots = 12;
  problem.time_step = 0.05;
  problem.initial_configuration = standing;
  for (const char* foot : test::kAnymalFeet)
    problem.contacts.push_back(
        test::point_contact_at(anymal.model, standing, foot, {0, 1, 2, 3, 8, 9, 10, 11}));
  const TranscriptionSizes estimate = minimum_transcription_sizes(anymal.model, problem);
  const Transcription built(anymal.model, problem);
  EXPECT_LE(estimate.constraints, built.num_constraints());
  EXPECT_LT(estimate.jacobian_nonzeros, double(built.jacobian_rows().size()));
  EXPECT_LE(estimate.hessian_nonzeros, double(built.hessian_rows().size()));
  EXPECT_LE(estimate.variables, built.num_variables());
  EXPECT_GT(estimate.jacobian_nonzeros, 0);
}

TEST(MemoryEstimate, AProblemTheMachineCannotHoldIsAnErrorBeforeItIsBuilt) {
  const Robot talos = load_robot("talos");
  TrajectoryProblem problem;
  problem.num_knots = 1000001;  // the most a task file allows: a million time steps
  problem.time_step = 1e-3;
  const double need = minimum_solve_bytes(minimum_transcription_sizes(talos.model, problem));
  if (!(need > physical_memory_bytes())) GTEST_SKIP() << "this machine holds " << need << " bytes";
  try {
    Transcription transcription(talos.model, problem);
    ADD_FAILURE() << "built";
  } catch (const InputError& error) {
    const std::string text = error.what();
    for (const char* part : {"num_knots: 1000001 knots need at least", "GiB", "variables",
                             "more than this machine's", "use fewer knots"})
      EXPECT_NE(text.find(part), std::string::npos) << text;
  }
  problem.num_knots = 200;  // a task of ordinary size passes
  EXPECT_NO_THROW(Transcription(talos.model, problem));
}

}  // namespace
}  // namespace torq
