// rmse: the ANYmal jump at the sweep's rates against a finer baseline (paper sec. V-B, fig. 5):
// RMSE of joint positions, velocities, torques and contact forces per formulation and rate,
// for the shipped feasibility task and for the effort-minimizing one.
#include <cmath>
#include <map>
#include <sstream>

#include "experiments.hpp"
#include "figures.hpp"
#include "rate_sweep.hpp"
#include "torq/common/error.hpp"
#include "trajectory_rmse.hpp"

namespace torq::cli {
namespace {

/// The paper's figure caption says a 120 Hz baseline, its text h = 0.01 (100 Hz); 100 Hz is
/// also the finest rate of the sweep, which a 100 Hz baseline would compare with itself, so
/// torq uses 120 Hz. --quick: 30 Hz against 20 and 10.
int baseline_rate(const ExperimentContext& context) { return context.quick ? 30 : 120; }

struct Study {
  std::string name, description;
  TaskVariant variant;
};

/// The trajectory a run wrote, solved or not (an unsolved one is marked in the report by its
/// status: --quick stops slow solves early).
std::optional<io::Solution> read_plan(const SolveOutcome& outcome) {
  if (!outcome.solution) return std::nullopt;
  try {
    return io::read_solution_file((outcome.directory / "solution.json").string()).solution;
  } catch (const InputError&) {
    return std::nullopt;
  }
}

/// Of consecutive rates (fine to coarse) with both values, how many rose: "X of Y".
std::string rises(const std::vector<double>& values) {
  int rose = 0, pairs = 0;
  for (std::size_t i = 0; i + 1 < values.size(); ++i) {
    if (std::isnan(values[i]) || std::isnan(values[i + 1])) continue;
    ++pairs;
    if (values[i + 1] > values[i]) ++rose;
  }
  return std::to_string(rose) + " of " + std::to_string(pairs);
}

}  // namespace

void run_rmse_experiment(const ExperimentContext& context) {
  const std::vector<Study> studies{
      {"feasibility", "the paper's problem (no cost, no ground clearance)", paper_problem("anymal_jump")},
      {"effort", "the effort cost with ground clearance, whose optimum is better defined",
       {"anymal_jump", {}, std::string("effort"), false}}};
  const int baseline = baseline_rate(context);
  std::vector<int> rates{baseline};
  for (int rate : sweep_rates(context)) rates.push_back(rate);

  std::vector<RunSpec> runs;
  std::vector<RateSweep> sweeps;
  for (const Study& study : studies) {
    sweeps.push_back(rate_sweep_runs(context, study.variant, rates, study.name + "-", 1,
                                     study.variant.cost ? quick_iteration_cap(context)
                                                        : std::vector<std::string>{}));
    runs.insert(runs.end(), sweeps.back().runs.begin(), sweeps.back().runs.end());
  }
  const std::vector<SolveOutcome> outcomes = run_solves(context, runs);

  CsvTable csv({"study", "dynamics", "rate_hz", "baseline_hz", "status", "rmse_q_rad",
                "rmse_v_rad_s", "rmse_tau_nm", "rmse_lambda_n", "rmse_all", "run", "baseline_run"});
  std::ostringstream md;
  md << report_preamble(context, "RMSE against a finer baseline (fig. 5)")
     << "Each formulation's solution at each rate against the same formulation's " << baseline
     << " Hz solution (the paper's figure caption says 120 Hz and its text h = 0.01; the "
        "sweep's finest rate is 100 Hz, so the baseline must be finer: 120 Hz), on the "
        "baseline's knots: joint positions and velocities interpolated linearly between the "
        "coarse knots, torques and contact forces held over their interval. Joint positions and "
        "velocities are the actuated joints' (the base is left out); forces in N."
     << (context.quick ? " --quick: 30 Hz against 20 and 10 Hz; the effort solves stop after 20 "
                         "iterations, and a cell of a run that did not solve shows its status."
                       : "")
     << "\n\n";
  std::size_t offset = 0;
  for (std::size_t s = 0; s < studies.size(); ++s) {
    const Study& study = studies[s];
    const RateSweep& sweep = sweeps[s];
    std::map<std::pair<int, std::string>, std::size_t> index;
    for (std::size_t i = 0; i < sweep.points.size(); ++i)
      index[{sweep.points[i].rate_hz, sweep.points[i].dynamics}] = offset + i;
    offset += sweep.points.size();

    std::map<std::string, std::map<std::string, std::vector<double>>> curves;  // quantity, dynamics
    std::vector<std::vector<std::string>> rows;
    std::vector<double> coarse_rates;
    std::map<std::string, std::optional<io::Solution>> baselines;
    std::map<std::string, std::vector<double>> solved_q;  // joint-position RMSE of solved runs only
    for (const char* dynamics : {"forward", "inverse"})
      baselines[dynamics] = read_plan(outcomes[index.at({baseline, dynamics})]);
    for (int rate : sweep_rates(context)) {
      coarse_rates.push_back(rate);
      std::vector<std::string> row{std::to_string(rate) + " Hz"};
      for (const char* dynamics : {"forward", "inverse"}) {
        const SolveOutcome& outcome = outcomes[index.at({rate, dynamics})];
        const std::optional<io::Solution> plan = read_plan(outcome);
        const std::optional<io::Solution>& reference = baselines[dynamics];
        TrajectoryRmse rmse{std::nan(""), std::nan(""), std::nan(""), std::nan(""), std::nan("")};
        if (plan && reference) rmse = trajectory_rmse(*plan, *reference);
        const SolveOutcome& base = outcomes[index.at({baseline, dynamics})];
        const std::string status = !base.solved() ? "baseline " + base.status() : outcome.status();
        for (const auto& [quantity, value] :
             std::vector<std::pair<std::string, double>>{{"joint positions (rad)", rmse.joint_positions},
                                                         {"joint velocities (rad/s)", rmse.joint_velocities},
                                                         {"torques (N m)", rmse.torques},
                                                         {"contact forces (N)", rmse.contact_forces}})
          curves[quantity][dynamics].push_back(value);
        const bool both_solved = outcome.solved() && outcomes[index.at({baseline, dynamics})].solved();
        solved_q[dynamics].push_back(both_solved ? rmse.joint_positions : std::nan(""));
        row.push_back(std::isnan(rmse.joint_positions)
                          ? status
                          : fixed(rmse.joint_positions, 3) + " / " + fixed(rmse.joint_velocities, 2) +
                                " / " + fixed(rmse.torques, 1) + " / " + fixed(rmse.contact_forces, 1) +
                                (both_solved ? "" : " (" + status + ")"));
        csv.add({study.name, dynamics, std::to_string(rate), std::to_string(baseline), status,
                 fixed(rmse.joint_positions, 6), fixed(rmse.joint_velocities, 6),
                 fixed(rmse.torques, 6), fixed(rmse.contact_forces, 6), fixed(rmse.all, 6),
                 relative_to_out(context, outcome.directory),
                 relative_to_out(context, outcomes[index.at({baseline, dynamics})].directory)});
      }
      rows.push_back(row);
    }

    md << "## " << study.name << ": " << study.description << "\n\n"
       << markdown_table({"rate", "forward: q / v / tau / lambda", "inverse: q / v / tau / lambda"}, rows)
       << "\n";
    // The paper's order: positions, velocities, torques, forces.
    std::vector<Panel> panels;
    for (const char* quantity : {"joint positions (rad)", "joint velocities (rad/s)", "torques (N m)",
                                 "contact forces (N)"})
      panels.push_back(line_panel(study.name + ": " + quantity, "rate (Hz)", "RMSE", coarse_rates,
                                  curves[quantity], false));
    md << write_figure(context, "rmse-" + study.name, panels) << "\n";

    // Findings, from the numbers above.
    const auto& q = solved_q;
    int inverse_lower = 0, pairs = 0;
    for (std::size_t i = 0; i < coarse_rates.size(); ++i) {
      if (std::isnan(q.at("forward")[i]) || std::isnan(q.at("inverse")[i])) continue;
      ++pairs;
      if (q.at("inverse")[i] < q.at("forward")[i]) ++inverse_lower;
    }
    md << "Findings (" << study.name << ", runs whose solve and baseline both solved): the "
          "inverse-dynamics joint-position RMSE was below the "
       << "forward one at " << inverse_lower << " of " << pairs
       << " rates [paper: below at every rate]; from one rate to the next coarser one it rose "
       << rises(q.at("inverse")) << " times for inverse and " << rises(q.at("forward"))
       << " times for forward dynamics [paper: it grows as the rate falls, faster for forward]. ";
    if (outcomes[index.at({baseline, "forward"})].solved() &&
        outcomes[index.at({baseline, "inverse"})].solved()) {
      const TrajectoryRmse between = trajectory_rmse(*baselines["forward"], *baselines["inverse"]);
      md << "The two formulations' " << baseline << " Hz solutions themselves differ by "
         << fixed(between.joint_positions, 3) << " rad in joint positions"
         << (between.joint_positions > 0.1
                 ? ": they are different motions, so a rate's RMSE measures which local solution "
                   "the solver found as much as the discretization error."
                 : ", so the baselines are one motion and the RMSE measures the discretization.");
    } else {
      md << "A baseline did not solve, so its formulation has no RMSE.";
    }
    md << "\n\n";
  }
  write_report(context, csv, md.str());
}

}  // namespace torq::cli
