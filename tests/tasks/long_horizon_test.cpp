// A task of tens of thousands of knots loads in time linear in the knots: asking which
// stance holds each knot, once per knot, link of the clearance and contact, took time
// quadratic in them (40 001 knots: 10^11 comparisons).
#include <gtest/gtest.h>

#include <chrono>

#include "torq/tasks/task.hpp"

namespace torq {
namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

TEST(LongHorizon, FortyThousandKnotsInStanceLoadInSeconds) {
  std::string yaml = "robot: {model: anymal_b}\nduration: 2.0\nrate: 20000\ncontacts:\n";
  for (const char* foot : {"LF_FOOT", "RF_FOOT", "LH_FOOT", "RH_FOOT"})
    yaml += "  - {frame: " + std::string(foot) + ", stance: [[0.0, 2.0]]}\n";
  yaml += "clearance: {links: all}\n";
  const auto start = std::chrono::steady_clock::now();
  const Task task = parse_task(yaml, "long.yaml", "");
  EXPECT_EQ(task.problem.num_knots, 40001);
  EXPECT_LT(seconds_since(start), 20.0);
}

}  // namespace
}  // namespace torq
