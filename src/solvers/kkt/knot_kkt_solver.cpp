#include "torq/solvers/kkt/knot_kkt_solver.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <utility>

#include "front_ldlt.hpp"
#include "householder_qr.hpp"
#include "torq/common/worker_pool.hpp"

namespace torq {

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// Rows whose block in the stage's controls has a norm below this fraction of the largest
// column of the stage's rows are pure-state rows (in exact arithmetic they are zero there: a
// contact placement depends on q only), and pure-state rows whose state block is as small are
// dependent on the others. Iterative refinement absorbs what the cut leaves.
constexpr double kRankTolerance = 1e-10;
// A link block E whose triangular factor has a diagonal entry below this fraction of its
// largest does not determine the next stage's state: the matrix is singular.
constexpr double kLinkTolerance = 1e-13;
// At most this many delayed variables per variable and row of the stage receiving them: the
// pivoted elimination stops there (a breakdown), since delays that keep growing from front
// to front (pure-state rows that find no pivot among the controls) make each front cost
// O(N^3).
constexpr int kMaxDelayedPerStage = 8;
// With KktBreakdown::Early the fronts stop much earlier, and the automatic elimination hands
// the matrix to the Riccati elimination. Traced on the paper's ANYmal jump, a factorization
// whose delays grow past its stage's own size mostly stops at the cap anyway (865 of 864
// delays, after 370-600 ms), where the Riccati elimination then served in 20 ms. Measured
// with torq's method over the paper's problems and the shipped ANYmal jump, both
// formulations, for caps of 8, 3, 2, 1.5, 1, 0.75, 0.5, 0.25 and 0 (README, the KKT
// solver's section): at 1 every problem solves in as many iterations as at 8 or fewer, in
// 18 % (ANYmal inverse) to 70 % of the factorization time; at 2 and 1.5 the ANYmal inverse
// takes 23 iterations instead of 11, at 0.5 the shipped ANYmal inverse jump 76 instead of
// 20, and at 0 it is not solved in 300 s.
constexpr int kMaxDelayedPerStageEarly = 1;

template <typename M>
void ensure_size(M& m, int rows, int cols) {
  if (m.rows() < rows || m.cols() < cols)
    m.resize(std::max<int>(rows, m.rows()), std::max<int>(cols, m.cols()));
}
void ensure_size(VectorXd& v, int n) {
  if (v.size() < n) v.resize(n);
}
// ensure_size with a quarter's headroom in each dimension that grows, for buffers whose size
// changes from factorization to factorization (the fronts, with their delays), so that they
// are not reallocated each time they grow by a few rows.
void ensure_size_with_headroom(MatrixXd& m, int rows, int cols) {
  if (m.rows() >= rows && m.cols() >= cols) return;
  const auto grown = [](Eigen::Index have, int need) {
    return need <= have ? have : std::max<Eigen::Index>(need, have + have / 4);
  };
  m.resize(grown(m.rows(), rows), grown(m.cols(), cols));
}
// The products and triangular solves of a solve with several right-hand sides, a column
// at a time: Eigen's matrix kernels pack their operands first, which for the few columns of
// a solve costs more than the arithmetic, while the vector kernel finds the matrix in cache
// from the second column on. A pass over the factors for several columns so reads them from
// memory once.
enum class Product { Set, Add, Subtract };
template <typename Result, typename Matrix, typename Columns>
void product(Result&& result, const Matrix& a, const Columns& x, Product how) {
  for (Eigen::Index c = 0; c < x.cols(); ++c) {
    auto out = result.col(c);
    switch (how) {
      case Product::Set:
        out.noalias() = a * x.col(c);
        break;
      case Product::Add:
        out.noalias() += a * x.col(c);
        break;
      case Product::Subtract:
        out.noalias() -= a * x.col(c);
        break;
    }
  }
}
template <typename Triangular, typename Columns>
void solve_in_place(const Triangular& triangular, Columns& b) {
  for (Eigen::Index c = 0; c < b.cols(); ++c) {
    auto column = b.col(c);
    triangular.solveInPlace(column);
  }
}
std::string entry_text(int row, int column) {
  return "entry (" + std::to_string(row) + ", " + std::to_string(column) + ")";
}

}  // namespace

struct KnotKktSolver::Impl {
  struct Stage {
    // --- layout -----------------------------------------------------------------------
    std::vector<int> primal;           // KKT indices: the state S (touched by incoming link
                                       // rows) first, then the controls U
    int n = 0, num_state = 0;          // primal variables, of which state
    std::vector<int> own_rows;         // equality rows of this stage only
    std::vector<int> active_own;       // per factorization: the unregularized ones (kept as rows)
    std::vector<int> condensed_own;    // and the regularized ones (condensed into the Hessian)
    MatrixXd condensed_rhs;            // their right-hand sides, kept for the multipliers
    std::vector<int> link_rows;        // equality rows coupling this stage with the next
    std::vector<int> inequality_rows;  // their multipliers
    std::vector<int> slacks;           // the slack of each inequality row
    int n_max = 0;                     // n plus one auxiliary column per link row

    // --- the matrix's values, scattered by the analysis ---------------------------------
    MatrixXd hessian;        // n x n (the auxiliary controls' is the identity)
    MatrixXd own_jacobian;   // own rows x n_max
    MatrixXd link_jacobian;  // link rows x n_max: in this stage's variables
    MatrixXd link_next;      // link rows x next stage's state: the block E
    MatrixXd cross_hessian;  // n x next stage's state
    bool has_cross_hessian = false;
    // The block of the cross Hessian that the pattern touches (rows and columns ranges):
    // the inverse-dynamics defect couples q_k with v_{k+1} only.
    int cross_row0 = 0, cross_rows = 0, cross_col0 = 0, cross_cols = 0;
    MatrixXd inequality_jacobian;  // inequality rows x n
    VectorXd slack_diagonal, slack_coupling, inequality_regularization;
    VectorXd own_regularization, link_regularization;  // delta_c of each row (positive)

    // --- the factorization ----------------------------------------------------------------
    // Sized for n_ext by reserve_factor_storage() before each factorization, and kept for
    // the solves; what one stage's elimination needs only while it runs is in StageWork.
    int n_ext = 0;             // n plus the active auxiliary columns
    MatrixXd reduced_hessian;  // Hs, then permuted in place
    MatrixXd rows;             // (own + n_ext) x n_ext: [own; deferred in]
    int num_deferred_in = 0, num_rows = 0;
    VectorXd condensed;  // per inequality row: sigma / (c^2 + delta sigma)
    VectorXd row_tau;
    std::vector<int> permutation;  // of the controls
    VectorXd norms;
    int rank = 0;       // of the rows' block in the controls
    MatrixXd range_qr;  // QR of R1^T (controls x rank): T in its upper triangle
    VectorXd range_tau, range_norms;
    std::vector<int> range_permutation;
    MatrixXd range_basis;          // Y = [Yr Z]: controls x controls, orthonormal
    MatrixXd state_map;            // Ms = -Yr T^-T A1_S: controls x num_state
                                   // (Z, the null-space basis, is Y's last nb columns)
    MatrixXd null_hessian;         // Hbb: its Cholesky factor L, or its eigenvectors Q
    MatrixXd null_state;           // L^-1 Hbs, or Q^T Hbs: nb x num_state
    bool null_indefinite = false;  // Hbb = Q diag(lambda) Q^T instead of L L^T
    VectorXd null_inverse_eigenvalues;
    MatrixXd value;  // Vss: num_state x num_state
    // The incoming link rows (the previous stage's link rows), paired with the state.
    MatrixXd link_qr;  // link rows x num_state, Householder QR of E
    VectorXd link_tau;
    MatrixXd state_from_previous;  // F: num_state x previous n_ext
    // (Q_E^T J)'s rows beyond the state's count (link rows - num_state) x previous n_ext,
    // which go on to the previous stage, and whether E has full column rank: both written
    // by pair_links_with_state before the recursion.
    MatrixXd link_rest;
    bool links_determine_state = true;
    std::vector<int> link_permutation;
    VectorXd link_norms;

    // --- solve work: a column per right-hand side solved at once (the pivoted solve: one) ---
    MatrixXd g, b, u0, null_rhs, vs, f, c_link, w, rho, y_rows, deferred_dual, ytmp, link_dual;
    MatrixXd inequality_rhs, slack_rhs;
    MatrixXd inequality_work;  // per inequality row: its share of g, or J w

    // --- the pivoted factorization (a front per stage) ---------------------------------------
    // The front's variables: the controls, the stage's own rows and the variables delayed
    // to it by the next front (fully summed), then the previous stage's primal variables.
    int nf = 0, nd_in = 0;
    MatrixXd front;  // the factor's columns (L below its pivots): front rows x pivots
    detail::FrontFactorization pivots;
    MatrixXd delayed_coupling;         // nd_in x n_max: with this stage's primal variables
    std::vector<char> delayed_is_row;  // per delayed variable: a row's multiplier (or primal)
    VectorXd delayed_rhs, delayed_solution, front_y, gs0;

    // --- the inequality rows' condensation (both eliminations) ---------------------------
    std::vector<int> inequality_columns;  // the stage's columns the rows touch
    VectorXd condensed_root;              // sqrt(condensed)
    MatrixXd inequality_compact;          // the rows on those columns, scaled by the roots
    MatrixXd inequality_gram;             // their Gram matrix
  };

  // What one stage's elimination writes and reads while it runs, shared by the stages
  // (the recursion eliminates one at a time), sized for the largest. Kept per stage, these
  // held 63 of the 170 MB the solver allocated for the ANYmal jump at 100 Hz (which, with
  // matrices sized for the auxiliary columns that regularized link rows rarely need, and
  // the Riccati elimination's where only the pivoted one ran, are now 59 MB). Memory is
  // time: on the machine this was measured on, first touching a 4 KB page costs 14-16 us,
  // so the 170 MB took longer than the solve's first iterations.
  struct StageWork {
    // The cost-to-go of the stage eliminated next, written by the one eliminated before it:
    // each stage reads it (into its reduced Hessian) before it writes the next.
    MatrixXd cost_to_go;
    MatrixXd range_work;       // T^-T A1_S: rank x num_state
    MatrixXd g_state, g_null;  // n_ext x num_state, n_ext x nb
    MatrixXd null_copy;        // Hbb before the factorization
    MatrixXd value_f;          // Vss F: num_state x previous n_ext
    MatrixXd cross_f;          // X F: previous n_ext x previous n_ext
  };

  KktLayout layout;
  int dimension = 0, num_primal = 0, num_dual = 0;
  std::vector<Stage> stages;
  StageWork work;
  std::vector<int> local;  // per KKT index: position in its stage's list of its kind
  // The pattern and the last values, for the residual of iterative refinement.
  std::vector<int> rows, columns;
  std::vector<double> values;
  // Where each entry's value goes: a stage Hessian's entries go to its lower triangle, which
  // each factorization mirrors (a pointer per entry to the upper one too held 8 bytes per
  // entry more, 13 MB for the TALOS jump, and doubled the scatter's writes).
  std::vector<double*> target;
  // Per entry: whether an earlier entry has its target (the barrier diagonal beside the
  // Hessian's, duplicates in Ipopt's triplets), so that it adds to it where the others
  // assign, and the matrix is written in one pass, not cleared first.
  std::vector<std::uint8_t> accumulates;
  KktInertia inertia;
  std::string diagnosis;
  bool factorized = false;
  bool auxiliary_active = false;
  bool recursion_stopped = false;  // a stage could not be eliminated: inertia incomplete
  // set_stop_at_wrong_inertia; whether the factorization running stops so (factorize_once's
  // `stop`: the automatic elimination's confirmations need exact counts); and the rows of the
  // stages the pivoted elimination has taken so far with the link rows into them
  // (factorize_front's bound).
  bool stop_at_wrong_inertia = false;
  bool stopping = false;
  int rows_so_far = 0;
  std::vector<double> reflector_work;  // one row of the widest block a reflector acts on
  // The pairing of each stage's incoming link rows with its state depends on the matrix
  // alone, not on the recursion's cost-to-go: it is done for every stage before the
  // recursion, split over the threads (set_threads), each with its own work space.
  struct LinkWork {
    MatrixXd qtj;  // Q_E^T J: link rows x previous n_ext
    std::vector<double> reflector;
  };
  std::vector<LinkWork> link_work;
  std::unique_ptr<WorkerPool> pool;
  bool links_paired = false;  // for the values of this factorize() call
  void pair_all_links();
  // The front being factorized, shared by the stages: each keeps only its factor's columns
  // (Stage::front). A front is mostly the variables delayed through it (hundreds, against
  // the few dozen it eliminates), so a whole front per stage held the ANYmal's forward jump
  // at 2 GB, and first touching those pages took more time than the factorizations' work.
  MatrixXd front_work;
  detail::FrontWork front_ldlt_work;  // what a front's partial LDL^T works in, shared
  // The variables a front delays to the previous one, among themselves (nd_in x nd_in): read
  // by that front only, before it writes the next.
  MatrixXd delayed_block;
  // The refinement's right-hand sides and residuals (dimension x columns), and per column
  // its scale and last residual measure; the columns still being refined.
  MatrixXd residual, original_rhs;
  std::vector<double> rhs_scale, last_measure;
  std::vector<int> refining;
  int solve_work_columns = 1;  // the columns the solve work is sized for
  void reserve_solve_columns(int columns);

