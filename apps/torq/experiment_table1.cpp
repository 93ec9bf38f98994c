// table1: the three reference tasks x {forward, inverse} x barrier strategies x linear
// solvers x Hessians with Ipopt, and torq's own interior-point method (its one strategy,
// exact Hessians, its knot-structured KKT solver): minimum time over the trials, iterations
// and time per iteration (paper, Table I).
#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "experiments.hpp"
#include "paper_numbers.hpp"

namespace torq::cli {
namespace {

/// A barrier strategy as torq solve's options: Ipopt's monotone rule, or the adaptive one
/// with each of its oracles (the paper compared Knitro's bar_murule values).
struct Strategy {
  std::string name;
  std::vector<std::string> options;
};

struct Configuration {
  std::string task, dynamics, solver, linear_solver, hessian;
  auto key() const { return std::tie(task, dynamics, solver, linear_solver, hessian); }
  bool operator<(const Configuration& other) const { return key() < other.key(); }
};

struct Table1Plan {
  std::vector<std::pair<std::string, int>> tasks;  // task and rate (0: the task's own)
  std::vector<Strategy> strategies;
  std::vector<std::string> linear_solvers, hessians;
};

Table1Plan plan_of(const ExperimentContext& context) {
  const Strategy monotone{"monotone", {"--mu-strategy", "monotone"}};
  auto adaptive = [](const std::string& oracle) {
    return Strategy{"adaptive " + oracle, {"--mu-strategy", "adaptive", "--mu-oracle", oracle}};
  };
  if (context.quick)
    // Coarse rates whose stance times fall on knots, two strategies, MUMPS, exact Hessians.
    return {{{"iiwa_circle", 25}, {"anymal_jump", 20}, {"talos_jump", 20}},
            {monotone, adaptive("quality-function")},
            {"mumps"},
            {"exact"}};
  return {{{"iiwa_circle", 0}, {"anymal_jump", 0}, {"talos_jump", 0}},
          {monotone, adaptive("quality-function"), adaptive("probing"), adaptive("loqo")},
          {"mumps", "torq", "torq-pivoted"},
          {"exact", "limited-memory"}};
}

double mean(const std::vector<double>& values) {
  double sum = 0;
  for (double v : values) sum += v;
  return values.empty() ? std::nan("") : sum / static_cast<double>(values.size());
}

double spread(const std::vector<double>& values) {
  if (values.size() < 2) return 0;
  const double m = mean(values);
  double sum = 0;
  for (double v : values) sum += (v - m) * (v - m);
  return std::sqrt(sum / static_cast<double>(values.size() - 1));
}

}  // namespace

void run_table1_experiment(const ExperimentContext& context) {
  Table1Plan plan = plan_of(context);
  if (!context.table1_tasks.empty())
    std::erase_if(plan.tasks, [&context](const auto& task) {
      return std::find(context.table1_tasks.begin(), context.table1_tasks.end(), task.first) ==
             context.table1_tasks.end();
    });
  const double max_time = solve_time_limit(context);
  std::vector<RunSpec> runs;
  std::vector<std::pair<Configuration, std::string>> run_keys;  // configuration, strategy
  for (const auto& [task, rate] : plan.tasks)
    for (const char* dynamics : {"forward", "inverse"}) {
      auto add_run = [&](const Configuration& configuration, const Strategy& strategy,
                         std::vector<std::string> options, int trial) {
        TaskVariant variant = paper_problem(task);
        if (rate > 0) variant.rate = rate;
        options.insert(options.end(), {"--max-cpu-time", std::to_string(max_time)});
        options.insert(options.end(), strategy.options.begin(), strategy.options.end());
        std::string id = task + "-" + dynamics + "-" +
                         (configuration.solver == "torq" ? std::string("torq-method-") : "") +
                         configuration.linear_solver + "-" + configuration.hessian + "-" +
                         strategy.name;
        for (char& c : id)
          if (c == ' ') c = '-';
        if (context.trials > 1) id += "-trial" + std::to_string(trial);
        runs.push_back(solve_run(context, id, variant, dynamics, options, run_timeout(max_time)));
        run_keys.push_back({configuration, strategy.name});
      };
      for (const std::string& linear_solver : plan.linear_solvers)
        for (const std::string& hessian : plan.hessians)
          for (const Strategy& strategy : plan.strategies)
            for (int trial = 1; trial <= context.trials; ++trial)
              add_run({task, dynamics, "ipopt", linear_solver, hessian}, strategy,
                      {"--linear-solver", linear_solver, "--hessian", hessian}, trial);
      // torq's own method, with the plan's Hessians and the barrier strategies of the plan
      // it has (monotone, and adaptive with probing, its default); its Newton steps come
      // from its knot-structured KKT solver.
      for (const std::string& hessian : plan.hessians)
        for (const Strategy& strategy : plan.strategies) {
          if (strategy.name != "monotone" && strategy.name != "adaptive probing") continue;
          for (int trial = 1; trial <= context.trials; ++trial)
            add_run({task, dynamics, "torq", "torq", hessian}, strategy,
                    {"--solver", "torq", "--linear-solver", "torq", "--hessian", hessian}, trial);
        }
    }
  const std::vector<SolveOutcome> outcomes = run_solves(context, runs);

  CsvTable csv({"task", "rate_hz", "dynamics", "solver", "linear_solver", "hessian",
                "barrier_strategy", "trial", "status", "iterations", "solve_time_s", "objective",
                "run"});
  std::map<Configuration, std::map<std::string, std::vector<const SolveOutcome*>>> trials;
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    const auto& [configuration, strategy] = run_keys[i];
    trials[configuration][strategy].push_back(&outcomes[i]);
    const int trial = static_cast<int>(trials[configuration][strategy].size());
    const std::string rate = [&] {
      for (const auto& [task, r] : plan.tasks)
        if (task == configuration.task && r > 0) return std::to_string(r);
      return std::string("task's");
    }();
    csv.add({configuration.task, rate, configuration.dynamics, configuration.solver,
             configuration.linear_solver, configuration.hessian, strategy, std::to_string(trial),
             outcomes[i].status(), std::to_string(outcomes[i].iterations()),
             fixed(outcomes[i].solve_time_s(), 4), scientific(outcomes[i].objective(), 6),
             relative_to_out(context, outcomes[i].directory)});
  }

