#include "torq/simulation/tracking.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "torq/spatial/mrp.hpp"

namespace torq::simulation {
namespace {

constexpr double kDegreesPerRadian = 180 / 3.14159265358979323846;

double rotation_angle(const Matrix3<double>& a, const Matrix3<double>& b) {
  const double cosine = std::clamp(((a.transpose() * b).trace() - 1) / 2, -1.0, 1.0);
  return std::acos(cosine);
}

/// Stances as knot intervals: the file's, or (older files) the runs of knots whose interval
/// carries a force.
std::vector<std::pair<int, int>> stance_knots(const io::Solution& solution, std::size_t c,
                                              int offset, double weight) {
  std::vector<std::pair<int, int>> stances;
  const io::SolutionContact& contact = solution.contacts[c];
  if (contact.stances) {
    for (const io::SolutionStance& stance : *contact.stances)
      stances.push_back({stance.first_knot, stance.last_knot});
    std::sort(stances.begin(), stances.end());
    return stances;
  }
  int start = -1;
  const int intervals = static_cast<int>(solution.lambda.size());
  for (int k = 0; k <= intervals; ++k) {
    const bool loaded =
        k < intervals && solution.lambda[k].segment<3>(offset).norm() > 1e-3 * weight;
    if (loaded && start < 0) start = k;
    if (!loaded && start >= 0) {
      stances.push_back({start, k});  // a force on interval k - 1 holds until knot k
      start = -1;
    }
  }
  return stances;
}

std::string seconds(double t, int digits = 3) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", digits, t);
  return text;
}

std::string change_name(bool touch_down) { return touch_down ? "touch-down" : "lift-off"; }

/// The normal force of each contact at each control period: a point contact's world z, a
/// surface contact's z in its frame.
std::vector<std::vector<double>> normal_forces(const io::Solution& solution,
                                               const Playback& playback) {
  std::vector<std::vector<double>> forces(solution.contacts.size());
  for (const VectorX<double>& lambda : playback.lambda) {
    int offset = 0;
    for (std::size_t c = 0; c < solution.contacts.size(); ++c) {
      forces[c].push_back(lambda[offset + 2]);
      offset += solution.contacts[c].dimension();
    }
  }
  return forces;
}

double robot_weight(const Model<double>& model) {
  return model.total_mass() * model.gravity.linear.norm();
}

}  // namespace

