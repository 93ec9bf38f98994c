// torq's knot-structured KKT solver against MUMPS on the same matrices: the KKT matrices
// Ipopt factorizes on real iterates of the reference tasks (at the paper's resolutions, both
// formulations), and of the ANYmal jump at 51 to 801 knots (the cost per knot must stay
// flat). Each matrix is factorized and solved by MUMPS and by torq's two eliminations
// (Riccati and pivoted; the default, automatic, is the pivoted one unless that stops),
// interleaved, repeated; the minimum time of each is printed with the inertia each reports
// and their relative residuals.
//
//   torq_kkt_bench [--repetitions N] [--task NAME]... [--iterations N] [--rate HZ]
//                  [--all-matrices] [--torq-only] [--dump DIR] [--no-sweep]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "support/kkt_capture.hpp"
#include "support/mumps_factorization.hpp"
#include "torq/common/heap_pages.hpp"
#include "torq/solvers/ipopt/ipopt_solver.hpp"
#include "torq/solvers/kkt/knot_kkt_solver.hpp"
#include "torq/tasks/task.hpp"

#ifndef TORQ_SOURCE_DIR
#error "TORQ_SOURCE_DIR must name the repository root"
#endif
#ifndef TORQ_BUILD_FLAGS
#define TORQ_BUILD_FLAGS "unknown"
#endif

