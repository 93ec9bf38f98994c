#include "torq/transcription/transcription_context.hpp"

namespace torq {

thread_local int TranscriptionContext::current_workspace = 0;

EvaluationWorkspace::EvaluationWorkspace(const Model<double>& model)
    : data(model), second_order(model), frame_jacobian(Matrix6X<double>::Zero(6, model.nv)) {}

TranscriptionContext::TranscriptionContext(const Model<double>& model_in,
                                           std::vector<Contact> contacts_in, int num_knots,
                                           double h)
    : model(model_in),
      contacts(std::move(contacts_in)),
      contact_dimension(torq::contact_dimension(contacts)),
      variables(model.nq, model.nv, model.num_actuated(), contact_dimension, num_knots),
      time_step(h) {
  int offset = 0;
  for (const Contact& contact : contacts) {
    contact_offsets.push_back(offset);
    offset += contact.dimension();
  }
  ensure_workspaces(1);
}

void TranscriptionContext::ensure_workspaces(int count) {
  while (static_cast<int>(workspaces.size()) < count)
    workspaces.push_back(std::make_unique<EvaluationWorkspace>(model));
}

}  // namespace torq
