#include "torq/viewer/link_placements.hpp"

#include <stdexcept>

#include "torq/algorithms/kinematics.hpp"

namespace torq::viewer {

std::vector<int> link_frames(const Model<double>& model, const std::vector<LinkVisual>& visuals) {
  std::vector<int> frames;
  for (const LinkVisual& visual : visuals) {
    const int frame = model.find_frame(visual.link);
    if (frame < 0)
      throw std::logic_error("link '" + visual.link + "' has no frame in model '" + model.name +
                             "'");
    frames.push_back(frame);
  }
  return frames;
}

std::vector<std::vector<SE3<double>>> frame_placements_along(
    const Model<double>& model, const std::vector<int>& frames,
    const std::vector<VectorX<double>>& configurations) {
  Data<double> data(model);
  std::vector<std::vector<SE3<double>>> placements;
  placements.reserve(configurations.size());
  for (const VectorX<double>& q : configurations) {
    forward_kinematics(model, data, q);
    std::vector<SE3<double>>& at_knot = placements.emplace_back();
    for (int frame : frames) at_knot.push_back(frame_placement(model, data, frame));
  }
  return placements;
}

}  // namespace torq::viewer
