#include "rate_sweep.hpp"

#include <cmath>
#include <sstream>

#include "paper_numbers.hpp"

namespace torq::cli {
namespace {

/// Rates from fine to coarse with the time of each (NaN: not solved), per formulation.
struct TimesByRate {
  std::vector<double> forward, inverse;
};

/// How many of a number of pairs: "X of Y".
struct Count {
  int hits = 0, pairs = 0;
  std::string text() const { return std::to_string(hits) + " of " + std::to_string(pairs); }
  bool all() const { return pairs > 0 && hits == pairs; }
};

/// How many consecutive pairs of solved times fell from one rate to the next coarser one.
Count falls(const std::vector<double>& times) {
  int fell = 0, pairs = 0;
  for (std::size_t i = 0; i + 1 < times.size(); ++i) {
    if (std::isnan(times[i]) || std::isnan(times[i + 1])) continue;
    ++pairs;
    if (times[i + 1] < times[i]) ++fell;
  }
  return {fell, pairs};
}

Count inverse_faster(const TimesByRate& times) {
  int faster = 0, pairs = 0;
  for (std::size_t i = 0; i < times.forward.size(); ++i) {
    if (std::isnan(times.forward[i]) || std::isnan(times.inverse[i])) continue;
    ++pairs;
    if (times.inverse[i] < times.forward[i]) ++faster;
  }
  return {faster, pairs};
}

}  // namespace

std::vector<int> sweep_rates(const ExperimentContext& context) {
  if (context.quick) return {20, 10};
  std::vector<int> rates;
  for (int rate = 100; rate >= 20; rate -= 10) rates.push_back(rate);
  return rates;
}

RateSweep rate_sweep_runs(const ExperimentContext& context, const TaskVariant& variant,
                          const std::vector<int>& rates, const std::string& prefix, int trials,
                          const std::vector<std::string>& extra) {
  RateSweep sweep;
  sweep.rates = rates;
  const double max_time = solve_time_limit(context);
  for (int rate : rates)
    for (const char* dynamics : {"forward", "inverse"})
      for (int trial = 1; trial <= trials; ++trial) {
        TaskVariant at_rate = variant;
        at_rate.rate = rate;
        const std::string id = prefix + variant.task + "-" + std::to_string(rate) + "hz-" +
                               dynamics + (trials > 1 ? "-trial" + std::to_string(trial) : "");
        std::vector<std::string> options{"--max-cpu-time", std::to_string(max_time)};
        options.insert(options.end(), extra.begin(), extra.end());
        sweep.runs.push_back(
            solve_run(context, id, at_rate, dynamics, options, run_timeout(max_time)));
        sweep.points.push_back({rate, dynamics, trial});
      }
  return sweep;
}

SweepSummaries summarize_sweep(const RateSweep& sweep, const std::vector<SolveOutcome>& outcomes) {
  std::map<std::pair<int, std::string>, std::vector<const SolveOutcome*>> trials;
  for (std::size_t i = 0; i < outcomes.size(); ++i)
    trials[{sweep.points[i].rate_hz, sweep.points[i].dynamics}].push_back(&outcomes[i]);
  SweepSummaries summaries;
  for (const auto& [key, list] : trials) summaries[key] = summarize_trials(list);
  return summaries;
}

std::string rate_sweep_findings(const RateSweep& sweep, const SweepSummaries& summaries) {
  TimesByRate ours, theirs;
  int unsolved = 0;
  for (int rate : sweep.rates) {
    for (const char* dynamics : {"forward", "inverse"}) {
      const TrialSummary& summary = summaries.at({rate, dynamics});
      if (!summary.solved()) ++unsolved;
      (std::string(dynamics) == "forward" ? ours.forward : ours.inverse)
          .push_back(summary.solved() ? summary.min_time_s : std::nan(""));
    }
    const std::optional<paper::RateRow> row = paper::table2_row(rate);
    theirs.forward.push_back(row ? row->forward_time_s : std::nan(""));
    theirs.inverse.push_back(row ? row->inverse_time_s : std::nan(""));
  }
  const Count faster = inverse_faster(ours), inverse_falls = falls(ours.inverse);
  std::ostringstream text;
  text << "Inverse dynamics was the faster formulation at " << faster.text()
       << " rates where both solved [paper: " << inverse_faster(theirs).text() << "]. "
       << "From one rate to the next coarser one the inverse-dynamics time fell "
       << inverse_falls.text() << " times [paper: " << falls(theirs.inverse).text()
       << "] and the forward-dynamics time " << falls(ours.forward).text()
       << " times [paper: " << falls(theirs.forward).text() << "]";
  text << (unsolved == 0 ? "; every configuration solved."
                         : "; " + std::to_string(unsolved) +
                               " configuration(s) did not solve (their status is in the table).");
  text << " So on torq the paper's finding that inverse dynamics is the faster formulation "
       << (faster.all()                     ? "holds at every rate"
           : faster.hits * 2 > faster.pairs ? "holds at most rates, not all"
                                            : "does not hold")
       << ", and its finding that the inverse-dynamics time falls steadily as the problem gets "
          "coarser "
       << (inverse_falls.all() ? "holds." : "does not hold at every step.");
  return text.str();
}

}  // namespace torq::cli