TrackingSummary evaluate_tracking(const io::SolutionFile& plan, const Playback& playback,
                                  const TrackingThresholds& thresholds) {
  const io::Solution& solution = plan.solution;
  const Model<double>& model = plan.robot.model;
  TrackingSummary summary;
  summary.thresholds = thresholds;
  summary.floating_base = model.floating_base;
  const int n = model.num_actuated(), first = model.first_actuated_dof();
  const double period = 1.0 / playback.control_rate;

  // Joint and base errors against the interpolated plan, at every tick.
  double squares = 0;
  for (std::size_t i = 0; i < playback.times.size(); ++i) {
    const Reference reference = reference_at(solution, playback.times[i], solution.tau.back());
    const VectorX<double>& q = playback.q[i];
    squares += (q.segment(first, n) - reference.q.segment(first, n)).squaredNorm();
    if (!model.floating_base) continue;
    const double position = (q.head<3>() - reference.q.head<3>()).norm();
    const double angle =
        kDegreesPerRadian * rotation_angle(rotation_from_mrp<double>(q.segment<3>(3)),
                                           rotation_from_mrp<double>(reference.q.segment<3>(3)));
    if (position > summary.base_position_error_worst) {
      summary.base_position_error_worst = position;
      summary.worst_position_time = playback.times[i];
    }
    if (angle > summary.base_orientation_error_worst) {
      summary.base_orientation_error_worst = angle;
      summary.worst_orientation_time = playback.times[i];
    }
    summary.base_position_error_end = position;
    summary.base_orientation_error_end = angle;
  }
  summary.joint_rmse =
      n > 0 ? std::sqrt(squares / (static_cast<double>(n) * playback.times.size())) : 0;
  const Reference last = reference_at(solution, playback.times.back(), solution.tau.back());
  summary.joint_error_end =
      n > 0 ? (playback.q.back().segment(first, n) - last.q.segment(first, n)).norm() / std::sqrt(n)
            : 0;
  if (!model.floating_base && summary.joint_error_end > thresholds.joint_end)
    summary.failures.push_back(std::string("the joints ended ") + seconds(summary.joint_error_end) +
                               " rad (RMS) from the plan (threshold " +
                               seconds(thresholds.joint_end) + " rad)");
  if (summary.base_position_error_end > thresholds.base_position)
    summary.failures.push_back(
        std::string("the base ended ") + seconds(summary.base_position_error_end) +
        " m from the plan (threshold " + seconds(thresholds.base_position) + " m)");
  if (summary.base_orientation_error_end > thresholds.base_orientation_deg)
    summary.failures.push_back(std::string("the base ended turned ") +
                               seconds(summary.base_orientation_error_end, 1) +
                               " degrees from the plan (threshold " +
                               seconds(thresholds.base_orientation_deg, 1) + " degrees)");

  // Contact changes: planned windows against the simulation's debounced changes.
  const double weight = robot_weight(model);
  const auto forces = normal_forces(solution, playback);
  const double t0 = solution.times.front();
  const int M = solution.num_knots();
  const double tolerance = thresholds.contact_change_periods * period;
  int offset = 0;
  for (std::size_t c = 0; c < solution.contacts.size(); ++c) {
    ContactTracking tracking;
    tracking.frame = solution.contacts[c].frame;
    for (const auto& [a, b] : stance_knots(solution, c, offset, weight)) {
      if (a > 0)
        tracking.planned.push_back({true, solution.times[a - 1] - t0, solution.times[a] - t0});
      if (b < M - 1)
        tracking.planned.push_back({false, solution.times[b] - t0, solution.times[b + 1] - t0});
    }
    offset += solution.contacts[c].dimension();
    // Runs of ticks on and off the ground; a run shorter than the bounce time (a foot that
    // leaves the ground for a few milliseconds on landing, or grazes it) joins its
    // neighbours, and the changes between the remaining runs are the observed ones.
    const std::vector<double>& f = forces[c];
    std::vector<std::pair<bool, std::size_t>> runs;  // state, first tick
    for (std::size_t i = 0; i < f.size(); ++i) {
      const bool loaded = f[i] > kContactForceShare * weight;
      if (runs.empty() || runs.back().first != loaded) runs.push_back({loaded, i});
    }
    const auto run_end = [&](std::size_t r) {
      return r + 1 < runs.size() ? runs[r + 1].second : f.size();
    };
    const std::size_t bounce_ticks =
        static_cast<std::size_t>(std::lround(thresholds.bounce / period));
    std::vector<std::pair<bool, std::size_t>> kept;
    for (std::size_t r = 0; r < runs.size(); ++r) {
      // The last run is kept whatever its length: the state at the end. A short first run is
      // the soft contact building up (MuJoCo's ground pushes only once penetrated).
      const bool short_run = r + 1 < runs.size() && run_end(r) - runs[r].second < bounce_ticks;
      if (short_run) {
        ++tracking.bounces;
        continue;
      }
      if (kept.empty() || kept.back().first != runs[r].first) kept.push_back(runs[r]);
    }
    for (std::size_t r = 1; r < kept.size(); ++r)
      tracking.observed.push_back(
          {kept[r].first, playback.times[kept[r].second], playback.times[kept[r].second]});
    tracking.followed = tracking.planned.size() == tracking.observed.size();
    for (std::size_t e = 0; tracking.followed && e < tracking.planned.size(); ++e) {
      const ContactChange& planned = tracking.planned[e];
      const ContactChange& observed = tracking.observed[e];
      tracking.followed = planned.touch_down == observed.touch_down &&
                          observed.time >= planned.time - tolerance &&
                          observed.time <= planned.latest + tolerance;
    }
    if (!tracking.followed) {
      // A stream rather than "literal" + string, which GCC 12 warns about falsely (-Wrestrict).
      std::ostringstream what;
      what << tracking.frame << ": planned";
      for (const ContactChange& e : tracking.planned)
        what << ' ' << change_name(e.touch_down) << " in [" << seconds(e.time) << ", "
             << seconds(e.latest) << "] s";
      if (tracking.planned.empty()) what << " no change";
      what << ", observed";
      for (const ContactChange& e : tracking.observed)
        what << ' ' << change_name(e.touch_down) << " at " << seconds(e.time) << " s";
      if (tracking.observed.empty()) what << " none";
      summary.failures.push_back(what.str());
    }
    summary.contacts.push_back(std::move(tracking));
  }

  for (std::size_t i = 0; i < playback.other_contacts.size(); ++i)
    for (const std::string& link : playback.other_contacts[i]) {
      auto entry = std::find_if(summary.other_contacts.begin(), summary.other_contacts.end(),
                                [&](const OtherContact& o) { return o.link == link; });
      if (entry == summary.other_contacts.end())
        summary.other_contacts.push_back({link, playback.times[i], playback.times[i]});
      else
        entry->last_time = playback.times[i];
    }
  if (!summary.other_contacts.empty()) {
    std::ostringstream what;
    what << "links that are not contact frames touched the ground:";
    for (const OtherContact& o : summary.other_contacts)
      what << ' ' << o.link << " (" << seconds(o.first_time) << "-" << seconds(o.last_time)
           << " s)";
    summary.failures.push_back(what.str());
  }
  summary.followed = summary.failures.empty();
  return summary;
}

