#pragma once
// The ANYmal jump solved at a list of rates with both formulations (paper sec. V-B): the runs
// of table2, rmse and (played back) simulation, and what the sweep shows.
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "experiment_support.hpp"

namespace torq::cli {

/// The rates of the sweep: the paper's 100, 90, ..., 20 Hz, or 20 and 10 Hz with --quick.
std::vector<int> sweep_rates(const ExperimentContext& context);

/// What one run of a sweep is.
struct SweepPoint {
  int rate_hz = 0;
  std::string dynamics;
  int trial = 1;
};

struct RateSweep {
  std::vector<int> rates;
  std::vector<SweepPoint> points;  // one per run, in the order of `runs`
  std::vector<RunSpec> runs;
};

/// The runs of `variant` at every rate, forward and inverse, `trials` times each, with the
/// `extra` options of torq solve; run ids are PREFIX + TASK-RATEhz-DYNAMICS[-trialT].
RateSweep rate_sweep_runs(const ExperimentContext& context, const TaskVariant& variant,
                          const std::vector<int>& rates, const std::string& prefix, int trials,
                          const std::vector<std::string>& extra = {});

using SweepSummaries = std::map<std::pair<int, std::string>, TrialSummary>;
/// Per (rate, dynamics) the trials summarized; the summaries point into `outcomes`.
SweepSummaries summarize_sweep(const RateSweep& sweep, const std::vector<SolveOutcome>& outcomes);

/// The findings paragraph of Table II, the same counts made on torq's and the paper's numbers:
/// at how many rates inverse dynamics was faster, and how often the time fell as the rate
/// was coarsened, per formulation.
std::string rate_sweep_findings(const RateSweep& sweep, const SweepSummaries& summaries);

}  // namespace torq::cli
