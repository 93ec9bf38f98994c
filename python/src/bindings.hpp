#pragma once
// The Python module `torq` (python/src/torq_module.cpp) is bound in parts, one per layer of
// the library; each part adds its classes and functions to the module.
#include <pybind11/pybind11.h>

namespace torq::python {

/// torq's exceptions as Python's: InputError -> ValueError, MissingFileError ->
/// FileNotFoundError (std::invalid_argument is pybind11's ValueError already).
void bind_errors(pybind11::module_& module);
/// Robot, Model, Data, load_robot.
void bind_model(pybind11::module_& module);
/// The dynamics functions and their derivatives.
void bind_dynamics(pybind11::module_& module);
/// Solution: a solve's result, saved and loaded in the solution file format.
void bind_solution(pybind11::module_& module);
/// Task and solve.
void bind_task(pybind11::module_& module);
/// view: the page of `torq view`.
void bind_view(pybind11::module_& module);
/// Simulation and simulate: playback in MuJoCo (`torq simulate`).
void bind_simulation(pybind11::module_& module);

}  // namespace torq::python
