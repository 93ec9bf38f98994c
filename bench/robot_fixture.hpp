#pragma once
// Shared by the benchmarks: the three bundled robots, a fixed pool of random states per robot,
// a loop that cycles over the pool, and the registration of robot/algorithm benchmarks.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "torq/algorithms/configuration.hpp"
#include "torq/model/data.hpp"
#include "torq/model/robot_library.hpp"

namespace torq::bench {

using torq::Data;
using torq::Model;
using torq::VectorX;

constexpr int kStatePoolSize = 64;  // power of two: the pool index wraps with a mask

struct RobotSpec {
  const char* name;   // benchmark prefix
  const char* frame;  // end-effector / foot frame of the Jacobian benchmarks
  // Bundled URDF loaded with a floating base and no locked joints, or nullptr for the
  // bundled robot `name` with its defaults.
  const char* unlocked_urdf = nullptr;
};

constexpr RobotSpec kRobots[] = {
    {"iiwa14", "iiwa_link_ee"},
    {"anymal_b", "LF_FOOT"},
    {"talos", "left_sole_link"},
    // All 32 joints of the reduced TALOS URDF (nv = 38), the model Pinocchio's published
    // TALOS figures are for; the paper's 27-joint model is `talos`.
    {"talos_38dof", "left_sole_link", "talos/talos.urdf"},
};

inline Model<double> load_benchmark_model(const RobotSpec& spec) {
  if (!spec.unlocked_urdf) return torq::load_robot(spec.name).model;
  torq::ModelOptions options;
  options.floating_base = true;
  return torq::model_from_urdf_string(torq::builtin_model_file(spec.unlocked_urdf), options);
}

struct State {
  VectorX<double> q, v, a, tau;
};

struct Fixture {
  Model<double> model;
  int frame = -1;
  std::vector<State> states;
};

/// The robot, its Jacobian frame and a fixed pool of random states; built once per robot.
inline const Fixture& fixture(const RobotSpec& spec) {
  static std::map<std::string, std::unique_ptr<Fixture>> cache;
  auto& slot = cache[spec.name];
  if (!slot) {
    auto fx = std::make_unique<Fixture>();
    fx->model = load_benchmark_model(spec);
    fx->frame = fx->model.frame_index(spec.frame);
    std::mt19937 rng(20240610u);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    auto random_vector = [&](int n, double scale) {
      VectorX<double> x(n);
      for (int k = 0; k < n; ++k) x[k] = scale * unit(rng);
      return x;
    };
    const int nv = fx->model.nv;
    for (int k = 0; k < kStatePoolSize; ++k)
      fx->states.push_back({torq::random_configuration(fx->model, rng), random_vector(nv, 1.0),
                            random_vector(nv, 1.0), random_vector(nv, 10.0)});
    slot = std::move(fx);
  }
  return *slot;
}

/// The fixture of a robot, or nullptr after marking the benchmark skipped with the reason
/// (a robot that fails to load).
inline const Fixture* fixture_or_skip(benchmark::State& st, const RobotSpec& spec) {
  try {
    return &fixture(spec);
  } catch (const std::exception& e) {
    st.SkipWithError(e.what());
    return nullptr;
  }
}

/// Runs `body(fixture, data, state)` once per iteration, cycling over the state pool.
template <typename Body>
void run(benchmark::State& st, const RobotSpec& spec, Body body) {
  const Fixture* fx = fixture_or_skip(st, spec);
  if (!fx) return;
  Data<double> data(fx->model);
  int k = 0;
  for (auto _ : st) {
    body(*fx, data, fx->states[k]);
    k = (k + 1) & (kStatePoolSize - 1);
  }
  st.counters["nv"] = fx->model.nv;
}

/// Registers `robot/name` for every robot, in microseconds, with a "min" statistic: with
/// --benchmark_repetitions, the fastest repetition (robot/name_min) is the figure least
/// disturbed by other load on the machine.
template <typename Fn>
void register_for_every_robot(const char* name, Fn fn) {
  for (const RobotSpec& robot : kRobots)
    benchmark::RegisterBenchmark((std::string(robot.name) + "/" + name).c_str(), fn, robot)
        ->Unit(benchmark::kMicrosecond)
        ->ComputeStatistics("min", [](const std::vector<double>& x) {
          return *std::min_element(x.begin(), x.end());
        });
}

inline std::string cpu_model_name() {
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpuinfo, line))
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(" \t", colon + 1));
    }
  return "unknown";
}

}  // namespace torq::bench
