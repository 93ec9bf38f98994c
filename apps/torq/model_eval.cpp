#include "model_eval.hpp"

#include "torq/algorithms/center_of_mass.hpp"
#include "torq/algorithms/configuration.hpp"
#include "torq/algorithms/forward_dynamics.hpp"
#include "torq/algorithms/forward_dynamics_derivatives.hpp"
#include "torq/algorithms/inverse_dynamics.hpp"
#include "torq/algorithms/jacobian.hpp"
#include "torq/algorithms/kinematics.hpp"
#include "torq/algorithms/mass_matrix.hpp"

namespace torq::cli {
namespace {

/// The contacts and their stacked forces lambda, in the order the state lists them.
struct ContactForces {
  std::vector<Contact> contacts;
  VectorX<double> lambda;
};

ContactForces stack_contact_forces(const Model<double>& model, const EvalState& state) {
  ContactForces out;
  std::vector<double> lambda;
  for (const ContactForce& contact : state.contacts) {
    out.contacts.push_back({model.frame_index(contact.frame), contact.type});
    lambda.insert(lambda.end(), contact.force.begin(), contact.force.end());
  }
  out.lambda = Eigen::Map<VectorX<double>>(lambda.data(), static_cast<Eigen::Index>(lambda.size()));
  return out;
}

/// J_s of M vdot + h = S^T tau + J_s^T lambda (FORMULATION.md): a point contact contributes the
/// world-aligned linear rows of its frame, a surface contact the 6 rows in its own frame.
MatrixX<double> contact_jacobian(const Model<double>& model, Data<double>& data,
                                 const VectorX<double>& q, const std::vector<Contact>& contacts) {
  MatrixX<double> J(contact_dimension(contacts), model.nv);
  compute_joint_jacobians(model, data, q);
  Matrix6X<double> frame_J(6, model.nv);
  int row = 0;
  for (const Contact& contact : contacts) {
    const bool point = contact.type == ContactType::Point;
    frame_jacobian(model, data, contact.frame,
                   point ? ReferenceFrame::LocalWorldAligned : ReferenceFrame::Local, frame_J);
    J.middleRows(row, contact.dimension()) = frame_J.topRows(contact.dimension());
    row += contact.dimension();
  }
  return J;
}

Json frame_placements(const Model<double>& model, Data<double>& data, const VectorX<double>& q,
                      const std::vector<std::string>& frames) {
  forward_kinematics(model, data, q);
  Json placements = Json::object();
  for (const std::string& name : frames) {
    const SE3<double> oMf = frame_placement(model, data, model.frame_index(name));
    placements[name] = {{"position", to_json(VectorX<double>(oMf.translation))},
                        {"rotation", to_json(MatrixX<double>(oMf.rotation))}};
  }
  return placements;
}

/// The centre of mass is undefined for a robot without mass (a URDF with no moving link).
Json center_of_mass_or_null(const Model<double>& model, Data<double>& data,
                            const VectorX<double>& q) {
  if (!(model.total_mass() > 0)) return nullptr;
  return to_json(VectorX<double>(center_of_mass(model, data, q)));
}

}  // namespace

Json evaluate_dynamics(const Robot& robot, const EvalState& state) {
  const Model<double>& model = robot.model;
  Data<double> data(model);
  const auto& [contacts, lambda] = stack_contact_forces(model, state);
  const VectorX<double> tau = generalized_force_from_actuation(model, state.tau);

  Json out;
  out["state"] = eval_state_to_json(state);
  out["inverse_dynamics"] =
      to_json(inverse_dynamics(model, data, state.q, state.v, state.a, contacts, lambda));
  out["forward_dynamics"] =
      to_json(forward_dynamics(model, data, state.q, state.v, tau, contacts, lambda));
  out["mass_matrix"] = to_json(mass_matrix(model, data, state.q));
  out["nonlinear_effects"] = to_json(nonlinear_effects(model, data, state.q, state.v));
  out["gravity"] = to_json(gravity_terms(model, data, state.q));
  out["center_of_mass"] = center_of_mass_or_null(model, data, state.q);
  out["contact_jacobian"] = to_json(contact_jacobian(model, data, state.q, contacts));
  out["frames"] = frame_placements(model, data, state.q, state.frames);
  return out;
}

Json evaluate_dynamics_derivatives(const Robot& robot, const EvalState& state) {
  const Model<double>& model = robot.model;
  Data<double> data(model);
  const auto& [contacts, lambda] = stack_contact_forces(model, state);
  Json out;
  inverse_dynamics_derivatives(model, data, state.q, state.v, state.a, contacts, lambda);
  out["d_inverse_dynamics"] = {{"dq", to_json(data.dtau_dq)},
                               {"dv", to_json(data.dtau_dv)},
                               {"da", to_json(data.mass_matrix)}};
  const VectorX<double> tau = generalized_force_from_actuation(model, state.tau);
  forward_dynamics_derivatives(model, data, state.q, state.v, tau, contacts, lambda);
  out["d_forward_dynamics"] = {
      {"dq", to_json(data.ddq_dq)}, {"dv", to_json(data.ddq_dv)}, {"dtau", to_json(data.ddq_dtau)}};
  return out;
}

}  // namespace torq::cli