std::string tracking_csv(const io::SolutionFile& plan, const Playback& playback) {
  const io::Solution& solution = plan.solution;
  const Model<double>& model = plan.robot.model;
  const int n = model.num_actuated(), first = model.first_actuated_dof();
  const double weight = robot_weight(model);
  const auto forces = normal_forces(solution, playback);
  std::vector<std::vector<std::pair<int, int>>> stances;
  int offset = 0;
  for (std::size_t c = 0; c < solution.contacts.size(); ++c) {
    stances.push_back(stance_knots(solution, c, offset, weight));
    offset += solution.contacts[c].dimension();
  }
  std::ostringstream out;
  out << "time_s,base_position_error_m,base_orientation_error_deg,joint_rms_error";
  for (const io::SolutionContact& contact : solution.contacts)
    out << ',' << contact.frame << "_planned," << contact.frame << "_on_ground," << contact.frame
        << "_normal_force_N";
  out << '\n';
  out.precision(9);
  const double t0 = solution.times.front();
  for (std::size_t i = 0; i < playback.lambda.size(); ++i) {
    const double t = playback.times[i];
    const Reference reference = reference_at(solution, t, solution.tau.back());
    const VectorX<double>& q = playback.q[i];
    double position = 0, angle = 0;
    if (model.floating_base) {
      position = (q.head<3>() - reference.q.head<3>()).norm();
      angle =
          kDegreesPerRadian * rotation_angle(rotation_from_mrp<double>(q.segment<3>(3)),
                                             rotation_from_mrp<double>(reference.q.segment<3>(3)));
    }
    const double rms =
        n > 0 ? (q.segment(first, n) - reference.q.segment(first, n)).norm() / std::sqrt(n) : 0;
    out << t << ',' << position << ',' << angle << ',' << rms;
    for (std::size_t c = 0; c < solution.contacts.size(); ++c) {
      bool planned = false;
      // After the plan, its last configuration is held: so are the stances at the last knot.
      const int M = solution.num_knots();
      for (const auto& [a, b] : stances[c])
        planned = planned || (t >= solution.times[a] - t0 - 1e-12 &&
                              (t <= solution.times[b] - t0 || b == M - 1));
      out << ',' << planned << ',' << (forces[c][i] > kContactForceShare * weight) << ','
          << forces[c][i];
    }
    out << '\n';
  }
  return out.str();
}

std::string summary_text(const TrackingSummary& summary) {
  std::ostringstream out;
  char line[200];
  std::snprintf(line, sizeof line, "  joint position RMSE %.4f rad, at the end %.4f rad\n",
                summary.joint_rmse, summary.joint_error_end);
  out << line;
  if (summary.floating_base) {
    std::snprintf(line, sizeof line,
                  "  base position error: end %.3f m, worst %.3f m at %.3f s\n"
                  "  base orientation error: end %.2f deg, worst %.2f deg at %.3f s\n",
                  summary.base_position_error_end, summary.base_position_error_worst,
                  summary.worst_position_time, summary.base_orientation_error_end,
                  summary.base_orientation_error_worst, summary.worst_orientation_time);
    out << line;
  }
  for (const ContactTracking& contact : summary.contacts) {
    out << "  " << contact.frame << ":";
    const std::size_t events = std::max(contact.planned.size(), contact.observed.size());
    for (std::size_t e = 0; e < events; ++e) {
      out << (e ? ";" : "") << " ";
      if (e < contact.planned.size())
        out << change_name(contact.planned[e].touch_down) << " planned ["
            << seconds(contact.planned[e].time) << ", " << seconds(contact.planned[e].latest)
            << "] s";
      else
        out << "no change planned";
      if (e < contact.observed.size())
        out << ", " << change_name(contact.observed[e].touch_down) << " at "
            << seconds(contact.observed[e].time, 4) << " s";
      else
        out << ", not observed";
    }
    if (events == 0) out << " no change planned or observed";
    if (contact.bounces > 0)
      out << "; " << contact.bounces << " bounce(s) under "
          << std::lround(summary.thresholds.bounce * 1000) << " ms";
    out << (contact.followed ? "  (ok)" : "  (NOT FOLLOWED)") << "\n";
  }
  out << "  ground contacts of other links: ";
  if (summary.other_contacts.empty()) out << "none";
  for (std::size_t i = 0; i < summary.other_contacts.size(); ++i)
    out << (i ? ", " : "") << summary.other_contacts[i].link << " ("
        << seconds(summary.other_contacts[i].first_time) << "-"
        << seconds(summary.other_contacts[i].last_time) << " s)";
  out << "\n";
  if (summary.followed) {
    out << "verdict: followed the plan\n";
  } else {
    out << "verdict: did not follow the plan\n";
    for (const std::string& failure : summary.failures) out << "  - " << failure << "\n";
  }
  return out.str();
}