  Impl(const KktLayout& layout_in, std::vector<int> rows_in, std::vector<int> columns_in,
       KktElimination elimination);
  void analyse();
  void reserve_factor_storage();
  /// out += sign K x over the pattern, with the last values (sign 1 or -1, so that a
  /// residual b - K x is formed entry by entry).
  /// For `vectors` x stored one after another, into as many out.
  void accumulate_product(const double* x, double* out, double sign, int vectors) const;
  mutable VectorXd product_half;  // the pattern's second half's share of a product
  KktFactorizationStatus factorize(const double* values_in);
  /// `stop`: end at the first stage that shows a wrong inertia (set_stop_at_wrong_inertia).
  KktFactorizationStatus factorize_once(const double* matrix_values, bool stop);
  KktElimination elimination = KktElimination::Automatic;
  bool pivoted = true;          // the elimination of the last factorization: pivoted, or Riccati
  bool prefer_riccati = false;  // Automatic: try the Riccati elimination first (factorize)
  // Automatic, with prefer_riccati: take the Riccati recursion's wrong inertia without the
  // pivoted fronts, until a factorization succeeds (factorize).
  bool trust_riccati_inertia = false;
  KktBreakdown breakdown = KktBreakdown::Late;
  // Symmetric equilibration (set_equilibration): the eliminations factorize D K D, with D
  // the diagonal that brings every row's largest entry near 1 (Ruiz's iteration), whose
  // inertia is K's (a congruence); `values` keep K for the refinement's residuals.
  bool equilibrate = false;
  VectorXd equilibration;
  std::vector<double> scaled_values;
  void equilibrate_values();
  /// rhs = K^-1 rhs with the last factorization (D (D K D)^-1 D with equilibration), for
  /// `columns` right-hand sides stored one after another.
  void apply_inverse(double* rhs, int columns);
  KktFactorizationStatus condense_inequalities(int k, Eigen::Ref<MatrixXd> H);
  bool pair_links_with_state(int k, LinkWork& w);
  KktFactorizationStatus take_link_pairing(int k);
  void substitute_state(int k, const Eigen::Ref<const MatrixXd>& V, Eigen::Ref<MatrixXd> out);
  // From the stage's primal solution in column `column` of its w, into that column's x.
  static void recover_inequalities(Stage& s, int column, double* x);
  // KktElimination::Riccati
  KktFactorizationStatus factorize_stage(int k);
  void solve_once(double* rhs, int columns);
  // A stage's share of the right-hand sides (both eliminations), from rhs into its work.
  void gather(int k, const double* rhs, int columns);
  // fn(k, part) for every stage k, the stages split over the threads (set_threads) in
  // contiguous ranges, `part` the thread's (for a work space of its own): for the work that
  // each stage does on its own entries alone.
  template <typename Function>
  void for_each_stage(const Function& fn);
  // KktElimination::Pivoted
  KktFactorizationStatus factorize_front(int k);
  void solve_pivoted(double* rhs);  // one right-hand side
};

KnotKktSolver::Impl::Impl(const KktLayout& layout_in, std::vector<int> rows_in,
                          std::vector<int> columns_in, KktElimination elimination)
    : layout(layout_in),
      rows(std::move(rows_in)),
      columns(std::move(columns_in)),
      elimination(elimination),
      pivoted(elimination != KktElimination::Riccati) {
  dimension = static_cast<int>(layout.stage.size());
  if (static_cast<int>(layout.kind.size()) != dimension)
    throw std::invalid_argument("KKT layout: stage and kind differ in size");
  if (rows.size() != columns.size())
    throw std::invalid_argument("KKT pattern: rows and columns differ in size");
  for (int i = 0; i < dimension; ++i)
    if (layout.stage[i] < 0 || layout.stage[i] >= layout.num_stages)
      throw std::invalid_argument("KKT layout: index " + std::to_string(i) + " has stage " +
                                  std::to_string(layout.stage[i]) + ", outside 0.." +
                                  std::to_string(layout.num_stages - 1));
  analyse();
}

void KnotKktSolver::Impl::analyse() {
  const int K = layout.num_stages;
  stages.assign(K, Stage{});
  local.assign(dimension, -1);
  auto kind = [&](int i) { return layout.kind[i]; };
  auto stage = [&](int i) { return layout.stage[i]; };
  for (std::size_t e = 0; e < rows.size(); ++e)
    if (rows[e] < 0 || rows[e] >= dimension || columns[e] < 0 || columns[e] >= dimension)
      throw std::invalid_argument("KKT pattern: " + entry_text(rows[e], columns[e]) +
                                  " is outside the dimension " + std::to_string(dimension));

  // First pass: which equality rows link two stages, which primal variables they touch in
  // the later stage (the state), and which slack belongs to which inequality row.
  std::vector<bool> is_link(dimension, false), is_state(dimension, false);
  std::vector<int> slack_row(dimension, -1);
  for (std::size_t e = 0; e < rows.size(); ++e) {
    int a = rows[e], b = columns[e];
    if (a == b) continue;
    if (kind(a) == KktIndexKind::Primal) std::swap(a, b);  // a: the non-primal, if any
    const KktIndexKind ka = kind(a), kb = kind(b);
    // The message's text, built only for an entry that is rejected.
    const auto where = [&] { return "KKT pattern: " + entry_text(rows[e], columns[e]); };
    if (ka == KktIndexKind::Primal) {
      if (std::abs(stage(a) - stage(b)) > 1)
        throw std::invalid_argument(where() + " couples stages that are not adjacent");
    } else if (kb == KktIndexKind::Primal) {
      const int d = stage(b) - stage(a);
      if (ka == KktIndexKind::EqualityMultiplier && d == 1) {
        is_link[a] = true;
        is_state[b] = true;
      } else if (d != 0) {
        throw std::invalid_argument(where() + ": a row of stage " + std::to_string(stage(a)) +
                                    " depends on a variable of stage " + std::to_string(stage(b)));
      }
      if (ka == KktIndexKind::Slack)
        throw std::invalid_argument(where() + " couples a slack with a primal variable");
    } else {
      if (kb == KktIndexKind::Slack) std::swap(a, b);
      if (kind(a) == KktIndexKind::Slack && kind(b) == KktIndexKind::InequalityMultiplier &&
          stage(a) == stage(b)) {
        if (slack_row[a] >= 0 && slack_row[a] != b)
          throw std::invalid_argument(where() + ": a slack in two inequality rows");
        slack_row[a] = b;
      } else {
        throw std::invalid_argument(where() + " couples two multipliers or slacks");
      }
    }
  }

  // The stages' lists, in the order of the KKT indices (state before controls).
  for (int i = 0; i < dimension; ++i) {
    Stage& s = stages[stage(i)];
    switch (kind(i)) {
      case KktIndexKind::Primal:
        if (is_state[i]) s.primal.push_back(i);
        break;
      case KktIndexKind::EqualityMultiplier:
        (is_link[i] ? s.link_rows : s.own_rows).push_back(i);
        break;
      case KktIndexKind::InequalityMultiplier:
        s.inequality_rows.push_back(i);
        break;
      case KktIndexKind::Slack:
        break;
    }
  }
  std::vector<int> row_of_slack_position(dimension, -1);
  for (int i = 0; i < dimension; ++i) {
    Stage& s = stages[stage(i)];
    if (kind(i) == KktIndexKind::Primal && !is_state[i]) s.primal.push_back(i);
  }
  for (int k = 0; k < K; ++k) {
    Stage& s = stages[k];
    s.num_state = 0;
    for (int i : s.primal) s.num_state += is_state[i] ? 1 : 0;
    s.n = static_cast<int>(s.primal.size());
    for (int p = 0; p < s.n; ++p) local[s.primal[p]] = p;
    for (int r = 0; r < static_cast<int>(s.own_rows.size()); ++r) local[s.own_rows[r]] = r;
    for (int r = 0; r < static_cast<int>(s.link_rows.size()); ++r) local[s.link_rows[r]] = r;
    for (int r = 0; r < static_cast<int>(s.inequality_rows.size()); ++r)
      local[s.inequality_rows[r]] = r;
    s.slacks.assign(s.inequality_rows.size(), -1);
  }
  for (int i = 0; i < dimension; ++i) {
    if (kind(i) != KktIndexKind::Slack) continue;
    if (slack_row[i] < 0)
      throw std::invalid_argument("KKT pattern: slack " + std::to_string(i) +
                                  " is in no inequality row");
    Stage& s = stages[stage(i)];
    int& slot = s.slacks[local[slack_row[i]]];
    if (slot >= 0)
      throw std::invalid_argument("KKT pattern: inequality row " + std::to_string(slack_row[i]) +
                                  " has two slacks");
    slot = i;
    local[i] = local[slack_row[i]];
  }
  for (int k = 0; k < K; ++k)
    for (std::size_t r = 0; r < stages[k].slacks.size(); ++r)
      if (stages[k].slacks[r] < 0)
        throw std::invalid_argument("KKT pattern: inequality row " +
                                    std::to_string(stages[k].inequality_rows[r]) + " has no slack");
  for (int k = 0; k + 1 < K; ++k)
    if (!stages[k].link_rows.empty() &&
        static_cast<int>(stages[k].link_rows.size()) < stages[k + 1].num_state)
      throw std::invalid_argument("KKT pattern: stage " + std::to_string(k) + " has " +
                                  std::to_string(stages[k].link_rows.size()) + " link rows for " +
                                  std::to_string(stages[k + 1].num_state) +
                                  " state variables of the next stage");
  if (!stages.empty() && !stages.back().link_rows.empty())
    throw std::invalid_argument("KKT pattern: the last stage has rows that link to a next one");

  num_primal = num_dual = 0;
  for (int i = 0; i < dimension; ++i)
    (kind(i) == KktIndexKind::Primal || kind(i) == KktIndexKind::Slack ? num_primal : num_dual)++;

  // The matrix's values and the solves' vectors, sized once.
  for (int k = 0; k < K; ++k) {
    Stage& s = stages[k];
    const int own = static_cast<int>(s.own_rows.size());
    const int links = static_cast<int>(s.link_rows.size());
    const int inequalities = static_cast<int>(s.inequality_rows.size());
    const int next_state = k + 1 < K ? stages[k + 1].num_state : 0;
    s.n_max = s.n + links;
    s.hessian.setZero(s.n, s.n);
    s.own_jacobian.setZero(own, s.n_max);
    s.link_jacobian.setZero(links, s.n_max);
    s.link_next.setZero(links, next_state);
    s.cross_hessian.setZero(s.n, next_state);
    s.inequality_jacobian.setZero(inequalities, s.n);
    s.slack_diagonal.setZero(inequalities);
    s.slack_coupling.setZero(inequalities);
    s.inequality_regularization.setZero(inequalities);
    s.own_regularization.setZero(own);
    s.active_own.reserve(own);
    s.condensed_own.reserve(own);
    s.condensed_rhs.setZero(own, 1);
    s.link_regularization.setZero(links);
    // No delayed variables until a front delays some (factorize_front grows it), but as
    // wide as its views.
    s.delayed_coupling.setZero(0, s.n_max);

    // The factorization's matrices are sized by reserve_factor_storage(), for the
    // elimination that uses them; the vectors here, for the largest n_ext.
    s.condensed.setZero(inequalities);
    const int controls_max = s.n_max - s.num_state;
    const int previous_max = k > 0 ? stages[k - 1].n_max : 0;
    s.row_tau.setZero(std::max(1, controls_max));
    s.permutation.assign(std::max(1, controls_max), 0);
    s.norms.setZero(std::max(1, controls_max));
    s.range_tau.setZero(std::max(1, controls_max));
    s.range_norms.setZero(std::max(1, controls_max));
    s.range_permutation.assign(std::max(1, controls_max), 0);
    s.null_inverse_eigenvalues.setZero(controls_max);
    const int in_links = k > 0 ? static_cast<int>(stages[k - 1].link_rows.size()) : 0;
    s.link_tau.setZero(std::max(1, s.num_state));
    s.link_permutation.assign(std::max(1, s.num_state), 0);
    s.link_norms.setZero(std::max(1, s.num_state));

    // Rows deferred to a stage never outnumber its variables (else they are dependent).
    const int rows_max = own + (k + 1 < K ? s.n_max : 0);
    s.g.setZero(s.n_max, 1);
    s.b.setZero(rows_max, 1);
    s.u0.setZero(std::max(controls_max, 1), 1);
    s.null_rhs.setZero(std::max(controls_max, 1), 1);
    s.vs.setZero(s.num_state, 1);
    s.f.setZero(s.num_state, 1);
    s.c_link.setZero(in_links, 1);
    s.w.setZero(s.n_max, 1);
    s.rho.setZero(s.n_max, 1);
    s.y_rows.setZero(rows_max, 1);
    s.deferred_dual.setZero(previous_max + 1, 1);
    s.ytmp.setZero(std::max({rows_max, s.n_max, 1}), 1);
    s.link_dual.setZero(in_links, 1);
    s.inequality_rhs.setZero(inequalities, 1);
    s.slack_rhs.setZero(inequalities, 1);
    s.inequality_work.setZero(inequalities, 1);
  }

  // Second pass: where each entry's value goes.
  target.assign(rows.size(), nullptr);
  for (std::size_t e = 0; e < rows.size(); ++e) {
    int a = rows[e], b = columns[e];
    if (kind(a) == KktIndexKind::Primal && kind(b) != KktIndexKind::Primal) std::swap(a, b);
    Stage& s = stages[stage(a)];
    const KktIndexKind ka = kind(a), kb = kind(b);
    if (a == b) {
      switch (ka) {
        case KktIndexKind::Primal:
          target[e] = &s.hessian(local[a], local[a]);
          break;
        case KktIndexKind::Slack:
          target[e] = &s.slack_diagonal[local[a]];
          break;
        case KktIndexKind::EqualityMultiplier:
          target[e] =
              is_link[a] ? &s.link_regularization[local[a]] : &s.own_regularization[local[a]];
          break;
        case KktIndexKind::InequalityMultiplier:
          target[e] = &s.inequality_regularization[local[a]];
          break;
      }
      continue;
    }
    if (ka == KktIndexKind::Primal) {  // both primal
      if (stage(a) > stage(b)) std::swap(a, b);
      if (stage(a) == stage(b)) {
        target[e] =
            &stages[stage(a)].hessian(std::max(local[a], local[b]), std::min(local[a], local[b]));
      } else {
        if (!is_state[b])
          throw std::invalid_argument("KKT pattern: " + entry_text(rows[e], columns[e]) +
                                      ": the Hessian couples stage " + std::to_string(stage(a)) +
                                      " with a variable of stage " + std::to_string(stage(b)) +
                                      " that no link row touches");
        Stage& sa = stages[stage(a)];
        if (!sa.has_cross_hessian) {
          sa.cross_row0 = local[a];
          sa.cross_col0 = local[b];
          sa.cross_rows = sa.cross_cols = 1;
        }
        const int row_end = std::max(sa.cross_row0 + sa.cross_rows, local[a] + 1);
        const int col_end = std::max(sa.cross_col0 + sa.cross_cols, local[b] + 1);
        sa.cross_row0 = std::min(sa.cross_row0, local[a]);
        sa.cross_col0 = std::min(sa.cross_col0, local[b]);
        sa.cross_rows = row_end - sa.cross_row0;
        sa.cross_cols = col_end - sa.cross_col0;
        sa.has_cross_hessian = true;
        target[e] = &sa.cross_hessian(local[a], local[b]);
      }
      continue;
    }
    if (kb == KktIndexKind::Primal) {
      if (ka == KktIndexKind::EqualityMultiplier) {
        if (!is_link[a])
          target[e] = &s.own_jacobian(local[a], local[b]);
        else if (stage(b) == stage(a))
          target[e] = &s.link_jacobian(local[a], local[b]);
        else
          target[e] = &s.link_next(local[a], local[b]);
      } else {
        target[e] = &s.inequality_jacobian(local[a], local[b]);
      }
      continue;
    }
    // A slack and its inequality row.
    const int row = kind(a) == KktIndexKind::Slack ? b : a;
    target[e] = &stages[stage(row)].slack_coupling[local[row]];
  }
  accumulates.assign(rows.size(), 0);
  for (double* t : target) *t = 0;
  for (std::size_t e = 0; e < rows.size(); ++e) {
    accumulates[e] = *target[e] != 0;
    *target[e] = 1;
  }
  for (double* t : target) *t = 0;
  values.assign(rows.size(), 0.0);
  int widest = 1;
  for (const Stage& s : stages) widest = std::max(widest, s.n_max);
  reflector_work.assign(widest + 1, 0.0);
  link_work.resize(1);
  link_work[0].reflector.assign(widest + 1, 0.0);
  residual.setZero(dimension, 1);
  original_rhs.setZero(dimension, 1);
}

