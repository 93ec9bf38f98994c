#include "torq/transcription/contact_wrench_cone_constraint.hpp"

#include "torq/transcription/friction_pyramid_constraint.hpp"

namespace torq {

ContactWrenchConeConstraint::ContactWrenchConeConstraint(VariableBlock wrench,
                                                         double friction_coefficient,
                                                         double half_length_x, double half_length_y,
                                                         std::string frame, int knot)
    : LinearConeConstraint(wrench, cone_rows(friction_coefficient, half_length_x, half_length_y),
                           "contact wrench cone", std::move(frame), knot) {}

Eigen::Matrix<double, ContactWrenchConeConstraint::kRows, 6> ContactWrenchConeConstraint::cone_rows(
    double mu, double X, double Y) {
  Eigen::Matrix<double, kRows, 6> A = Eigen::Matrix<double, kRows, 6>::Zero();
  // Columns: f_x, f_y, f_z, m_x, m_y, m_z. The friction rows are those of a point contact.
  A.topLeftCorner<4, 3>() = FrictionPyramidConstraint::pyramid_rows(mu);
  A.row(4) << 0, 0, -Y, 1, 0, 0;
  A.row(5) << 0, 0, -Y, -1, 0, 0;
  A.row(6) << 0, 0, -X, 0, 1, 0;
  A.row(7) << 0, 0, -X, 0, -1, 0;
  int row = 8;
  for (double sx : {1.0, -1.0})
    for (double sy : {1.0, -1.0}) {
      // m_z <= m_max:  m_z + sx (Y f_x + mu m_x) + sy (X f_y + mu m_y) - mu (X + Y) f_z <= 0.
      A.row(row++) << sx * Y, sy * X, -mu * (X + Y), sx * mu, sy * mu, 1;
      // m_z >= m_min: -m_z + sx (Y f_x - mu m_x) + sy (X f_y - mu m_y) - mu (X + Y) f_z <= 0.
      A.row(row++) << sx * Y, sy * X, -mu * (X + Y), -sx * mu, -sy * mu, -1;
    }
  return A;
}

}  // namespace torq
