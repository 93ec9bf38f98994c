#include "trajectory_rmse.hpp"

#include <algorithm>
#include <cmath>

#include "torq/common/error.hpp"

namespace torq::cli {
namespace {

/// Sums of squared differences and their counts, per quantity.
struct SquaredSum {
  double sum = 0;
  long count = 0;
  void add(const VectorX<double>& difference) {
    sum += difference.squaredNorm();
    count += difference.size();
  }
  double rms() const { return count == 0 ? 0.0 : std::sqrt(sum / static_cast<double>(count)); }
};

/// The interval of `solution` that contains time t, and where in it t lies (0..1). A time
/// on a knot belongs to the interval it starts (up to rounding of the times).
std::pair<int, double> locate(const io::Solution& solution, double t) {
  const int last_interval = solution.num_knots() - 2;
  const double h = solution.time_step;
  const int k = std::clamp(static_cast<int>(std::floor(t / h + 1e-9)), 0, last_interval);
  const double s = (t - solution.times[k]) / (solution.times[k + 1] - solution.times[k]);
  return {k, std::clamp(s, 0.0, 1.0)};
}

VectorX<double> linear_at(const std::vector<VectorX<double>>& rows, std::pair<int, double> where) {
  const auto [k, s] = where;
  return (1 - s) * rows[k] + s * rows[k + 1];
}

void require(bool same, const std::string& what) {
  if (!same) throw InputError("cannot compare the solutions: " + what);
}

}  // namespace

TrajectoryRmse trajectory_rmse(const io::Solution& solution, const io::Solution& reference) {
  require(solution.joint_names == reference.joint_names, "their joints differ");
  require(solution.contact_dimension() == reference.contact_dimension(),
          "their contacts differ");
  require(solution.num_knots() >= 2 && reference.num_knots() >= 2, "fewer than two knots");
  require(std::abs(solution.times.back() - reference.times.back()) <= 1e-9 * reference.times.back(),
          "their durations differ");
  const int num_joints = static_cast<int>(reference.joint_names.size());
  SquaredSum q, v, tau, lambda, all;
  for (int j = 0; j < reference.num_knots(); ++j) {
    const auto where = locate(solution, reference.times[j]);
    const VectorX<double> dq = linear_at(solution.q, where) - reference.q[j];
    const VectorX<double> dv = linear_at(solution.v, where) - reference.v[j];
    q.add(dq.tail(num_joints));
    v.add(dv.tail(num_joints));
    all.add(dq);
    all.add(dv);
    if (j + 1 == reference.num_knots()) break;  // no torques or forces at the last knot
    const int k = where.first;
    const VectorX<double> dtau = solution.tau[k] - reference.tau[j];
    const VectorX<double> dlambda = solution.lambda[k] - reference.lambda[j];
    tau.add(dtau);
    lambda.add(dlambda);
    all.add(dtau);
    all.add(dlambda);
  }
  return {q.rms(), v.rms(), tau.rms(), lambda.rms(), all.rms()};
}

}  // namespace torq::cli