// Automatic: the pivoted elimination, whose threshold pivots keep the inertia and the
// accuracy on the ill-conditioned iterates of the legged robots (where the Riccati
// recursion's updates cancel: residuals of 1e18 and more on the ANYmal's forward-dynamics
// and restoration-phase matrices); where it stops (a row that finds no pivot down to the
// first knot, as the arm's end-effector targets do), the Riccati elimination, if it
// certifies a minimizer's inertia. An uncertified Riccati count is not taken: on the
// matrices where the pivoted elimination stops, it is mostly the cancellation's, and the
// caller's regularization (the answer to a singular matrix) serves the solve better
// (ANYmal jump, 100 Hz, inverse: 16 iterations, against 37 when such counts are taken).
//
// Once the Riccati elimination has served where the pivoted one stopped, the next matrices
// (an interior-point method's next iterates, of the same problem) try it first, and the
// pivoted elimination only where it certifies nothing: where the pivoted fronts stop on one
// iterate they stop on the next too, so trying them first wasted a factorization each time
// (the paper's iiwa circle with torq's method: 1.24 -> 0.73 s of factorizations, the same
// iterates). A matrix the pivoted elimination factorizes again (with any inertia) turns the
// preference back, unless it confirms the Riccati recursion's wrong inertia: then the
// recursion's counts stand (no pivoted fronts) for the next matrices until one succeeds,
// which in an interior-point method are the same matrix with a larger delta_w, whose
// pivoted fronts only confirmed the count again at ten times the recursion's cost (the
// paper's ANYmal jump: 90, 93 and 283 ms against 28). Not after pivoted fronts that could
// not pair rows down to the first knot (the iiwa's targets): there the recursion's counts
// were wrong, and taking them made the iiwa circle end restoration_failed.
KktFactorizationStatus KnotKktSolver::Impl::factorize(const double* values_in) {
  // A NaN or an infinity has no inertia: no elimination is tried on it (the threshold
  // tests compare false with a NaN, and a front's pivot search then found no position).
  for (std::size_t e = 0; e < rows.size(); ++e)
    if (!std::isfinite(values_in[e])) {
      factorized = false;
      inertia = {};
      diagnosis = entry_text(rows[e], columns[e]) + " is not finite";
      return KktFactorizationStatus::Singular;
    }
  if (values_in != values.data()) std::copy(values_in, values_in + rows.size(), values.begin());
  links_paired = false;
  if (equilibrate) {
    equilibrate_values();
    values_in = scaled_values.data();
  } else {
    values_in = values.data();
  }
  const bool stop = stop_at_wrong_inertia;
  if (elimination != KktElimination::Automatic) return factorize_once(values_in, stop);
  if (prefer_riccati) {
    // Whether the recursion's wrong inertia is trusted is decided on exact counts (its own
    // against the pivoted fronts'); only a trusted recursion stops at its verdict.
    const bool stop_trusted = stop && trust_riccati_inertia;
    pivoted = false;
    const KktFactorizationStatus riccati = factorize_once(values_in, stop_trusted);
    if (riccati == KktFactorizationStatus::Success) {
      trust_riccati_inertia = false;
      return riccati;
    }
    if (riccati == KktFactorizationStatus::WrongInertia && trust_riccati_inertia) return riccati;
    const KktInertia riccati_inertia = inertia;
    pivoted = true;
    const KktFactorizationStatus status = factorize_once(values_in, stop_trusted);
    // The pivoted elimination confirmed the Riccati recursion's count: the inertia
    // correction's next, more regularized matrices take the recursion's count until one
    // succeeds. Another count: the recursion's was its cancellation's, so the pivoted
    // fronts go first.
    const bool confirmed = status == KktFactorizationStatus::WrongInertia &&
                           inertia.positive == riccati_inertia.positive &&
                           inertia.negative == riccati_inertia.negative &&
                           inertia.zero == riccati_inertia.zero;
    trust_riccati_inertia = riccati == KktFactorizationStatus::WrongInertia && confirmed;
    if (!trust_riccati_inertia && (status == KktFactorizationStatus::Success ||
                                   status == KktFactorizationStatus::WrongInertia))
      prefer_riccati = false;
    return status;
  }
  pivoted = true;
  const KktFactorizationStatus status = factorize_once(values_in, stop);
  if (status == KktFactorizationStatus::Success) trust_riccati_inertia = false;
  if (status != KktFactorizationStatus::Singular && status != KktFactorizationStatus::Breakdown)
    return status;
  const std::string pivoted_diagnosis = diagnosis;
  const KktInertia pivoted_inertia = inertia;
  pivoted = false;
  if (factorize_once(values_in, stop) == KktFactorizationStatus::Success) {
    prefer_riccati = true;
    return KktFactorizationStatus::Success;
  }
  pivoted = true;
  factorized = false;
  inertia = pivoted_inertia;
  diagnosis = pivoted_diagnosis + " (and the Riccati elimination certifies no minimizer's inertia)";
  return status;
}

void KnotKktSolver::Impl::equilibrate_values() {
  // Passes until every row's largest entry is within a factor of 2 of 1 (a few, on the
  // legged robots' matrices with barrier diagonals of 1e-9 to 1e24), at most 10.
  constexpr int kMostPasses = 10;
  constexpr double kSpread = 2;
  equilibration.setOnes(dimension);
  scaled_values = values;
  VectorXd factor(dimension);
  for (int pass = 0; pass < kMostPasses; ++pass) {
    factor.setZero();
    for (std::size_t e = 0; e < rows.size(); ++e) {
      const double magnitude = std::abs(scaled_values[e]);
      factor[rows[e]] = std::max(factor[rows[e]], magnitude);
      factor[columns[e]] = std::max(factor[columns[e]], magnitude);
    }
    bool balanced = true;
    for (int i = 0; i < dimension; ++i) {
      const double largest = factor[i];
      if (largest > 0 && (largest > kSpread || largest < 1 / kSpread)) balanced = false;
      factor[i] = largest > 0 ? 1 / std::sqrt(largest) : 1;
    }
    if (balanced) break;
    for (std::size_t e = 0; e < rows.size(); ++e)
      scaled_values[e] *= factor[rows[e]] * factor[columns[e]];
    equilibration.array() *= factor.array();
  }
}

void KnotKktSolver::Impl::apply_inverse(double* rhs, int columns) {
  reserve_solve_columns(columns);
  Eigen::Map<MatrixXd> r(rhs, dimension, columns);
  if (equilibrate) r.array().colwise() *= equilibration.array();
  if (pivoted) {
    for (int c = 0; c < columns; ++c) solve_pivoted(r.col(c).data());
  } else {
    solve_once(rhs, columns);
  }
  if (equilibrate) r.array().colwise() *= equilibration.array();
}

