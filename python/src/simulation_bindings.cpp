// torq.simulate: a plan played back in MuJoCo as `torq simulate` plays it.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <optional>

#include "bindings.hpp"
#include "solution_argument.hpp"
#include "solution_record.hpp"
#include "torq/common/error.hpp"
#include "torq/io/json.hpp"
#include "torq/simulation/playback.hpp"
#include "torq/simulation/tracking.hpp"

namespace py = pybind11;

namespace torq::python {
namespace {

/// A Simulation is a Solution (simulation.json has the solution file's schema, so it can be
/// viewed and saved as one) with the tracking's verdict and CSV beside it.
struct SimulationRecord : SolutionRecord {
  SimulationRecord(io::Json simulation_document, std::string csv)
      : SolutionRecord(std::move(simulation_document)), tracking_csv(std::move(csv)) {}
  std::string tracking_csv;
};

simulation::Controller controller_of(const std::string& word) {
  if (word == "feedforward") return simulation::Controller::Feedforward;
  if (word == "pd") return simulation::Controller::Pd;
  if (word == "feedforward-pd") return simulation::Controller::FeedforwardPd;
  throw InputError("controller: expected \"feedforward\", \"pd\" or \"feedforward-pd\", got \"" +
                   word + "\"");
}

double positive(const char* keyword, std::optional<double> value) {
  if (!value) return 0;  // the playback's default
  if (!(*value > 0))
    throw InputError(std::string(keyword) + ": expected a positive number, got " +
                     std::to_string(*value));
  return *value;
}

/// kp or kd: one number for every actuated joint, or one per joint in v order.
VectorX<double> gain_of(const char* name, const py::handle& value, const Model<double>& model) {
  const int n = model.num_actuated();
  VectorX<double> gains;
  if (!py::isinstance<py::sequence>(value) && py::hasattr(value, "__float__"))  // NumPy scalars too
    gains = VectorX<double>::Constant(n, value.cast<double>());
  else if (!py::isinstance<py::str>(value) && py::isinstance<py::sequence>(value))
    try {
      gains = value.cast<VectorX<double>>();
    } catch (const py::cast_error&) {
      throw py::type_error(std::string("gains: ") + name + ": expected numbers, got " +
                           py::str(value).cast<std::string>());
    }
  else
    throw py::type_error(std::string("gains: ") + name + ": expected a number or a list, got " +
                         python_type_name(value));
  if (gains.size() != n)
    throw InputError(std::string("gains: ") + name + ": expected a number or " + std::to_string(n) +
                     " (one per actuated joint of robot '" + model.name + "'), got " +
                     std::to_string(gains.size()));
  for (int j = 0; j < n; ++j)
    if (!std::isfinite(gains[j]) || gains[j] < 0)
      throw InputError(std::string("gains: ") + name + ": expected gains >= 0 (joint " +
                       model.actuated_joint_names()[j] + ")");
  return gains;
}

std::shared_ptr<SimulationRecord> simulate(const py::object& solution,
                                           const std::string& controller,
                                           std::optional<double> control_rate,
                                           std::optional<double> sim_rate, const py::object& gains,
                                           std::optional<double> duration) {
  const SolutionArgument plan = solution_argument(solution, "simulate");
  simulation::PlaybackOptions options;
  options.controller = controller_of(controller);
  options.control_rate = positive("control_rate", control_rate);
  options.simulation_rate = positive("sim_rate", sim_rate);
  options.duration = positive("duration", duration);
  if (!gains.is_none()) {
    if (py::isinstance<py::str>(gains) || py::isinstance<py::dict>(gains) ||
        !py::isinstance<py::sequence>(gains))
      throw py::type_error("gains: expected a pair (kp, kd), got " + python_type_name(gains));
    const py::sequence pair = gains.cast<py::sequence>();
    if (pair.size() != 2) throw InputError("gains: expected a pair (kp, kd)");
    const Model<double>& model = plan.file.robot.model;
    options.gains = simulation::Gains{gain_of("kp", pair[0], model), gain_of("kd", pair[1], model)};
  }
  std::optional<simulation::Playback> playback;
  {
    py::gil_scoped_release release;  // MuJoCo steps for seconds on the humanoid
    playback = simulation::play_back(plan.file, options);
  }
  const simulation::TrackingSummary summary = simulation::evaluate_tracking(plan.file, *playback);
  return std::make_shared<SimulationRecord>(
      simulation::simulation_json(plan.file, *playback, summary, plan.source),
      simulation::tracking_csv(plan.file, *playback));
}

/// A JSON value of the document as Python's json module reads it.
py::object python_value(const io::Json& value) {
  return py::module_::import("json").attr("loads")(
      value.dump(-1, ' ', false, io::Json::error_handler_t::replace));
}

}  // namespace

void bind_simulation(py::module_& module) {
  py::class_<SimulationRecord, SolutionRecord, std::shared_ptr<SimulationRecord>>(
      module, "Simulation",
      "A plan played back in MuJoCo (simulate()): a Solution with the simulated trajectory "
      "at the control ticks (times, q, v; tau applied and MuJoCo's contact forces lambda_ "
      "over each control period), which save() writes as `torq simulate` writes "
      "simulation.json, with the tracking's verdict.")
      .def_property_readonly(
          "followed",
          [](const SimulationRecord& s) {
            return s.document.at("summary").at("followed").get<bool>();
          },
          "Whether the robot followed the plan (README.md, \"Playing a plan back in MuJoCo\").")
      .def_property_readonly(
          "failures",
          [](const SimulationRecord& s) {
            return s.document.at("summary").at("failures").get<std::vector<std::string>>();
          },
          "Why it did not follow the plan, one sentence each (empty when it did).")
      .def_property_readonly(
          "summary",
          [](const SimulationRecord& s) { return python_value(s.document.at("summary")); },
          "The tracking summary of simulation.json as a dict: joint errors, base errors, "
          "planned and observed contact changes, other links on the ground, thresholds.")
      .def_property_readonly(
          "settings",
          [](const SimulationRecord& s) { return python_value(s.document.at("simulation")); },
          "simulation.json's `simulation`: plan, controller, control_rate_hz, "
          "simulation_rate_hz, duration_s, kp, kd, initial_lift_m, warnings.")
      .def_readonly("tracking_csv", &SimulationRecord::tracking_csv,
                    "The text `torq simulate` writes as tracking.csv: errors and contacts per "
                    "control tick.")
      .def("__repr__", [](const SimulationRecord& s) {
        return "<torq.Simulation " + std::to_string(s.times.size()) + " ticks, " +
               (s.document.at("summary").at("followed").get<bool>() ? "followed" : "not followed") +
               ">";
      });

  module.def("simulate", &simulate, py::arg("solution"), py::kw_only(),
             py::arg("controller") = "feedforward-pd", py::arg("control_rate") = py::none(),
             py::arg("sim_rate") = py::none(), py::arg("gains") = py::none(),
             py::arg("duration") = py::none(),
             "Plays a plan (a Solution or the path of a solution file) back in MuJoCo as "
             "`torq simulate` does, and returns a Simulation.\n\n"
             "controller: \"feedforward\" (planned torques alone), \"pd\" (feedback alone) or "
             "\"feedforward-pd\"; control_rate (Hz; default 400 on point feet, 2000 on soles, "
             "1000 without contacts); sim_rate (MuJoCo's Hz, a whole multiple of the control "
             "rate; default 4000); gains=(kp, kd), each a number for every actuated joint or "
             "one per joint (default: by the kind of robot, less on light joints); duration "
             "(s; default the plan's duration + 0.5). The GIL is released while MuJoCo runs. "
             "Raises ValueError for a bad option or a plan MuJoCo cannot play (no torques).");
}

}  // namespace torq::python
