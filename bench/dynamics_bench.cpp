// Per-call times of the dynamics core on the three bundled robots (issue item 10):
// forward kinematics, a frame Jacobian, RNEA, ABA and CRBA.
//
//   cmake --build build-bench -j2 --target torq_bench
//   build-bench/bin/torq_bench --benchmark_repetitions=5 --benchmark_min_time=0.2
//
// Benchmarks are named robot/algorithm (e.g. anymal_b/rnea) and report microseconds per
// call. Each iteration takes the next state of a pool of kStatePoolSize random states
// (configuration within the joint limits, random v, a, tau), so the numbers are averages
// over states rather than one lucky state; the pool is small enough to stay in L1/L2.
//
//   fk              forward_kinematics (data.liMi, data.oMi)
//   jacobian        compute_joint_jacobians + frame_jacobian (LocalWorldAligned) of the
//                   end-effector / foot frame
//   frame_jacobian  frame_jacobian alone, after one compute_joint_jacobians (its cost does
//                   not depend on the state)
//   rnea            inverse_dynamics(q, v, a)
//   aba             forward_dynamics(q, v, tau), tau of size nv
//   crba            mass_matrix(q), upper triangle (as Pinocchio's crba fills it, the state of
//                   ../shared/bench/pinocchio-side-by-side.md)
//   crba_both       mass_matrix(q), both triangles
#include "robot_fixture.hpp"
#include "torq/algorithms/forward_dynamics.hpp"
#include "torq/algorithms/inverse_dynamics.hpp"
#include "torq/algorithms/jacobian.hpp"
#include "torq/algorithms/kinematics.hpp"
#include "torq/algorithms/mass_matrix.hpp"

namespace {

using namespace torq::bench;

void bench_fk(benchmark::State& st, const RobotSpec& spec) {
  run(st, spec, [](const Fixture& fx, Data<double>& data, const State& s) {
    torq::forward_kinematics(fx.model, data, s.q);
    benchmark::DoNotOptimize(data.oMi.data());
    benchmark::ClobberMemory();
  });
}

void bench_jacobian(benchmark::State& st, const RobotSpec& spec) {
  const Fixture* fx = fixture_or_skip(st, spec);
  if (!fx) return;
  torq::Matrix6X<double> J(6, fx->model.nv);
  run(st, spec, [&J](const Fixture& f, Data<double>& data, const State& s) {
    torq::compute_joint_jacobians(f.model, data, s.q);
    torq::frame_jacobian(f.model, data, f.frame, torq::ReferenceFrame::LocalWorldAligned, J);
    benchmark::DoNotOptimize(J.data());
    benchmark::ClobberMemory();
  });
}

void bench_frame_jacobian(benchmark::State& st, const RobotSpec& spec) {
  const Fixture* fx = fixture_or_skip(st, spec);
  if (!fx) return;
  const Model<double>& model = fx->model;
  Data<double> data(model);
  torq::compute_joint_jacobians(model, data, fx->states[0].q);
  torq::Matrix6X<double> J(6, model.nv);
  for (auto _ : st) {
    torq::frame_jacobian(model, data, fx->frame, torq::ReferenceFrame::LocalWorldAligned, J);
    benchmark::DoNotOptimize(J.data());
    benchmark::ClobberMemory();
  }
  st.counters["nv"] = model.nv;
}

void bench_rnea(benchmark::State& st, const RobotSpec& spec) {
  run(st, spec, [](const Fixture& fx, Data<double>& data, const State& s) {
    benchmark::DoNotOptimize(torq::inverse_dynamics(fx.model, data, s.q, s.v, s.a).data());
    benchmark::ClobberMemory();
  });
}

void bench_aba(benchmark::State& st, const RobotSpec& spec) {
  run(st, spec, [](const Fixture& fx, Data<double>& data, const State& s) {
    benchmark::DoNotOptimize(torq::forward_dynamics(fx.model, data, s.q, s.v, s.tau).data());
    benchmark::ClobberMemory();
  });
}

template <torq::MassMatrixTriangles triangles>
void bench_crba(benchmark::State& st, const RobotSpec& spec) {
  run(st, spec, [](const Fixture& fx, Data<double>& data, const State& s) {
    benchmark::DoNotOptimize(torq::mass_matrix(fx.model, data, s.q, triangles).data());
    benchmark::ClobberMemory();
  });
}

// Registers robot/algorithm for every robot, and records the CPU and compiler in the
// report's context (printed before the table, and in the JSON output).
const bool registered = [] {
  benchmark::AddCustomContext("cpu_model", cpu_model_name());
  benchmark::AddCustomContext("compiler", __VERSION__);
  benchmark::AddCustomContext("state_pool",
                              std::to_string(kStatePoolSize) + " random states per robot");
  using Fn = void (*)(benchmark::State&, const RobotSpec&);
  const std::pair<const char*, Fn> algorithms[] = {
      {"fk", bench_fk},
      {"jacobian", bench_jacobian},
      {"frame_jacobian", bench_frame_jacobian},
      {"rnea", bench_rnea},
      {"aba", bench_aba},
      {"crba", bench_crba<torq::MassMatrixTriangles::Upper>},
      {"crba_both", bench_crba<torq::MassMatrixTriangles::Both>},
  };
  for (const auto& [name, fn] : algorithms) register_for_every_robot(name, fn);
  return true;
}();

}  // namespace
