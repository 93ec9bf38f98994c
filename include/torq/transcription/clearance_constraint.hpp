#pragma once
// A link above the ground at one knot: z(P_i(q_k)) - r_i >= margin for each candidate lowest
// point P_i of its collision shapes (r_i a sphere's radius, else 0). The lowest point of a
// box or cylinder jumps from vertex to vertex as the link turns, so its height is not a
// smooth function of q; the height of each vertex is, and the lowest one is above the margin
// exactly when every one is, hence one smooth row per vertex:
// - a box: its 8 corners (exact: a box's lowest point is a corner);
// - a cylinder: the 2 x 8 vertices of the octagonal prism that circumscribes it (radius
//   r / cos(pi/8)), which contains the cylinder, so a prism above the margin is a cylinder
//   above it, at most 0.083 r lower than needed (conservative). The exact lowest point of a
//   disc, o_z - r sqrt(1 - a_z^2), is not differentiable when the disc is level (a_z = 1),
//   which is how a shank's end rests in stance;
// - a sphere: its centre, with r_i = its radius (exact and smooth);
// - a link with no box, cylinder or sphere (meshes are not read): its frame's origin.
#include "torq/model/visual_shapes.hpp"
#include "torq/transcription/constraint_block.hpp"
#include "torq/transcription/local_hessian.hpp"
#include "torq/transcription/trajectory_problem.hpp"
#include "torq/transcription/transcription_context.hpp"

namespace torq {

/// The candidate lowest points of a link's shapes (link coordinates, see above), without
/// repeats and, for a link of at most 128 vertices, without those inside the convex hull of
/// the others (never the lowest); empty when no shape is a box, cylinder or sphere.
std::vector<ClearancePoint> clearance_points(const std::vector<VisualShape>& shapes);

class ClearanceConstraint final : public ConstraintBlock {
 public:
  /// `points` in the axes of `frame`; the frame's origin when empty.
  ClearanceConstraint(TranscriptionContext& context, int knot, int frame,
                      const std::vector<ClearancePoint>& points, double margin);

  std::string name() const override;
  std::string row_name(int row) const override;
  int num_rows() const override { return static_cast<int>(offsets_.size()); }
  /// margin <= row <= infinity.
  void bounds(Eigen::Ref<VectorX<double>> lower, Eigen::Ref<VectorX<double>> upper) const override;
  std::vector<JacobianBlock> jacobian_structure() const override;
  std::vector<HessianBlock> hessian_structure() const override;
  void evaluate(const VectorX<double>& x, Eigen::Ref<VectorX<double>> values,
                JacobianWriter* jacobian) override;
  void add_hessian(const VectorX<double>& x, const ConstVectorRef<double>& multipliers,
                   HessianWriter& hessian) override;

 private:
  TranscriptionContext& context_;
  int knot_, frame_, body_;
  double margin_;
  std::vector<Vector3<double>> offsets_;  // the points in body coordinates
  std::vector<double> radii_;
  VariableBlock q_;
  std::vector<VariableBlock> support_;    // runs of q_k that move the body
  std::vector<int> support_coordinates_;  // their coordinates, concatenated
  LocalHessian hessian_;
  VectorX<double> q_value_;
  Matrix3X<double> point_derivative_;  // 3 x nq, of one point
  MatrixX<double> derivative_;         // rows x nq
};

}  // namespace torq
