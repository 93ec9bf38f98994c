#pragma once
// Fixed-size Eigen aliases shared by every layer. Every type is generic over the scalar so
// that the algorithms run with double and with automatic-differentiation scalars alike.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <type_traits>

// torq's ABI (CMakeLists.txt says why): a program that allocates or frees torq's matrices
// must configure Eigen as torq does, whatever its instruction set. find_package(torq) and
// the target torq::torq add these definitions; other builds pass them by hand.
#if EIGEN_MAX_ALIGN_BYTES != 16 || EIGEN_MALLOC_ALREADY_ALIGNED != 0
#error "torq needs -DEIGEN_MAX_ALIGN_BYTES=16 -DEIGEN_MALLOC_ALREADY_ALIGNED=0 (README.md, Library)"
#endif

namespace torq {

template <typename S>
using Vector3 = Eigen::Matrix<S, 3, 1>;
template <typename S>
using Vector6 = Eigen::Matrix<S, 6, 1>;
template <typename S>
using Matrix3 = Eigen::Matrix<S, 3, 3>;
template <typename S>
using Matrix6 = Eigen::Matrix<S, 6, 6>;
template <typename S>
using VectorX = Eigen::Matrix<S, Eigen::Dynamic, 1>;
template <typename S>
using MatrixX = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
template <typename S>
using Matrix6X = Eigen::Matrix<S, 6, Eigen::Dynamic>;
template <typename S>
using Matrix3X = Eigen::Matrix<S, 3, Eigen::Dynamic>;

/// Read-only view of a vector: accepts vectors and contiguous segments without a copy. The
/// scalar is not deduced from it (type_identity), so calls deduce S from the model alone.
template <typename S>
using ConstVectorRef = Eigen::Ref<const VectorX<std::type_identity_t<S>>>;

/// The cross-product matrix: skew(a) * b == a.cross(b).
template <typename S>
Matrix3<S> skew(const Vector3<S>& a) {
  Matrix3<S> m;
  m << S(0), -a.z(), a.y(), a.z(), S(0), -a.x(), -a.y(), a.x(), S(0);
  return m;
}

}  // namespace torq
