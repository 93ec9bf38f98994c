#pragma once
// Names of the coordinates of q and v, for messages that say which row or variable is meant
// ("base z", "base linear z", "LF_KFE"): a floating base's position, MRP and velocity
// components (FORMULATION.md: v = [v_B in the world, w_B in the base]), then the joints' names.
#include <string>

#include "torq/model/model.hpp"

namespace torq {

/// The name of configuration coordinate `index` (0 <= index < nq).
std::string configuration_coordinate_name(const Model<double>& model, int index);
/// The name of velocity coordinate `index` (0 <= index < nv).
std::string velocity_coordinate_name(const Model<double>& model, int index);

}  // namespace torq
