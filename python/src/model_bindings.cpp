// Robots and their models: load_robot, Robot, Model, Data.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <random>

#include "bindings.hpp"
#include "model_data.hpp"
#include "torq/algorithms/configuration.hpp"
#include "torq/model/robot_library.hpp"

namespace py = pybind11;

namespace torq::python {
namespace {

std::vector<std::string> frame_names(const Model<double>& model) {
  std::vector<std::string> names;
  for (const Frame<double>& frame : model.frames) names.push_back(frame.name);
  return names;
}

std::shared_ptr<Robot> load_robot_for_python(const std::string& name_or_urdf,
                                             std::optional<bool> floating_base,
                                             std::map<std::string, double> locked_joints,
                                             std::optional<std::string> srdf) {
  RobotOptions options;
  options.floating_base = floating_base;
  options.locked_joints = std::move(locked_joints);
  options.srdf_path = std::move(srdf);
  return std::make_shared<Robot>(load_robot(name_or_urdf, options));
}

void bind_model_class(py::module_& module) {
  // A Model lives inside its Robot (or Task); Python objects of it keep that owner alive.
  py::class_<Model<double>>(module, "Model",
                            "A robot's kinematic tree with inertias, frames and limits "
                            "(immutable). Obtained from Robot.model or Task.model.")
      .def_readonly("name", &Model<double>::name, "The robot's name (URDF).")
      .def_readonly("nq", &Model<double>::nq, "Size of the configuration q.")
      .def_readonly("nv", &Model<double>::nv, "Size of the velocity v (and of a, tau).")
      .def_readonly("floating_base", &Model<double>::floating_base,
                    "Whether q starts with a floating base [r, psi] (psi: modified "
                    "Rodrigues parameters) and v with [v_B (world), w_B (base frame)].")
      .def_property_readonly("num_actuated", &Model<double>::num_actuated,
                             "Number of actuated joints (nv less the base's six).")
      .def_property_readonly("num_bodies", &Model<double>::num_bodies,
                             "Number of bodies, the world (body 0) included.")
      .def_property_readonly("total_mass", &Model<double>::total_mass, "Total mass, kg.")
      .def_readonly("body_names", &Model<double>::body_names, "Body names, world first.")
      .def_readonly("joint_names", &Model<double>::joint_names,
                    "Joint names per body, 'universe' first.")
      .def_property_readonly("actuated_joint_names", &Model<double>::actuated_joint_names,
                             "Names of the actuated joints, in v order after the base.")
      .def_property_readonly("frame_names", &frame_names, "Every frame (links, joints), by index.")
      .def("frame_index", &Model<double>::frame_index, py::arg("name"),
           "Index of the frame with that name; ValueError if there is none.")
      .def("has_frame", &Model<double>::has_frame, py::arg("name"))
      .def_property_readonly(
          "lower_position_limit",
          [](const Model<double>& model) -> const VectorX<double>& {
            return model.lower_position_limit;
          },
          py::return_value_policy::reference_internal,
          "Lower limits of q (nq; -inf where unbounded), a read-only view.")
      .def_property_readonly(
          "upper_position_limit",
          [](const Model<double>& model) -> const VectorX<double>& {
            return model.upper_position_limit;
          },
          py::return_value_policy::reference_internal,
          "Upper limits of q (nq; +inf where unbounded), a read-only view.")
      .def_property_readonly(
          "velocity_limit",
          [](const Model<double>& model) -> const VectorX<double>& { return model.velocity_limit; },
          py::return_value_policy::reference_internal,
          "Velocity limits (nv; +inf where unbounded), a read-only view.")
      .def_property_readonly(
          "effort_limit",
          [](const Model<double>& model) -> const VectorX<double>& { return model.effort_limit; },
          py::return_value_policy::reference_internal,
          "Effort limits (nv; +inf where unbounded), a read-only view.")
      .def_property_readonly(
          "gravity",
          [](const Model<double>& model) { return Vector3<double>(model.gravity.linear); },
          "Gravity in the world, m/s^2.")
      .def_readonly("locked_joints", &Model<double>::locked_joints,
                    "Joints locked when the model was built, with their values.")
      .def(
          "neutral_configuration",
          [](const Model<double>& model) { return neutral_configuration(model); },
          "The configuration with every coordinate zero.")
      .def(
          "random_configuration",
          [](const Model<double>& model, std::uint32_t seed) {
            std::mt19937 rng(seed);
            return random_configuration(model, rng);
          },
          py::arg("seed"),
          "A configuration within the position limits (any base orientation), drawn as "
          "`torq model eval --random SEED` draws it.")
      .def("__repr__", [](const Model<double>& model) {
        return "<torq.Model '" + model.name + "' nq=" + std::to_string(model.nq) +
               " nv=" + std::to_string(model.nv) + ">";
      });
}

void bind_robot_class(py::module_& module) {
  py::class_<Robot, std::shared_ptr<Robot>>(module, "Robot",
                                            "A loaded robot: its model and reference poses.")
      .def_readonly("source", &Robot::source, "The bundled robot's name or the URDF path.")
      .def_readonly("builtin", &Robot::builtin, "Whether it is a bundled robot.")
      .def_property_readonly(
          "model", [](const Robot& robot) -> const Model<double>& { return robot.model; },
          py::return_value_policy::reference_internal, "The model (kept alive with the robot).")
      .def_readonly("reference_configurations", &Robot::reference_configurations,
                    "Reference poses (SRDF group states) by name, as configurations q.")
      .def("__repr__", [](const Robot& robot) {
        return "<torq.Robot '" + robot.source + "' nq=" + std::to_string(robot.model.nq) +
               " nv=" + std::to_string(robot.model.nv) + ">";
      });
}

void bind_data_class(py::module_& module) {
  py::class_<ModelData>(module, "Data",
                        "Work space of the dynamics functions for one model, sized once: "
                        "calls with it allocate nothing in C++. Keeps its model alive.")
      .def(py::init<const Model<double>&>(), py::arg("model"), py::keep_alive<1, 2>())
      .def_property_readonly(
          "model", [](const ModelData& data) -> const Model<double>& { return *data.model; },
          py::return_value_policy::reference_internal, "The model this Data was made for.");
}

}  // namespace

void bind_model(py::module_& module) {
  bind_model_class(module);
  bind_robot_class(module);
  bind_data_class(module);
  module.def("builtin_robot_names", &builtin_robot_names, "The names of the bundled robots.");
  module.def("load_robot", &load_robot_for_python, py::arg("name_or_urdf"),
             py::arg("floating_base") = py::none(),
             py::arg("locked_joints") = std::map<std::string, double>{},
             py::arg("srdf") = py::none(),
             "Loads a bundled robot by name (iiwa14, anymal_b, talos) or a URDF file by path.\n\n"
             "floating_base: None for the robot's default (bundled robots) or fixed (URDF).\n"
             "locked_joints: joint name -> value, locked in addition to the robot's defaults.\n"
             "srdf: an SRDF file with reference poses (default: the bundled one, or FILE.srdf "
             "beside FILE.urdf).\n\n"
             "Raises FileNotFoundError for a missing URDF or SRDF file, ValueError for an "
             "unknown robot name or a bad file.");
}

}  // namespace torq::python
