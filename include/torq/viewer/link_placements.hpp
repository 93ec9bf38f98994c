#pragma once
// What `torq view` draws of a robot, computed by torq rather than by the page: the world
// placement of every link that has visual shapes, at every knot of a trajectory. The page
// then never repeats torq's kinematics (MRP bases, locked joints, merged fixed links).
#include <vector>

#include "torq/model/model.hpp"
#include "torq/model/visual_shapes.hpp"

namespace torq::viewer {

/// The model's frame of each link in `visuals`, in that order. A link the model has no frame
/// of (none: every URDF link is a frame) would be an internal error.
std::vector<int> link_frames(const Model<double>& model, const std::vector<LinkVisual>& visuals);

/// worldMframe of each frame in `frames` at each configuration: result[knot][i].
std::vector<std::vector<SE3<double>>> frame_placements_along(
    const Model<double>& model, const std::vector<int>& frames,
    const std::vector<VectorX<double>>& configurations);

}  // namespace torq::viewer
