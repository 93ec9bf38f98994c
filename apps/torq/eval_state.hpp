#pragma once
// The state `torq model eval` evaluates the dynamics at: q, v, a, tau, contact forces and the
// frames to report. It comes from a JSON file (validated field by field) or is drawn at
// random, and is echoed in the output so that every run can be repeated.
#include <cstdint>
#include <string>
#include <vector>

#include "json_io.hpp"
#include "torq/algorithms/contact.hpp"
#include "torq/model/model.hpp"

namespace torq::cli {

struct ContactForce {
  std::string frame;
  ContactType type = ContactType::Point;
  /// Point: a force in world axes (3); surface: [f; m] in the contact frame (6).
  VectorX<double> force;
};

struct EvalState {
  VectorX<double> q, v, a;
  VectorX<double> tau;  // actuated joints only (nv - 6 for a floating base)
  std::vector<ContactForce> contacts;
  std::vector<std::string> frames;  // frames whose placements to report
};

/// Reads and validates a state; missing q, v, a, tau are zeros. Throws InputError naming the
/// file and the field.
EvalState eval_state_from_json(const Json& input, const Model<double>& model,
                               const std::string& source);

/// q from random_configuration, v and a uniform in [-1, 1], tau uniform in [-10, 10]; no
/// contacts, no frames.
EvalState random_eval_state(const Model<double>& model, std::uint32_t seed);

/// Adds frames to report, checking that the model has them. `origin` names them in messages
/// (e.g. "--frame").
void add_reported_frame(EvalState& state, const Model<double>& model, const std::string& frame,
                        const std::string& origin);

/// The state in the input format: eval_state_from_json(eval_state_to_json(s)) == s.
Json eval_state_to_json(const EvalState& state);

std::string_view contact_type_name(ContactType type);
/// Numbers in a contact's force: 3 for a point, 6 for a surface (FORMULATION.md).
int contact_force_dimension(ContactType type);

}  // namespace torq::cli
