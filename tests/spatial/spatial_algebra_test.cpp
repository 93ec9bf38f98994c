// The spatial operations against their 6x6 matrix definitions (Featherstone 2008, ch. 2).
#include <gtest/gtest.h>

#include <random>

#include "torq/spatial/inertia.hpp"
#include "torq/spatial/mrp.hpp"

namespace torq {
namespace {

struct Rng {
  std::mt19937 gen{11};
  std::uniform_real_distribution<double> unit{-1.0, 1.0};
  double operator()() { return unit(gen); }
  Vector3<double> vec() { return {(*this)(), (*this)(), (*this)()}; }
  SE3<double> se3() { return {rotation_from_mrp<double>(vec() * 0.5), vec()}; }
  Inertia<double> inertia() {
    const Matrix3<double> R = rotation_from_mrp<double>(vec() * 0.5);
    const Vector3<double> d = vec().cwiseAbs() + Vector3<double>::Constant(0.1);
    return {2.0 + (*this)(), vec() * 0.2, R * d.asDiagonal() * R.transpose()};
  }
};

// Motion transform X of aMb acting on [linear; angular].
Matrix6<double> motion_matrix(const SE3<double>& M) {
  Matrix6<double> X = Matrix6<double>::Zero();
  X.topLeftCorner<3, 3>() = M.rotation;
  X.topRightCorner<3, 3>() = skew(M.translation) * M.rotation;
  X.bottomRightCorner<3, 3>() = M.rotation;
  return X;
}

TEST(SpatialAlgebra, TransformsMatchTheirMatrices) {
  Rng rng;
  for (int trial = 0; trial < 20; ++trial) {
    const SE3<double> M = rng.se3();
    const Motion<double> m(rng.vec(), rng.vec());
    const Force<double> f(rng.vec(), rng.vec());
    const Matrix6<double> X = motion_matrix(M);
    const Matrix6<double> X_force = X.inverse().transpose();
    EXPECT_LT((M.act(m).vector() - X * m.vector()).norm(), 1e-13);
    EXPECT_LT((M.act_inverse(m).vector() - X.inverse() * m.vector()).norm(), 1e-12);
    EXPECT_LT((M.act(f).vector() - X_force * f.vector()).norm(), 1e-12);
    EXPECT_LT((M.act_inverse(f).vector() - X.transpose() * f.vector()).norm(), 1e-12);
    // Power is invariant under a change of frame.
    EXPECT_NEAR(M.act(m).dot(M.act(f)), m.dot(f), 1e-12);
  }
}

TEST(SpatialAlgebra, InertiaOperationsMatchTheirMatrices) {
  Rng rng;
  for (int trial = 0; trial < 20; ++trial) {
    const Inertia<double> I = rng.inertia(), J = rng.inertia();
    const SE3<double> M = rng.se3();
    const Motion<double> v(rng.vec(), rng.vec());
    EXPECT_LT(((I * v).vector() - I.matrix() * v.vector()).norm(), 1e-13);
    EXPECT_LT(((I + J).matrix() - (I.matrix() + J.matrix())).norm(), 1e-12);
    const Matrix6<double> X = motion_matrix(M);
    const Matrix6<double> expected = X.inverse().transpose() * I.matrix() * X.inverse();
    EXPECT_LT((I.transformed_by(M).matrix() - expected).norm(), 1e-12);
    EXPECT_LT((transform_inertia_matrix(M, I.matrix()) - expected).norm(), 1e-12);
  }
}

TEST(SpatialAlgebra, CrossProductsAreTheDerivativesOfTransforms) {
  // crf(v) = -crm(v)^T, so that v x* is the dual of v x.
  Rng rng;
  const Motion<double> v(rng.vec(), rng.vec()), m(rng.vec(), rng.vec());
  const Force<double> f(rng.vec(), rng.vec());
  EXPECT_NEAR(v.cross(m).dot(f), -m.dot(v.cross(f)), 1e-13);
}

TEST(SpatialAlgebra, RotationsAboutCoordinateAxesMatchTheGeneralFormula) {
  // The coordinate-axis shortcut (both signs) and the general axis, against Eigen's
  // angle-axis rotation.
  Rng rng;
  const Vector3<double> general = rng.vec().normalized();
  const Vector3<double> axes[] = {Vector3<double>::UnitX(),
                                  Vector3<double>::UnitY(),
                                  Vector3<double>::UnitZ(),
                                  -Vector3<double>::UnitX(),
                                  -Vector3<double>::UnitY(),
                                  -Vector3<double>::UnitZ(),
                                  general};
  const int expected_index[] = {0, 1, 2, 0, 1, 2, -1};
  for (int a = 0; a < 7; ++a) {
    const Vector3<double>& axis = axes[a];
    EXPECT_EQ(coordinate_axis(axis), expected_index[a]);
    const Matrix3<double> P = rng.se3().rotation;
    const double angle = 3 * rng();
    const Matrix3<double> expected = P * Eigen::AngleAxisd(angle, axis).toRotationMatrix();
    Matrix3<double> out;
    multiply_by_rotation_about_axis(P, axis, angle, out);
    EXPECT_LT((out - expected).norm(), 1e-14) << "axis " << axis.transpose();
    EXPECT_LT((rotate_axis(P, axis) - P * axis).norm(), 1e-15) << "axis " << axis.transpose();
  }
}

}  // namespace
}  // namespace torq