  // The best time per task and formulation is bold, as in the paper.
  std::map<std::pair<std::string, std::string>, double> best;
  std::map<Configuration, std::map<std::string, TrialSummary>> summaries;
  for (const auto& [configuration, by_strategy] : trials)
    for (const auto& [strategy, list] : by_strategy) {
      const TrialSummary summary = summarize_trials(list);
      summaries[configuration][strategy] = summary;
      auto [entry, inserted] =
          best.try_emplace({configuration.task, configuration.dynamics}, summary.min_time_s);
      if (summary.solved() && (std::isnan(entry->second) || summary.min_time_s < entry->second))
        entry->second = summary.min_time_s;
    }

  std::vector<std::string> header{"task", "dynamics", "solver", "linear solver", "Hessian"};
  for (const Strategy& strategy : plan.strategies) header.push_back(strategy.name);
  header.push_back("time per iteration (s)");
  header.push_back("[paper: best time (iter.); time per iteration]");
  std::vector<std::vector<std::string>> rows;
  int pairs = 0, inverse_faster = 0;
  std::vector<double> per_iteration_ratio, iteration_difference;
  for (const auto& [configuration, by_strategy] : summaries) {
    std::vector<std::string> row{configuration.task, configuration.dynamics,
                                 configuration.solver == "torq" ? "torq's method" : "Ipopt",
                                 configuration.linear_solver, configuration.hessian};
    std::vector<double> per_iteration;
    for (const Strategy& strategy : plan.strategies) {
      const auto found = by_strategy.find(strategy.name);
      if (found == by_strategy.end()) {  // torq's method has no quality function or loqo
        row.push_back("—");
        continue;
      }
      const TrialSummary& summary = found->second;
      std::string cell = time_and_iterations(summary);
      if (summary.solved() &&
          summary.min_time_s == best[{configuration.task, configuration.dynamics}])
        cell = "**" + cell + "**";
      row.push_back(cell);
      if (summary.solved()) per_iteration.push_back(summary.time_per_iteration_s());
      if (configuration.dynamics == "inverse") {
        Configuration forward = configuration;
        forward.dynamics = "forward";
        const TrialSummary& other = summaries.at(forward).at(strategy.name);
        if (summary.solved() && other.solved()) {
          ++pairs;
          if (summary.min_time_s < other.min_time_s) ++inverse_faster;
          per_iteration_ratio.push_back(summary.time_per_iteration_s() /
                                        other.time_per_iteration_s());
          iteration_difference.push_back(summary.iterations - other.iterations);
        }
      }
    }
    row.push_back(per_iteration.empty()
                      ? "—"
                      : fixed(mean(per_iteration), 4) + " ± " + fixed(spread(per_iteration), 4));
    const std::optional<paper::BestRow> theirs =
        paper::table1_row(configuration.task, configuration.dynamics);
    row.push_back(theirs ? "[" + fixed(theirs->best_time_s, 2) + " (" +
                               std::to_string(theirs->best_iterations) + "); " +
                               fixed(theirs->per_iteration_low_s, 2) + "-" +
                               fixed(theirs->per_iteration_high_s, 2) + "]"
                         : "");
    rows.push_back(row);
  }

