#pragma once
// Contact forces at frames, as FORMULATION.md defines them:
// - point contact: lambda_i in R^3, a force in world coordinates at the frame origin;
// - surface contact: lambda_i = [f; m] in R^6, a wrench at the frame origin in frame axes.
#include <span>

#include "torq/algorithms/check.hpp"
#include "torq/model/data.hpp"

namespace torq {

enum class ContactType { Point, Surface };

struct Contact {
  int frame = 0;
  ContactType type = ContactType::Point;
  int dimension() const { return type == ContactType::Point ? 3 : 6; }
};

using ContactList = std::span<const Contact>;

inline int contact_dimension(ContactList contacts) {
  int n = 0;
  for (const Contact& c : contacts) n += c.dimension();
  return n;
}

/// Sets data.f_ext (body frames) to the wrenches of the contact forces lambda. Point
/// contacts need data.oMi (the body orientation in the world).
template <typename S>
void set_contact_wrenches(const Model<S>& model, Data<S>& data, ContactList contacts,
                          const ConstVectorRef<S>& lambda) {
  check_size(lambda.size(), contact_dimension(contacts), "lambda (contact forces)");
  for (auto& fe : data.f_ext) fe = Force<S>::Zero();
  int k = 0;
  for (const Contact& contact : contacts) {
    const Frame<S>& frame = model.frames[contact.frame];
    Force<S> wrench;
    if (contact.type == ContactType::Point) {
      const Vector3<S> f_world = lambda.template segment<3>(k);
      wrench.linear = frame.body > 0
                          ? Vector3<S>(data.oMi[frame.body].rotation.transpose() * f_world)
                          : f_world;
      wrench.angular = frame.placement.translation.cross(wrench.linear);
    } else {
      const Force<S> in_frame(lambda.template segment<3>(k), lambda.template segment<3>(k + 3));
      wrench = frame.placement.act(in_frame);
    }
    data.f_ext[frame.body] += wrench;
    k += contact.dimension();
  }
}

}  // namespace torq
