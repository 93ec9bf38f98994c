#pragma once
// An MJCF model (MuJoCo's XML) written from torq's own Model, so that MuJoCo simulates the
// rigid-body system torq plans for, whatever URDF it came from: one MuJoCo body per torq body
// (links on fixed or locked joints are already merged into them, which welds them), its
// inertia as torq holds it, each joint with torq's axis and limits, a free joint for a
// floating base, a motor per actuated joint with the model's torque limit, the links'
// collision shapes, contact geometry at the contact frames and a ground plane.
//
// This header does not include MuJoCo: writing the text needs none of it.
#include <optional>
#include <string>
#include <vector>

#include "torq/algorithms/contact.hpp"
#include "torq/model/robot_library.hpp"

namespace torq::simulation {

/// A contact frame of a plan and the geometry it touches the ground with.
struct ContactGeometry {
  std::string frame;
  ContactType type = ContactType::Point;
  /// A surface contact's sole: lengths along the frame's x and y (a box, its bottom face at
  /// the frame's origin). A point contact uses its link's collision spheres, or a small
  /// sphere at the frame when the link has none.
  std::optional<Eigen::Vector2d> sole;
};

struct MjcfOptions {
  std::vector<ContactGeometry> contacts;
  double ground_friction = 0.7;  // the ground's sliding friction coefficient
  double time_step = 1.0 / 4000;
  bool ground = true;
};

/// What each MuJoCo geom stands for, in the order the MJCF declares them.
struct GeomRole {
  std::string name;  // the geom's name in the MJCF
  std::string link;  // the URDF link (frame) it belongs to, "" for the ground
  int body = 0;      // torq body it is attached to (0: world)
  int contact = -1;  // index into MjcfOptions::contacts, or -1
};

struct Mjcf {
  std::string xml;
  std::vector<GeomRole> geoms;
  /// Shapes left out (meshes: MuJoCo would need the files and their convex hulls), as text.
  std::vector<std::string> warnings;
};

/// Radius of the sphere put at a point contact frame whose link has no collision shape.
inline constexpr double kContactSphereRadius = 0.01;
/// Thickness of a surface contact's sole box.
inline constexpr double kSoleThickness = 0.01;

/// The MJCF of `robot`. Throws InputError for a contact frame the model does not have or a
/// surface contact without a sole.
Mjcf mjcf_from_robot(const Robot& robot, const MjcfOptions& options);

}  // namespace torq::simulation
