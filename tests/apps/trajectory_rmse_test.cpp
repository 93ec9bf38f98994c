// The RMSE of `torq experiment rmse` and `minimization` on made-up trajectories: zero against
// itself, the shift against a shifted copy, and the stated interpolation (positions and
// velocities linear, torques and forces held) reproduced exactly across rates.
#include "trajectory_rmse.hpp"

#include <gtest/gtest.h>

#include <random>

#include "torq/common/error.hpp"

namespace torq::cli {
namespace {

/// A two-joint fixed-base arm with one point contact over 1 s at `rate` Hz; every row drawn
/// at random, or from `q_of_time` (q = v = that at each knot) when given.
io::Solution made_up_solution(int rate, unsigned seed, double (*q_of_time)(double) = nullptr) {
  io::Solution solution;
  solution.joint_names = {"shoulder", "elbow"};
  solution.contacts = {{"tip", ContactType::Point, 0.7, std::nullopt, std::nullopt}};
  solution.time_step = 1.0 / rate;
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> uniform(-1, 1);
  auto row = [&](int size, double t) {
    VectorX<double> x(size);
    for (int i = 0; i < size; ++i) x(i) = q_of_time ? q_of_time(t) + i : uniform(random);
    return x;
  };
  for (int k = 0; k <= rate; ++k) {
    const double t = k * solution.time_step;
    solution.times.push_back(t);
    solution.q.push_back(row(2, t));
    solution.v.push_back(row(2, t));
    if (k < rate) {
      solution.tau.push_back(row(2, t));
      solution.lambda.push_back(row(3, t));
    }
  }
  return solution;
}

TEST(TrajectoryRmse, IsZeroAgainstItself) {
  const io::Solution solution = made_up_solution(20, 1);
  const TrajectoryRmse rmse = trajectory_rmse(solution, solution);
  EXPECT_EQ(rmse.joint_positions, 0);
  EXPECT_EQ(rmse.joint_velocities, 0);
  EXPECT_EQ(rmse.torques, 0);
  EXPECT_EQ(rmse.contact_forces, 0);
  EXPECT_EQ(rmse.all, 0);
}

TEST(TrajectoryRmse, IsTheShiftAgainstAShiftedCopy) {
  const io::Solution solution = made_up_solution(20, 2);
  io::Solution shifted = solution;
  const double shift = 0.125;
  for (auto* rows : {&shifted.q, &shifted.v, &shifted.tau, &shifted.lambda})
    for (VectorX<double>& row : *rows) row.array() += shift;
  const TrajectoryRmse rmse = trajectory_rmse(shifted, solution);
  EXPECT_NEAR(rmse.joint_positions, shift, 1e-12);
  EXPECT_NEAR(rmse.joint_velocities, shift, 1e-12);
  EXPECT_NEAR(rmse.torques, shift, 1e-12);
  EXPECT_NEAR(rmse.contact_forces, shift, 1e-12);
  EXPECT_NEAR(rmse.all, shift, 1e-12);
}

double ramp(double t) { return 3 * t - 1; }

TEST(TrajectoryRmse, InterpolatesPositionsLinearlyAndHoldsTorques) {
  // A linear motion at 10 Hz is the same motion on 40 Hz knots.
  const io::Solution fine = made_up_solution(40, 0, ramp);
  io::Solution coarse = made_up_solution(10, 0, ramp);
  EXPECT_NEAR(trajectory_rmse(coarse, fine).joint_positions, 0, 1e-12);
  EXPECT_NEAR(trajectory_rmse(coarse, fine).joint_velocities, 0, 1e-12);
  // Torques held: the coarse torque of interval k is compared with the fine ones inside it.
  io::Solution fine_held = fine;
  for (std::size_t j = 0; j < fine_held.tau.size(); ++j) {
    fine_held.tau[j] = coarse.tau[j / 4];
    fine_held.lambda[j] = coarse.lambda[j / 4];
  }
  EXPECT_NEAR(trajectory_rmse(coarse, fine_held).torques, 0, 1e-12);
  EXPECT_NEAR(trajectory_rmse(coarse, fine_held).contact_forces, 0, 1e-12);
}

TEST(TrajectoryRmse, RejectsSolutionsOfDifferentTasks) {
  const io::Solution solution = made_up_solution(20, 3);
  io::Solution other = solution;
  other.joint_names[1] = "wrist";
  EXPECT_THROW(trajectory_rmse(other, solution), InputError);
}

}  // namespace
}  // namespace torq::cli