// The solve work of every stage for `columns` right-hand sides (growing only; its values
// are scratch, rewritten by every solve).
void KnotKktSolver::Impl::reserve_solve_columns(int columns) {
  if (columns <= solve_work_columns) return;
  solve_work_columns = columns;
  // A reflector acting on more than a few columns works in a row of them (apply_reflector).
  if (reflector_work.size() < static_cast<std::size_t>(columns)) reflector_work.resize(columns);
  for (Stage& s : stages)
    for (MatrixXd* m : {&s.condensed_rhs, &s.g, &s.b, &s.u0, &s.null_rhs, &s.vs, &s.f, &s.c_link,
                        &s.w, &s.rho, &s.y_rows, &s.deferred_dual, &s.ytmp, &s.link_dual,
                        &s.inequality_rhs, &s.slack_rhs, &s.inequality_work})
      m->setZero(m->rows(), columns);
}

KktFactorizationStatus KnotKktSolver::Impl::factorize_once(const double* matrix_values, bool stop) {
  stopping = stop;
  factorized = false;
  diagnosis.clear();
  inertia = {};
  // Only the pattern's entries are ever written: each by its first entry, summed with the
  // later ones of the same target in the pattern's order (entries outside the pattern stay
  // zero from the analysis). The auxiliary columns of regularized link rows are rewritten
  // below; clear those of the last factorization first.
  if (auxiliary_active)
    for (Stage& s : stages) {
      s.link_jacobian.rightCols(s.n_max - s.n).setZero();
    }
  for (std::size_t e = 0; e < rows.size(); ++e)
    *target[e] = accumulates[e] ? *target[e] + matrix_values[e] : matrix_values[e];
  for (Stage& s : stages)  // the stage Hessians' upper triangles, from their lower ones
    for (int j = 0; j < s.n; ++j)
      for (int i = j + 1; i < s.n; ++i) s.hessian(j, i) = s.hessian(i, j);
  // The matrix stores -delta on the multipliers' diagonal: Ipopt's dual regularization
  // delta_c, or in its restoration phase a different value on every row (its condensed n and
  // p variables).
  // - A regularized row of one stage, a^T w - delta y = b, is condensed into the stage's
  //   Hessian (H += a a^T / delta; a negative pivot), like an inequality row: it then needs no
  //   rank decision, which a regularized row could not be given reliably.
  // - A regularized link row is the row a^T w + sqrt(delta) t = b of an auxiliary control t
  //   of its stage with Hessian 1 (t = -sqrt(delta) y), so that it still pairs with the next
  //   stage's state. Scaled so (rather than with Hessian 1 / delta), t does not spread the
  //   scale of the reduced Hessians. Each t adds a positive eigenvalue, left out of the
  //   inertia.
  auxiliary_active = false;
  for (Stage& s : stages) {
    s.own_regularization = -s.own_regularization;
    s.link_regularization = -s.link_regularization;
    s.inequality_regularization = -s.inequality_regularization;
    s.active_own.clear();
    s.condensed_own.clear();
    for (int r = 0; r < static_cast<int>(s.own_rows.size()); ++r) {
      if (s.own_regularization[r] < 0) {
        diagnosis = "an equality row with a positive diagonal entry";
        return KktFactorizationStatus::Singular;
      }
      (s.own_regularization[r] > 0 ? s.condensed_own : s.active_own).push_back(r);
    }
    s.n_ext = s.n;
    for (int r = 0; r < static_cast<int>(s.link_rows.size()); ++r) {
      const double delta = s.link_regularization[r];
      if (delta < 0) {
        diagnosis = "an equality row with a positive diagonal entry";
        return KktFactorizationStatus::Singular;
      }
      if (delta == 0) continue;
      auxiliary_active = true;
      s.link_jacobian(r, s.n_ext) = std::sqrt(delta);
      ++s.n_ext;
    }
  }
  reserve_factor_storage();
  if (!links_paired) pair_all_links();
  // Every stage's cost-to-go is written by the next one; the last stage has none.
  work.cost_to_go.setZero();
  for (Stage& s : stages) s.num_deferred_in = s.nd_in = 0;
  recursion_stopped = false;
  rows_so_far = 0;
  for (int k = layout.num_stages - 1; k >= 0; --k) {
    const KktFactorizationStatus status = pivoted ? factorize_front(k) : factorize_stage(k);
    if (status == KktFactorizationStatus::Singular || status == KktFactorizationStatus::Breakdown)
      return status;
    // After a wrong inertia keep going (the count stays exact), unless the stage could not
    // be eliminated at all or the caller asked for the verdict alone.
    if (recursion_stopped) return KktFactorizationStatus::WrongInertia;
  }
  if (auxiliary_active)
    for (const Stage& s : stages) inertia.positive -= s.n_ext - s.n;
  factorized = true;
  return inertia.positive == num_primal && inertia.negative == num_dual && inertia.zero == 0
             ? KktFactorizationStatus::Success
             : KktFactorizationStatus::WrongInertia;
}

// Sizes the matrices the factorization writes for the stages' n_ext (growing only): those of
// the pivoted elimination and those of the Riccati elimination each when it first runs, so
// that a solve holds no storage for an elimination it does not use.
void KnotKktSolver::Impl::reserve_factor_storage() {
  const int K = layout.num_stages;
  for (int k = 0; k < K; ++k) {
    Stage& s = stages[k];
    const int n = s.n_ext, nS = s.num_state, nU = n - nS;
    const int np = k > 0 ? stages[k - 1].n_ext : 0;
    const int in_links = k > 0 ? static_cast<int>(stages[k - 1].link_rows.size()) : 0;
    ensure_size(s.reduced_hessian, n, n);
    ensure_size(s.link_qr, in_links, nS);
    ensure_size(s.state_from_previous, nS, np);
    ensure_size(s.link_rest, std::max(in_links - nS, 0), np);
    for (LinkWork& w : link_work) ensure_size(w.qtj, in_links, np);
    ensure_size(work.cost_to_go, n, n);
    ensure_size(work.value_f, nS, np);
    ensure_size(work.cross_f, np, np);
    if (pivoted) continue;
    const int own = static_cast<int>(s.own_rows.size());
    ensure_size(s.rows, own + (k + 1 < K ? n : 0), n);
    ensure_size(s.range_qr, nU, nU);
    ensure_size(s.range_basis, nU, nU);
    ensure_size(s.state_map, nU, nS);
    ensure_size(s.null_hessian, nU, nU);
    ensure_size(s.null_state, nU, nS);
    ensure_size(s.value, nS, nS);
    ensure_size(work.range_work, nU, nS);
    ensure_size(work.g_state, n, nS);
    ensure_size(work.g_null, n, nU);
    ensure_size(work.null_copy, nU, nU);
  }
}

KktFactorizationStatus KnotKktSolver::Impl::factorize_stage(int k) {
  Stage& s = stages[k];
  const int n = s.n_ext, nS = s.num_state, nU = n - nS;
  const int own = static_cast<int>(s.active_own.size());
  KktFactorizationStatus status = KktFactorizationStatus::Success;

  // 1. The stage Hessian with the cost-to-go of the later stages and the inequality rows
  //    condensed: each row with its slack is a 2 x 2 pivot [sigma c; c -delta].
  auto H = s.reduced_hessian.topLeftCorner(n, n);
  H = work.cost_to_go.topLeftCorner(n, n);
  H.topLeftCorner(s.n, s.n) += s.hessian;
  H.diagonal().tail(n - s.n).array() += 1.0;  // the auxiliary controls'
  if (condense_inequalities(k, H) == KktFactorizationStatus::Singular)
    return KktFactorizationStatus::Singular;
  for (int r : s.condensed_own) {
    const auto row = s.own_jacobian.row(r).head(s.n);
    H.topLeftCorner(s.n, s.n).noalias() += (1.0 / s.own_regularization[r]) * row.transpose() * row;
    ++inertia.negative;
  }

  // 2. The equality rows: the stage's own, then those the next stage deferred to it.
  s.num_rows = own + s.num_deferred_in;
  const int m = s.num_rows;
  for (int i = 0; i < own; ++i) s.rows.row(i).head(n) = s.own_jacobian.row(s.active_own[i]).head(n);
  auto A = s.rows.topLeftCorner(m, n);

  // 3. Rank-revealing QR of their block in the controls; Q^T applied to the state block.
  s.rank = 0;
  double row_scale = 0;
  for (int j = 0; j < n; ++j) row_scale = std::max(row_scale, A.col(j).norm());
  if (m > 0 && nU > 0)
    s.rank = detail::householder_qr(A.rightCols(nU), s.row_tau.data(), s.permutation.data(),
                                    s.norms.data(), true, kRankTolerance * row_scale);
  else
    for (int j = 0; j < nU; ++j) s.permutation[j] = j;
  const int r = s.rank, nb = nU - r, p = m - r;
  if (r > 0) {
    auto state_block = A.leftCols(nS);
    detail::apply_qr_transpose(A.rightCols(nU), s.row_tau.data(), r, state_block,
                               reflector_work.data());
  }
  inertia.positive += r;
  inertia.negative += r;

  // 4. Permute the controls of H as the QR did: H <- P^T H P.
  {
    auto Hu_rows = work.g_null.topLeftCorner(n, nU);  // work space for the permutation
    for (int j = 0; j < nU; ++j) Hu_rows.col(j) = H.col(nS + s.permutation[j]);
    H.rightCols(nU) = Hu_rows;
    for (int j = 0; j < nU; ++j) Hu_rows.col(j) = H.row(nS + s.permutation[j]).transpose();
    H.bottomRows(nU) = Hu_rows.transpose();
  }

  // 5. The controls as functions of the state and null-space coordinates z, in an
  //    orthonormal basis: with R1 = R[:r, :] = [T^T 0] Y^T (a QR of R1^T),
  //    u~ = Yr T^-T (b1 - A1_S s) + Z z,  Z = Y[:, r:]. An orthonormal Z keeps the reduced
  //    Hessian Z^T H Z as well conditioned as H on the null space (the barrier terms of
  //    active bounds reach 1e10 and more), where Z = [-R11^-1 R12; I] would amplify them.
  {
    auto Yqr = s.range_qr.topLeftCorner(nU, r);
    Yqr = A.block(0, nS, r, nU).transpose().triangularView<Eigen::Lower>();
    if (r > 0)
      detail::householder_qr(Yqr, s.range_tau.data(), s.range_permutation.data(),
                             s.range_norms.data(), false, 0);
    auto Y = s.range_basis.topLeftCorner(nU, nU);
    Y.setIdentity();
    detail::apply_qr(Eigen::Ref<MatrixXd>(Yqr), s.range_tau.data(), r, Y, reflector_work.data());
  }
  const auto T = s.range_qr.topLeftCorner(r, r).triangularView<Eigen::Upper>();
  const auto Yr = s.range_basis.topLeftCorner(nU, r);
  auto Ms = s.state_map.topLeftCorner(nU, nS);
  const auto Mb = s.range_basis.block(0, r, nU, nb);
  {
    auto TA = work.range_work.topLeftCorner(r, nS);  // T^-T A1_S
    TA = A.topLeftCorner(r, nS);
    T.transpose().solveInPlace(TA);
    Ms.noalias() = -Yr * TA;
  }

  // 6. The reduced Hessian over (s, z).
  auto Gs = work.g_state.topLeftCorner(n, nS);
  auto Gb = work.g_null.topLeftCorner(n, nb);
  Gs = H.leftCols(nS);
  Gs.noalias() += H.rightCols(nU) * Ms;
  Gb.noalias() = H.rightCols(nU) * Mb;
  auto Hbb = s.null_hessian.topLeftCorner(nb, nb);
  auto Hbs = s.null_state.topLeftCorner(nb, nS);
  Hbb.noalias() = Mb.transpose() * Gb.bottomRows(nU);
  Hbs.noalias() = Mb.transpose() * Gs.bottomRows(nU);
  auto V = s.value.topLeftCorner(nS, nS);
  V = Gs.topRows(nS);
  V.noalias() += Ms.transpose() * Gs.bottomRows(nU);

  // 7. The certificate: the reduced Hessian of the controls is positive definite. If it is
  //    not, its eigen-decomposition keeps the elimination exact (and the inertia with it);
  //    that path is taken once per inertia correction, so it may allocate.
  s.null_indefinite = false;
  {
    if (!stopping) work.null_copy.topLeftCorner(nb, nb) = Hbb;  // for the eigen path
    Eigen::LLT<Eigen::Ref<MatrixXd>> llt(Hbb);
    if (llt.info() == Eigen::Success) {
      inertia.positive += nb;
      // (Not on empty blocks: Eigen's triangular solve then reads through a null pointer.)
      if (nb > 0 && nS > 0) {
        Hbb.triangularView<Eigen::Lower>().solveInPlace(Hbs);  // L^-1 Hbs
        V.noalias() -= Hbs.transpose() * Hbs;
      }
    } else if (stopping) {
      // An indefinite reduced Hessian leaves fewer than n positive eigenvalues whatever the
      // other stages hold (each of their pieces has a fixed count but their own reduced
      // Hessians, which give at most their size): the verdict is known here.
      diagnosis = "stage " + std::to_string(k) + ": reduced Hessian of " + std::to_string(nb) +
                  " controls is not positive definite (stopped there)";
      recursion_stopped = true;
      // At least one negative eigenvalue too many (a zero one is counted so too).
      inertia.negative = num_dual + 1;
      inertia.positive = dimension - inertia.negative;
      inertia.zero = 0;
      return KktFactorizationStatus::WrongInertia;
    } else {
      Eigen::SelfAdjointEigenSolver<MatrixXd> eigen(work.null_copy.topLeftCorner(nb, nb));
      const VectorXd& lambda = eigen.eigenvalues();
      const double scale = std::max(1e-300, lambda.cwiseAbs().maxCoeff());
      // An eigenvalue zero within the eigensolver's accuracy makes the reduced Hessian
      // singular: a wrong inertia too (the caller raises delta_w), not dependent rows.
      bool exactly_singular = false;
      for (int i = 0; i < nb; ++i) {
        if (std::abs(lambda[i]) <= std::numeric_limits<double>::epsilon() * scale) {
          ++inertia.zero;
          exactly_singular = exactly_singular || lambda[i] == 0;
        } else {
          (lambda[i] > 0 ? inertia.positive : inertia.negative)++;
        }
      }
      if (exactly_singular) {
        diagnosis = "stage " + std::to_string(k) + ": singular reduced Hessian of " +
                    std::to_string(nb) + " controls";
        recursion_stopped = true;
        return KktFactorizationStatus::WrongInertia;
      }
      if (diagnosis.empty())
        diagnosis = "stage " + std::to_string(k) + ": reduced Hessian of " + std::to_string(nb) +
                    " controls is not positive definite";
      status = KktFactorizationStatus::WrongInertia;
      s.null_indefinite = true;
      Hbb = eigen.eigenvectors();  // Q, with Hbb = Q diag(lambda) Q^T
      s.null_inverse_eigenvalues.head(nb) = lambda.cwiseInverse();
      MatrixXd w = Hbb.transpose() * Hbs;  // Q^T Hbs
      Hbs = w;
      V.noalias() -= w.transpose() * s.null_inverse_eigenvalues.head(nb).asDiagonal() * w;
    }
  }

  // 8. Pure-state rows: A[r:m, :nS]. A row that vanishes in the state too depends on the
  //    others; at the first stage nothing can absorb any.
  for (int i = r; i < m; ++i)
    if (!(A.row(i).head(nS).norm() > kRankTolerance * row_scale)) {
      diagnosis = "stage " + std::to_string(k) + ": dependent equality rows";
      return KktFactorizationStatus::Singular;
    }
  if (k == 0) {
    if (p > 0) {
      diagnosis = "stage 0: " + std::to_string(p) + " dependent equality rows";
      return KktFactorizationStatus::Singular;
    }
    return status;
  }

  // 9. The incoming link rows pair with the state: s = F w_prev + f.
  Stage& prev = stages[k - 1];
  const int mL = static_cast<int>(prev.link_rows.size());
  const int np = prev.n_ext;
  if (take_link_pairing(k) == KktFactorizationStatus::Singular)
    return KktFactorizationStatus::Singular;
  const auto F = s.state_from_previous.topLeftCorner(nS, np);

  // 10. Rows deferred to the previous stage: the pure-state rows through s = F w + f, and the
  //     link rows beyond the state's count (e.g. v = 0 at the last knot).
  const int deferred = p + (mL - nS);
  if (deferred > np) {
    diagnosis = "stage " + std::to_string(k) + ": " + std::to_string(deferred) +
                " rows deferred to a stage of " + std::to_string(np) + " variables";
    return KktFactorizationStatus::Singular;
  }
  const int prev_own = static_cast<int>(prev.active_own.size());
  auto D = prev.rows.block(prev_own, 0, deferred, np);
  D.topRows(p).noalias() = A.block(r, 0, p, nS) * F;
  D.bottomRows(mL - nS) = s.link_rest.topLeftCorner(mL - nS, np);
  prev.num_deferred_in = deferred;

  // 11. The cost-to-go of the previous stage: F^T V F + X F + F^T X^T.
  substitute_state(k, V, work.cost_to_go.topLeftCorner(np, np));
  return status;
}

