#pragma once
// The geometry of a URDF's links: <visual> elements, for drawing a robot, and <collision>
// elements, for keeping it above the ground (the clearance constraint) and for the
// simulator's contact geometry (torq simulate). torq's dynamics never reads either, so
// they are kept beside the model rather than in it.
#include <array>
#include <string>
#include <vector>

#include "torq/spatial/se3.hpp"

namespace torq {

enum class ShapeType { Box, Cylinder, Sphere, Mesh };

/// One <visual> or <collision> of a link. A cylinder's axis is its local z, as in URDF.
struct VisualShape {
  ShapeType type = ShapeType::Box;
  Vector3<double> size = Vector3<double>::Zero();  // box: edge lengths
  double radius = 0;                               // cylinder, sphere
  double length = 0;                               // cylinder
  std::string mesh_filename;                       // mesh: as written in the URDF
  Vector3<double> mesh_scale = Vector3<double>::Ones();
  SE3<double> origin;                                 // linkMshape
  std::array<double, 4> rgba = {0.7, 0.7, 0.7, 1.0};  // the material's colour, or grey
};

/// The shapes of one URDF link, named as the link (and so as the model's frame of it).
/// A collision shape keeps the default colour.
struct LinkVisual {
  std::string link;
  std::vector<VisualShape> shapes;
};

/// The links that have <visual> elements, in the URDF's link order (urdfdom's, by name).
/// `source` names the text in messages. Throws InputError for text that is not a URDF.
std::vector<LinkVisual> visual_shapes_from_urdf_string(const std::string& urdf_xml,
                                                       const std::string& source);

/// The links that have <collision> elements, in the same order and form.
std::vector<LinkVisual> collision_shapes_from_urdf_string(const std::string& urdf_xml,
                                                          const std::string& source);

/// The distance from a point (in link coordinates) to a box, cylinder or sphere, 0 inside
/// it. Throws std::invalid_argument for a mesh, whose extent torq does not read.
double distance_to_shape(const VisualShape& shape, const Vector3<double>& point);

}  // namespace torq