io::Json summary_json(const TrackingSummary& summary) {
  io::Json contacts = io::Json::array();
  for (const ContactTracking& contact : summary.contacts) {
    io::Json planned = io::Json::array(), observed = io::Json::array();
    for (const ContactChange& e : contact.planned)
      planned.push_back(
          {{"change", change_name(e.touch_down)}, {"from", e.time}, {"to", e.latest}});
    for (const ContactChange& e : contact.observed)
      observed.push_back({{"change", change_name(e.touch_down)}, {"time", e.time}});
    contacts.push_back({{"frame", contact.frame},
                        {"planned", planned},
                        {"observed", observed},
                        {"bounces", contact.bounces},
                        {"followed", contact.followed}});
  }
  io::Json others = io::Json::array();
  for (const OtherContact& o : summary.other_contacts)
    others.push_back({{"link", o.link}, {"from", o.first_time}, {"to", o.last_time}});
  io::Json json = {{"followed", summary.followed},
                   {"failures", summary.failures},
                   {"joint_rmse", summary.joint_rmse},
                   {"joint_error_end", summary.joint_error_end}};
  if (summary.floating_base) {
    json["base_position_error_end_m"] = summary.base_position_error_end;
    json["base_position_error_worst_m"] = summary.base_position_error_worst;
    json["base_orientation_error_end_deg"] = summary.base_orientation_error_end;
    json["base_orientation_error_worst_deg"] = summary.base_orientation_error_worst;
  }
  json["contacts"] = contacts;
  json["other_contacts"] = others;
  json["thresholds"] = {
      {"base_position_m", summary.thresholds.base_position},
      {"base_orientation_deg", summary.thresholds.base_orientation_deg},
      {"contact_change_control_periods", summary.thresholds.contact_change_periods},
      {"bounce_s", summary.thresholds.bounce},
      {"joint_end_rad", summary.thresholds.joint_end}};
  return json;
}

io::Json simulation_json(const io::SolutionFile& plan, const Playback& playback,
                         const TrackingSummary& summary, const std::string& plan_path) {
  const io::Solution& source = plan.solution;
  const double period = 1.0 / playback.control_rate;
  const int last_tick = static_cast<int>(playback.times.size()) - 1;
  io::Solution simulated;
  simulated.task = source.task;
  simulated.robot = source.robot;
  simulated.robot.model = plan.robot.source;  // as loaded: a URDF path found beside the plan
  simulated.joint_names = source.joint_names;
  simulated.contacts = source.contacts;
  // The plan's stances on the simulation's ticks, so that a viewer draws them in time.
  const auto tick_of = [&](int knot) {
    return std::clamp(
        static_cast<int>(std::lround((source.times[knot] - source.times.front()) / period)), 0,
        last_tick);
  };
  for (io::SolutionContact& contact : simulated.contacts)
    if (contact.stances)
      for (io::SolutionStance& stance : *contact.stances) {
        stance.first_knot = tick_of(stance.first_knot);
        stance.last_knot = tick_of(stance.last_knot);
      }
  simulated.dynamics = source.dynamics;
  simulated.hessian = source.hessian;
  simulated.time_step = period;
  simulated.times = playback.times;
  simulated.q = playback.q;
  simulated.v = playback.v;
  simulated.tau = playback.tau;
  simulated.lambda = playback.lambda;
  io::Json json = io::solution_json(simulated);
  json["simulation"] = {{"plan", plan_path},
                        {"simulator", "MuJoCo"},
                        {"controller", controller_name(playback.controller)},
                        {"control_rate_hz", playback.control_rate},
                        {"simulation_rate_hz", playback.simulation_rate},
                        {"duration_s", playback.times.back()},
                        {"kp", io::to_json(playback.gains.kp)},
                        {"kd", io::to_json(playback.gains.kd)},
                        {"initial_lift_m", playback.initial_lift},
                        {"warnings", playback.warnings}};
  json["summary"] = summary_json(summary);
  return json;
}

}  // namespace torq::simulation