// The right-hand side per stage: the primal part, with the condensed inequality rows'
// contribution, the inequality and slack rows, and the incoming link rows. Eliminating the
// slack row (sigma ds + c dy = r_s) and the inequality row (J dw + c ds - delta dy = r_d)
// gives dy = D (J dw - r_d + c r_s / sigma)... written without dividing by sigma:
// D c r_s / sigma = c r_s / (c^2 + delta sigma).
void KnotKktSolver::Impl::gather(int k, const double* rhs, int columns) {
  Stage& s = stages[k];
  const int inequalities = static_cast<int>(s.inequality_rows.size());
  for (int c = 0; c < columns; ++c) {
    const double* x = rhs + static_cast<Eigen::Index>(c) * dimension;
    auto g = s.g.col(c);
    g.setZero();
    for (int j = 0; j < s.n; ++j) g[j] = x[s.primal[j]];
    if (k > 0)
      for (std::size_t r = 0; r < stages[k - 1].link_rows.size(); ++r)
        s.c_link(r, c) = x[stages[k - 1].link_rows[r]];
    if (inequalities == 0) continue;
    auto t = s.inequality_work.col(c).head(inequalities);
    for (int i = 0; i < inequalities; ++i) {
      s.inequality_rhs(i, c) = x[s.inequality_rows[i]];
      s.slack_rhs(i, c) = x[s.slacks[i]];
      const double cp = s.slack_coupling[i], sigma = s.slack_diagonal[i];
      t[i] = s.condensed[i] * s.inequality_rhs(i, c) -
             cp * s.slack_rhs(i, c) / (cp * cp + s.inequality_regularization[i] * sigma);
    }
    // g += J^T t over the columns the rows touch (condense_inequalities found them): a dot
    // product down each column, where a row of the column-major J is strided.
    const auto J = s.inequality_jacobian.topRows(inequalities);
    for (int j : s.inequality_columns) g[j] += J.col(j).dot(t);
  }
}

template <typename Function>
void KnotKktSolver::Impl::for_each_stage(const Function& fn) {
  // Capturing two pointers keeps the task within std::function's own storage: a
  // factorization or a solve allocates nothing, on any number of threads.
  const auto range = [this, &fn](int part) {
    const long K = layout.num_stages, parts = pool ? pool->size() : 1;
    for (long k = K * part / parts; k < K * (part + 1) / parts; ++k) fn(static_cast<int>(k), part);
  };
  if (pool)
    pool->run(range);
  else
    range(0);
}