namespace torq {
namespace {

struct Settings {
  int repetitions = 5;
  int iterations = 8;  // Ipopt iterations whose matrices are captured
  std::vector<std::string> tasks = {"iiwa_circle", "anymal_jump", "talos_jump"};
  bool sweep = true;
  double rate = 0;             // knots per second instead of the task file's (0: the file's)
  bool all_matrices = false;   // every captured matrix, not the first and the last
  bool torq_only = false;      // skip MUMPS (for profiling torq's solver)
  std::string dump_directory;  // write each matrix there as text, for offline analysis
};

using Matrix = test::CapturedKktMatrix;

constexpr int kPivotedKnots = 250;  // the pivoted elimination is timed up to this many knots

struct TorqTiming {
  double ms = 1e300, factor_ms = 1e300;
  int negative = 0;
  bool certified = false;
  double residual = 0;
  std::string diagnosis;  // why the factorization stopped, when it did
  // Two right-hand sides (an interior-point step with and without its corrector): solved one
  // after the other, and together in one pass over the factors (solve_columns).
  double two_solves_ms = 1e300, paired_ms = 1e300;
};

struct Timing {
  double mumps_ms = 1e300, mumps_factor_ms = 1e300;
  int mumps_negative = 0;
  double mumps_residual = 0;
  long mumps_factor_entries = 0;
  TorqTiming pivoted, riccati;
  // torq's factorizations that end at the first stage showing a wrong inertia, as both
  // interior-point methods use them (KnotKktSolver::set_stop_at_wrong_inertia).
  double riccati_stop_ms = 1e300, pivoted_stop_ms = 1e300;
};

// One factorization by torq, its time folded into the minimum so far.
KktFactorizationStatus time_factorization(KnotKktSolver& torq, const Matrix& m, double& ms) {
  const auto start = std::chrono::steady_clock::now();
  const KktFactorizationStatus status = torq.factorize(m.values.data());
  ms = std::min(
      ms,
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  return status;
}

// Both solvers' solves are refined as their interior-point methods refine them: Ipopt's
// (residual_ratio_max 1e-10, min_refinement_steps 1, max_refinement_steps 10) for MUMPS,
// torq's method's (the same ratio and limit, no step where the first solve meets it) for
// torq's.
constexpr double kRatioTolerance = 1e-10;
constexpr int kMostRefinements = 10;

// A MUMPS solve refined as Ipopt refines it: at least one step, then until the residual
// ratio is at most 1e-10 or stops falling.
void refined_mumps_solve(test::MumpsFactorization& mumps, const Matrix& m, const Eigen::VectorXd& b,
                         Eigen::VectorXd& x) {
  x = b;
  mumps.solve(x.data());
  const double rhs_norm = b.cwiseAbs().maxCoeff();
  double previous = std::numeric_limits<double>::infinity();
  for (int step = 0; step < kMostRefinements; ++step) {
    Eigen::VectorXd r = test::residual(m, x, b);
    const double ratio =
        kkt_residual_ratio(r.cwiseAbs().maxCoeff(), x.cwiseAbs().maxCoeff(), rhs_norm);
    if (step >= 1 && (ratio <= kRatioTolerance || !(ratio < previous))) break;
    previous = ratio;
    mumps.solve(r.data());
    x += r;
  }
}

// One factorization and solve by torq, its times folded into the minimum so far.
void time_torq(KnotKktSolver& torq, const Matrix& m, const Eigen::VectorXd& b, TorqTiming& t) {
  const auto start = std::chrono::steady_clock::now();
  const KktFactorizationStatus status = time_factorization(torq, m, t.factor_ms);
  Eigen::VectorXd x = b;
  const bool solvable =
      status == KktFactorizationStatus::Success || status == KktFactorizationStatus::WrongInertia;
  // As torq's interior-point method solves: refined until Ipopt's residual ratio is at most
  // 1e-10, for at most 10 steps.
  if (solvable)
    torq.solve(x.data(), kRatioTolerance, kMostRefinements,
               KktResidualTest::SolutionAndRightHandSide);
  t.ms = std::min(
      t.ms,
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  t.certified = status == KktFactorizationStatus::Success;
  t.negative = t.certified ? torq.num_dual() : torq.inertia().negative;
  t.residual = solvable ? test::relative_residual(m, x, b) : -1;
  t.diagnosis = torq.diagnosis();
  if (!solvable) return;
  Eigen::MatrixXd pair(b.size(), 2);
  pair.col(0) = b;
  pair.col(1) = b.reverse();
  auto since = [](auto start) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
        .count();
  };
  Eigen::MatrixXd one = pair;
  const auto singles = std::chrono::steady_clock::now();
  constexpr auto kRatio = KktResidualTest::SolutionAndRightHandSide;
  torq.solve(one.col(0).data(), kRatioTolerance, kMostRefinements, kRatio);
  torq.solve(one.col(1).data(), kRatioTolerance, kMostRefinements, kRatio);
  t.two_solves_ms = std::min(t.two_solves_ms, since(singles));
  one = pair;
  double relative[2];
  const auto paired = std::chrono::steady_clock::now();
  torq.solve_columns(one.data(), 2, relative, kRatioTolerance, kMostRefinements, kRatio);
  t.paired_ms = std::min(t.paired_ms, since(paired));
}

Timing time_matrix(const Matrix& m, int repetitions, bool torq_only, bool pivoted_too) {
  const int n = static_cast<int>(m.layout.stage.size());
  test::MumpsFactorization mumps(n, m.rows, m.columns);
  KnotKktSolver pivoted(m.layout, m.rows, m.columns, KktElimination::Pivoted);
  KnotKktSolver riccati(m.layout, m.rows, m.columns, KktElimination::Riccati);
  KnotKktSolver pivoted_stop(m.layout, m.rows, m.columns, KktElimination::Pivoted);
  KnotKktSolver riccati_stop(m.layout, m.rows, m.columns, KktElimination::Riccati);
  pivoted_stop.set_stop_at_wrong_inertia(true);
  riccati_stop.set_stop_at_wrong_inertia(true);
  Eigen::VectorXd b(n);
  for (int i = 0; i < n; ++i) b[i] = std::sin(1.0 + i);  // a fixed, dense right-hand side
  Timing t;
  Eigen::VectorXd x;
  // --torq-only: MUMPS neither factorizes nor solves (a solve without a factorization would
  // time nothing), and its columns print nan.
  if (torq_only) t.mumps_ms = t.mumps_factor_ms = t.mumps_residual = NAN;
  if (!pivoted_too) t.pivoted_stop_ms = NAN;
  for (int r = 0; r < repetitions; ++r) {
    if (!torq_only) {
      const auto start = std::chrono::steady_clock::now();
      mumps.factorize(m.values.data());
      t.mumps_factor_ms = std::min(t.mumps_factor_ms, std::chrono::duration<double, std::milli>(
                                                          std::chrono::steady_clock::now() - start)
                                                          .count());
      refined_mumps_solve(mumps, m, b, x);
      t.mumps_ms = std::min(t.mumps_ms, std::chrono::duration<double, std::milli>(
                                            std::chrono::steady_clock::now() - start)
                                            .count());
      t.mumps_negative = mumps.negative_eigenvalues();
      t.mumps_factor_entries = mumps.factor_entries();
      t.mumps_residual = test::relative_residual(m, x, b);
    }
    if (pivoted_too) time_torq(pivoted, m, b, t.pivoted);
    time_torq(riccati, m, b, t.riccati);
    if (pivoted_too) time_factorization(pivoted_stop, m, t.pivoted_stop_ms);
    time_factorization(riccati_stop, m, t.riccati_stop_ms);
  }
  return t;
}

std::string cpu_model() {
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpuinfo, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown";
}

Task task_at_rate(const std::string& name, double rate) {
  const std::string path = std::string(TORQ_SOURCE_DIR) + "/tasks/" + name + ".yaml";
  if (rate <= 0) return load_task(path);
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  const std::string changed = std::regex_replace(text.str(), std::regex("\\nrate: *[0-9.]+"),
                                                 "\nrate: " + std::to_string(rate));
  return parse_task(changed, path, std::string(TORQ_SOURCE_DIR) + "/tasks");
}

void run(const std::string& name, double rate, DynamicsFormulation dynamics,
         const Settings& settings, bool all_matrices) {
  const Task task = task_at_rate(name, rate);
  const std::vector<Matrix> matrices =
      test::capture_kkt_matrices(task, dynamics, settings.iterations);
  // The first matrix, and the last (a later iterate), unless all are asked for.
  std::vector<std::size_t> chosen;
  for (std::size_t i = 0; i < matrices.size(); ++i)
    if (all_matrices || i == 0 || i + 1 == matrices.size()) chosen.push_back(i);
  for (std::size_t i : chosen) {
    const Matrix& m = matrices[i];
    if (!settings.dump_directory.empty()) {
      std::ofstream out(settings.dump_directory + "/" + name + "_" +
                        std::string(dynamics_formulation_name(dynamics)) + "_" + std::to_string(i) +
                        ".txt");
      out.precision(17);
      out << m.layout.stage.size() << " " << m.rows.size() << "\n";
      for (std::size_t j = 0; j < m.layout.stage.size(); ++j)
        out << m.layout.stage[j] << " " << static_cast<int>(m.layout.kind[j]) << "\n";
      for (std::size_t e = 0; e < m.rows.size(); ++e)
        out << m.rows[e] << " " << m.columns[e] << " " << m.values[e] << "\n";
    }
    // The pivoted elimination's fronts grow with the knots (README): beyond a few hundred
    // knots one factorization takes minutes, or stops at its cap on delays.
    const bool pivoted_too = task.problem.num_knots <= kPivotedKnots;
    const Timing t = time_matrix(m, settings.repetitions, settings.torq_only, pivoted_too);
    const int knots = task.problem.num_knots;
    std::printf(
        "%-12s %-8s %5d %4zu %7zu %9.2f %9.2f %9.2f %9.2f %6.1f %6.1f %8.1f %7d %7d%s %9.1e "
        "%9.1e %6.1f  %9.2f %7d%s %9.1e  %7.2f %7.2f  %7.2f %7.2f\n",
        name.c_str(), dynamics_formulation_name(dynamics).data(), knots, i, m.layout.stage.size(),
        t.mumps_factor_ms, t.mumps_ms, t.riccati.factor_ms, t.riccati.ms,
        t.mumps_factor_ms / t.riccati.factor_ms, t.mumps_ms / t.riccati.ms,
        1000 * t.riccati.ms / knots, t.mumps_negative, t.riccati.negative,
        t.riccati.certified ? " " : "*", t.mumps_residual, t.riccati.residual,
        t.mumps_factor_entries / 1e6, pivoted_too ? t.pivoted.ms : NAN, t.pivoted.negative,
        t.pivoted.certified ? " " : "*", t.pivoted.residual, t.riccati.two_solves_ms,
        t.riccati.paired_ms, t.riccati_stop_ms, t.pivoted_stop_ms);
    for (const auto& [elimination, timing] :
         {std::pair{"Riccati", &t.riccati}, {"pivoted", &t.pivoted}})
      if (timing->residual < 0 && !timing->diagnosis.empty())
        std::printf("    %s: singular, %s\n", elimination, timing->diagnosis.c_str());
    std::fflush(stdout);
  }
}

}  // namespace
}  // namespace torq

int main(int argc, char** argv) {
  using namespace torq;
  retain_freed_memory();
  back_heap_with_huge_pages(1L << 30);  // as the torq command line does
  Settings settings;
  std::vector<std::string> tasks;
  for (int i = 1; i < argc; ++i) {
    const std::string argument = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "torq_kkt_bench: " << argument << ": expected a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (argument == "--repetitions") {
      settings.repetitions = std::max(1, std::atoi(value().c_str()));
    } else if (argument == "--iterations") {
      settings.iterations = std::max(1, std::atoi(value().c_str()));
    } else if (argument == "--task") {
      tasks.push_back(value());
    } else if (argument == "--rate") {
      settings.rate = std::atof(value().c_str());
    } else if (argument == "--all-matrices") {
      settings.all_matrices = true;
    } else if (argument == "--torq-only") {
      settings.torq_only = true;
    } else if (argument == "--dump") {
      settings.dump_directory = value();
    } else if (argument == "--no-sweep") {
      settings.sweep = false;
    } else {
      std::cerr << "usage: torq_kkt_bench [--repetitions N] [--iterations N] [--task NAME]... "
                   "[--rate HZ] [--all-matrices] [--torq-only] [--dump DIR] [--no-sweep]\n";
      return argument == "--help" ? 0 : 2;
    }
  }
  if (!tasks.empty()) settings.tasks = tasks;
  std::printf("machine:  %s, %u logical CPU(s)\nflags:    %s\n", cpu_model().c_str(),
              std::thread::hardware_concurrency(), TORQ_BUILD_FLAGS);
  std::printf(
      "times:    ms, minimum of %d interleaved repetitions: the factorization alone (fact) and "
      "with one solve, refined as each solver's interior-point method refines it (Ipopt's "
      "residual ratio 1e-10, for MUMPS at least one step); ratios MUMPS / torq\n",
      settings.repetitions);
  std::printf(
      "inertia:  negative eigenvalues (MUMPS's pivots; torq's count, * where the matrix has "
      "not a minimizer's inertia)\ntorq:     the Riccati elimination; pivoted: "
      "the pivoted elimination, factorization + solve (nan: not timed, over 250 knots); res -1: "
      "singular\n2 rhs:    the Riccati elimination's solves of two right-hand sides, ms: one after "
      "the other (2 x 1), and together (1 x 2)\nstop:     factorizations that end at the first "
      "stage showing a wrong inertia, as torq's interior-point method and Ipopt use them, ms: "
      "Riccati (r stop), pivoted (p stop)\n\n");
  std::printf(
      "%-12s %-8s %5s %4s %7s %9s %9s %9s %9s %6s %6s %8s %7s %7s  %9s %9s %6s  %9s %7s  %9s  "
      "%7s %7s  %7s %7s\n",
      "task", "dynamics", "knots", "mat", "dim", "MUMPS fac", "MUMPS", "torq fact", "torq",
      "r fact", "ratio", "us/knot", "neg M", "neg T", "res M", "res T", "fill M", "pivoted",
      "neg P", "res P", "2 x 1", "1 x 2", "r stop", "p stop");
  for (const std::string& name : settings.tasks)
    for (DynamicsFormulation dynamics :
         {DynamicsFormulation::Inverse, DynamicsFormulation::Forward})
      run(name, settings.rate, dynamics, settings, settings.all_matrices);
  if (settings.sweep) {
    std::printf("\nANYmal jump, 2 s at 25 to 400 Hz (the first matrix of each solve)\n");
    for (DynamicsFormulation dynamics :
         {DynamicsFormulation::Inverse, DynamicsFormulation::Forward})
      for (double rate : {25.0, 50.0, 100.0, 200.0, 400.0}) {
        Settings one = settings;
        one.iterations = 1;
        run("anymal_jump", rate, dynamics, one, false);
      }
  }
  std::printf("\nfill M: entries of MUMPS's factor, millions.\n");
  return 0;
}
