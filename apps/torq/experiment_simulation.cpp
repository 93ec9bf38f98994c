// simulation: every plan of table2 played back in MuJoCo with torq simulate's defaults (the
// paper's controller, sec. V-D), both formulations: how well the plans of each rate are
// followed, the check the paper made on hardware, here across discretizations.
#include <cmath>
#include <map>
#include <sstream>

#include "experiments.hpp"
#include "figures.hpp"
#include "rate_sweep.hpp"
#include "torq/common/error.hpp"

namespace torq::cli {
namespace {

/// Which formulation's plans were tracked more closely, rate by rate.
std::string simulation_comparison(const std::map<std::string, std::vector<double>>& joint_rmse) {
  int inverse_closer = 0, pairs = 0;
  const std::vector<double>& forward = joint_rmse.at("forward");
  const std::vector<double>& inverse = joint_rmse.at("inverse");
  for (std::size_t i = 0; i < forward.size(); ++i) {
    if (std::isnan(forward[i]) || std::isnan(inverse[i])) continue;
    ++pairs;
    if (inverse[i] < forward[i]) ++inverse_closer;
  }
  return "The inverse-dynamics plan was tracked more closely (joint-position RMSE) at " +
         std::to_string(inverse_closer) + " of " + std::to_string(pairs) +
         " rates where both were played back [the paper: both formulations' plans consistent "
         "enough to run on the robots, compared at one rate only].";
}

}  // namespace

void run_simulation_experiment(const ExperimentContext& context) {
  // table2's plans: its runs on disk are reused (resumed), missing ones solved now into
  // table2's directory, so that the two reports name the same files.
  ExperimentContext table2 = context;
  table2.name = "table2";
  table2.scheduler.resume = true;
  const RateSweep sweep = rate_sweep_runs(table2, paper_problem("anymal_jump"), sweep_rates(context), "", context.trials);
  const std::vector<SolveOutcome> plans = run_solves(table2, sweep.runs);

  std::vector<RunSpec> runs;
  std::vector<std::size_t> plan_of_run;
  for (std::size_t i = 0; i < plans.size(); ++i) {
    if (sweep.points[i].trial != 1 || !plans[i].solution) continue;  // one playback per plan
    const std::string id = plans[i].record.id;
    const std::filesystem::path directory = context.runs_directory() / id;
    runs.push_back({id,
                    {context.torq, "simulate", (plans[i].directory / "solution.json").string(),
                     "--out", directory.string()},
                    directory,
                    context.timeout_s > 0 ? context.timeout_s : 600});
    plan_of_run.push_back(i);
  }
  const std::vector<RunRecord> records = run_sweep(context, runs);

  CsvTable csv({"rate_hz", "dynamics", "plan_status", "run_status", "followed", "joint_rmse_rad",
                "base_position_error_end_m", "base_orientation_error_end_deg", "failures", "plan",
                "run"});
  std::map<std::string, std::vector<double>> joint_rmse, base_error;
  std::map<std::pair<int, std::string>, std::string> cells;
  std::map<std::pair<int, std::string>, std::pair<double, double>> values;  // RMSE, base error
  int followed_count = 0, played = 0;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const SweepPoint& point = sweep.points[plan_of_run[r]];
    const SolveOutcome& plan = plans[plan_of_run[r]];
    std::optional<io::Json> summary;
    try {
      if (records[r].status == "exited")
        summary = io::read_json_file((runs[r].directory / "simulation.json").string())["summary"];
    } catch (const InputError&) {
    }
    const bool followed = summary && summary->value("followed", false);
    const double rmse = summary ? summary->value("joint_rmse", std::nan("")) : std::nan("");
    const double position = summary ? summary->value("base_position_error_end_m", std::nan("")) : std::nan("");
    const double angle = summary ? summary->value("base_orientation_error_end_deg", std::nan("")) : std::nan("");
    std::string failures;
    if (summary)
      for (const auto& failure : (*summary)["failures"]) failures += (failures.empty() ? "" : "; ") + failure.get<std::string>();
    if (summary) ++played;
    if (followed) ++followed_count;
    csv.add({std::to_string(point.rate_hz), point.dynamics, plan.status(), records[r].status,
             summary ? (followed ? "yes" : "no") : "—", fixed(rmse, 5), fixed(position, 4), fixed(angle, 2),
             failures, relative_to_out(context, plan.directory), relative_to_out(context, runs[r].directory)});
    cells[{point.rate_hz, point.dynamics}] =
        summary ? std::string(followed ? "followed" : "not followed") + ", " + fixed(rmse, 3) + " rad, " +
                      fixed(100 * position, 1) + " cm, " + fixed(angle, 1) + " deg"
                : records[r].status;
    values[{point.rate_hz, point.dynamics}] = {rmse, position};
  }

  std::vector<std::vector<std::string>> rows;
  std::vector<double> rates;
  for (int rate : sweep.rates) {
    rates.push_back(rate);
    std::vector<std::string> row{std::to_string(rate) + " Hz"};
    for (const char* dynamics : {"forward", "inverse"}) {
      const auto cell = cells.find({rate, dynamics});
      row.push_back(cell != cells.end() ? cell->second : "no plan");
      const auto value = values.find({rate, dynamics});
      const bool played_back = value != values.end();
      joint_rmse[dynamics].push_back(played_back ? value->second.first : std::nan(""));
      base_error[dynamics].push_back(played_back ? value->second.second : std::nan(""));
    }
    rows.push_back(row);
  }

  std::ostringstream md;
  md << report_preamble(context, "Simulation: table2's plans played back in MuJoCo")
     << "Each plan of table2 (first trial) played back by `torq simulate` with its defaults: "
        "feedforward torques and joint PD feedback at 400 Hz, MuJoCo at 4 kHz. Each cell: the "
        "verdict, the joint-position RMSE, and the base's position and orientation error at the "
        "end. The paper played its plans on the robots at 100 Hz only [both jumps executed "
        "reliably].\n\n"
     << markdown_table({"rate", "forward dynamics", "inverse dynamics"}, rows) << "\n"
     << write_figure(context, "simulation",
                     {line_panel("joint-position RMSE in playback", "rate (Hz)", "RMSE (rad)", rates, joint_rmse, false),
                      line_panel("base position error at the end", "rate (Hz)", "error (m)", rates, base_error, false)})
     << "\n## Findings\n\n"
     << followed_count << " of " << played << " plans played back were followed by the simulated "
        "robot (torq simulate's verdict: base within 5 cm and 5 degrees at the end, every lift-off "
        "and touch-down on time, no other link on the ground). "
     << simulation_comparison(joint_rmse) << "\n";
  write_report(context, csv, md.str());
}

}  // namespace torq::cli