void KnotKktSolver::Impl::solve_once(double* rhs, int C) {
  const int K = layout.num_stages;
  for_each_stage([&](int k, int) {
    gather(k, rhs, C);
    Stage& s = stages[k];
    for (int c = 0; c < C; ++c) {
      const double* x = rhs + static_cast<Eigen::Index>(c) * dimension;
      for (std::size_t i = 0; i < s.active_own.size(); ++i)
        s.b(i, c) = x[s.own_rows[s.active_own[i]]];
      for (int r : s.condensed_own) {  // a^T w - delta y = b_r: H w + a y = g gains a b_r / delta
        s.condensed_rhs(r, c) = x[s.own_rows[r]];
        s.g.col(c).head(s.n) += (s.condensed_rhs(r, c) / s.own_regularization[r]) *
                                s.own_jacobian.row(r).head(s.n).transpose();
      }
    }
  });

  // Backward: reduce the right-hand sides as the factorization reduced the matrix.
  for (int k = K - 1; k >= 0; --k) {
    Stage& s = stages[k];
    const int n = s.n_ext, nS = s.num_state, nU = n - nS, r = s.rank, nb = nU - r, m = s.num_rows,
              p = m - r;
    auto g = s.g.topLeftCorner(n, C);
    // Permute the controls.
    {
      auto tmp = s.rho.topLeftCorner(nU, C);
      for (int j = 0; j < nU; ++j) tmp.row(j) = g.row(nS + s.permutation[j]);
      g.bottomRows(nU) = tmp;
    }
    auto b = s.b.topLeftCorner(m, C);
    if (r > 0) {
      const Eigen::Ref<MatrixXd> qr = s.rows.block(0, nS, m, nU);
      detail::apply_qr_transpose(qr, s.row_tau.data(), r, b, reflector_work.data());
    }
    const auto H = s.reduced_hessian.topLeftCorner(n, n);
    // u0 = Yr T^-T b1, and h = g - H w0 with w0 = [0; u0].
    auto u0 = s.u0.topLeftCorner(nU, C);
    {
      auto t = s.ytmp.topLeftCorner(r, C);
      t = b.topRows(r);
      solve_in_place(s.range_qr.topLeftCorner(r, r).triangularView<Eigen::Upper>().transpose(), t);
      product(u0, s.range_basis.topLeftCorner(nU, r), t, Product::Set);
    }
    auto h = s.rho.topLeftCorner(n, C);
    h = g;
    product(h, H.rightCols(nU), u0, Product::Subtract);
    const auto Ms = s.state_map.topLeftCorner(nU, nS);
    const auto Mb = s.range_basis.block(0, r, nU, nb);
    auto hb = s.null_rhs.topLeftCorner(nb, C);
    product(hb, Mb.transpose(), h.bottomRows(nU), Product::Set);
    auto vs = s.vs.topLeftCorner(nS, C);
    vs = h.topRows(nS);
    product(vs, Ms.transpose(), h.bottomRows(nU), Product::Add);
    if (!s.null_indefinite) {
      solve_in_place(s.null_hessian.topLeftCorner(nb, nb).triangularView<Eigen::Lower>(), hb);
      product(vs, s.null_state.topLeftCorner(nb, nS).transpose(), hb, Product::Subtract);
    } else {
      MatrixXd q = s.null_hessian.topLeftCorner(nb, nb).transpose() * hb;
      hb = q;
      vs.noalias() -= s.null_state.topLeftCorner(nb, nS).transpose() *
                      (s.null_inverse_eigenvalues.head(nb).asDiagonal() * hb);
    }
    if (k == 0) continue;
    Stage& prev = stages[k - 1];
    const int mL = static_cast<int>(prev.link_rows.size()), np = prev.n_ext;
    auto c = s.c_link.topLeftCorner(mL, C);
    const Eigen::Ref<MatrixXd> QE = s.link_qr.topLeftCorner(mL, nS);
    detail::apply_qr_transpose(QE, s.link_tau.data(), nS, c, reflector_work.data());
    auto f = s.f.topLeftCorner(nS, C);
    f = c.topRows(nS);
    solve_in_place(QE.topRows(nS).triangularView<Eigen::Upper>(), f);
    // Deferred rows' right-hand side: [b_pure - P f; c_bottom].
    const int prev_own = static_cast<int>(prev.active_own.size());
    auto bd = prev.b.block(prev_own, 0, p + mL - nS, C);
    bd.topRows(p) = b.middleRows(r, p);
    product(bd.topRows(p), s.rows.block(r, 0, p, nS), f, Product::Subtract);
    bd.bottomRows(mL - nS) = c.bottomRows(mL - nS);
    // The previous stage's gradient: g_prev -= X f + F^T (V f - vs).
    const auto F = s.state_from_previous.topLeftCorner(nS, np);
    auto Vf = s.ytmp.topLeftCorner(nS, C);
    product(Vf, s.value.topLeftCorner(nS, nS), f, Product::Set);
    Vf -= vs;
    product(prev.g.topLeftCorner(np, C), F.transpose(), Vf, Product::Subtract);
    if (prev.has_cross_hessian)
      product(prev.g.block(prev.cross_row0, 0, prev.cross_rows, C),
              prev.cross_hessian.block(prev.cross_row0, prev.cross_col0, prev.cross_rows,
                                       prev.cross_cols),
              f.middleRows(prev.cross_col0, prev.cross_cols), Product::Subtract);
  }

  // Forward: the primal step stage by stage, then the multipliers of each stage's rows.
  for (int k = 0; k < K; ++k) {
    Stage& s = stages[k];
    const int n = s.n_ext, nS = s.num_state, nU = n - nS, r = s.rank, nb = nU - r, m = s.num_rows,
              p = m - r;
    auto w = s.w.topLeftCorner(n, C);
    if (k > 0) {
      Stage& prev = stages[k - 1];
      w.topRows(nS) = s.f.topLeftCorner(nS, C);
      product(w.topRows(nS), s.state_from_previous.topLeftCorner(nS, prev.n_ext),
              prev.w.topLeftCorner(prev.n_ext, C), Product::Add);
    }
    auto z = w.bottomRows(nb);
    z = s.null_rhs.topLeftCorner(nb, C);
    product(z, s.null_state.topLeftCorner(nb, nS), w.topRows(nS), Product::Subtract);
    if (!s.null_indefinite) {
      solve_in_place(
          s.null_hessian.topLeftCorner(nb, nb).triangularView<Eigen::Lower>().transpose(), z);
    } else {
      MatrixXd q = s.null_hessian.topLeftCorner(nb, nb) *
                   (s.null_inverse_eigenvalues.head(nb).asDiagonal() * z);
      z = q;
    }
    // z was solved in place of w's last nb rows: move it out before writing the controls.
    auto zc = s.null_rhs.topLeftCorner(nb, C);
    zc = z;
    auto u = w.bottomRows(nU);
    u = s.u0.topLeftCorner(nU, C);
    product(u, s.state_map.topLeftCorner(nU, nS), w.topRows(nS), Product::Add);
    product(u, s.range_basis.block(0, r, nU, nb), zc, Product::Add);

    // rho = g - H w - X_prev^T w_prev (permuted coordinates).
    const auto H = s.reduced_hessian.topLeftCorner(n, n);
    auto rho = s.rho.topLeftCorner(n, C);
    rho = s.g.topLeftCorner(n, C);
    product(rho, H, w, Product::Subtract);
    if (k > 0 && stages[k - 1].has_cross_hessian) {
      Stage& prev = stages[k - 1];
      product(rho.middleRows(prev.cross_col0, prev.cross_cols),
              prev.cross_hessian
                  .block(prev.cross_row0, prev.cross_col0, prev.cross_rows, prev.cross_cols)
                  .transpose(),
              prev.w.block(prev.cross_row0, 0, prev.cross_rows, C), Product::Subtract);
    }
    // Multipliers of the rows: transformed y~ = [y_range; y_pure].
    auto y = s.y_rows.topLeftCorner(m, C);
    // R1^T y = rho_U with R1^T = Yr T: y = T^-1 Yr^T rho_U.
    product(y.topRows(r), s.range_basis.topLeftCorner(nU, r).transpose(), rho.bottomRows(nU),
            Product::Set);
    {
      auto yr = y.topRows(r);
      solve_in_place(s.range_qr.topLeftCorner(r, r).triangularView<Eigen::Upper>(), yr);
    }
    y.bottomRows(p) = s.deferred_dual.topLeftCorner(p, C);
    if (k > 0) {
      Stage& prev = stages[k - 1];
      const int mL = static_cast<int>(prev.link_rows.size());
      auto yl = s.link_dual.topLeftCorner(mL, C);
      auto top = yl.topRows(nS);
      top = rho.topRows(nS);
      product(top, s.rows.topLeftCorner(m, nS).transpose(), y, Product::Subtract);
      const Eigen::Ref<MatrixXd> QE = s.link_qr.topLeftCorner(mL, nS);
      solve_in_place(QE.topRows(nS).triangularView<Eigen::Upper>().transpose(), top);
      yl.bottomRows(mL - nS) = s.deferred_dual.block(p, 0, mL - nS, C);
      detail::apply_qr(QE, s.link_tau.data(), nS, yl, reflector_work.data());
      for (int c = 0; c < C; ++c) {
        double* x = rhs + static_cast<Eigen::Index>(c) * dimension;
        for (int i = 0; i < mL; ++i) x[prev.link_rows[i]] = yl(i, c);
      }
    }
    if (r > 0) {
      const Eigen::Ref<MatrixXd> qr = s.rows.block(0, nS, m, nU);
      detail::apply_qr(qr, s.row_tau.data(), r, y, reflector_work.data());
    }
    const int own = static_cast<int>(s.active_own.size());
    if (k + 1 < K) stages[k + 1].deferred_dual.topLeftCorner(m - own, C) = y.bottomRows(m - own);

    // Undo the permutation of the controls and write the primal step.
    {
      auto tmp = s.rho.topLeftCorner(nU, C);
      for (int j = 0; j < nU; ++j) tmp.row(s.permutation[j]) = w.row(nS + j);
      // w is needed in permuted form by the next stage only through its state part (the
      // first nS entries, unpermuted) and F acts on the previous stage's permuted w: F
      // was built from link_jacobian columns in the unpermuted order, so keep w unpermuted.
      w.bottomRows(nU) = tmp;
    }
    for (int c = 0; c < C; ++c) {
      double* x = rhs + static_cast<Eigen::Index>(c) * dimension;
      for (int i = 0; i < own; ++i) x[s.own_rows[s.active_own[i]]] = y(i, c);
    }
  }
  // Each stage's primal step and what follows from it alone.
  for_each_stage([&](int k, int) {
    Stage& s = stages[k];
    for (int c = 0; c < C; ++c) {
      double* x = rhs + static_cast<Eigen::Index>(c) * dimension;
      const auto w = s.w.col(c);
      for (int j = 0; j < s.n; ++j) x[s.primal[j]] = w[j];
      for (int r : s.condensed_own)
        x[s.own_rows[r]] =
            (s.own_jacobian.row(r).head(s.n).dot(w.head(s.n)) - s.condensed_rhs(r, c)) /
            s.own_regularization[r];
      recover_inequalities(s, c, x);
    }
  });
}

namespace {
// Duff and Reid's threshold: a pivot at least this fraction of the largest other entry of its
// column. Ipopt runs MUMPS with 1e-6 (raised when its solves are inaccurate) and MA27 with
// 1e-8; the knot order leaves fewer pivots to chance than a general ordering does.
constexpr double kPivotThreshold = 1e-6;

}  // namespace

// Each inequality row with its slack is a 2 x 2 pivot [sigma c; c -delta]; condensed, it
// adds condensed_i J_i^T J_i to the stage Hessian H. The rows touch few of the stage's
// columns (a clearance row q only, a friction row lambda only; TALOS's clearance gives 700
// rows a knot), so the sum is one symmetric rank-k update on those columns (BLAS-3)
// rather than a rank-1 update of all of H per row.
KktFactorizationStatus KnotKktSolver::Impl::condense_inequalities(int k, Eigen::Ref<MatrixXd> H) {
  Stage& s = stages[k];
  const int inequalities = static_cast<int>(s.inequality_rows.size());
  if (inequalities == 0) return KktFactorizationStatus::Success;
  ensure_size(s.condensed_root, inequalities);
  for (int i = 0; i < inequalities; ++i) {
    const double sigma = s.slack_diagonal[i], c = s.slack_coupling[i],
                 delta = s.inequality_regularization[i];
    const double det = -sigma * delta - c * c;
    if (det == 0) {
      diagnosis = "stage " + std::to_string(k) + ": inequality row with a singular slack pivot";
      return KktFactorizationStatus::Singular;
    }
    if (det < 0) {
      ++inertia.positive;
      ++inertia.negative;
    } else {
      (sigma - delta > 0 ? inertia.positive : inertia.negative) += 2;
    }
    s.condensed[i] = sigma / (c * c + delta * sigma);
    s.condensed_root[i] = std::sqrt(s.condensed[i]);
  }
  const auto J = s.inequality_jacobian.topLeftCorner(inequalities, s.n);
  s.inequality_columns.clear();
  for (int j = 0; j < s.n; ++j)
    if (!J.col(j).isZero(0)) s.inequality_columns.push_back(j);
  const int m = static_cast<int>(s.inequality_columns.size());
  ensure_size(s.inequality_compact, inequalities, m);
  ensure_size(s.inequality_gram, m, m);
  auto C = s.inequality_compact.topLeftCorner(inequalities, m);
  for (int t = 0; t < m; ++t)
    C.col(t) = J.col(s.inequality_columns[t]).cwiseProduct(s.condensed_root.head(inequalities));
  auto G = s.inequality_gram.topLeftCorner(m, m);
  G.setZero();
  G.selfadjointView<Eigen::Lower>().rankUpdate(C.transpose());
  for (int b = 0; b < m; ++b) {
    const int cb = s.inequality_columns[b];
    H(cb, cb) += G(b, b);
    for (int a = b + 1; a < m; ++a) {
      const int ca = s.inequality_columns[a];
      H(ca, cb) += G(a, b);
      H(cb, ca) += G(a, b);
    }
  }
  return KktFactorizationStatus::Success;
}

// The incoming link rows pair with stage k's state S: with their block E = Q [R; 0] in S
// (Householder QR) and J in the previous stage's variables w, S = F w + f with
// F = -R^-1 (Q^T J)_top; the pairs are nS positive and nS negative pivots (counted where the
// recursion reaches the stage). The bottom rows of Q^T J (more link rows than state) go on
// to the previous stage (Stage::link_rest). False if E does not have full column rank.
bool KnotKktSolver::Impl::pair_links_with_state(int k, LinkWork& w) {
  Stage& s = stages[k];
  const Stage& prev = stages[k - 1];
  const int nS = s.num_state, mL = static_cast<int>(prev.link_rows.size()), np = prev.n_ext;
  auto QE = s.link_qr.topLeftCorner(mL, nS);
  QE = prev.link_next.leftCols(nS);
  if (nS > 0) {
    detail::householder_qr(QE, s.link_tau.data(), s.link_permutation.data(), s.link_norms.data(),
                           false, 0);
    const double largest = QE.diagonal().cwiseAbs().maxCoeff();
    if (!(QE.diagonal().cwiseAbs().minCoeff() > kLinkTolerance * largest)) return false;
  }
  auto QtJ = w.qtj.topLeftCorner(mL, np);
  QtJ = prev.link_jacobian.leftCols(np);
  detail::apply_qr_transpose(QE, s.link_tau.data(), nS, QtJ, w.reflector.data());
  auto F = s.state_from_previous.topLeftCorner(nS, np);
  F = -QtJ.topRows(nS);
  QE.topRows(nS).triangularView<Eigen::Upper>().solveInPlace(F);
  s.link_rest.topLeftCorner(mL - nS, np) = QtJ.bottomRows(mL - nS);
  return true;
}

// Every stage's pairing (pair_links_with_state), the stages split into contiguous ranges,
// one per thread: each stage's result depends on its own entries alone, so the factors are
// the same bit for bit for any number of threads.
void KnotKktSolver::Impl::pair_all_links() {
  for_each_stage([this](int k, int part) {
    if (k > 0) stages[k].links_determine_state = pair_links_with_state(k, link_work[part]);
  });
  links_paired = true;
}

// Stage k's pairing as the recursion reaches it: its pivots' inertia, or the diagnosis of
// a link block without full column rank.
KktFactorizationStatus KnotKktSolver::Impl::take_link_pairing(int k) {
  if (!stages[k].links_determine_state) {
    diagnosis = "stage " + std::to_string(k) +
                ": the link rows from the previous stage do not determine its state";
    return KktFactorizationStatus::Singular;
  }
  inertia.positive += stages[k].num_state;
  inertia.negative += stages[k].num_state;
  return KktFactorizationStatus::Success;
}