  std::ostringstream findings;
  findings << "With the same task, solver, linear solver, Hessian and barrier strategy, inverse "
              "dynamics "
              "was faster than forward dynamics in "
           << inverse_faster << " of " << pairs << " pairs where both solved";
  if (!per_iteration_ratio.empty())
    findings << "; its time per iteration was " << fixed(mean(per_iteration_ratio), 2)
             << " times the forward one on average, and it took "
             << fixed(std::abs(mean(iteration_difference)), 1)
             << (mean(iteration_difference) < 0 ? " iterations fewer" : " iterations more")
             << " on average";
  findings << ". [Paper: its text says inverse dynamics was faster for each robot with the "
              "same solver and strategy; its table has it faster in "
           << paper::kTable1InverseFaster << " of " << paper::kTable1Pairs
           << " pairs where both solved (iiwa 9 of 9, ANYmal 3 of 9, TALOS 4 of 6), its time "
              "per iteration ";
  // The paper's per-iteration ratios, from the ranges of its last column.
  std::vector<double> paper_ratio;
  for (const char* task : {"iiwa_circle", "anymal_jump", "talos_jump"})
    paper_ratio.push_back((paper::table1_row(task, "inverse")->per_iteration_low_s +
                           paper::table1_row(task, "inverse")->per_iteration_high_s) /
                          (paper::table1_row(task, "forward")->per_iteration_low_s +
                           paper::table1_row(task, "forward")->per_iteration_high_s));
  findings << fixed(mean(paper_ratio), 2)
           << " times the forward one, iterations about the same.] The paper's explanation, "
              "that the problem is not harder with forward dynamics but each iteration costs "
              "more, ";
  // Within 10 % the two formulations' iterations cost the same: the runs are single trials
  // on a shared machine, whose times vary by more than that.
  if (per_iteration_ratio.empty())
    findings << "cannot be checked here (no pair solved)";
  else if (mean(per_iteration_ratio) < 0.9)
    findings << "holds on torq in the time per iteration";
  else
    findings << "does not hold on torq: its inverse-dynamics iterations cost "
             << (mean(per_iteration_ratio) <= 1.1 ? "about as much as" : "more than")
             << " the forward ones"
             << (mean(iteration_difference) < 0
                     ? ", and where inverse dynamics is faster it is by taking fewer iterations"
                     : "");
  findings << ".";

  std::ostringstream md;
  md << report_preamble(context, "Table I: time and iterations per task, formulation and solver")
     << "Each cell: the solver's solve time in seconds (Ipopt's, or torq's own interior-point "
        "method's with its knot-structured KKT solver: monotone barrier, exact Hessian), minimum "
        "over the trials, and the iterations in parentheses; the best per task and formulation "
        "in bold. The last columns: the time per "
        "iteration, mean ± standard deviation over the strategies that solved, and the paper's "
        "best cell and its range of time per iteration (Knitro; MA27, MA57, MA97). The tasks "
        "are the paper's problems: the shipped ones without their ground clearance"
     << (context.quick ? "; --quick solves them at coarse rates (iiwa 25 Hz, ANYmal and TALOS "
                         "20 Hz) and stops each after 30 s of CPU time, so its times are not the "
                         "paper's problem "
                         "sizes"
                       : "")
     << ".\n\n"
     << markdown_table(header, rows) << "\n## Findings\n\n"
     << findings.str() << "\n";
  write_report(context, csv, md.str());
}

}  // namespace torq::cli
