// The dynamics functions, as the C++ API has them: f(model, data, q, ...) with the Data of
// that model. Inputs are read in place from float64 arrays (Eigen::Ref, no copy); results are
// returned as new arrays, since the next call overwrites the Data they are computed in.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <utility>
#include <variant>

#include "bindings.hpp"
#include "model_data.hpp"
#include "torq/algorithms/center_of_mass.hpp"
#include "torq/algorithms/configuration.hpp"
#include "torq/algorithms/forward_dynamics.hpp"
#include "torq/algorithms/forward_dynamics_derivatives.hpp"
#include "torq/algorithms/inverse_dynamics.hpp"
#include "torq/algorithms/inverse_dynamics_derivatives.hpp"
#include "torq/algorithms/jacobian.hpp"
#include "torq/algorithms/kinematics.hpp"
#include "torq/algorithms/mass_matrix.hpp"

namespace py = pybind11;

namespace torq::python {
namespace {

using Vector = Eigen::Ref<const VectorX<double>>;
/// A frame by name or by index.
using FrameSpec = std::variant<std::string, int>;
/// A contact: a frame name (a point contact), or (frame name, "point" | "surface").
using ContactSpec = std::variant<std::string, std::pair<std::string, std::string>>;

int frame_of(const Model<double>& model, const FrameSpec& frame) {
  if (const std::string* name = std::get_if<std::string>(&frame)) return model.frame_index(*name);
  const int index = std::get<int>(frame);
  if (index < 0 || index >= static_cast<int>(model.frames.size()))
    throw std::invalid_argument("frame: index " + std::to_string(index) + " out of range (" +
                                std::to_string(model.frames.size()) + " frames)");
  return index;
}

std::vector<Contact> contacts_of(const Model<double>& model,
                                 const std::vector<ContactSpec>& specs) {
  std::vector<Contact> contacts;
  contacts.reserve(specs.size());
  for (const ContactSpec& spec : specs) {
    if (const std::string* frame = std::get_if<std::string>(&spec)) {
      contacts.push_back({model.frame_index(*frame), ContactType::Point});
      continue;
    }
    const auto& [frame, type] = std::get<std::pair<std::string, std::string>>(spec);
    if (type != "point" && type != "surface")
      throw std::invalid_argument("contacts: frame '" + frame +
                                  "': expected the type \"point\" or \"surface\", got \"" + type +
                                  "\"");
    contacts.push_back(
        {model.frame_index(frame), type == "point" ? ContactType::Point : ContactType::Surface});
  }
  return contacts;
}

/// Forward dynamics takes generalized forces (nv) or the actuated joints' torques alone (nv - 6
/// for a floating base, as `torq model eval` reads tau); the latter are mapped into the Data's
/// buffer.
const VectorX<double>& generalized_force(ModelData& data, const Vector& tau) {
  const Model<double>& model = *data.model;
  if (tau.size() == model.nv) {
    data.generalized_force = tau;
    return data.generalized_force;
  }
  if (tau.size() != model.num_actuated())
    throw std::invalid_argument("tau: expected " + std::to_string(model.nv) +
                                " generalized forces or " + std::to_string(model.num_actuated()) +
                                " actuated joint torques, got " + std::to_string(tau.size()) +
                                " entries");
  generalized_force_from_actuation_into(model, tau, data.generalized_force);
  return data.generalized_force;
}

VectorX<double> inverse_dynamics_py(const Model<double>& model, ModelData& data, const Vector& q,
                                    const Vector& v, const Vector& a,
                                    const std::vector<ContactSpec>& contacts,
                                    const Vector& forces) {
  data.check_model(model);
  return inverse_dynamics(model, data.data, q, v, a, contacts_of(model, contacts), forces);
}

VectorX<double> forward_dynamics_py(const Model<double>& model, ModelData& data, const Vector& q,
                                    const Vector& v, const Vector& tau,
                                    const std::vector<ContactSpec>& contacts,
                                    const Vector& forces) {
  data.check_model(model);
  return forward_dynamics(model, data.data, q, v, generalized_force(data, tau),
                          contacts_of(model, contacts), forces);
}

MatrixX<double> contact_jacobian_py(const Model<double>& model, ModelData& data, const Vector& q,
                                    const std::vector<ContactSpec>& contact_specs) {
  data.check_model(model);
  const std::vector<Contact> contacts = contacts_of(model, contact_specs);
  MatrixX<double> transpose(model.nv, contact_dimension(contacts));
  compute_joint_jacobians(model, data.data, q);
  contact_jacobian_transpose(model, data.data, contacts, transpose);
  return transpose.transpose();
}

py::tuple frame_placement_py(const Model<double>& model, ModelData& data, const Vector& q,
                             const FrameSpec& frame) {
  data.check_model(model);
  const int index = frame_of(model, frame);
  forward_kinematics(model, data.data, q);
  const SE3<double> placement = frame_placement(model, data.data, index);
  return py::make_tuple(Vector3<double>(placement.translation),
                        Matrix3<double>(placement.rotation));
}

Matrix6X<double> frame_jacobian_py(const Model<double>& model, ModelData& data, const Vector& q,
                                   const FrameSpec& frame, const std::string& reference) {
  data.check_model(model);
  const int index = frame_of(model, frame);
  if (reference != "local" && reference != "local_world_aligned")
    throw std::invalid_argument("reference: expected \"local\" or \"local_world_aligned\", got \"" +
                                reference + "\"");
  Matrix6X<double> jacobian(6, model.nv);
  compute_joint_jacobians(model, data.data, q);
  frame_jacobian(model, data.data, index,
                 reference == "local" ? ReferenceFrame::Local : ReferenceFrame::LocalWorldAligned,
                 jacobian);
  return jacobian;
}

Vector3<double> center_of_mass_py(const Model<double>& model, ModelData& data, const Vector& q) {
  data.check_model(model);
  if (!(model.total_mass() > 0))
    throw std::invalid_argument("center_of_mass: the model '" + model.name + "' has no mass");
  return center_of_mass(model, data.data, q);
}

py::tuple inverse_dynamics_derivatives_py(const Model<double>& model, ModelData& data,
                                          const Vector& q, const Vector& v, const Vector& a,
                                          const std::vector<ContactSpec>& contacts,
                                          const Vector& forces) {
  data.check_model(model);
  inverse_dynamics_derivatives(model, data.data, q, v, a, contacts_of(model, contacts), forces);
  return py::make_tuple(MatrixX<double>(data.data.dtau_dq), MatrixX<double>(data.data.dtau_dv),
                        MatrixX<double>(data.data.mass_matrix));
}

py::tuple forward_dynamics_derivatives_py(const Model<double>& model, ModelData& data,
                                          const Vector& q, const Vector& v, const Vector& tau,
                                          const std::vector<ContactSpec>& contacts,
                                          const Vector& forces) {
  data.check_model(model);
  forward_dynamics_derivatives(model, data.data, q, v, generalized_force(data, tau),
                               contacts_of(model, contacts), forces);
  return py::make_tuple(MatrixX<double>(data.data.ddq_dq), MatrixX<double>(data.data.ddq_dv),
                        MatrixX<double>(data.data.ddq_dtau));
}

constexpr const char* kContactsDoc =
    "contacts: frames in contact, each a frame name (a point contact) or a pair (frame, "
    "\"point\" | \"surface\"); forces: their forces stacked in that order (FORMULATION.md): a "
    "point contact's force in world axes (3), a surface contact's [f; m] in its frame (6).";

}  // namespace

void bind_dynamics(py::module_& module) {
  const auto model_ = py::arg("model");
  const auto data_ = py::arg("data");
  const auto q_ = py::arg("q");
  const auto v_ = py::arg("v");
  const auto no_contacts = py::arg("contacts") = std::vector<ContactSpec>{};
  const auto no_forces = py::arg("forces") = VectorX<double>();
  const std::string contacts_doc = kContactsDoc;

  module.def("inverse_dynamics", &inverse_dynamics_py, model_, data_, q_, v_, py::arg("a"),
             no_contacts, no_forces,
             ("Generalized forces tau (nv) that produce the acceleration a at (q, v) under the "
              "contact forces: tau = M(q) a + h(q, v) - J_c^T forces.\n\n" +
              contacts_doc)
                 .c_str());
  module.def("forward_dynamics", &forward_dynamics_py, model_, data_, q_, v_, py::arg("tau"),
             no_contacts, no_forces,
             ("Accelerations (nv) from M(q) a + h(q, v) = S^T tau + J_c^T forces. tau: the "
              "generalized forces (nv) or the actuated joints' torques (nv - 6 for a floating "
              "base).\n\n" +
              contacts_doc)
                 .c_str());
  module.def(
      "mass_matrix",
      [](const Model<double>& model, ModelData& data, const Vector& q) -> MatrixX<double> {
        data.check_model(model);
        return mass_matrix(model, data.data, q);
      },
      model_, data_, q_, "The joint-space mass matrix M(q), nv x nv, symmetric.");
  module.def(
      "nonlinear_effects",
      [](const Model<double>& model, ModelData& data, const Vector& q,
         const Vector& v) -> VectorX<double> {
        data.check_model(model);
        return nonlinear_effects(model, data.data, q, v);
      },
      model_, data_, q_, v_, "h(q, v) = C(q, v) v + g(q): the generalized forces at a = 0.");
  module.def(
      "gravity",
      [](const Model<double>& model, ModelData& data, const Vector& q) -> VectorX<double> {
        data.check_model(model);
        return gravity_terms(model, data.data, q);
      },
      model_, data_, q_, "g(q), the generalized gravity forces (nv).");
  module.def("center_of_mass", &center_of_mass_py, model_, data_, q_,
             "The robot's centre of mass in the world (3); ValueError for a model without mass.");
  module.def("frame_placement", &frame_placement_py, model_, data_, q_, py::arg("frame"),
             "The placement of a frame (name or index) in the world at q: (position (3), "
             "rotation (3 x 3)).");
  module.def("frame_jacobian", &frame_jacobian_py, model_, data_, q_, py::arg("frame"),
             py::arg("reference") = "local",
             "The 6 x nv Jacobian [linear; angular] of a frame (name or index) at q: the "
             "velocity of its origin in its own axes (reference=\"local\") or in the world's "
             "(\"local_world_aligned\").");
  module.def("contact_jacobian", &contact_jacobian_py, model_, data_, q_, py::arg("contacts"),
             ("J_c(q) of M vdot + h = S^T tau + J_c^T forces: a point contact's 3 world-aligned "
              "linear rows, a surface contact's 6 rows in its frame.\n\n" +
              contacts_doc)
                 .c_str());
  module.def("inverse_dynamics_derivatives", &inverse_dynamics_derivatives_py, model_, data_, q_,
             v_, py::arg("a"), no_contacts, no_forces,
             ("(dtau/dq, dtau/dv, dtau/da = M), each nv x nv, of inverse_dynamics, q with MRP for "
              "a floating base (as `torq model eval --derivatives` gives them).\n\n" +
              contacts_doc)
                 .c_str());
  module.def("forward_dynamics_derivatives", &forward_dynamics_derivatives_py, model_, data_, q_,
             v_, py::arg("tau"), no_contacts, no_forces,
             ("(da/dq, da/dv, da/dtau = M^-1), each nv x nv, of forward_dynamics with respect to "
              "the generalized forces (as `torq model eval --derivatives` gives them).\n\n" +
              contacts_doc)
                 .c_str());
}

}  // namespace torq::python
