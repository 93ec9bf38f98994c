// The closed-form contact wrench cone against its definition: the wrenches that forces at
// the four corners of the sole, each in its friction pyramid, produce at the sole's centre.
// Every such generator satisfies every row, every row is tight on some generators (so it
// touches the cone, not a loose bound; the centre-of-pressure and yaw rows are facets, the
// friction rows lower-dimensional faces that the paper keeps), and a wrench just outside a
// face violates it.
#include "torq/transcription/contact_wrench_cone_constraint.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace torq {
namespace {

using Wrench = Eigen::Matrix<double, 6, 1>;

/// The edges of the cone: a unit-normal force on one edge of a corner's friction pyramid,
/// as a wrench at the sole's centre (m = p x f).
std::vector<Wrench> cone_generators(double mu, double X, double Y) {
  std::vector<Wrench> generators;
  for (double x : {X, -X})
    for (double y : {Y, -Y})
      for (const Vector3<double>& edge : {Vector3<double>(mu, 0, 1), Vector3<double>(-mu, 0, 1),
                                          Vector3<double>(0, mu, 1), Vector3<double>(0, -mu, 1)}) {
        Wrench w;
        w << edge, Vector3<double>(x, y, 0).cross(edge);
        generators.push_back(w);
      }
  return generators;
}

struct Sole {
  double mu, X, Y;
};

class ContactWrenchCone : public ::testing::TestWithParam<Sole> {};

TEST_P(ContactWrenchCone, ContainsEveryCornerForceAndEachRowIsAFace) {
  const auto [mu, X, Y] = GetParam();
  const auto A = ContactWrenchConeConstraint::cone_rows(mu, X, Y);
  const std::vector<Wrench> generators = cone_generators(mu, X, Y);
  for (int row = 0; row < A.rows(); ++row) {
    std::vector<Wrench> tight;
    for (const Wrench& g : generators) {
      const double value = A.row(row).dot(g);
      EXPECT_LE(value, 1e-12) << "row " << row << " cuts off a corner force";
      if (std::abs(value) < 1e-12) tight.push_back(g);
    }
    Eigen::Matrix<double, 6, Eigen::Dynamic> span(6, tight.size());
    for (std::size_t i = 0; i < tight.size(); ++i) span.col(i) = tight[i];
    const long dimension = tight.empty() ? 0 : Eigen::FullPivLU<MatrixX<double>>(span).rank();
    // A facet of a cone in R^6 holds five independent edges; the friction rows (0-3) touch
    // the cone along the four corners' edges of one side of their pyramids.
    EXPECT_EQ(dimension, row < 4 ? 3 : 5) << "row " << row;
  }
}

TEST_P(ContactWrenchCone, RandomCombinationsOfCornerForcesAreInside) {
  const auto [mu, X, Y] = GetParam();
  const auto A = ContactWrenchConeConstraint::cone_rows(mu, X, Y);
  const std::vector<Wrench> generators = cone_generators(mu, X, Y);
  std::srand(3);
  for (int trial = 0; trial < 200; ++trial) {
    Wrench w = Wrench::Zero();
    for (const Wrench& g : generators) w += (0.5 + 0.5 * Eigen::VectorXd::Random(1)[0]) * g;
    EXPECT_LE((A * w).maxCoeff(), 1e-12);
  }
}

TEST_P(ContactWrenchCone, WrenchesBeyondTheSoleOrTheFrictionAreOutside) {
  const auto [mu, X, Y] = GetParam();
  const auto A = ContactWrenchConeConstraint::cone_rows(mu, X, Y);
  const double fz = 100;
  auto outside = [&](Wrench w) { return (A * w).maxCoeff() > 1e-9; };
  Wrench w = Wrench::Zero();
  w[2] = fz;
  EXPECT_FALSE(outside(w));
  // Centre of pressure just beyond the sole's edge along x: m_y = -x f_z.
  w[4] = -1.01 * X * fz;
  EXPECT_TRUE(outside(w));
  w[4] = -0.99 * X * fz;
  EXPECT_FALSE(outside(w));
  // ... and along y: m_x = y f_z.
  w[4] = 0;
  w[3] = 1.01 * Y * fz;
  EXPECT_TRUE(outside(w));
  w[3] = 0;
  // Tangential force beyond the pyramid.
  w[0] = 1.01 * mu * fz;
  EXPECT_TRUE(outside(w));
  w[0] = 0;
  // The largest yaw torque of a pure normal force: mu (X + Y) f_z, from tangential corner
  // forces turning the same way.
  w[5] = 0.99 * mu * (X + Y) * fz;
  EXPECT_FALSE(outside(w));
  w[5] = 1.01 * mu * (X + Y) * fz;
  EXPECT_TRUE(outside(w));
  w[5] = -1.01 * mu * (X + Y) * fz;
  EXPECT_TRUE(outside(w));
  // Pulling is outside.
  w = Wrench::Zero();
  w[2] = -1;
  EXPECT_TRUE(outside(w));
}

INSTANTIATE_TEST_SUITE_P(Soles, ContactWrenchCone,
                         ::testing::Values(Sole{0.7, 0.1, 0.05}, Sole{0.3, 0.12, 0.07},
                                           Sole{1.0, 0.05, 0.05}));

}  // namespace
}  // namespace torq
