#include "transcription_nlp.hpp"

#include <IpIpoptCalculatedQuantities.hpp>
#include <IpIpoptData.hpp>
#include <IpOrigIpoptNLP.hpp>
#include <IpTNLPAdapter.hpp>
#include <algorithm>
#include <cmath>
#include <exception>

namespace torq::detail {

namespace {

VectorX<double> as_vector(const Ipopt::Number* x, Ipopt::Index n) {
  return Eigen::Map<const VectorX<double>>(x, n);
}

}  // namespace

TranscriptionNlp::TranscriptionNlp(Transcription& transcription,
                                   const VectorX<double>& initial_guess, SolveResult& result,
                                   std::function<bool(const IterationRecord&)> on_iteration,
                                   double max_wall_time_s)
    : transcription_(transcription),
      initial_guess_(initial_guess),
      result_(result),
      start_(std::chrono::steady_clock::now()),
      on_iteration_(std::move(on_iteration)),
      max_wall_time_s_(max_wall_time_s) {}

bool TranscriptionNlp::get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                                    IndexStyleEnum& index_style) {
  n = transcription_.num_variables();
  m = transcription_.num_constraints();
  nnz_jac_g = static_cast<Index>(transcription_.jacobian_rows().size());
  nnz_h_lag = static_cast<Index>(transcription_.hessian_rows().size());
  index_style = C_STYLE;
  return true;
}

bool TranscriptionNlp::get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                                       Number* g_u) {
  // Infinite bounds are below Ipopt's nlp_lower_bound_inf (above nlp_upper_bound_inf): none.
  std::copy_n(transcription_.variable_lower_bounds().data(), n, x_l);
  std::copy_n(transcription_.variable_upper_bounds().data(), n, x_u);
  std::copy_n(transcription_.constraint_lower_bounds().data(), m, g_l);
  std::copy_n(transcription_.constraint_upper_bounds().data(), m, g_u);
  return true;
}

bool TranscriptionNlp::get_scaling_parameters(Number& obj_scaling, bool& use_x_scaling, Index n,
                                              Number* x_scaling, bool& use_g_scaling, Index m,
                                              Number* g_scaling) {
  // x~ = x / magnitude; each row of g then scaled so that its largest derivative with
  // respect to x~ is at most 100 at the initial guess (Ipopt's gradient-based rule).
  constexpr double kLargestDerivative = 100;
  const VectorX<double> magnitudes = transcription_.typical_variable_magnitudes();
  obj_scaling = 1;
  use_x_scaling = true;
  for (Index i = 0; i < n; ++i) x_scaling[i] = 1 / magnitudes[i];
  transcription_.set_point(initial_guess_);
  const VectorX<double>& jacobian = transcription_.jacobian_values();
  VectorX<double> largest = VectorX<double>::Zero(m);
  for (Eigen::Index e = 0; e < jacobian.size(); ++e) {
    const int row = transcription_.jacobian_rows()[e],
              column = transcription_.jacobian_columns()[e];
    largest[row] = std::max(largest[row], std::abs(jacobian[e]) * magnitudes[column]);
  }
  use_g_scaling = true;
  for (Index i = 0; i < m; ++i)
    g_scaling[i] = largest[i] > kLargestDerivative ? kLargestDerivative / largest[i] : 1.0;
  return true;
}

bool TranscriptionNlp::get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* z_L,
                                          Number* z_U, Index m, bool init_lambda, Number* lambda) {
  if (init_x) std::copy_n(initial_guess_.data(), n, x);
  // Ipopt asks for multipliers only with warm_start_init_point=yes: a warm start's
  // (solve_with_ipopt sets the option), or, where the option came without them
  // (--ipopt-option), the values of Ipopt's cold start: bound multipliers of
  // bound_mult_init_val's default 1, constraint multipliers 0; that warm start then differs
  // from a cold one by its smaller pushes from the bounds.
  if (init_z) {
    if (warm_start_) {
      std::copy_n(warm_start_->lower_bound_multipliers.data(), n, z_L);
      std::copy_n(warm_start_->upper_bound_multipliers.data(), n, z_U);
    } else {
      std::fill_n(z_L, n, 1.0);
      std::fill_n(z_U, n, 1.0);
    }
  }
  if (init_lambda) {
    if (warm_start_)
      std::copy_n(warm_start_->constraint_multipliers.data(), m, lambda);
    else
      std::fill_n(lambda, m, 0.0);
  }
  return true;
}

template <typename Evaluate>
bool TranscriptionNlp::guarded(const Number* x, bool new_x, const Evaluate& evaluate,
                               const VectorX<double>* multipliers, double objective_factor) {
  try {
    if (new_x) transcription_.set_point(as_vector(x, transcription_.num_variables()));
    last_evaluation_failed_ = !evaluate();
    if (last_evaluation_failed_) {
      // Named once, at the first: later ones follow from it.
      const std::string where =
          transcription_.describe_non_finite_evaluation(objective_factor, multipliers);
      evaluation_error_ = "not finite: " + (where.empty() ? "a problem function" : where);
      if (non_finite_evaluation_.empty()) non_finite_evaluation_ = evaluation_error_;
    }
  } catch (const std::exception& error) {
    last_evaluation_failed_ = true;
    evaluation_error_ = error.what();
  }
  return !last_evaluation_failed_;
}

