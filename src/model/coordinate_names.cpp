#include "torq/model/coordinate_names.hpp"

#include <array>

namespace torq {

namespace {

// The joint whose coordinates include `index`, and its position among them.
template <typename FirstIndex, typename Size>
std::string coordinate_name(const Model<double>& model, int index, FirstIndex first, Size size,
                            const std::array<const char*, 6>& base_names) {
  for (int body = 1; body < model.num_bodies(); ++body) {
    const int offset = index - first(body);
    if (offset < 0 || offset >= size(model.joint_types[body])) continue;
    if (model.joint_types[body] == JointType::FloatingBaseMRP) return base_names[offset];
    return model.joint_names[body];
  }
  return "coordinate " + std::to_string(index);
}

}  // namespace

std::string configuration_coordinate_name(const Model<double>& model, int index) {
  return coordinate_name(model, index, [&](int body) { return model.idx_q[body]; }, joint_nq,
                         {"base x", "base y", "base z", "base MRP x", "base MRP y", "base MRP z"});
}

std::string velocity_coordinate_name(const Model<double>& model, int index) {
  return coordinate_name(model, index, [&](int body) { return model.idx_v[body]; }, joint_nv,
                         {"base linear x", "base linear y", "base linear z", "base angular x",
                          "base angular y", "base angular z"});
}

}  // namespace torq
