#pragma once
// The visual geometry of a URDF's links (<visual> elements), for drawing a robot: torq's
// dynamics never reads it, so it is kept beside the model rather than in it.
#include <array>
#include <string>
#include <vector>

#include "torq/spatial/se3.hpp"

namespace torq {

enum class ShapeType { Box, Cylinder, Sphere, Mesh };

/// One <visual> of a link. A cylinder's axis is its local z, as in URDF.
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
struct LinkVisual {
  std::string link;
  std::vector<VisualShape> shapes;
};

/// The links that have <visual> elements, in the URDF's link order (urdfdom's, by name).
/// `source` names the text in messages. Throws InputError for text that is not a URDF.
std::vector<LinkVisual> visual_shapes_from_urdf_string(const std::string& urdf_xml,
                                                       const std::string& source);

/// The links' <collision> elements in the same form (no colours): the simulator's contact
/// geometry. A URDF without them yields no shapes.
std::vector<LinkVisual> collision_shapes_from_urdf_string(const std::string& urdf_xml,
                                                          const std::string& source);

}  // namespace torq