// With stage k's state S = F w + f (pair_links_with_state), a Hessian V over S and the
// previous stage's cross Hessian X (between w and S) become out = F^T V F + X F + F^T X^T
// over the previous stage's variables w. Only the touched block of X is multiplied.
void KnotKktSolver::Impl::substitute_state(int k, const Eigen::Ref<const MatrixXd>& V,
                                           Eigen::Ref<MatrixXd> out) {
  Stage& s = stages[k];
  const Stage& prev = stages[k - 1];
  const int nS = s.num_state, np = prev.n_ext;
  const auto F = s.state_from_previous.topLeftCorner(nS, np);
  auto VF = work.value_f.topLeftCorner(nS, np);
  VF.noalias() = V * F;
  out.noalias() = F.transpose() * VF;
  if (!prev.has_cross_hessian) return;
  const int r0 = prev.cross_row0, nr = prev.cross_rows, c0 = prev.cross_col0, nc = prev.cross_cols;
  auto XFr = work.cross_f.topLeftCorner(nr, np);
  XFr.noalias() = prev.cross_hessian.block(r0, c0, nr, nc) * F.middleRows(c0, nc);
  out.middleRows(r0, nr) += XFr;
  out.middleCols(r0, nr) += XFr.transpose();
}

KktFactorizationStatus KnotKktSolver::Impl::factorize_front(int k) {
  Stage& s = stages[k];
  const int n = s.n_ext, nS = s.num_state, nU = n - nS;
  const int own = static_cast<int>(s.own_rows.size());
  const int nd = s.nd_in;
  KktFactorizationStatus status = KktFactorizationStatus::Success;

  // 1. The stage Hessian with the next front's contribution and the inequality rows
  //    condensed (each row with its slack a 2 x 2 pivot [sigma c; c -delta]).
  auto H = s.reduced_hessian.topLeftCorner(n, n);
  H = work.cost_to_go.topLeftCorner(n, n);
  H.topLeftCorner(s.n, s.n) += s.hessian;
  H.diagonal().tail(n - s.n).array() += 1.0;  // the auxiliary controls'
  if (condense_inequalities(k, H) == KktFactorizationStatus::Singular)
    return KktFactorizationStatus::Singular;

  // 2. The incoming link rows pair with the state: s = F w_prev + f, with E = Q [R; 0]. The
  //    rows beyond the state's count ((Q^T J)'s bottom rows, e.g. v = 0 at the last knot) are
  //    delayed to the previous front.
  int np = 0, mL = 0;
  if (k > 0) {
    Stage& prev = stages[k - 1];
    mL = static_cast<int>(prev.link_rows.size());
    np = prev.n_ext;
    if (take_link_pairing(k) == KktFactorizationStatus::Singular)
      return KktFactorizationStatus::Singular;
  }

  // 3. The front: [controls, own rows, delayed] fully summed, then the previous stage's
  //    primal variables, with the state substituted.
  const int nf = nU + own + nd, N = nf + np;
  // Delays that keep growing from front to front (pure-state rows at fine resolutions, which
  // find no pivot among the controls) make each front cost O(N^3): stop rather than take
  // hours over one factorization.
  const int delay_limit =
      breakdown == KktBreakdown::Early && elimination == KktElimination::Automatic
          ? kMaxDelayedPerStageEarly
          : kMaxDelayedPerStage;
  if (nd > delay_limit * std::max(1, s.n_max + own)) {
    diagnosis = "stage " + std::to_string(k) + ": " + std::to_string(nd) +
                " delayed pivots (the pivoted elimination cannot pair pure-state rows at this "
                "resolution; the Riccati elimination or MUMPS can)";
    return KktFactorizationStatus::Breakdown;
  }
  s.nf = nf;
  ensure_size_with_headroom(front_work, N, N);
  auto A = front_work.topLeftCorner(N, N);
  // Every block of the lower triangle is written below but the own rows' columns, which
  // are zero but for their diagonal; the upper triangle is the lower's transpose.
  A.block(nU, nU, own + nd, own).setZero();
  const auto Jo = s.own_jacobian.topLeftCorner(own, n);
  const auto Dp = s.delayed_coupling.topLeftCorner(nd, n);
  A.topLeftCorner(nU, nU) = H.bottomRightCorner(nU, nU);
  A.block(nU, 0, own, nU) = Jo.rightCols(nU);
  A.block(nU + own, 0, nd, nU) = Dp.rightCols(nU);
  for (int r = 0; r < own; ++r) A(nU + r, nU + r) = -s.own_regularization[r];
  A.block(nU + own, nU + own, nd, nd) = delayed_block.topLeftCorner(nd, nd);
  if (k > 0) {
    const auto F = s.state_from_previous.topLeftCorner(nS, np);
    // The fully summed variables' coupling with the state, through F.
    A.block(nf, 0, np, nU).noalias() = F.transpose() * H.block(0, nS, nS, nU);
    A.block(nf, nU, np, own).noalias() = F.transpose() * Jo.leftCols(nS).transpose();
    A.block(nf, nU + own, np, nd).noalias() = F.transpose() * Dp.leftCols(nS).transpose();
    substitute_state(k, H.topLeftCorner(nS, nS), A.bottomRightCorner(np, np));
  }
  A.triangularView<Eigen::StrictlyUpper>() = A.transpose();

  // 4. Eliminate what the threshold allows; at the first stage, everything.
  detail::partial_ldlt(A, nf, kPivotThreshold, k == 0, s.pivots, front_ldlt_work);
  inertia.positive += s.pivots.positive;
  inertia.negative += s.pivots.negative;
  const int eliminated = s.pivots.eliminated, remaining = nf - eliminated;
  const auto is_row = [&](int variable) {
    return variable >= nU && (variable < nU + own || s.delayed_is_row[variable - nU - own]);
  };
  int rows_delayed = k > 0 ? mL - nS : 0;  // the link rows beyond the state's count
  for (int position = eliminated; position < nf; ++position)
    rows_delayed += is_row(s.pivots.order[position]) ? 1 : 0;
  // 4b. The variables and rows eliminated so far (S; K_SS nonsingular, its inertia that of
  //     S's pivots) against the q rows delayed out of this front, the only rows outside S
  //     that touch S's variables. In a minimizer's KKT matrix W is positive definite on the
  //     steps that vanish outside S and meet every row, so on the null space of S's r rows
  //     it has at most q eigenvalues that are not positive, and K_SS has between r and r + q
  //     negative eigenvalues (exactly r where q = 0). Any other count is a verdict. Every row
  //     of the stages taken so far is in S or delayed out of this front: r + q of them.
  rows_so_far += own + static_cast<int>(s.inequality_rows.size()) + mL;
  const int rows_in_s = rows_so_far - rows_delayed;
  if (stopping && k > 0 &&
      (inertia.negative > rows_so_far || (rows_delayed == 0 && inertia.negative != rows_in_s))) {
    diagnosis = "stages " + std::to_string(k) +
                " to the last: " + std::to_string(inertia.negative) +
                " negative pivots where a minimizer's KKT matrix has " + std::to_string(rows_in_s) +
                (rows_delayed > 0 ? " to " + std::to_string(rows_so_far) : std::string()) +
                " (stopped there)";
    recursion_stopped = true;
    // The stages not eliminated counted as a minimizer's would have them: each of the
    // rows left a negative eigenvalue (exact where those stages and the delayed rows are
    // regular).
    inertia.negative += num_dual - rows_in_s;
    inertia.positive = dimension - inertia.negative;
    return KktFactorizationStatus::WrongInertia;
  }
  // What the solves need of the front: its factor's columns.
  ensure_size_with_headroom(s.front, N, eliminated);
  s.front.topLeftCorner(N, eliminated) = A.leftCols(eliminated);
  if (k == 0) {
    if (remaining > 0) {
      diagnosis = "stage 0: " + std::to_string(remaining) + " dependent equality rows";
      inertia.zero += remaining;
      return KktFactorizationStatus::Singular;
    }
    return status;
  }

  // 5. To the previous front: the Schur complement on its primal variables, and the
  //    remaining variables with the link rows beyond the state's count, delayed.
  Stage& prev = stages[k - 1];
  const int extra = mL - nS, delayed = remaining + extra;
  work.cost_to_go.topLeftCorner(np, np) = A.bottomRightCorner(np, np);
  ensure_size_with_headroom(delayed_block, delayed, delayed);
  ensure_size_with_headroom(prev.delayed_coupling, delayed, prev.n_max);
  delayed_block.topLeftCorner(delayed, delayed).setZero();
  delayed_block.topLeftCorner(remaining, remaining) =
      A.block(eliminated, eliminated, remaining, remaining);
  // Only the previous stage's auxiliary columns (beyond np) are not written below.
  prev.delayed_coupling.block(0, np, delayed, prev.n_max - np).setZero();
  prev.delayed_coupling.topLeftCorner(remaining, np) =
      A.block(nf, eliminated, np, remaining).transpose();
  prev.delayed_coupling.block(remaining, 0, extra, np) = s.link_rest.topLeftCorner(extra, np);
  prev.nd_in = delayed;
  // Grows only (a vector keeps its capacity): no allocation once the delays have peaked.
  if (static_cast<int>(prev.delayed_is_row.size()) < delayed) prev.delayed_is_row.resize(delayed);
  for (int i = 0; i < remaining; ++i)
    prev.delayed_is_row[i] = is_row(s.pivots.order[eliminated + i]) ? 1 : 0;
  for (int i = remaining; i < delayed; ++i) prev.delayed_is_row[i] = 1;  // the extra link rows
  return status;
}

