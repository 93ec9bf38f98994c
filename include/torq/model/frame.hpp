#pragma once
#include <string>

#include "torq/spatial/se3.hpp"

namespace torq {

enum class FrameType {
  Body,        // the frame of a body that a joint moves (a URDF link with a movable joint)
  Link,        // a URDF link merged into its parent through fixed joints
  FixedJoint,  // the frame of a fixed (or locked) URDF joint
  Joint,       // the frame of a movable joint (it coincides with its child body)
};

/// A named frame rigidly attached to a body.
template <typename S>
struct Frame {
  std::string name;
  int body = 0;      // index of the body it is attached to (0 = world)
  SE3<S> placement;  // bodyMframe
  FrameType type = FrameType::Body;

  template <typename T>
  Frame<T> cast() const {
    return {name, body, placement.template cast<T>(), type};
  }
};

}  // namespace torq
