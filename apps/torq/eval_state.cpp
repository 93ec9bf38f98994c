#include "eval_state.hpp"

#include <random>

#include "torq/algorithms/configuration.hpp"
#include "torq/common/error.hpp"

namespace torq::cli {

std::string_view contact_type_name(ContactType type) {
  return type == ContactType::Point ? "point" : "surface";
}

int contact_force_dimension(ContactType type) { return Contact{0, type}.dimension(); }

namespace {

/// A vector field of the input, zeros when the file does not give it.
VectorX<double> optional_vector(const Json& input, const JsonLocation& file, const char* key,
                                int size, std::string_view size_note = "") {
  if (!input.contains(key)) return VectorX<double>::Zero(size);
  return read_finite_numbers(input.at(key), file.key(key), size, size_note);
}

std::string unknown_frame_message(const std::string& frame) {
  return "unknown frame '" + frame + "' ('torq model info ROBOT' lists the frames)";
}

void check_frame_exists(const Model<double>& model, const std::string& frame,
                        const JsonLocation& where) {
  if (!model.has_frame(frame)) where.fail(unknown_frame_message(frame));
}

ContactType read_contact_type(const Json& value, const JsonLocation& where) {
  const std::string type = read_string(value, where);
  if (type == "point") return ContactType::Point;
  if (type == "surface") return ContactType::Surface;
  where.fail("expected \"point\" or \"surface\", got \"" + type + "\"");
}

ContactForce read_contact(const Json& value, const Model<double>& model,
                          const JsonLocation& where) {
  if (!value.is_object())
    where.fail("expected an object {\"frame\", \"type\", \"force\"}, got " +
               describe_json_value(value));
  reject_unknown_keys(value, where, {"frame", "type", "force"});
  for (const char* key : {"frame", "type", "force"})
    if (!value.contains(key)) where.fail("missing key '" + std::string(key) + "'");
  ContactForce contact;
  contact.frame = read_string(value.at("frame"), where.key("frame"));
  check_frame_exists(model, contact.frame, where.key("frame"));
  contact.type = read_contact_type(value.at("type"), where.key("type"));
  contact.force = read_finite_numbers(
      value.at("force"), where.key("force"), contact_force_dimension(contact.type),
      "for a " + std::string(contact_type_name(contact.type)) + " contact");
  return contact;
}

std::vector<ContactForce> read_contacts(const Json& input, const Model<double>& model,
                                        const JsonLocation& file) {
  if (!input.contains("contacts")) return {};
  const Json& list = input.at("contacts");
  const JsonLocation where = file.key("contacts");
  if (!list.is_array())
    where.fail("expected an array of contacts, got " + describe_json_value(list));
  std::vector<ContactForce> contacts;
  for (std::size_t k = 0; k < list.size(); ++k)
    contacts.push_back(read_contact(list[k], model, where.index(k)));
  return contacts;
}

std::vector<std::string> read_frames(const Json& input, const Model<double>& model,
                                     const JsonLocation& file) {
  if (!input.contains("frames")) return {};
  const Json& list = input.at("frames");
  const JsonLocation where = file.key("frames");
  if (!list.is_array())
    where.fail("expected an array of frame names, got " + describe_json_value(list));
  std::vector<std::string> frames;
  for (std::size_t k = 0; k < list.size(); ++k) {
    frames.push_back(read_string(list[k], where.index(k)));
    check_frame_exists(model, frames.back(), where.index(k));
  }
  return frames;
}

}  // namespace

EvalState eval_state_from_json(const Json& input, const Model<double>& model,
                               const std::string& source) {
  const JsonLocation file(source);
  if (!input.is_object())
    file.fail("expected a JSON object with keys q, v, a, tau, contacts, frames; got " +
              describe_json_value(input));
  reject_unknown_keys(input, file, {"q", "v", "a", "tau", "contacts", "frames"});
  EvalState state;
  state.q = optional_vector(input, file, "q", model.nq);
  state.v = optional_vector(input, file, "v", model.nv);
  state.a = optional_vector(input, file, "a", model.nv);
  state.tau = optional_vector(input, file, "tau", model.num_actuated(), "(one per actuated joint)");
  state.contacts = read_contacts(input, model, file);
  state.frames = read_frames(input, model, file);
  return state;
}

EvalState random_eval_state(const Model<double>& model, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const auto uniform_vector = [&](int size, double half_width) {
    VectorX<double> x(size);
    for (double& value : x) value = half_width * unit(rng);
    return x;
  };
  EvalState state;
  state.q = random_configuration(model, rng);
  state.v = uniform_vector(model.nv, 1.0);
  state.a = uniform_vector(model.nv, 1.0);
  state.tau = uniform_vector(model.num_actuated(), 10.0);
  return state;
}

void add_reported_frame(EvalState& state, const Model<double>& model, const std::string& frame,
                        const std::string& origin) {
  if (!model.has_frame(frame)) throw InputError(origin + ": " + unknown_frame_message(frame));
  state.frames.push_back(frame);
}

Json eval_state_to_json(const EvalState& state) {
  Json contacts = Json::array();
  for (const ContactForce& contact : state.contacts)
    contacts.push_back({{"frame", contact.frame},
                        {"type", contact_type_name(contact.type)},
                        {"force", to_json(contact.force)}});
  return {{"q", to_json(state.q)},     {"v", to_json(state.v)}, {"a", to_json(state.a)},
          {"tau", to_json(state.tau)}, {"contacts", contacts},  {"frames", state.frames}};
}

}  // namespace torq::cli
