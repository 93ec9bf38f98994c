#pragma once
// Forward-mode automatic differentiation: a dual number carries a value and its derivatives
// along N directions at once. torq's algorithms are generic over the scalar, so running a
// first-order derivative routine with Dual<N> gives exact second derivatives (used for the
// Hessian of the Lagrangian), with no finite differences.
#include <Eigen/Core>
#include <cmath>

namespace torq {

template <int N>
struct Dual {
  using Gradient = Eigen::Matrix<double, N, 1>;
  double value = 0.0;
  Gradient grad = Gradient::Zero();

  Dual() = default;
  Dual(double v) : value(v) {}  // NOLINT: constants convert implicitly, as doubles do
  Dual(double v, const Gradient& g) : value(v), grad(g) {}

  Dual& operator+=(const Dual& o) {
    value += o.value;
    grad += o.grad;
    return *this;
  }
  Dual& operator-=(const Dual& o) {
    value -= o.value;
    grad -= o.grad;
    return *this;
  }
  Dual& operator*=(const Dual& o) {
    grad = grad * o.value + o.grad * value;
    value *= o.value;
    return *this;
  }
  Dual& operator/=(const Dual& o) {
    const double inv = 1.0 / o.value;
    grad = (grad - o.grad * (value * inv)) * inv;
    value *= inv;
    return *this;
  }
};

template <int N>
Dual<N> operator-(const Dual<N>& a) {
  return {-a.value, -a.grad};
}
template <int N>
Dual<N> operator+(Dual<N> a, const Dual<N>& b) {
  return a += b;
}
template <int N>
Dual<N> operator-(Dual<N> a, const Dual<N>& b) {
  return a -= b;
}
template <int N>
Dual<N> operator*(const Dual<N>& a, const Dual<N>& b) {
  return {a.value * b.value, a.grad * b.value + b.grad * a.value};
}
template <int N>
Dual<N> operator/(Dual<N> a, const Dual<N>& b) {
  return a /= b;
}
template <int N>
Dual<N> operator+(Dual<N> a, double b) {
  a.value += b;
  return a;
}
template <int N>
Dual<N> operator+(double b, Dual<N> a) {
  a.value += b;
  return a;
}
template <int N>
Dual<N> operator-(Dual<N> a, double b) {
  a.value -= b;
  return a;
}
template <int N>
Dual<N> operator-(double b, const Dual<N>& a) {
  return {b - a.value, -a.grad};
}
template <int N>
Dual<N> operator*(const Dual<N>& a, double b) {
  return {a.value * b, a.grad * b};
}
template <int N>
Dual<N> operator*(double b, const Dual<N>& a) {
  return {a.value * b, a.grad * b};
}
template <int N>
Dual<N> operator/(const Dual<N>& a, double b) {
  return {a.value / b, a.grad / b};
}
template <int N>
Dual<N> operator/(double b, const Dual<N>& a) {
  const double inv = 1.0 / a.value;
  return {b * inv, a.grad * (-b * inv * inv)};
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
Dual<N> sin(const Dual<N>& a) {
  return {std::sin(a.value), a.grad * std::cos(a.value)};
}
template <int N>
Dual<N> cos(const Dual<N>& a) {
  return {std::cos(a.value), a.grad * -std::sin(a.value)};
}
template <int N>
Dual<N> sqrt(const Dual<N>& a) {
  const double r = std::sqrt(a.value);
  return {r, a.grad * (r > 0 ? 0.5 / r : 0.0)};
}
template <int N>
Dual<N> acos(const Dual<N>& a) {
  return {std::acos(a.value), a.grad * (-1.0 / std::sqrt(1.0 - a.value * a.value))};
}
template <int N>
Dual<N> abs(const Dual<N>& a) {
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
