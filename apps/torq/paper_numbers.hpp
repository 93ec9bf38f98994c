#pragma once
// The numbers of Ferrolho et al. (ICRA 2021, ../shared/reference/) that `torq experiment`
// prints beside its own: Table I (best time per robot and formulation), Table II and the
// minimization experiment of sec. V-C. The paper ran Knitro with HSL linear solvers.
#include <array>
#include <optional>
#include <string_view>

namespace torq::cli::paper {

/// Table II: the ANYmal jump per rate, both formulations.
struct RateRow {
  int rate_hz;
  double forward_time_s;
  int forward_iterations;
  double inverse_time_s;
  int inverse_iterations;
};
inline constexpr std::array<RateRow, 9> kTable2{{{100, 3.289, 10, 3.295, 13},
                                                 {90, 3.916, 14, 2.774, 13},
                                                 {80, 5.227, 21, 1.821, 9},
                                                 {70, 4.062, 19, 1.344, 8},
                                                 {60, 1.518, 9, 1.193, 8},
                                                 {50, 2.226, 16, 0.983, 8},
                                                 {40, 1.099, 9, 0.785, 8},
                                                 {30, 0.731, 8, 0.534, 7},
                                                 {20, 0.433, 7, 0.354, 7}}};

inline std::optional<RateRow> table2_row(int rate_hz) {
  for (const RateRow& row : kTable2)
    if (row.rate_hz == rate_hz) return row;
  return std::nullopt;
}

/// Table I: per robot and formulation, the best time over linear solvers and barrier
/// strategies (bold in the paper), its iterations, and the range of the average time per
/// iteration over the three linear solvers.
struct BestRow {
  std::string_view task;
  std::string_view dynamics;
  double best_time_s;
  int best_iterations;
  double per_iteration_low_s, per_iteration_high_s;
};
inline constexpr std::array<BestRow, 6> kTable1{{{"iiwa_circle", "forward", 0.40, 5, 0.08, 0.09},
                                                 {"iiwa_circle", "inverse", 0.20, 4, 0.05, 0.07},
                                                 {"anymal_jump", "forward", 2.21, 7, 0.29, 0.31},
                                                 {"anymal_jump", "inverse", 2.10, 9, 0.22, 0.25},
                                                 {"talos_jump", "forward", 11.48, 15, 0.68, 0.94},
                                                 {"talos_jump", "inverse", 6.59, 13, 0.50, 0.57}}};

inline std::optional<BestRow> table1_row(std::string_view task, std::string_view dynamics) {
  for (const BestRow& row : kTable1)
    if (row.task == task && row.dynamics == dynamics) return row;
  return std::nullopt;
}

/// Table I's pairs (same robot, linear solver and barrier strategy) in which both formulations
/// solved, and those in which inverse dynamics was faster, counted from the table's cells.
inline constexpr int kTable1Pairs = 24;
inline constexpr int kTable1InverseFaster = 16;

/// Sec. V-C: the effort cost on the ANYmal jump (MA57, adaptive barrier), minimum over 10.
struct Minimization {
  double objective, iterations, time_s;
};
inline constexpr Minimization kMinimizationForward{3.567801e4, 43, 14.570};
inline constexpr Minimization kMinimizationInverse{3.567804e4, 26, 6.208};
inline constexpr double kMinimizationRmse = 0.038;
/// Fig. 6's line: the feasibility error under which a problem counts as feasible.
inline constexpr double kFeasibilityLine = 1e-3;

}  // namespace torq::cli::paper
