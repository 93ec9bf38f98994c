// minimization: the effort cost on the ANYmal jump, both formulations (paper sec. V-C, fig. 6),
// as the paper wrote the task (no ground clearance) and with the shipped clearance.
#include <cmath>
#include <map>
#include <sstream>

#include "experiments.hpp"
#include "figures.hpp"
#include "paper_numbers.hpp"
#include "torq/common/error.hpp"
#include "trajectory_rmse.hpp"

namespace torq::cli {
namespace {

struct Variant {
  std::string name, description;
  TaskVariant task;
};

/// The first iteration whose infeasibility is under fig. 6's line, or -1.
int first_feasible_iteration(const io::Json& log) {
  for (const io::Json& entry : log)
    if (entry["infeasibility"].is_number() &&
        entry["infeasibility"].get<double>() < paper::kFeasibilityLine)
      return entry.value("iter", -1);
  return -1;
}

/// What the solution does that the paper's robot cannot: how low its base goes (its origin's z)
/// and how far its joints turn.
struct PlanExtremes {
  double lowest_base_z = std::nan(""), largest_joint = std::nan("");
};

PlanExtremes extremes_of(const io::Solution& plan) {
  PlanExtremes extremes{1e300, 0};
  const int num_joints = static_cast<int>(plan.joint_names.size());
  for (const VectorX<double>& q : plan.q) {
    if (plan.robot.floating_base) extremes.lowest_base_z = std::min(extremes.lowest_base_z, q(2));
    extremes.largest_joint =
        std::max(extremes.largest_joint, q.tail(num_joints).cwiseAbs().maxCoeff());
  }
  if (!plan.robot.floating_base) extremes.lowest_base_z = std::nan("");
  return extremes;
}

}  // namespace

void run_minimization_experiment(const ExperimentContext& context) {
  const std::vector<Variant> variants{
      {"paper",
       "as the paper wrote it: the effort cost, no ground clearance",
       {"anymal_jump", std::nullopt, std::string("effort"), true}},
      {"clearance",
       "the effort cost with the shipped ground clearance (every link above z = 0)",
       {"anymal_jump", std::nullopt, std::string("effort"), false}}};
  // The paper used Knitro's adaptive barrier rule; Ipopt's adaptive one is the nearest.
  // --quick: 10 Hz instead of 100, 20 iterations at most.
  const double max_time = solve_time_limit(context, 900);
  std::vector<RunSpec> runs;
  std::vector<std::pair<std::size_t, std::string>> keys;  // variant, dynamics
  for (std::size_t v = 0; v < variants.size(); ++v)
    for (const char* dynamics : {"forward", "inverse"})
      for (int trial = 1; trial <= context.trials; ++trial) {
        TaskVariant task = variants[v].task;
        if (context.quick) task.rate = 10;
        const std::string id = variants[v].name + "-" + dynamics +
                               (context.trials > 1 ? "-trial" + std::to_string(trial) : "");
        std::vector<std::string> options{"--mu-strategy", "adaptive", "--max-cpu-time",
                                         std::to_string(max_time)};
        for (const std::string& option : quick_iteration_cap(context)) options.push_back(option);
        runs.push_back(solve_run(context, id, task, dynamics, options, run_timeout(max_time)));
        keys.push_back({v, dynamics});
      }
  const std::vector<SolveOutcome> outcomes = run_solves(context, runs);

  CsvTable csv({"variant", "dynamics", "trial", "status", "objective", "iterations", "solve_time_s",
                "first_iteration_below_1e-3", "final_infeasibility", "lowest_base_z_m",
                "largest_joint_rad", "run"});
  std::map<std::pair<std::size_t, std::string>, std::vector<const SolveOutcome*>> trials;
  for (std::size_t i = 0; i < outcomes.size(); ++i) trials[keys[i]].push_back(&outcomes[i]);

  std::ostringstream md;
  md << report_preamble(context,
                        "Minimization: the effort cost on the ANYmal jump (sec. V-C, fig. 6)")
     << "The cost sum_k (tau_k^T tau_k + lambda_k^T lambda_k) / (M - 1) (FORMULATION.md) on "
        "`tasks/anymal_jump.yaml`"
     << (context.quick ? " at 10 Hz and stopped after 20 iterations (--quick; the paper's 100 Hz "
                         "to convergence without it)"
                       : " at 100 Hz")
     << ", Ipopt's adaptive barrier rule (the paper: Knitro's, with MA57), MUMPS, exact Hessian. "
        "Time: minimum over the trials.\n\n";
  for (std::size_t v = 0; v < variants.size(); ++v) {
    std::map<std::string, TrialSummary> summary;
    std::map<std::string, std::optional<io::Solution>> plans;
    std::vector<std::vector<std::string>> rows;
    std::map<std::string, std::vector<double>> objective_curve, infeasibility_curve;
    std::vector<double> iterations_axis;
    for (const char* dynamics : {"forward", "inverse"}) {
      const auto& list = trials.at({v, dynamics});
      summary[dynamics] = summarize_trials(list);
      const TrialSummary& s = summary[dynamics];
      const paper::Minimization& theirs = std::string(dynamics) == "forward"
                                              ? paper::kMinimizationForward
                                              : paper::kMinimizationInverse;
      PlanExtremes extremes;
      int feasible_at = -1;
      double final_infeasibility = std::nan("");
      if (s.first && s.first->solution) {
        const io::Json& log = (*s.first->solution)["log"];
        feasible_at = first_feasible_iteration(log);
        std::vector<double> objective, infeasibility, iterations;
        for (const io::Json& entry : log) {
          iterations.push_back(entry.value("iter", 0));
          objective.push_back(entry["objective"].is_number() ? entry["objective"].get<double>()
                                                             : std::nan(""));
          infeasibility.push_back(entry["infeasibility"].is_number()
                                      ? entry["infeasibility"].get<double>()
                                      : std::nan(""));
        }
        if (!infeasibility.empty()) final_infeasibility = infeasibility.back();
        if (iterations.size() > iterations_axis.size()) iterations_axis = iterations;
        objective_curve[dynamics] = objective;
        infeasibility_curve[dynamics] = infeasibility;
        try {
          plans[dynamics] =
              io::read_solution_file((s.first->directory / "solution.json").string()).solution;
          extremes = extremes_of(*plans[dynamics]);
        } catch (const InputError&) {
        }
      }
      for (std::size_t t = 0; t < list.size(); ++t) {
        const SolveOutcome* trial = list[t];
        csv.add({variants[v].name, dynamics, std::to_string(t + 1), trial->status(),
                 scientific(trial->objective(), 7), std::to_string(trial->iterations()),
                 fixed(trial->solve_time_s(), 4), std::to_string(feasible_at),
                 scientific(final_infeasibility, 3), fixed(extremes.lowest_base_z, 4),
                 fixed(extremes.largest_joint, 3), relative_to_out(context, trial->directory)});
      }
      const double objective = s.first ? s.first->objective() : std::nan("");
      rows.push_back({dynamics, s.status,
                      scientific(objective, 6) + " [" + scientific(theirs.objective, 6) + "]",
                      std::to_string(s.iterations) + " [" + fixed(theirs.iterations, 0) + "]",
                      fixed(s.min_time_s, 3) + " [" + fixed(theirs.time_s, 3) + "]",
                      feasible_at < 0 ? "—" : std::to_string(feasible_at),
                      scientific(final_infeasibility, 2), fixed(extremes.lowest_base_z, 3),
                      fixed(extremes.largest_joint, 2)});
    }
    // Each formulation's curve over the longest log's iterations, padded with gaps.
    for (auto* curves : {&objective_curve, &infeasibility_curve})
      for (auto& [name, curve] : *curves) curve.resize(iterations_axis.size(), std::nan(""));

    md << "## " << variants[v].name << ": " << variants[v].description << "\n\n"
       << markdown_table({"dynamics", "status", "objective [paper]", "iterations [paper]",
                          "time (s) [paper]", "first iteration with infeasibility < 1e-3",
                          "final infeasibility", "lowest base z (m)", "largest joint angle (rad)"},
                         rows)
       << "\n";
    Panel infeasibility = line_panel(variants[v].name + ": feasibility error", "iteration",
                                     "infeasibility", iterations_axis, infeasibility_curve, true);
    infeasibility.reference_lines.push_back(paper::kFeasibilityLine);
    md << write_figure(context, "minimization-" + variants[v].name,
                       {line_panel(variants[v].name + ": cost", "iteration", "objective",
                                   iterations_axis, objective_curve, true),
                        infeasibility})
       << "\n";

    std::ostringstream findings;
    const double forward =
        summary["forward"].solved() ? summary["forward"].first->objective() : std::nan("");
    const double inverse =
        summary["inverse"].solved() ? summary["inverse"].first->objective() : std::nan("");
    findings << "Findings (" << variants[v].name << "): ";
    if (std::isnan(forward) || std::isnan(inverse)) {
      findings << "not both formulations solved, so they cannot be compared. ";
    } else {
      const TrajectoryRmse between = trajectory_rmse(*plans["forward"], *plans["inverse"]);
      findings << "the final objectives differ by "
               << fixed(100 * std::abs(forward - inverse) / std::min(forward, inverse), 2)
               << " % [paper: 0.0001 %], the RMSE between the two solutions over q, v, tau and "
                  "lambda is "
               << fixed(between.all, 3) << " [paper: " << fixed(paper::kMinimizationRmse, 3)
               << "], and inverse dynamics took " << summary["inverse"].iterations
               << " iterations and " << fixed(summary["inverse"].min_time_s, 2)
               << " s against forward's " << summary["forward"].iterations << " and "
               << fixed(summary["forward"].min_time_s, 2)
               << " s [paper: 26 and 6.21 s against 43 and 14.57 s]: inverse dynamics was "
               << (summary["inverse"].min_time_s < summary["forward"].min_time_s ? "faster"
                                                                                 : "slower")
               << ", as the paper found it "
               << (summary["inverse"].min_time_s < summary["forward"].min_time_s ? "too" : "faster")
               << ". torq's objective is "
               << fixed(std::min(forward, inverse) / paper::kMinimizationInverse.objective, 3)
               << " times the paper's. ";
      const PlanExtremes e = extremes_of(*plans["inverse"]);
      findings << "The inverse-dynamics solution's base origin goes down to z = "
               << fixed(e.lowest_base_z, 3) << " m and its largest joint angle is "
               << fixed(e.largest_joint, 2) << " rad";
      if (e.largest_joint > 3.0 || e.lowest_base_z < 0.2)
        findings << ": with only the feet meeting the ground in the model (unless clearance "
                    "keeps the links up) and the URDF's joint limits of +-9.42 rad, the optimum "
                    "folds the legs under a body that sinks towards the ground, a motion the "
                    "paper's robot could not make"
                 << (std::min(forward, inverse) < paper::kMinimizationInverse.objective
                         ? "; that is how torq's objective can be below the paper's."
                         : ".");
      else
        findings << (std::min(forward, inverse) < paper::kMinimizationInverse.objective
                         ? ": a standing robot's motion; torq's objective below the paper's has "
                           "other causes (the model's masses and limits, the solver's local "
                           "optimum)."
                         : ": a standing robot's motion.");
    }
    md << findings.str() << "\n\n";
  }
  write_report(context, csv, md.str());
}

}  // namespace torq::cli