bool TranscriptionNlp::eval_f(Index, const Number* x, bool new_x, Number& obj_value) {
  return guarded(x, new_x, [&] {
    obj_value = transcription_.objective();
    return std::isfinite(obj_value);
  });
}

bool TranscriptionNlp::eval_grad_f(Index n, const Number* x, bool new_x, Number* grad_f) {
  return guarded(x, new_x, [&] {
    const VectorX<double>& gradient = transcription_.objective_gradient();
    std::copy_n(gradient.data(), n, grad_f);
    return gradient.allFinite();
  });
}

bool TranscriptionNlp::eval_g(Index, const Number* x, bool new_x, Index m, Number* g) {
  return guarded(x, new_x, [&] {
    const VectorX<double>& values = transcription_.constraint_values();
    std::copy_n(values.data(), m, g);
    return values.allFinite();
  });
}

bool TranscriptionNlp::eval_jac_g(Index, const Number* x, bool new_x, Index, Index nele_jac,
                                  Index* iRow, Index* jCol, Number* values) {
  if (!values) {
    std::copy_n(transcription_.jacobian_rows().data(), nele_jac, iRow);
    std::copy_n(transcription_.jacobian_columns().data(), nele_jac, jCol);
    return true;
  }
  return guarded(x, new_x, [&] {
    const VectorX<double>& jacobian = transcription_.jacobian_values();
    std::copy_n(jacobian.data(), nele_jac, values);
    return jacobian.allFinite();
  });
}

bool TranscriptionNlp::eval_h(Index, const Number* x, bool new_x, Number obj_factor, Index m,
                              const Number* lambda, bool, Index nele_hess, Index* iRow, Index* jCol,
                              Number* values) {
  if (!values) {
    std::copy_n(transcription_.hessian_rows().data(), nele_hess, iRow);
    std::copy_n(transcription_.hessian_columns().data(), nele_hess, jCol);
    return true;
  }
  const VectorX<double> multipliers = as_vector(lambda, m);
  return guarded(
      x, new_x,
      [&] {
        const VectorX<double>& hessian = transcription_.hessian_values(obj_factor, multipliers);
        std::copy_n(hessian.data(), nele_hess, values);
        return hessian.allFinite();
      },
      &multipliers, obj_factor);
}

void TranscriptionNlp::finalize_solution(Ipopt::SolverReturn, Index n, const Number* x,
                                         const Number* z_L, const Number* z_U, Index m,
                                         const Number*, const Number* lambda, Number obj_value,
                                         const Ipopt::IpoptData*,
                                         Ipopt::IpoptCalculatedQuantities*) {
  result_.x = as_vector(x, n);
  result_.objective = obj_value;
  // Ipopt's multipliers of the problem as posed (unscaled), with torq's sign convention.
  if (z_L && z_U && lambda) {
    result_.lower_bound_multipliers = as_vector(z_L, n);
    result_.upper_bound_multipliers = as_vector(z_U, n);
    result_.constraint_multipliers = as_vector(lambda, m);
  }
}

bool TranscriptionNlp::intermediate_callback(Ipopt::AlgorithmMode mode, Index iter,
                                             Number obj_value, Number inf_pr, Number, Number,
                                             Number, Number, Number, Number, Index,
                                             const Ipopt::IpoptData* ip_data,
                                             Ipopt::IpoptCalculatedQuantities* ip_cq) {
  // Keep the least infeasible iterate: a solve that stops early (iteration or time limit)
  // returns it rather than Ipopt's last iterate, which may be worse. Ipopt 3.11 hands the
  // iterate over only in its internal form: scaled, with the fixed variables removed.
  if (mode == Ipopt::RegularMode && ip_data && ip_cq && inf_pr < least_infeasibility_) {
    auto* original = dynamic_cast<Ipopt::OrigIpoptNLP*>(Ipopt::GetRawPtr(ip_cq->GetIpoptNLP()));
    auto* adapter =
        original ? dynamic_cast<Ipopt::TNLPAdapter*>(Ipopt::GetRawPtr(original->nlp())) : nullptr;
    if (adapter && Ipopt::IsValid(ip_data->curr())) {
      const Ipopt::SmartPtr<const Ipopt::Vector> x =
          original->NLP_scaling()->unapply_vector_scaling_x(ip_data->curr()->x());
      least_infeasible_.resize(transcription_.num_variables());
      adapter->ResortX(*x, least_infeasible_.data());
      least_infeasibility_ = inf_pr;
      least_infeasible_iteration_ = iter;
    }
  }
  const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start_;
  result_.log.push_back({iter, obj_value, inf_pr, elapsed.count()});
  // A NaN or an infinity stops the solve (Ipopt would otherwise only shorten its step):
  // the point is to say where it came from, not to step around it.
  if (!non_finite_evaluation_.empty()) return false;
  // The iteration is reported first (its progress line), then the clock checked.
  if (on_iteration_ && !on_iteration_(result_.log.back())) return false;
  if (elapsed.count() > max_wall_time_s_) {
    wall_time_exceeded_ = true;
    return false;
  }
  return true;
}

}  // namespace torq::detail
