#include "torq/model/visual_shapes.hpp"

#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <stdexcept>

#include "torq/common/error.hpp"

namespace torq {
namespace {

SE3<double> placement_of(const urdf::Pose& pose) {
  const Eigen::Quaterniond quat(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  return {quat.normalized().toRotationMatrix(),
          Vector3<double>(pose.position.x, pose.position.y, pose.position.z)};
}

/// False for geometry this reader does not know (urdfdom may add kinds); such a visual is
/// left out rather than drawn wrong.
bool read_geometry(const urdf::Geometry& geometry, VisualShape& shape) {
  switch (geometry.type) {
    case urdf::Geometry::BOX: {
      const auto& box = static_cast<const urdf::Box&>(geometry);
      shape.type = ShapeType::Box;
      shape.size = {box.dim.x, box.dim.y, box.dim.z};
      return true;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& cylinder = static_cast<const urdf::Cylinder&>(geometry);
      shape.type = ShapeType::Cylinder;
      shape.radius = cylinder.radius;
      shape.length = cylinder.length;
      return true;
    }
    case urdf::Geometry::SPHERE:
      shape.type = ShapeType::Sphere;
      shape.radius = static_cast<const urdf::Sphere&>(geometry).radius;
      return true;
    case urdf::Geometry::MESH: {
      const auto& mesh = static_cast<const urdf::Mesh&>(geometry);
      shape.type = ShapeType::Mesh;
      shape.mesh_filename = mesh.filename;
      shape.mesh_scale = {mesh.scale.x, mesh.scale.y, mesh.scale.z};
      return true;
    }
  }
  return false;
}

urdf::ModelInterfaceSharedPtr parse(const std::string& urdf_xml, const std::string& source) {
  urdf::ModelInterfaceSharedPtr urdf;
  try {
    urdf = urdf::parseURDF(urdf_xml);
  } catch (const std::exception& e) {
    throw InputError(source + ": invalid URDF: " + e.what());
  }
  if (!urdf) throw InputError(source + ": invalid URDF");
  return urdf;
}

}  // namespace

std::vector<LinkVisual> visual_shapes_from_urdf_string(const std::string& urdf_xml,
                                                       const std::string& source) {
  const urdf::ModelInterfaceSharedPtr urdf = parse(urdf_xml, source);
  std::vector<LinkVisual> links;
  for (const auto& [name, link] : urdf->links_) {
    LinkVisual visual{name, {}};
    for (const urdf::VisualSharedPtr& element : link->visual_array) {
      if (!element || !element->geometry) continue;
      VisualShape shape;
      if (!read_geometry(*element->geometry, shape)) continue;
      shape.origin = placement_of(element->origin);
      if (element->material) {
        const urdf::Color& color = element->material->color;
        shape.rgba = {color.r, color.g, color.b, color.a};
      }
      visual.shapes.push_back(std::move(shape));
    }
    if (!visual.shapes.empty()) links.push_back(std::move(visual));
  }
  return links;
}

std::vector<LinkVisual> collision_shapes_from_urdf_string(const std::string& urdf_xml,
                                                          const std::string& source) {
  const urdf::ModelInterfaceSharedPtr urdf = parse(urdf_xml, source);
  std::vector<LinkVisual> links;
  for (const auto& [name, link] : urdf->links_) {
    LinkVisual collision{name, {}};
    for (const urdf::CollisionSharedPtr& element : link->collision_array) {
      if (!element || !element->geometry) continue;
      VisualShape shape;
      if (!read_geometry(*element->geometry, shape)) continue;
      shape.origin = placement_of(element->origin);
      collision.shapes.push_back(std::move(shape));
    }
    if (!collision.shapes.empty()) links.push_back(std::move(collision));
  }
  return links;
}

double distance_to_shape(const VisualShape& shape, const Vector3<double>& point) {
  const Vector3<double> p = shape.origin.act_inverse(point);  // in the shape's axes
  switch (shape.type) {
    case ShapeType::Box:
      return (p.cwiseAbs() - shape.size / 2).cwiseMax(0.0).norm();
    case ShapeType::Cylinder: {
      const double radial = std::max(0.0, p.head<2>().norm() - shape.radius);
      const double axial = std::max(0.0, std::abs(p.z()) - shape.length / 2);
      return std::hypot(radial, axial);
    }
    case ShapeType::Sphere:
      return std::max(0.0, p.norm() - shape.radius);
    case ShapeType::Mesh:
      break;
  }
  throw std::invalid_argument("distance_to_shape: a mesh has no extent torq reads");
}

}  // namespace torq
