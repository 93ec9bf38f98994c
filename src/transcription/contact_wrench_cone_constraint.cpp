#include "torq/transcription/contact_wrench_cone_constraint.hpp"

#include <limits>

namespace torq {

ContactWrenchConeConstraint::ContactWrenchConeConstraint(VariableBlock wrench,
                                                         double friction_coefficient,
                                                         double half_length_x,
                                                         double half_length_y, std::string frame,
                                                         int knot)
    : wrench_(wrench),
      rows_(cone_rows(friction_coefficient, half_length_x, half_length_y)),
      frame_(std::move(frame)),
      knot_(knot) {}

Eigen::Matrix<double, ContactWrenchConeConstraint::kRows, 6>
ContactWrenchConeConstraint::cone_rows(double mu, double X, double Y) {
  Eigen::Matrix<double, kRows, 6> A;
  // Columns: f_x, f_y, f_z, m_x, m_y, m_z.
  A.row(0) << 1, 0, -mu, 0, 0, 0;
  A.row(1) << -1, 0, -mu, 0, 0, 0;
  A.row(2) << 0, 1, -mu, 0, 0, 0;
  A.row(3) << 0, -1, -mu, 0, 0, 0;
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

std::string ContactWrenchConeConstraint::name() const {
  return "contact wrench cone of frame '" + frame_ + "' at knot " + std::to_string(knot_);
}

void ContactWrenchConeConstraint::bounds(Eigen::Ref<VectorX<double>> lower,
                                         Eigen::Ref<VectorX<double>> upper) const {
  lower.setConstant(-std::numeric_limits<double>::infinity());
  upper.setZero();
}

std::vector<JacobianBlock> ContactWrenchConeConstraint::jacobian_structure() const {
  return {{0, kRows, wrench_}};
}

void ContactWrenchConeConstraint::evaluate(const VectorX<double>& x,
                                           Eigen::Ref<VectorX<double>> values,
                                           JacobianWriter* jacobian) {
  values = rows_ * segment(x, wrench_);
  if (jacobian) jacobian->dense(rows_);
}

}  // namespace torq
