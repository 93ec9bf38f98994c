// Per-call times of the derivatives on the three bundled robots (issue 3, item 8):
//   rnea_derivatives   inverse_dynamics_derivatives: dID/dq, dID/dv and M
//   aba_derivatives    forward_dynamics_derivatives: dFD/dq, dFD/dv, M^-1
//   id_gradient        inverse_dynamics_gradient: d(mu^T ID)/d(q, v, a), O(n)
//   id_hessian         Hessian of mu^T ID over (q, v, a, lambda)
//   fd_hessian         Hessian of mu^T FD over (q, v, tau, lambda)
//   frame_hessian      Hessian of mu^T p(q), the foot / end-effector position
// No contacts (Pinocchio's computeRNEADerivatives / computeABADerivatives have none).
#include "robot_fixture.hpp"
#include "torq/algorithms/forward_dynamics_derivatives.hpp"
#include "torq/algorithms/inverse_dynamics_gradient.hpp"
#include "torq/algorithms/second_order_derivatives.hpp"

namespace {

using namespace torq::bench;

const VectorX<double> kNoContactForces;

void bench_rnea_derivatives(benchmark::State& st, const RobotSpec& spec) {
  run(st, spec, [](const Fixture& fx, Data<double>& data, const State& s) {
    torq::inverse_dynamics_derivatives(fx.model, data, s.q, s.v, s.a, {}, kNoContactForces);
    benchmark::DoNotOptimize(data.dtau_dq.data());
    benchmark::ClobberMemory();
  });
}

void bench_aba_derivatives(benchmark::State& st, const RobotSpec& spec) {
  run(st, spec, [](const Fixture& fx, Data<double>& data, const State& s) {
    torq::forward_dynamics_derivatives(fx.model, data, s.q, s.v, s.tau, {}, kNoContactForces);
    benchmark::DoNotOptimize(data.ddq_dq.data());
    benchmark::ClobberMemory();
  });
}

void bench_id_gradient(benchmark::State& st, const RobotSpec& spec) {
  VectorX<double> gradient;
  run(st, spec, [&gradient](const Fixture& fx, Data<double>& data, const State& s) {
    gradient.resize(fx.model.nq + 2 * fx.model.nv);
    torq::inverse_dynamics_gradient(fx.model, data, s.q, s.v, s.a, {}, kNoContactForces, s.v,
                                    gradient);
    benchmark::DoNotOptimize(gradient.data());
    benchmark::ClobberMemory();
  });
}

/// Runs `body(second_order, state)` per iteration with one workspace per robot.
template <typename Body>
void run_second_order(benchmark::State& st, const RobotSpec& spec, Body body) {
  const Fixture* fixture = fixture_or_skip(st, spec);
  if (!fixture) return;
  const Fixture& fx = *fixture;
  torq::SecondOrderDerivatives second_order(fx.model);
  int k = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(body(fx, second_order, fx.states[k]).data());
    benchmark::ClobberMemory();
    k = (k + 1) & (kStatePoolSize - 1);
  }
  st.counters["nv"] = fx.model.nv;
}

void bench_id_hessian(benchmark::State& st, const RobotSpec& spec) {
  run_second_order(st, spec, [](const Fixture&, torq::SecondOrderDerivatives& so, const State& s) {
    return so.inverse_dynamics_hessian(s.q, s.v, s.a, {}, kNoContactForces, s.v);
  });
}

void bench_fd_hessian(benchmark::State& st, const RobotSpec& spec) {
  run_second_order(st, spec, [](const Fixture&, torq::SecondOrderDerivatives& so, const State& s) {
    return so.forward_dynamics_hessian(s.q, s.v, s.tau, {}, kNoContactForces, s.v);
  });
}

void bench_frame_hessian(benchmark::State& st, const RobotSpec& spec) {
  run_second_order(
      st, spec, [](const Fixture& fx, torq::SecondOrderDerivatives& so, const State& s) {
        return so.frame_position_hessian(s.q, fx.frame, torq::Vector3<double>(0.3, -0.4, 1.0));
      });
}

const bool registered = [] {
  register_for_every_robot("rnea_derivatives", bench_rnea_derivatives);
  register_for_every_robot("aba_derivatives", bench_aba_derivatives);
  register_for_every_robot("id_gradient", bench_id_gradient);
  register_for_every_robot("id_hessian", bench_id_hessian);
  register_for_every_robot("fd_hessian", bench_fd_hessian);
  register_for_every_robot("frame_hessian", bench_frame_hessian);
  return true;
}();

}  // namespace
