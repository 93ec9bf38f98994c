#include "knot_linear_solver.hpp"

#include <HSLLoader.h>

#include <chrono>
#include <optional>
#include <stdexcept>
#include <vector>

namespace torq::detail {

KktLayout ipopt_kkt_layout(const Transcription& transcription, bool restoration) {
  const KnotLayout& knots = transcription.knot_layout();
  const VectorX<double>& lower = transcription.constraint_lower_bounds();
  const VectorX<double>& upper = transcription.constraint_upper_bounds();
  std::vector<int> equality_knots, inequality_knots;
  for (int row = 0; row < transcription.num_constraints(); ++row)
    (lower[row] == upper[row] ? equality_knots : inequality_knots).push_back(knots.row_knot[row]);
  KktLayout layout;
  layout.num_stages = knots.num_knots;
  auto add = [&](const std::vector<int>& stages, KktIndexKind kind) {
    for (int stage : stages) {
      layout.stage.push_back(stage);
      layout.kind.push_back(kind);
    }
  };
  std::vector<int> free_knots;
  for (int j = 0; j < transcription.num_variables(); ++j)
    if (!knots.variable_fixed[j]) free_knots.push_back(knots.variable_knot[j]);
  add(free_knots, KktIndexKind::Primal);
  if (restoration) {  // n_c, p_c, n_d, p_d
    add(equality_knots, KktIndexKind::Primal);
    add(equality_knots, KktIndexKind::Primal);
    add(inequality_knots, KktIndexKind::Primal);
    add(inequality_knots, KktIndexKind::Primal);
  }
  add(inequality_knots, KktIndexKind::Slack);
  add(equality_knots, KktIndexKind::EqualityMultiplier);
  add(inequality_knots, KktIndexKind::InequalityMultiplier);
  return layout;
}

struct KnotLinearSolverScope::Context {
  KktLayout main_layout, restoration_layout;
  const KktLayout* layout = nullptr;  // the one of the analysed system
  std::vector<int> rows, columns;     // its pattern, 0-based
  std::function<void(const KktMatrixView&)> on_factorization;
  KktElimination elimination = KktElimination::Automatic;
  int threads = 1;  // the transcription's: the solver pairs the knots' link rows on them
  std::unique_ptr<KnotKktSolver> solver;
  std::string error;
  int factorizations = 0;
  double factorization_seconds = 0;
};

namespace {

thread_local KnotLinearSolverScope::Context* current = nullptr;

// MA27's INFO entries that Ipopt reads (Fortran numbering minus one).
constexpr int kFlag = 0, kError = 1, kRealSpace = 4, kIntegerSpace = 5, kRealCompressions = 11,
              kIntegerCompressions = 12, kNegativeEigenvalues = 14;
constexpr int kInfoSize = 20;

void clear_info(ipfint* info) {
  for (int i = 0; i < kInfoSize; ++i) info[i] = 0;
}

void initialize(ipfint* icntl, double* cntl) {
  for (int i = 0; i < 30; ++i) icntl[i] = 0;
  for (int i = 0; i < 5; ++i) cntl[i] = 0;
}

void analyse(ipfint* n, ipfint* nz, const ipfint* irn, const ipfint* icn, ipfint*, ipfint*, ipfint*,
             ipfint*, ipfint* nsteps, ipfint*, ipfint*, double*, ipfint* info, double* ops) {
  clear_info(info);
  *nsteps = 1;
  *ops = 0;
  KnotLinearSolverScope::Context* context = current;
  if (!context) {
    info[kFlag] = -1;
    return;
  }
  context->solver.reset();
  const KktLayout* layout = nullptr;
  for (const KktLayout* candidate : {&context->main_layout, &context->restoration_layout})
    if (static_cast<int>(candidate->stage.size()) == *n) layout = candidate;
  if (!layout) {
    context->error = "torq linear solver: Ipopt's system has dimension " + std::to_string(*n) +
                     ", which matches neither the transcription's nor its restoration's";
    info[kFlag] = -1;
    return;
  }
  std::vector<int>& rows = context->rows;
  std::vector<int>& columns = context->columns;
  rows.resize(*nz);
  columns.resize(*nz);
  for (int e = 0; e < *nz; ++e) {
    rows[e] = irn[e] - 1;
    columns[e] = icn[e] - 1;
  }
  context->layout = layout;
  try {
    context->solver = std::make_unique<KnotKktSolver>(*layout, rows, columns, context->elimination);
    context->solver->set_threads(context->threads);
    // Ipopt refactorizes a matrix of the wrong inertia with a larger delta_w before it solves
    // with it: the count need only differ from the multipliers' number.
    context->solver->set_stop_at_wrong_inertia(true);
  } catch (const std::exception& error) {
    context->error = std::string("torq linear solver: ") + error.what();
    info[kFlag] = -1;
    return;
  }
  // Ipopt sizes its (unused) factor arrays from these: keep them small.
  info[kRealSpace] = *nz;
  info[kIntegerSpace] = 1;
}

void factorize(ipfint*, ipfint*, const ipfint*, const ipfint*, double* a, ipfint*, ipfint*, ipfint*,
               ipfint*, ipfint*, ipfint* maxfrt, ipfint*, ipfint*, double*, ipfint* info) {
  clear_info(info);
  *maxfrt = 1;
  KnotLinearSolverScope::Context* context = current;
  if (!context || !context->solver) {
    info[kFlag] = -1;
    return;
  }
  if (context->on_factorization)
    context->on_factorization({*context->layout, context->rows, context->columns, a});
  const auto start = std::chrono::steady_clock::now();
  const KktFactorizationStatus status = context->solver->factorize(a);
  context->factorization_seconds +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ++context->factorizations;
  info[kRealCompressions] = info[kIntegerCompressions] = 0;
  // Ipopt's MA27 interface has no status for a breakdown: as singular, Ipopt regularizes.
  if (status == KktFactorizationStatus::Singular || status == KktFactorizationStatus::Breakdown) {
    info[kFlag] = 3;  // rank deficient: Ipopt regularizes
    info[kError] = context->solver->dimension() - 1;
    return;
  }
  // With a positive definite reduced Hessian at every stage the inertia is a minimizer's;
  // otherwise the count where the factorization stopped, made to differ from the
  // multipliers' number.
  info[kNegativeEigenvalues] =
      status == KktFactorizationStatus::Success
          ? context->solver->num_dual()
          : context->solver->inertia().negative +
                (context->solver->inertia().negative == context->solver->num_dual() ? 1 : 0);
}

void solve(ipfint*, double*, ipfint*, ipfint*, ipfint*, double*, ipfint*, double* rhs, ipfint*,
           ipfint*, ipfint*, double*) {
  KnotLinearSolverScope::Context* context = current;
  if (!context || !context->solver) return;
  context->solver->solve(rhs, 1e-10, 10);
}

}  // namespace

KnotLinearSolverScope::KnotLinearSolverScope(
    const Transcription& transcription, KktElimination elimination,
    std::function<void(const KktMatrixView&)> on_factorization)
    : context_(std::make_unique<Context>()) {
  context_->on_factorization = std::move(on_factorization);
  context_->elimination = elimination;
  context_->threads = transcription.threads();
  context_->main_layout = ipopt_kkt_layout(transcription, false);
  context_->restoration_layout = ipopt_kkt_layout(transcription, true);
  current = context_.get();
  LSL_setMA27(&analyse, &factorize, &solve, &initialize);
}

KnotLinearSolverScope::~KnotLinearSolverScope() {
  current = nullptr;
  LSL_setMA27(nullptr, nullptr, nullptr, nullptr);
}

const std::string& KnotLinearSolverScope::error() const { return context_->error; }
int KnotLinearSolverScope::factorizations() const { return context_->factorizations; }
double KnotLinearSolverScope::factorization_seconds() const {
  return context_->factorization_seconds;
}

}  // namespace torq::detail
