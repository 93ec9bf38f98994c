#pragma once
// Forward-mode automatic differentiation: a dual number carries a value and its derivatives
// along N directions at once. torq's algorithms are generic over the scalar, so running a
// first-order derivative routine with Dual<N> gives exact second derivatives (used for the
// Hessian of the Lagrangian), with no finite differences.
#include <Eigen/Core>
#include <cmath>

// Always inlined: the Hessians run these on every entry of every spatial product, deep in
// routines so large that GCC's inlining limits stop inlining them there. Out of line, each
// product returns its 80 bytes through memory and the next one loads them back before the
// stores have completed: measured on an AMD EPYC (Zen 3), the ANYmal's inverse-dynamics
// Hessian took 120 us, with half of it in operator* on that load (README, "Speed").
#if defined(__GNUC__)
#define TORQ_DUAL_INLINE __attribute__((always_inline)) inline
#else
#define TORQ_DUAL_INLINE inline
#endif

namespace torq {

template <int N>
struct Dual {
  using Gradient = Eigen::Matrix<double, N, 1>;
  double value = 0.0;
  Gradient grad = Gradient::Zero();

  Dual() = default;
  TORQ_DUAL_INLINE Dual(double v) : value(v) {}  // NOLINT: constants convert implicitly
  TORQ_DUAL_INLINE Dual(double v, const Gradient& g) : value(v), grad(g) {}

  /// The gradient left uninitialized, for the operators below that write every entry.
  struct Uninitialized {};
  TORQ_DUAL_INLINE Dual(double v, Uninitialized) : value(v), grad() {}

