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
}

namespace {

constexpr double kNegligible = 1e-13;
constexpr double kCancellation = 1e-12;
// Pivots per block: the fully summed columns are updated once per this many. 16 against 8,
// 12, 32 and 64 in torq_kkt_bench's pivoted fronts (the ANYmal and TALOS jumps): the
// fastest or within the noise of it on each; 32 and 64 took 26-98 % longer on the fronts
// that delay hundreds of variables (each block's end examines every rejected candidate
// again).
constexpr int kBlock = 16;

}  // namespace

void FrontWork::reserve(int dimension) {
  if (pending.rows() < dimension) pending.resize(dimension, kBlock);
  if (candidate.size() < dimension) candidate.resize(dimension);
  if (partner.size() < dimension) partner.resize(dimension);
  if (pair.rows() < dimension) pair.resize(dimension, 2);
  if (static_cast<int>(rejected.size()) < dimension) rejected.resize(dimension);
}

namespace {

// The pivots of the current block, [first, first + count), whose updates the fully summed
// columns have not received yet: L's columns are in `a`, their unscaled columns (L D) in
// `work.pending` by row.
struct PendingBlock {
  int first = 0, count = 0;
};

// Swaps positions i and j of the symmetric matrix: rows over every column (the eliminated
// columns carry L's rows along, the pending block's unscaled columns too) and columns over
// the trailing rows.
void swap_positions(Eigen::Ref<Eigen::MatrixXd> a, int i, int j, int from, FrontFactorization& f,
                    FrontWork& work, const PendingBlock& block) {
  if (i == j) return;
  a.row(i).swap(a.row(j));
  const int n = static_cast<int>(a.rows());
  a.col(i).tail(n - from).swap(a.col(j).tail(n - from));
  work.pending.row(i).head(block.count).swap(work.pending.row(j).head(block.count));
  std::swap(work.rejected[i], work.rejected[j]);
  std::swap(f.order[i], f.order[j]);
}

// Column c over rows [p, n) as the block's pending pivots leave it: a(p:, c) - L W(c, :)^T.
void current_column(const Eigen::Ref<Eigen::MatrixXd>& a, const FrontWork& work,
                    const PendingBlock& block, int p, int c, Eigen::Ref<Eigen::VectorXd> out) {
  const int m = static_cast<int>(a.rows()) - p;
  out = a.col(c).tail(m);
  if (block.count > 0)
    out.noalias() -=
        a.block(p, block.first, m, block.count) * work.pending.row(c).head(block.count).transpose();
}

// The block's updates of the fully summed columns [p, fully_summed) over rows [p, n), as
// one matrix product; a new block starts at p, with no candidate rejected yet.
void apply_block(Eigen::Ref<Eigen::MatrixXd> a, FrontWork& work, PendingBlock& block, int p,
                 int fully_summed) {
  const int m = static_cast<int>(a.rows()) - p, width = fully_summed - p;
  if (block.count > 0 && width > 0)
    a.block(p, p, m, width).noalias() -= a.block(p, block.first, m, block.count) *
                                         work.pending.block(p, 0, width, block.count).transpose();
  block.first = p;
  block.count = 0;
  std::fill(work.rejected.begin() + p, work.rejected.begin() + std::max(p, fully_summed), 0);
}

// Largest |v(i - p)| over rows i of [p, p + v.size()) other than skip0 and skip1.
double column_max(const Eigen::Ref<const Eigen::VectorXd>& v, int p, int skip0, int skip1) {
  double largest = 0;
  const int m = static_cast<int>(v.size());
  for (int i = 0; i < m; ++i)
    if (i + p != skip0 && i + p != skip1) largest = std::max(largest, std::abs(v[i]));
  return largest;
}

// The pivots update the fully summed columns as they are taken (the threshold test needs
// them whole), but the trailing block, which no pivot is chosen from, only once at the end:
// T -= L_T D L_T^T as one matrix product (BLAS-3) instead of one rank-1 or rank-2 update per
// pivot; then the rows of the delayed positions over the trailing columns, left as they
// were, are made the transpose of their columns again.
void update_trailing(Eigen::Ref<Eigen::MatrixXd> a, int fully_summed, FrontFactorization& f,
                     FrontWork& work) {
  const int n = static_cast<int>(a.rows()), e = f.eliminated, t = n - fully_summed;
  if (t > 0 && e > 0) {
    const auto l = a.block(fully_summed, 0, t, e);
    if (work.scaled.rows() < t || work.scaled.cols() < e)
      work.scaled.resize(std::max<int>(t, work.scaled.rows()),
                         std::max<int>(e, work.scaled.cols()));
    auto c = work.scaled.topLeftCorner(t, e);  // L_T D: the columns before their scaling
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
  FrontWork work;
  partial_ldlt(a, fully_summed, threshold, force, f, work);
}

void partial_ldlt(Eigen::Ref<Eigen::MatrixXd> a, int fully_summed, double threshold, bool force,
                  FrontFactorization& f, FrontWork& work) {
  const int n = static_cast<int>(a.rows());
  if (static_cast<int>(f.order.size()) < n) f.reserve(n);
  work.reserve(n);
  for (int i = 0; i < n; ++i) f.order[i] = i;
  f.eliminated = 0;
  f.positive = f.negative = 0;
  const double scale = std::max(a.cwiseAbs().maxCoeff(), 1e-300);
  // Entries this small against the front's largest are rounding errors of cancelled ones (a
  // dependent row eliminated against its twin): never pivots.
  const double negligible = kNegligible * scale;
  f.smallest_pivot = 1;
  PendingBlock block;
  std::fill(work.rejected.begin(), work.rejected.begin() + n, 0);
  int p = 0;
  while (p < fully_summed) {
    if (block.count + 2 > kBlock) apply_block(a, work, block, p, fully_summed);
    const int m = n - p;
    auto vc = work.candidate.head(m), vr = work.partner.head(m);
    // The first candidate that passes the threshold test (a 1 x 1 pivot, or a 2 x 2 with the
    // largest entry of its column among the fully summed positions), each examined on its
    // up-to-date column.
    int chosen = -1, partner = -1;
    for (int c = p; c < fully_summed && chosen < 0; ++c) {
      if (work.rejected[c]) continue;
      work.rejected[c] = 1;  // unless chosen below
      current_column(a, work, block, p, c, vc);
      const double diagonal = std::abs(vc[c - p]);
      const double gamma = column_max(vc, p, c, -1);
      if (diagonal > negligible && diagonal >= threshold * gamma) {
        chosen = c;
        break;
      }
      int r = -1;
      double best = 0;
      for (int i = p; i < fully_summed; ++i)
        if (i != c && std::abs(vc[i - p]) > best) {
          best = std::abs(vc[i - p]);
          r = i;
        }
      if (r < 0 || !(best > negligible)) continue;
      current_column(a, work, block, p, r, vr);
      const double acc = vc[c - p], arr = vr[r - p], acr = vc[r - p];
      const double det = acc * arr - acr * acr;
      // A determinant lost to cancellation (relative to its two products) is no pivot; its
      // size against the front's largest entry is not the test: a pure-state row couples to
      // the controls by h^2 M^-1 while a bound's barrier term puts 1e8 on the diagonal.
      if (!(std::abs(det) > kCancellation * (std::abs(acc * arr) + acr * acr))) continue;
      const double gc = column_max(vc, p, c, r), gr = column_max(vr, p, c, r);
      const double bound = std::abs(det) / threshold;
      if (std::abs(arr) * gc + std::abs(acr) * gr <= bound &&
          std::abs(acr) * gc + std::abs(acc) * gr <= bound) {
        chosen = c;
        partner = r;
      }
    }
    if (chosen >= 0) work.rejected[chosen] = 0;
    // Nothing passed since the block began: with the block's updates applied, every
    // candidate is examined again before the search ends.
    if (chosen < 0 && block.count > 0) {
      apply_block(a, work, block, p, fully_summed);
      continue;
    }
    bool current = chosen >= 0;  // vc (and vr) hold the chosen pivot's up-to-date column(s)
    if (chosen < 0) {
      if (!force) break;
      // Nothing to delay to: the largest diagonal entry, else the largest off-diagonal pair,
      // over the columns brought up to date.
      apply_block(a, work, block, p, fully_summed);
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
      current = false;
    }
    if (partner < 0) {
      swap_positions(a, p, chosen, p, f, work, block);
      // The chosen column's rows p and chosen swapped with the positions.
      if (current) {
        std::swap(vc[0], vc[chosen - p]);
      } else {
        current_column(a, work, block, p, p, vc);
      }
      a.col(p).tail(m) = vc;
      work.pending.col(block.count).segment(p, m) = vc;
      ++block.count;
      const double d = a(p, p);
      f.smallest_pivot = std::min(f.smallest_pivot, std::abs(d) / scale);
      (d > 0 ? f.positive : f.negative)++;
      f.size[p] = 1;
      f.inverse_diagonal[p] = 1 / d;
      a.col(p).tail(m - 1) /= d;
      ++p;
    } else {
      swap_positions(a, p, chosen, p, f, work, block);
      if (partner == p) partner = chosen;  // the partner was at p and moved to chosen
      swap_positions(a, p + 1, partner, p, f, work, block);
      // The search's columns (c's in vc, r's in vr) with their rows swapped as the
      // positions were; the forced pivot's are brought up to date here.
      if (current) {
        std::swap(vc[0], vc[chosen - p]);
        std::swap(vr[0], vr[chosen - p]);
        std::swap(vc[1], vc[partner - p]);
        std::swap(vr[1], vr[partner - p]);
      } else {
        current_column(a, work, block, p, p, vc);
        current_column(a, work, block, p, p + 1, vr);
      }
      a.col(p).tail(m) = vc;
      a.col(p + 1).tail(m) = vr;
      work.pending.col(block.count).segment(p, m) = vc;
      work.pending.col(block.count + 1).segment(p, m) = vr;
      block.count += 2;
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
      auto l2 = work.pair.topRows(m - 2);
      l2.noalias() = c2 * dinv;
      c2 = l2;
      p += 2;
    }
  }
  apply_block(a, work, block, p, fully_summed);
  f.eliminated = p;
  update_trailing(a, fully_summed, f, work);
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
