// table2: the ANYmal jump at 100, 90, ..., 20 Hz, both formulations (paper, Table II).
#include <map>
#include <sstream>

#include "experiments.hpp"
#include "figures.hpp"
#include "paper_numbers.hpp"
#include "rate_sweep.hpp"

namespace torq::cli {

void run_table2_experiment(const ExperimentContext& context) {
  const RateSweep sweep = rate_sweep_runs(context, paper_problem("anymal_jump"), sweep_rates(context), "", context.trials);
  const std::vector<SolveOutcome> outcomes = run_solves(context, sweep.runs);

  CsvTable csv({"rate_hz", "dynamics", "trial", "status", "iterations", "solve_time_s",
                "objective", "constraint_violation", "run"});
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    const SweepPoint& point = sweep.points[i];
    const SolveOutcome& outcome = outcomes[i];
    const double violation = outcome.solution
                                 ? outcome.solution->value("constraint_violation", std::nan(""))
                                 : std::nan("");
    csv.add({std::to_string(point.rate_hz), point.dynamics, std::to_string(point.trial),
             outcome.status(), std::to_string(outcome.iterations()),
             fixed(outcome.solve_time_s(), 4), scientific(outcome.objective(), 6),
             scientific(violation, 3), relative_to_out(context, outcome.directory)});
  }

  // Per rate and formulation, the minimum over the trials.
  const auto summaries = summarize_sweep(sweep, outcomes);
  std::vector<std::vector<std::string>> rows;
  std::vector<double> rates;
  std::map<std::string, std::vector<double>> times;
  for (int rate : sweep.rates) {
    const TrialSummary& forward = summaries.at({rate, "forward"});
    const TrialSummary& inverse = summaries.at({rate, "inverse"});
    const std::optional<paper::RateRow> theirs = paper::table2_row(rate);
    auto bracket = [&theirs](double time, int iterations) {
      return theirs ? " [" + fixed(time, 3) + " (" + std::to_string(iterations) + ")]"
                    : std::string();
    };
    rows.push_back({std::to_string(rate) + " Hz",
                    time_and_iterations(forward) +
                        (theirs ? bracket(theirs->forward_time_s, theirs->forward_iterations) : ""),
                    time_and_iterations(inverse) +
                        (theirs ? bracket(theirs->inverse_time_s, theirs->inverse_iterations) : "")});
    rates.push_back(rate);
    times["forward"].push_back(forward.solved() ? forward.min_time_s : std::nan(""));
    times["inverse"].push_back(inverse.solved() ? inverse.min_time_s : std::nan(""));
  }

  std::ostringstream md;
  md << report_preamble(context, "Table II: the ANYmal jump at coarser discretizations")
     << "The paper's problem: `tasks/anymal_jump.yaml` without its ground clearance "
        "(`clearance: none`) at each rate, both formulations, default solver options (MUMPS, "
        "exact Hessian, monotone barrier). Time: Ipopt's solve time in seconds (minimum over "
        "the trials); iterations in parentheses."
     << (context.quick ? " --quick: 20 and 10 Hz, each solve stopped after 30 s of CPU time." : "")
     << "\n\n"
     << markdown_table({"rate", "forward dynamics: time (iter.)", "inverse dynamics: time (iter.)"},
                       rows)
     << "\n## Findings\n\n"
     << rate_sweep_findings(sweep, summaries) << "\n";
  const std::string figure =
      write_figure(context, "table2", {line_panel("solve time against the rate", "rate (Hz)",
                                                  "time (s)", rates, times, false)});
  md << "\n" << figure << "\n";
  write_report(context, csv, md.str());
}

}  // namespace torq::cli