  // Plain loops over the N entries rather than Eigen expressions: Eigen's assignment loops
  // are functions GCC stops inlining in these large routines (see TORQ_DUAL_INLINE), and a
  // loop of N fused multiply-adds vectorizes as well.
  TORQ_DUAL_INLINE Dual& operator+=(const Dual& o) {
    value += o.value;
    for (int k = 0; k < N; ++k) grad[k] += o.grad[k];
    return *this;
  }
  TORQ_DUAL_INLINE Dual& operator-=(const Dual& o) {
    value -= o.value;
    for (int k = 0; k < N; ++k) grad[k] -= o.grad[k];
    return *this;
  }
  TORQ_DUAL_INLINE Dual& operator*=(const Dual& o) {
    for (int k = 0; k < N; ++k) grad[k] = grad[k] * o.value + o.grad[k] * value;
    value *= o.value;
    return *this;
  }
  TORQ_DUAL_INLINE Dual& operator/=(const Dual& o) {
    const double inv = 1.0 / o.value;
    const double ratio = value * inv;
    for (int k = 0; k < N; ++k) grad[k] = (grad[k] - o.grad[k] * ratio) * inv;
    value *= inv;
    return *this;
  }
  /// {value, grad * factor}
  TORQ_DUAL_INLINE static Dual scaled(double value, const Dual& a, double factor) {
    Dual r(value, Uninitialized{});
    for (int k = 0; k < N; ++k) r.grad[k] = a.grad[k] * factor;
    return r;
  }
};

template <int N>
TORQ_DUAL_INLINE Dual<N> operator-(const Dual<N>& a) {
  return Dual<N>::scaled(-a.value, a, -1.0);
}
// Operands by reference and results built in place: a Dual taken by value is copied in
// 16-byte moves (its alignment), which the loops below then read in 32-byte loads that
// cannot be forwarded from those stores (a stall of tens of cycles per operation on an AMD
// EPYC, Zen 3: half of a Hessian's time).
template <int N>
TORQ_DUAL_INLINE Dual<N> operator+(const Dual<N>& a, const Dual<N>& b) {
  Dual<N> r(a.value + b.value, typename Dual<N>::Uninitialized{});
  for (int k = 0; k < N; ++k) r.grad[k] = a.grad[k] + b.grad[k];
  return r;
}
template <int N>
TORQ_DUAL_INLINE Dual<N> operator-(const Dual<N>& a, const Dual<N>& b) {
  Dual<N> r(a.value - b.value, typename Dual<N>::Uninitialized{});
  for (int k = 0; k < N; ++k) r.grad[k] = a.grad[k] - b.grad[k];
  return r;
}
template <int N>
TORQ_DUAL_INLINE Dual<N> operator*(const Dual<N>& a, const Dual<N>& b) {
  Dual<N> r(a.value * b.value, typename Dual<N>::Uninitialized{});
  for (int k = 0; k < N; ++k) r.grad[k] = a.grad[k] * b.value + b.grad[k] * a.value;
  return r;
}
template <int N>
TORQ_DUAL_INLINE Dual<N> operator/(const Dual<N>& a, const Dual<N>& b) {
  const double inv = 1.0 / b.value;
  const double ratio = a.value * inv;
  Dual<N> r(ratio, typename Dual<N>::Uninitialized{});
  for (int k = 0; k < N; ++k) r.grad[k] = (a.grad[k] - b.grad[k] * ratio) * inv;
  return r;
}
template <int N>
TORQ_DUAL_INLINE Dual<N> operator+(const Dual<N>& a, double b) {
  return Dual<N>::scaled(a.value + b, a, 1.0);
}
template <int N>
TORQ_DUAL_INLINE Dual<N> operator+(double b, const Dual<N>& a) {
  return Dual<N>::scaled(a.value + b, a, 1.0);
}
template <int N>
TORQ_DUAL_INLINE Dual<N> operator-(const Dual<N>& a, double b) {
  return Dual<N>::scaled(a.value - b, a, 1.0);
}
template <int N>
TORQ_DUAL_INLINE Dual<N> operator-(double b, const Dual<N>& a) {
  return Dual<N>::scaled(b - a.value, a, -1.0);
}
template <int N>
TORQ_DUAL_INLINE Dual<N> operator*(const Dual<N>& a, double b) {
  return Dual<N>::scaled(a.value * b, a, b);
}
template <int N>
TORQ_DUAL_INLINE Dual<N> operator*(double b, const Dual<N>& a) {
  return Dual<N>::scaled(a.value * b, a, b);
}
template <int N>
TORQ_DUAL_INLINE Dual<N> operator/(const Dual<N>& a, double b) {
  const double inv = 1.0 / b;
  return Dual<N>::scaled(a.value * inv, a, inv);
}
template <int N>
TORQ_DUAL_INLINE Dual<N> operator/(double b, const Dual<N>& a) {
  const double inv = 1.0 / a.value;
  return Dual<N>::scaled(b * inv, a, -b * inv * inv);
}

// Comparisons look at values only: branches follow the value, as in the double code.
#define TORQ_DUAL_COMPARISON(op)                         \
  template <int N>                                       \
  bool operator op(const Dual<N>& a, const Dual<N>& b) { \
    return a.value op b.value;                           \
  }                                                      \
  template <int N>                                       \
  bool operator op(const Dual<N>& a, double b) {         \
    return a.value op b;                                 \
  }                                                      \
  template <int N>                                       \
  bool operator op(double a, const Dual<N>& b) {         \
    return a op b.value;                                 \
  }
TORQ_DUAL_COMPARISON(<)
TORQ_DUAL_COMPARISON(>)
TORQ_DUAL_COMPARISON(<=)
TORQ_DUAL_COMPARISON(>=)
TORQ_DUAL_COMPARISON(==)
TORQ_DUAL_COMPARISON(!=)
#undef TORQ_DUAL_COMPARISON

template <int N>
TORQ_DUAL_INLINE Dual<N> sin(const Dual<N>& a) {
  return Dual<N>::scaled(std::sin(a.value), a, std::cos(a.value));
}
template <int N>
TORQ_DUAL_INLINE Dual<N> cos(const Dual<N>& a) {
  return Dual<N>::scaled(std::cos(a.value), a, -std::sin(a.value));
}
template <int N>
TORQ_DUAL_INLINE Dual<N> sqrt(const Dual<N>& a) {
  const double r = std::sqrt(a.value);
  return Dual<N>::scaled(r, a, r > 0 ? 0.5 / r : 0.0);
}
template <int N>
TORQ_DUAL_INLINE Dual<N> acos(const Dual<N>& a) {
  return Dual<N>::scaled(std::acos(a.value), a, -1.0 / std::sqrt(1.0 - a.value * a.value));
}
template <int N>
TORQ_DUAL_INLINE Dual<N> abs(const Dual<N>& a) {
  return a.value < 0 ? -a : a;
}
template <int N>
bool isfinite(const Dual<N>& a) {
  return std::isfinite(a.value) && a.grad.allFinite();
}

/// A vector of duals seeded so that entry `first + k` has unit derivative along direction
/// k (for k < count), and every other entry none.
template <int N>
Eigen::Matrix<Dual<N>, Eigen::Dynamic, 1> seed_directions(const Eigen::VectorXd& x, int first,
                                                          int count) {
  Eigen::Matrix<Dual<N>, Eigen::Dynamic, 1> out(x.size());
  for (int i = 0; i < x.size(); ++i) {
    out[i] = Dual<N>(x[i]);
    const int k = i - first;
    if (k >= 0 && k < count) out[i].grad[k] = 1.0;
  }
  return out;
}

}  // namespace torq

namespace Eigen {
template <int N>
struct NumTraits<torq::Dual<N>> : NumTraits<double> {
  using Real = torq::Dual<N>;
  using NonInteger = torq::Dual<N>;
  using Nested = torq::Dual<N>;
  using Literal = double;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 1 + N,
    AddCost = 1 + N,
    MulCost = 1 + 2 * N,
  };
};
}  // namespace Eigen
