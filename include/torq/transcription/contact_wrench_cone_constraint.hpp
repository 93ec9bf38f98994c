#pragma once
// The contact wrench cone of a rectangular sole at one knot, in closed form (Caron, Pham and
// Nakamura, "Stability of surface contacts for humanoid robots: closed-form formulae of the
// contact wrench cone for rectangular support areas", ICRA 2015, eq. 15-16). The wrench
// w = [f; m] acts at the centre of the sole and is expressed in the contact frame, whose z
// axis is the sole's normal; X and Y are the sole's half-lengths along the frame's x and y
// axes. The cone is the set of wrenches that forces at the four corners, each inside its
// linearized friction pyramid, can produce:
//   |f_x| <= mu f_z,  |f_y| <= mu f_z                      (friction)
//   |m_x| <= Y f_z,   |m_y| <= X f_z                       (centre of pressure in the sole)
//   m_min <= m_z <= m_max, with                            (yaw torque)
//     m_min = -mu (X + Y) f_z + |Y f_x - mu m_x| + |X f_y - mu m_y|
//     m_max = +mu (X + Y) f_z - |Y f_x + mu m_x| - |X f_y + mu m_y|
// as 16 linear rows A w <= 0 (each absolute value splits into its two signs). f_z >= 0 is
// a variable bound.
#include "torq/transcription/linear_cone_constraint.hpp"

namespace torq {

class ContactWrenchConeConstraint final : public LinearConeConstraint {
 public:
  static constexpr int kRows = 16;

  /// `wrench` is the contact's 6 entries of lambda_k, [f; m] in the contact frame.
  ContactWrenchConeConstraint(VariableBlock wrench, double friction_coefficient,
                              double half_length_x, double half_length_y, std::string frame,
                              int knot);

  /// The rows A of the cone A w <= 0.
  static Eigen::Matrix<double, kRows, 6> cone_rows(double friction_coefficient,
                                                   double half_length_x, double half_length_y);
};

}  // namespace torq
