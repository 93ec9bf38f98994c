#include "front_ldlt.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <utility>

namespace torq::detail {

void FrontFactorization::reserve(int dimension) {
  order.resize(dimension);
  size.resize(dimension);
  inverse_diagonal.resize(dimension);
  inverse_off.resize(dimension);
  work.resize(dimension, 2);
}

namespace {

constexpr double kNegligible = 1e-13;
constexpr double kCancellation = 1e-12;

// Swaps positions i and j of the symmetric matrix: rows over every column (the eliminated
// columns carry L's rows along) and columns over the trailing rows.
void swap_positions(Eigen::Ref<Eigen::MatrixXd> a, int i, int j, int from, FrontFactorization& f) {
  if (i == j) return;
  a.row(i).swap(a.row(j));
  const int n = static_cast<int>(a.rows());
  a.col(i).tail(n - from).swap(a.col(j).tail(n - from));
  std::swap(f.order[i], f.order[j]);
}

// Largest |a(i, c)| over rows i in [from, n) other than those in `skip`.
double column_max(const Eigen::Ref<Eigen::MatrixXd>& a, int c, int from, int skip0, int skip1) {
  const int n = static_cast<int>(a.rows());
  double largest = 0;
  const double* column = a.col(c).data();
  for (int i = from; i < n; ++i)
    if (i != skip0 && i != skip1) largest = std::max(largest, std::abs(column[i]));
  return largest;
}

// The pivots update the fully summed columns as they are taken (the threshold test needs
// them whole), but the trailing block, which no pivot is chosen from, only once at the end:
// T -= L_T D L_T^T as one matrix product (BLAS-3) instead of one rank-1 or rank-2 update per
// pivot; then the rows of the delayed positions over the trailing columns, left as they
// were, are made the transpose of their columns again.
void update_trailing(Eigen::Ref<Eigen::MatrixXd> a, int fully_summed, FrontFactorization& f) {
  const int n = static_cast<int>(a.rows()), e = f.eliminated, t = n - fully_summed;
  if (t > 0 && e > 0) {
    const auto l = a.block(fully_summed, 0, t, e);
    if (f.scaled.rows() < t || f.scaled.cols() < e)
      f.scaled.resize(std::max<int>(t, f.scaled.rows()), std::max<int>(e, f.scaled.cols()));
    auto c = f.scaled.topLeftCorner(t, e);  // L_T D: the columns before their scaling
    for (int p = 0; p < e;) {
      if (f.size[p] == 1) {
        c.col(p) = l.col(p) / f.inverse_diagonal[p];
        ++p;
      } else {
        Eigen::Matrix2d inverse;
        inverse << f.inverse_diagonal[p], f.inverse_off[p], f.inverse_off[p],
            f.inverse_diagonal[p + 1];
        c.middleCols<2>(p).noalias() = l.middleCols<2>(p) * inverse.inverse();
        p += 2;
      }
    }
    a.bottomRightCorner(t, t).noalias() -= c * l.transpose();
  }
  if (t > 0 && fully_summed > e)
    a.block(e, fully_summed, fully_summed - e, t) =
        a.block(fully_summed, e, t, fully_summed - e).transpose();
}

}  // namespace

void partial_ldlt(Eigen::Ref<Eigen::MatrixXd> a, int fully_summed, double threshold, bool force,
                  FrontFactorization& f) {
  const int n = static_cast<int>(a.rows());
  for (int i = 0; i < n; ++i) f.order[i] = i;
  f.eliminated = 0;
  f.positive = f.negative = 0;
  const double scale = std::max(a.cwiseAbs().maxCoeff(), 1e-300);
  // Entries this small against the front's largest are rounding errors of cancelled ones (a
  // dependent row eliminated against its twin): never pivots.
  const double negligible = kNegligible * scale;
  f.smallest_pivot = 1;
  int p = 0;
  while (p < fully_summed) {
    // The first candidate that passes the threshold test (a 1 x 1 pivot, or a 2 x 2 with the
    // largest entry of its column among the fully summed positions).
    int chosen = -1, partner = -1;
    for (int c = p; c < fully_summed && chosen < 0; ++c) {
      const double diagonal = std::abs(a(c, c));
      const double gamma = column_max(a, c, p, c, -1);
      if (diagonal > negligible && diagonal >= threshold * gamma) {
        chosen = c;
        break;
      }
      int r = -1;
      double best = 0;
      for (int i = p; i < fully_summed; ++i)
        if (i != c && std::abs(a(i, c)) > best) {
          best = std::abs(a(i, c));
          r = i;
        }
      if (r < 0 || !(best > negligible)) continue;
      const double acc = a(c, c), arr = a(r, r), acr = a(r, c);
      const double det = acc * arr - acr * acr;
      // A determinant lost to cancellation (relative to its two products) is no pivot; its
      // size against the front's largest entry is not the test: a pure-state row couples to
      // the controls by h^2 M^-1 while a bound's barrier term puts 1e8 on the diagonal.
      if (!(std::abs(det) > kCancellation * (std::abs(acc * arr) + acr * acr))) continue;
      const double gc = column_max(a, c, p, c, r), gr = column_max(a, r, p, c, r);
      const double bound = std::abs(det) / threshold;
      if (std::abs(arr) * gc + std::abs(acr) * gr <= bound &&
          std::abs(acr) * gc + std::abs(acc) * gr <= bound) {
        chosen = c;
        partner = r;
      }
    }
    if (chosen < 0) {
      if (!force) break;
      // Nothing to delay to: the largest diagonal entry, else the largest off-diagonal pair.
      double best = 0;
      for (int c = p; c < fully_summed; ++c)
        if (std::abs(a(c, c)) > best) {
          best = std::abs(a(c, c));
          chosen = c;
        }
      if (best <= negligible) {
        double pair = 0;
        for (int c = p; c < fully_summed; ++c)
          for (int i = c + 1; i < fully_summed; ++i)
            if (std::abs(a(i, c)) > pair) {
              pair = std::abs(a(i, c));
              chosen = c;
              partner = i;
            }
        if (pair <= negligible) break;  // nothing but rounding errors left: singular
      }
      if (chosen < 0) break;  // no entry compares with the scale (a NaN): singular
    }
    const int m = n - p;
    if (partner < 0) {
      swap_positions(a, p, chosen, p, f);
      const double d = a(p, p);
      f.smallest_pivot = std::min(f.smallest_pivot, std::abs(d) / scale);
      (d > 0 ? f.positive : f.negative)++;
      f.size[p] = 1;
      f.inverse_diagonal[p] = 1 / d;
      auto column = a.col(p).tail(m - 1);
      // Update of the fully summed columns with the unscaled column, then L = C / d.
      a.block(p + 1, p + 1, m - 1, fully_summed - p - 1).noalias() -=
          (column / d) * column.head(fully_summed - p - 1).transpose();
      column /= d;
      ++p;
    } else {
      swap_positions(a, p, chosen, p, f);
      if (partner == p) partner = chosen;  // the partner was at p and moved to chosen
      swap_positions(a, p + 1, partner, p, f);
      const double x = a(p, p), y = a(p + 1, p), z = a(p + 1, p + 1);
      const double det = x * z - y * y;
      f.smallest_pivot = std::min(
          f.smallest_pivot, std::abs(det) / (std::abs(x) + std::abs(z) + std::abs(y)) / scale);
      if (det < 0) {
        ++f.positive;
        ++f.negative;
      } else {
        (x + z > 0 ? f.positive : f.negative) += 2;
      }
      f.size[p] = 2;
      f.size[p + 1] = 0;
      f.inverse_diagonal[p] = z / det;
      f.inverse_diagonal[p + 1] = x / det;
      f.inverse_off[p] = -y / det;
      auto c2 = a.block(p + 2, p, m - 2, 2);
      Eigen::Matrix2d dinv;
      dinv << z / det, -y / det, -y / det, x / det;
      auto l2 = f.work.topRows(m - 2);
      l2.noalias() = c2 * dinv;
      a.block(p + 2, p + 2, m - 2, fully_summed - p - 2).noalias() -=
          l2 * c2.topRows(fully_summed - p - 2).transpose();
      c2 = l2;
      p += 2;
    }
  }
  f.eliminated = p;
  update_trailing(a, fully_summed, f);
}

void front_forward(const Eigen::Ref<const Eigen::MatrixXd>& a, const FrontFactorization& f,
                   Eigen::Ref<Eigen::VectorXd> y) {
  const int n = static_cast<int>(a.rows());
  for (int p = 0; p < f.eliminated;) {
    if (f.size[p] == 1) {
      y.tail(n - p - 1).noalias() -= a.col(p).tail(n - p - 1) * y[p];
      ++p;
    } else {
      y.tail(n - p - 2).noalias() -= a.block(p + 2, p, n - p - 2, 2) * y.segment<2>(p);
      p += 2;
    }
  }
}

void front_backward(const Eigen::Ref<const Eigen::MatrixXd>& a, const FrontFactorization& f,
                    Eigen::Ref<Eigen::VectorXd> y) {
  const int n = static_cast<int>(a.rows());
  for (int p = f.eliminated - 1; p >= 0;) {
    if (f.size[p] == 1) {
      y[p] = f.inverse_diagonal[p] * y[p] - a.col(p).tail(n - p - 1).dot(y.tail(n - p - 1));
      --p;
    } else {  // p is the second of a 2 x 2 pivot at p - 1
      const int q = p - 1;
      const double y0 = y[q], y1 = y[q + 1];
      double x0 = f.inverse_diagonal[q] * y0 + f.inverse_off[q] * y1;
      double x1 = f.inverse_off[q] * y0 + f.inverse_diagonal[q + 1] * y1;
      x0 -= a.col(q).tail(n - q - 2).dot(y.tail(n - q - 2));
      x1 -= a.col(q + 1).tail(n - q - 2).dot(y.tail(n - q - 2));
      y[q] = x0;
      y[q + 1] = x1;
      p -= 2;
    }
  }
}

}  // namespace torq::detail
