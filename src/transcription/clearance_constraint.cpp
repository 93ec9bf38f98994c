#include "torq/transcription/clearance_constraint.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "frame_support.hpp"
#include "torq/algorithms/frame_derivatives.hpp"

namespace torq {
namespace {

// Vertices of the polygon that circumscribes a cylinder's rim circles (see the header).
constexpr int kRimVertices = 8;
// The hull filter below visits every plane through three vertices against every vertex:
// n^4 / 6 steps, 45 million at this bound (ANYmal's base has 96 vertices). A link of 80
// boxes (640 vertices) took 4 s, and a fuzzed task file hit libFuzzer's timeout here;
// beyond the bound every vertex is kept, since the row of a vertex inside the hull is
// implied by the others' and only costs the solver.
constexpr int kMostFilteredVertices = 128;

void add_point(std::vector<ClearancePoint>& points, const Vector3<double>& position,
               double radius) {
  // Two shapes can share a vertex; a repeated row would make the Jacobian rank-deficient
  // when it is active.
  for (const ClearancePoint& point : points)
    if ((point.position - position).norm() < 1e-12 && point.radius == radius) return;
  points.push_back({position, radius});
}

/// The vertices of a link's shapes that can be its lowest point: those on the boundary of
/// their convex hull (a linear function's minimum over a polytope is at a vertex of it). A
/// vertex inside the hull, as where two of a link's boxes overlap, is never the lowest and
/// its row would only cost the solver. A point is kept when it lies on a plane through three
/// of the points with every point on one side (a supporting plane); every hull vertex lies
/// on a facet's plane, and a point inside the hull on none. Fewer than 5 points, more than
/// kMostFilteredVertices, or points in one plane, are kept as they are.
std::vector<ClearancePoint> hull_vertices(const std::vector<ClearancePoint>& vertices) {
  const int n = static_cast<int>(vertices.size());
  if (n < 5 || n > kMostFilteredVertices) return vertices;
  double scale = 0;
  for (const ClearancePoint& v : vertices)
    scale = std::max(scale, (v.position - vertices[0].position).norm());
  const double tolerance = 1e-9 * scale;
  std::vector<bool> on_hull(n, false);
  bool any_plane = false;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      for (int k = j + 1; k < n; ++k) {
        const Vector3<double>& a = vertices[i].position;
        Vector3<double> normal = (vertices[j].position - a).cross(vertices[k].position - a);
        if (normal.norm() < 1e-9 * scale * scale) continue;  // collinear
        normal.normalize();
        bool above = false, below = false;
        for (int m = 0; m < n && !(above && below); ++m) {
          const double side = normal.dot(vertices[m].position - a);
          above = above || side > tolerance;
          below = below || side < -tolerance;
        }
        if (above && below) continue;
        if (!above && !below) continue;  // every point in this plane: no volume
        any_plane = true;
        for (int m = 0; m < n; ++m)
          if (std::abs(normal.dot(vertices[m].position - a)) <= tolerance) on_hull[m] = true;
      }
  if (!any_plane) return vertices;
  std::vector<ClearancePoint> kept;
  for (int m = 0; m < n; ++m)
    if (on_hull[m]) kept.push_back(vertices[m]);
  return kept;
}

}  // namespace

std::vector<ClearancePoint> clearance_points(const std::vector<VisualShape>& shapes) {
  std::vector<ClearancePoint> points, spheres;
  for (const VisualShape& shape : shapes) {
    switch (shape.type) {
      case ShapeType::Box:
        for (int corner = 0; corner < 8; ++corner) {
          const Vector3<double> sign((corner & 1) ? 1 : -1, (corner & 2) ? 1 : -1,
                                     (corner & 4) ? 1 : -1);
          add_point(points, shape.origin.act(sign.cwiseProduct(shape.size) / 2), 0);
        }
        break;
      case ShapeType::Cylinder: {
        const double rim = shape.radius / std::cos(std::numbers::pi / kRimVertices);
        for (double z : {-shape.length / 2, shape.length / 2})
          for (int k = 0; k < kRimVertices; ++k) {
            const double angle = 2 * std::numbers::pi * k / kRimVertices;
            add_point(
                points,
                shape.origin.act(Vector3<double>(rim * std::cos(angle), rim * std::sin(angle), z)),
                0);
          }
        break;
      }
      case ShapeType::Sphere:
        add_point(spheres, shape.origin.translation, shape.radius);
        break;
      case ShapeType::Mesh:
        break;  // torq reads no mesh files
    }
  }
  // A sphere's row is its centre's height less its radius, not a vertex's: kept apart.
  points = hull_vertices(points);
  points.insert(points.end(), spheres.begin(), spheres.end());
  return points;
}

ClearanceConstraint::ClearanceConstraint(TranscriptionContext& context, int knot, int frame,
                                         const std::vector<ClearancePoint>& points, double margin)
    : context_(context),
      knot_(knot),
      frame_(frame),
      body_(context.model.frames[frame].body),
      margin_(margin),
      q_(context.variables.configuration(knot)),
      support_(detail::frame_support(context.model, frame, q_)),
      support_coordinates_(detail::local_coordinates(support_, q_)),
      hessian_(support_),
      point_derivative_(Matrix3X<double>::Zero(3, context.model.nq)) {
  const SE3<double>& body_placement = context.model.frames[frame].placement;  // bodyMframe
  if (points.empty()) {
    offsets_.push_back(body_placement.translation);
    radii_.push_back(0);
  }
  for (const ClearancePoint& point : points) {
    offsets_.push_back(body_placement.act(point.position));
    radii_.push_back(point.radius);
  }
  derivative_ = MatrixX<double>::Zero(num_rows(), context.model.nq);
  hessian_.add_all_pairs();
}

std::string ClearanceConstraint::name() const {
  return "clearance of link '" + context_.model.frames[frame_].name + "' at knot " +
         std::to_string(knot_);
}

std::string ClearanceConstraint::row_name(int row) const {
  return "height of candidate lowest point " + std::to_string(row);
}

void ClearanceConstraint::bounds(Eigen::Ref<VectorX<double>> lower,
                                 Eigen::Ref<VectorX<double>> upper) const {
  lower.setConstant(margin_);
  upper.setConstant(std::numeric_limits<double>::infinity());
}

std::vector<JacobianBlock> ClearanceConstraint::jacobian_structure() const {
  std::vector<JacobianBlock> structure;
  for (const VariableBlock& run : support_) structure.push_back({0, num_rows(), run});
  return structure;
}

std::vector<HessianBlock> ClearanceConstraint::hessian_structure() const {
  return hessian_.structure();
}

void ClearanceConstraint::evaluate(const VectorX<double>& x, Eigen::Ref<VectorX<double>> values,
                                   JacobianWriter* jacobian) {
  const Model<double>& model = context_.model;
  Data<double>& data = context_.work().data;
  q_value_ = segment(x, q_);
  compute_supporting_joint_jacobians(model, data, q_value_, body_);
  for (int i = 0; i < num_rows(); ++i) {
    Vector3<double> point;
    if (jacobian) {
      point =
          body_point_derivative(model, data, q_value_, body_, 1.0, offsets_[i], point_derivative_);
      derivative_.row(i) = point_derivative_.row(2);
    } else {
      point = body_ > 0 ? data.oMi[body_].act(offsets_[i]) : offsets_[i];
    }
    values[i] = point.z() - radii_[i];
  }
  if (!jacobian) return;
  for (const VariableBlock& run : support_)
    jacobian->dense(derivative_.middleCols(run.offset - q_.offset, run.size));
}

void ClearanceConstraint::add_hessian(const VectorX<double>& x,
                                      const ConstVectorRef<double>& multipliers,
                                      HessianWriter& hessian) {
  // sum_i mu_i z(p_b + R_b c_i) = z(m p_b + R_b c) with m = sum_i mu_i, c = sum_i mu_i c_i:
  // one weighted point (frame_derivatives.hpp), so one pass whatever the number of rows.
  double weight = 0;
  Vector3<double> offset = Vector3<double>::Zero();
  for (int i = 0; i < num_rows(); ++i) {
    weight += multipliers[i];
    offset += multipliers[i] * offsets_[i];
  }
  q_value_ = segment(x, q_);
  const MatrixX<double>& full = context_.work().second_order.body_point_hessian(
      q_value_, body_, weight, offset, Vector3<double>::UnitZ());
  const int n = static_cast<int>(support_coordinates_.size());
  auto local = TranscriptionContext::work_block(context_.work().local_hessian, n, n);
  detail::gather_local_hessian(full, support_coordinates_, local);
  hessian_.write(local, hessian);
}

}  // namespace torq
