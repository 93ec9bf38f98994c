#pragma once
// The Ipopt view of a Transcription (internal to the adapter, alive for one solve). Every
// callback delegates: structure once, values in the same order, the new_x flag to set the
// evaluation point once so that f, g and their derivatives share one dynamics pass.
#include <IpTNLP.hpp>
#include <chrono>
#include <functional>
#include <limits>

#include "torq/solvers/solve_result.hpp"
#include "torq/transcription/transcription.hpp"

namespace torq::detail {

class TranscriptionNlp : public Ipopt::TNLP {
 public:
  using Index = Ipopt::Index;
  using Number = Ipopt::Number;

  /// Writes the final point, objective, violation and per-iteration log into `result`.
  TranscriptionNlp(Transcription& transcription, const VectorX<double>& initial_guess,
                   SolveResult& result,
                   std::function<bool(const IterationRecord&)> on_iteration = {},
                   double max_wall_time_s = std::numeric_limits<double>::infinity());

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override;
  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override;
  bool get_scaling_parameters(Number& obj_scaling, bool& use_x_scaling, Index n, Number* x_scaling,
                              bool& use_g_scaling, Index m, Number* g_scaling) override;
  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* z_L, Number* z_U,
                          Index m, bool init_lambda, Number* lambda) override;
  bool eval_f(Index n, const Number* x, bool new_x, Number& obj_value) override;
  bool eval_grad_f(Index n, const Number* x, bool new_x, Number* grad_f) override;
  bool eval_g(Index n, const Number* x, bool new_x, Index m, Number* g) override;
  bool eval_jac_g(Index n, const Number* x, bool new_x, Index m, Index nele_jac, Index* iRow,
                  Index* jCol, Number* values) override;
  bool eval_h(Index n, const Number* x, bool new_x, Number obj_factor, Index m,
              const Number* lambda, bool new_lambda, Index nele_hess, Index* iRow, Index* jCol,
              Number* values) override;
  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number* z_L,
                         const Number* z_U, Index m, const Number* g, const Number* lambda,
                         Number obj_value, const Ipopt::IpoptData* ip_data,
                         Ipopt::IpoptCalculatedQuantities* ip_cq) override;
  bool intermediate_callback(Ipopt::AlgorithmMode mode, Index iter, Number obj_value, Number inf_pr,
                             Number inf_du, Number mu, Number d_norm, Number regularization_size,
                             Number alpha_du, Number alpha_pr, Index ls_trials,
                             const Ipopt::IpoptData* ip_data,
                             Ipopt::IpoptCalculatedQuantities* ip_cq) override;

  /// Starts Ipopt from these multipliers too (when its warm_start_init_point asks for them);
  /// they must outlive the solve.
  void set_warm_start(const Multipliers* multipliers) { warm_start_ = multipliers; }

  /// Whether the last evaluation failed (an exception or a non-finite value), and why.
  bool last_evaluation_failed() const { return last_evaluation_failed_; }
  /// The iterate of the smallest primal infeasibility seen (regular iterations only), or
  /// empty when none could be read.
  const VectorX<double>& least_infeasible_iterate() const { return least_infeasible_; }
  int least_infeasible_iteration() const { return least_infeasible_iteration_; }
  const std::string& evaluation_error() const { return evaluation_error_; }
  /// Where the first evaluation that was not finite was not ("the inverse dynamics defect at
  /// knot 57 ..."), or empty. Once there is one, the solve stops at the end of the iteration.
  const std::string& non_finite_evaluation() const { return non_finite_evaluation_; }
  /// Whether the solve was stopped for having run longer than max_wall_time_s (Ipopt 3.11
  /// limits CPU time only; torq checks the wall clock at the end of every iteration).
  bool wall_time_exceeded() const { return wall_time_exceeded_; }

 private:
  /// Sets the evaluation point when Ipopt says it is new, then runs `evaluate`, turning an
  /// exception or a non-finite result into a failed evaluation.
  template <typename Evaluate>
  bool guarded(const Number* x, bool new_x, const Evaluate& evaluate,
               const VectorX<double>* multipliers = nullptr, double objective_factor = 0);

  Transcription& transcription_;
  VectorX<double> initial_guess_;
  const Multipliers* warm_start_ = nullptr;
  SolveResult& result_;
  std::chrono::steady_clock::time_point start_;
  std::function<bool(const IterationRecord&)> on_iteration_;
  double max_wall_time_s_;
  bool wall_time_exceeded_ = false;
  bool last_evaluation_failed_ = false;
  VectorX<double> least_infeasible_;
  double least_infeasibility_ = std::numeric_limits<double>::infinity();
  int least_infeasible_iteration_ = -1;
  std::string evaluation_error_;
  std::string non_finite_evaluation_;
};

}  // namespace torq::detail