void KnotKktSolver::Impl::solve_pivoted(double* rhs) {
  const int K = layout.num_stages;
  for_each_stage([&](int k, int) { gather(k, rhs, 1); });

  // Backward: each front's forward substitution, its rest handed to the previous front.
  for (int k = K - 1; k >= 0; --k) {
    Stage& s = stages[k];
    const int n = s.n_ext, nS = s.num_state, nU = n - nS, nd = s.nd_in, nf = s.nf;
    const int own = static_cast<int>(s.own_rows.size());
    const int np = k > 0 ? stages[k - 1].n_ext : 0;
    const int N = nf + np;
    ensure_size(s.front_y, N);
    ensure_size(s.gs0, nS);
    auto y = s.front_y.head(N);  // in the front's variable order first
    const auto H = s.reduced_hessian.topLeftCorner(n, n);
    const auto Jo = s.own_jacobian.topLeftCorner(own, n);
    const auto Dp = s.delayed_coupling.topLeftCorner(nd, n);
    y.head(nU) = s.g.col(0).segment(nS, nU);
    for (int r = 0; r < own; ++r) y[nU + r] = rhs[s.own_rows[r]];
    y.segment(nU + own, nd) = s.delayed_rhs.head(nd);
    s.gs0.head(nS) = s.g.col(0).head(nS);
    int mL = 0;
    if (k > 0) {
      Stage& prev = stages[k - 1];
      mL = static_cast<int>(prev.link_rows.size());
      auto c = s.c_link.col(0).head(mL);
      const Eigen::Ref<MatrixXd> QE = s.link_qr.topLeftCorner(mL, nS);
      detail::apply_qr_transpose(QE, s.link_tau.data(), nS, c, reflector_work.data());
      auto f = s.f.col(0).head(nS);
      f = c.head(nS);
      QE.topRows(nS).triangularView<Eigen::Upper>().solveInPlace(f);
      y.head(nU).noalias() -= H.block(nS, 0, nU, nS) * f;
      y.segment(nU, own).noalias() -= Jo.leftCols(nS) * f;
      y.segment(nU + own, nd).noalias() -= Dp.leftCols(nS) * f;
      // The previous stage's gradient: + F^T (g_s - Hss f) - X f.
      const auto F = s.state_from_previous.topLeftCorner(nS, np);
      auto gs = s.ytmp.col(0).head(nS);
      gs = s.g.col(0).head(nS);
      gs.noalias() -= H.topLeftCorner(nS, nS) * f;
      auto yc = y.tail(np);
      yc = prev.g.col(0).head(np);
      yc.noalias() += F.transpose() * gs;
      if (prev.has_cross_hessian)
        yc.segment(prev.cross_row0, prev.cross_rows).noalias() -=
            prev.cross_hessian.block(prev.cross_row0, prev.cross_col0, prev.cross_rows,
                                     prev.cross_cols) *
            f.segment(prev.cross_col0, prev.cross_cols);
    }
    // Into pivot order (the previous stage's variables are never permuted).
    ensure_size(s.ytmp, nf, 1);
    auto perm = s.ytmp.col(0).head(nf);
    for (int p = 0; p < nf; ++p) perm[p] = y[s.pivots.order[p]];
    y.head(nf) = perm;
    detail::front_forward(s.front.topLeftCorner(N, s.pivots.eliminated), s.pivots, y);
    if (k > 0) {
      Stage& prev = stages[k - 1];
      const int eliminated = s.pivots.eliminated, remaining = nf - eliminated;
      ensure_size(prev.delayed_rhs, prev.nd_in);
      prev.delayed_rhs.head(remaining) = y.segment(eliminated, remaining);
      prev.delayed_rhs.segment(remaining, mL - nS) = s.c_link.col(0).segment(nS, mL - nS);
      prev.g.col(0).head(np) = y.tail(np);
    }
  }

  // Forward: each front's backward substitution, then the state and the link multipliers.
  for (int k = 0; k < K; ++k) {
    Stage& s = stages[k];
    const int n = s.n_ext, nS = s.num_state, nU = n - nS, nd = s.nd_in, nf = s.nf;
    const int own = static_cast<int>(s.own_rows.size());
    const int np = k > 0 ? stages[k - 1].n_ext : 0;
    const int N = nf + np;
    auto y = s.front_y.head(N);
    const int eliminated = s.pivots.eliminated, remaining = nf - eliminated;
    if (k > 0) {
      Stage& prev = stages[k - 1];
      y.segment(eliminated, remaining) = s.delayed_solution.head(remaining);
      y.tail(np) = prev.w.col(0).head(np);
    }
    detail::front_backward(s.front.topLeftCorner(N, s.pivots.eliminated), s.pivots, y);
    auto x = s.ytmp.col(0).head(nf);  // in the front's variable order
    for (int p = 0; p < nf; ++p) x[s.pivots.order[p]] = y[p];
    auto wk = s.w.col(0).head(n);
    wk.tail(nU) = x.head(nU);
    if (k + 1 < K) {
      ensure_size(stages[k + 1].delayed_solution, nd);
      stages[k + 1].delayed_solution.head(nd) = x.segment(nU + own, nd);
    }
    for (int r = 0; r < own; ++r) rhs[s.own_rows[r]] = x[nU + r];
    if (k > 0) {
      Stage& prev = stages[k - 1];
      const int mL = static_cast<int>(prev.link_rows.size());
      const auto F = s.state_from_previous.topLeftCorner(nS, np);
      wk.head(nS) = s.f.col(0).head(nS);
      wk.head(nS).noalias() += F * prev.w.col(0).head(np);
      // E^T lambda = g_s - Hss s - Hsu u - A_s^T y_own - Dp_s^T d - X^T w_prev.
      const auto H = s.reduced_hessian.topLeftCorner(n, n);
      auto top = s.link_dual.col(0).head(mL);
      top.head(nS) = s.gs0.head(nS);
      top.head(nS).noalias() -= H.topRows(nS) * wk;
      top.head(nS).noalias() -=
          s.own_jacobian.topLeftCorner(own, nS).transpose() * x.segment(nU, own);
      top.head(nS).noalias() -=
          s.delayed_coupling.topLeftCorner(nd, nS).transpose() * x.segment(nU + own, nd);
      if (prev.has_cross_hessian)
        top.segment(prev.cross_col0, prev.cross_cols).noalias() -=
            prev.cross_hessian
                .block(prev.cross_row0, prev.cross_col0, prev.cross_rows, prev.cross_cols)
                .transpose() *
            prev.w.col(0).segment(prev.cross_row0, prev.cross_rows);
      const Eigen::Ref<MatrixXd> QE = s.link_qr.topLeftCorner(mL, nS);
      QE.topRows(nS).triangularView<Eigen::Upper>().transpose().solveInPlace(top.head(nS));
      top.tail(mL - nS) = s.delayed_solution.segment(remaining, mL - nS);
      detail::apply_qr(QE, s.link_tau.data(), nS, top, reflector_work.data());
      for (int i = 0; i < mL; ++i) rhs[prev.link_rows[i]] = top[i];
    }
  }
  for_each_stage([&](int k, int) {
    Stage& s = stages[k];
    for (int j = 0; j < s.n; ++j) rhs[s.primal[j]] = s.w(j, 0);
    recover_inequalities(s, 0, rhs);
  });
}

// With a stage's primal solution w, its inequality rows' multipliers and slacks (condensed
// by condense_inequalities) into rhs.
void KnotKktSolver::Impl::recover_inequalities(Stage& s, int column, double* x) {
  const int inequalities = static_cast<int>(s.inequality_rows.size());
  if (inequalities == 0) return;
  // J w column by column over the columns the rows touch (see gather).
  const auto w = s.w.col(column);
  auto Jw = s.inequality_work.col(column).head(inequalities);
  Jw.setZero();
  const auto J = s.inequality_jacobian.topRows(inequalities);
  for (int j : s.inequality_columns) Jw += w[j] * J.col(j);
  for (int i = 0; i < inequalities; ++i) {
    const double c = s.slack_coupling[i], sigma = s.slack_diagonal[i],
                 delta = s.inequality_regularization[i];
    const double jw = Jw[i], r_d = s.inequality_rhs(i, column), r_s = s.slack_rhs(i, column);
    const double yd = s.condensed[i] * (jw - r_d) + c * r_s / (c * c + delta * sigma);
    x[s.inequality_rows[i]] = yd;
    // The slack from whichever of its two rows is better conditioned: the slack row
    // (sigma ds + c dy = r_s) when sigma dominates, since dividing the inequality row's
    // cancellation by c would leave an error that sigma multiplies (barrier terms of 1e10).
    x[s.slacks[i]] =
        std::abs(sigma) >= std::abs(c) ? (r_s - c * yd) / sigma : (r_d + delta * yd - jw) / c;
  }
}

const char* kkt_elimination_name(KktElimination elimination) {
  switch (elimination) {
    case KktElimination::Pivoted:
      return "Pivoted";
    case KktElimination::Riccati:
      return "Riccati";
    case KktElimination::Automatic:
      return "Automatic";
  }
  return "unknown";
}

KnotKktSolver::KnotKktSolver(const KktLayout& layout, std::vector<int> rows,
                             std::vector<int> columns, KktElimination elimination)
    : impl_(std::make_unique<Impl>(layout, std::move(rows), std::move(columns), elimination)) {}

KnotKktSolver::~KnotKktSolver() = default;

int KnotKktSolver::dimension() const { return impl_->dimension; }
int KnotKktSolver::num_primal() const { return impl_->num_primal; }
int KnotKktSolver::num_dual() const { return impl_->num_dual; }

KktFactorizationStatus KnotKktSolver::factorize(const double* values) {
  return impl_->factorize(values);
}
double* KnotKktSolver::value_buffer() { return impl_->values.data(); }

KktInertia KnotKktSolver::inertia() const { return impl_->inertia; }
void KnotKktSolver::set_threads(int threads) {
  Impl& d = *impl_;
  threads = std::max(threads, 1);
  if (threads == static_cast<int>(d.link_work.size())) return;
  d.pool = threads > 1 ? std::make_unique<WorkerPool>(threads) : nullptr;
  const std::size_t widest = d.link_work[0].reflector.size();
  d.link_work.resize(static_cast<std::size_t>(threads));
  for (Impl::LinkWork& w : d.link_work) w.reflector.assign(widest, 0.0);
}

void KnotKktSolver::set_breakdown(KktBreakdown breakdown) { impl_->breakdown = breakdown; }
void KnotKktSolver::set_equilibration(bool equilibrate) { impl_->equilibrate = equilibrate; }
void KnotKktSolver::set_stop_at_wrong_inertia(bool stop) { impl_->stop_at_wrong_inertia = stop; }
KktElimination KnotKktSolver::last_elimination() const {
  return impl_->pivoted ? KktElimination::Pivoted : KktElimination::Riccati;
}
const std::string& KnotKktSolver::diagnosis() const { return impl_->diagnosis; }

void KnotKktSolver::Impl::accumulate_product(const double* x, double* out, double sign,
                                             int vectors) const {
  // The pattern in two halves, the second summed into a buffer of its own and added at the
  // end: the halves run on two threads where there are, and the sums are the same for any
  // number of threads.
  const Eigen::Index size = static_cast<Eigen::Index>(vectors) * dimension;
  ensure_size(product_half, size);
  product_half.head(size).setZero();
  // One reference captured keeps the task within std::function's own storage (no allocation).
  const struct {
    const Impl& impl;
    const double* x;
    double* out;
    double sign;
    Eigen::Index size;
  } job{*this, x, out, sign, size};
  const auto half = [&job](int part) {
    if (part > 1) return;
    const Impl& d = job.impl;
    double* into = part == 0 ? job.out : d.product_half.data();
    const std::size_t middle = d.rows.size() / 2;
    const std::size_t first = part == 0 ? 0 : middle, last = part == 0 ? middle : d.rows.size();
    for (std::size_t e = first; e < last; ++e) {
      const int i = d.rows[e], j = d.columns[e];
      const double value = job.sign * d.values[e];
      for (Eigen::Index o = 0; o < job.size; o += d.dimension) {
        into[o + i] += value * job.x[o + j];
        if (i != j) into[o + j] += value * job.x[o + i];
      }
    }
  };
  if (pool) {
    pool->run(half);
  } else {
    half(0);
    half(1);
  }
  Eigen::Map<VectorXd>(out, size) += product_half.head(size);
}

void KnotKktSolver::multiply(const double* x, double* out) const {
  std::fill(out, out + impl_->dimension, 0.0);
  impl_->accumulate_product(x, out, 1, 1);
}

double KnotKktSolver::solve(double* rhs, double tolerance, int max_refinements,
                            KktResidualTest test) {
  double relative = 0;
  solve_columns(rhs, 1, &relative, tolerance, max_refinements, test);
  return relative;
}

void KnotKktSolver::solve_columns(double* rhs, int columns, double* relative, double tolerance,
                                  int max_refinements, KktResidualTest test) {
  Impl& d = *impl_;
  if (!d.factorized) throw std::logic_error("KnotKktSolver::solve before a factorization");
  if (columns < 1)
    throw std::invalid_argument("KnotKktSolver::solve_columns: " + std::to_string(columns) +
                                " right-hand sides");
  const int N = d.dimension;
  Eigen::Map<MatrixXd> x(rhs, N, columns);
  ensure_size(d.original_rhs, N, columns);
  ensure_size(d.residual, N, columns);
  auto b = d.original_rhs.leftCols(columns);
  auto residual = d.residual.leftCols(columns);
  b = x;
  d.rhs_scale.assign(columns, 0);
  d.last_measure.assign(columns, std::numeric_limits<double>::infinity());
  d.refining.clear();
  for (int c = 0; c < columns; ++c) {
    d.rhs_scale[c] = std::max(b.col(c).cwiseAbs().maxCoeff(), 1e-300);
    d.refining.push_back(c);
  }
  d.apply_inverse(rhs, columns);
  for (int step = 0; !d.refining.empty(); ++step) {
    residual = b;
    d.accumulate_product(rhs, d.residual.data(), -1, columns);
    // Each column is refined as long as it needs: the ones that do are moved to the front
    // of the residual, whose first columns one pass then solves.
    int kept = 0;
    for (int c : d.refining) {
      const double largest = residual.col(c).cwiseAbs().maxCoeff();
      relative[c] = largest / d.rhs_scale[c];
      const double measure =
          test == KktResidualTest::RightHandSide
              ? relative[c]
              : kkt_residual_ratio(largest, x.col(c).cwiseAbs().maxCoeff(), d.rhs_scale[c]);
      // A step that does not reduce the residual has reached what the factorization's
      // accuracy allows: on the ANYmal jump's first iterates the residual stays at 2-3e-9
      // over ten steps.
      if (measure <= tolerance || step >= max_refinements || !(measure < d.last_measure[c]))
        continue;
      d.last_measure[c] = measure;
      if (kept != c) residual.col(kept) = residual.col(c);  // kept < c: not read again
      d.refining[kept++] = c;
    }
    d.refining.resize(kept);
    if (kept == 0) break;
    d.apply_inverse(d.residual.data(), kept);
    for (int i = 0; i < kept; ++i) x.col(d.refining[i]) += residual.col(i);
  }
}

}  // namespace torq
