#include "householder_qr.hpp"

#include <cmath>
#include <utility>

namespace torq::detail {

int householder_qr(MatrixRef a, double* tau, int* permutation, double* norms, bool pivoting,
                   double tolerance) {
  const int m = static_cast<int>(a.rows()), n = static_cast<int>(a.cols());
  const int steps = std::min(m, n);
  for (int j = 0; j < n; ++j) permutation[j] = j;
  for (int k = 0; k < steps; ++k) {
    if (pivoting) {
      // Exact norms of the remaining columns (no downdating: these blocks are small, and
      // downdated norms lose the accuracy the rank decision needs).
      int best = k;
      for (int j = k; j < n; ++j) {
        norms[j] = a.col(j).tail(m - k).squaredNorm();
        if (norms[j] > norms[best]) best = j;
      }
      if (best != k) {
        a.col(k).swap(a.col(best));
        std::swap(permutation[k], permutation[best]);
      }
      const double norm = std::sqrt(norms[best]);
      if (norm == 0 || norm <= tolerance) return k;
    }
    auto x = a.col(k).tail(m - k);
    // A column already zero below its diagonal takes no reflector (H = I, tau = 0, LAPACK's
    // convention): R keeps its entry with its sign. The link blocks' state columns are such
    // columns (-I's in both formulations' position defects, and in the forward one's velocity
    // defects), so their QR costs nothing there, nor does applying it.
    if (x.tail(m - k - 1).isZero(0)) {
      tau[k] = 0;
      continue;
    }
    const double alpha = x.norm();
    const double x0 = x[0];
    const double beta = x0 > 0 ? -alpha : alpha;
    // v = x - beta e1, scaled so that v[0] = 1; H = I - tau v v^T maps x to beta e1.
    x.tail(m - k - 1) /= (x0 - beta);
    tau[k] = (beta - x0) / beta;
    x[0] = beta;
    if (k + 1 < n) {
      auto v_tail = a.col(k).tail(m - k - 1);
      for (int j = k + 1; j < n; ++j) {
        auto column = a.col(j).tail(m - k);
        double dot = column[0] + v_tail.dot(column.tail(m - k - 1));
        dot *= tau[k];
        column[0] -= dot;
        column.tail(m - k - 1) -= dot * v_tail;
      }
    }
  }
  return steps;
}

}  // namespace torq::detail
