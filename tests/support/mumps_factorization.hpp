#pragma once
// MUMPS (sequential, Debian's libmumps-seq) on a symmetric matrix given as triplets: the
// reference factorization that torq's knot-structured KKT solver is checked and timed against,
// with the options Ipopt 3.11 gives it (pivot tolerance 1e-6, automatic ordering and scaling,
// workspace 1000 % over the estimate). Header-only: the tests and the benchmarks use it.
#include <dmumps_c.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace torq::test {

class MumpsFactorization {
 public:
  /// Analyses the pattern (0-based triplets, either triangle, duplicates summed).
  MumpsFactorization(int dimension, const std::vector<int>& rows, const std::vector<int>& columns)
      : rows_(rows.size()), columns_(columns.size()) {
    for (std::size_t e = 0; e < rows.size(); ++e) {
      rows_[e] = rows[e] + 1;
      columns_[e] = columns[e] + 1;
    }
    id_.job = -1;
    id_.par = 1;
    id_.sym = 2;  // general symmetric (indefinite)
    id_.comm_fortran = -987654;
    dmumps_c(&id_);
    id_.icntl[0] = id_.icntl[1] = id_.icntl[2] = -1;  // no output
    id_.icntl[3] = 0;
    id_.icntl[5] = 7;   // permutation to a zero-free diagonal: automatic
    id_.icntl[6] = 7;   // ordering: automatic
    id_.icntl[7] = 77;  // scaling: automatic
    id_.icntl[9] = 0;   // no iterative refinement (Ipopt refines itself)
    id_.icntl[12] = 1;  // no ScaLAPACK on the root
    id_.icntl[13] = 1000;
    id_.cntl[0] = 1e-6;  // pivot tolerance
    id_.n = dimension;
    id_.nnz = static_cast<int>(rows_.size());
    id_.irn = rows_.data();
    id_.jcn = columns_.data();
    values_.assign(rows_.size(), 0.0);
    id_.a = values_.data();
    id_.job = 1;
    dmumps_c(&id_);
    if (id_.infog[0] < 0)
      throw std::runtime_error("MUMPS analysis: INFOG(1) = " + std::to_string(id_.infog[0]));
  }
  ~MumpsFactorization() {
    id_.job = -2;
    dmumps_c(&id_);
  }
  MumpsFactorization(const MumpsFactorization&) = delete;
  MumpsFactorization& operator=(const MumpsFactorization&) = delete;

  /// Factorizes; false if MUMPS fails (e.g. a singular matrix).
  bool factorize(const double* values) {
    values_.assign(values, values + values_.size());
    id_.a = values_.data();
    id_.job = 2;
    dmumps_c(&id_);
    return id_.infog[0] >= 0;
  }
  /// Negative pivots of the last factorization (INFOG(12)): its negative eigenvalues.
  int negative_eigenvalues() const { return id_.infog[11]; }
  /// Entries of the factor (INFOG(29)).
  long factor_entries() const { return id_.infog[28]; }
  void solve(double* rhs) {
    id_.rhs = rhs;
    id_.job = 3;
    dmumps_c(&id_);
  }

 private:
  DMUMPS_STRUC_C id_{};
  std::vector<int> rows_, columns_;
  std::vector<double> values_;
};

}  // namespace torq::test
