// Every constraint block's Jacobian and Hessian contribution, and the cost's gradient and
// Hessian, against central finite differences: of the constraint values (Jacobian) and of
// the analytical Jacobian weighted by the block's multipliers (Hessian). On a two-link
// pendulum and on ANYmal, with both dynamics formulations, point and surface contacts,
// position, orientation and pose targets, the wrench cone, links above the ground (every
// kind of collision shape, and a frame's origin) and the effort cost, at a random point.
#include <gtest/gtest.h>

#include <memory>
#include <set>

#include "support/finite_differences.hpp"
#include "torq/transcription/clearance_constraint.hpp"
#include "torq/transcription/transcription.hpp"
#include "transcription/test_problems.hpp"

namespace torq {
namespace {

struct DerivativeCase {
  std::string name;
  bool anymal = false;
  DynamicsFormulation dynamics = DynamicsFormulation::Forward;
};

void PrintTo(const DerivativeCase& c, std::ostream* out) { *out << c.name; }

/// A transcription with every kind of block, and a random point to check it at.
struct Instance {
  std::unique_ptr<Model<double>> model;
  std::unique_ptr<Transcription> transcription;
  VectorX<double> x;
};

/// The clearance of a link of a loaded robot, from its collision shapes.
LinkClearance link_clearance(const Robot& robot, const std::string& link, std::vector<int> knots) {
  LinkClearance clearance{link, {}, std::move(knots), 0.02};
  for (const LinkVisual& shapes : robot.collisions)
    if (shapes.link == link) clearance.points = clearance_points(shapes.shapes);
  return clearance;
}

Instance make_instance(const DerivativeCase& c) {
  Instance instance;
  TrajectoryProblem problem;
  problem.dynamics = c.dynamics;
  problem.time_step = 0.05;
  problem.minimize_effort = true;
  VectorX<double> nominal;
  if (c.anymal) {
    const Robot anymal = load_robot("anymal_b");
    instance.model = std::make_unique<Model<double>>(anymal.model);
    nominal = test::anymal_standing(anymal);
    problem.num_knots = 4;
    for (const char* foot : test::kAnymalFeet)
      problem.contacts.push_back(test::point_contact_at(
          *instance.model, nominal, foot,
          std::string(foot) == "LF_FOOT" ? std::vector<int>{0, 2} : std::vector<int>{0, 1, 2, 3}));
    // A surface contact on a shank, to reach the orientation constraint and 6-D wrenches.
    ContactSchedule shank;
    shank.frame = "LH_SHANK";
    shank.type = ContactType::Surface;
    shank.stances = {{{1},
                      test::frame_position(*instance.model, nominal, "LH_SHANK"),
                      test::frame_rotation(*instance.model, nominal, "LH_SHANK")}};
    problem.contacts.push_back(shank);
    problem.frame_targets.push_back(
        {"LF_FOOT", 1, problem.contacts[0].stances[0].position + Vector3<double>(0, 0, 0.05), {}});
    // A pose target on the base: position and orientation together.
    problem.frame_targets.push_back(
        {"base", 1, Vector3<double>(0, 0, 0.5),
         Matrix3<double>(Eigen::AngleAxisd(0.2, Vector3<double>::UnitZ()))});
    // Clearance: the base's boxes and cylinders, a shank's box, an adapter's cylinder (a link
    // merged into the shank's body), a foot's sphere, and the origin of the base_inertia link (no
    // shape).
    for (const char* link : {"base", "RF_SHANK", "LH_ADAPTER", "LF_FOOT", "base_inertia"})
      problem.clearances.push_back(link_clearance(anymal, link, {1, 2}));
    EXPECT_TRUE(problem.clearances.back().points.empty());
  } else {
    instance.model = std::make_unique<Model<double>>(test::pendulum_model(2));
    nominal = VectorX<double>::Constant(2, 0.4);
    problem.num_knots = 5;  // the target at knot 3 is not the last knot's
    problem.contacts.push_back(test::point_contact_at(*instance.model, nominal, "tip", {1, 2}));
    ContactSchedule elbow;
    elbow.frame = "link2";
    elbow.type = ContactType::Surface;
    elbow.stances = {{{2, 3},
                      test::frame_position(*instance.model, nominal, "link2"),
                      test::frame_rotation(*instance.model, nominal, "link2")}};
    problem.contacts.push_back(elbow);
    problem.frame_targets.push_back({"tip", 3, Vector3<double>(0.3, 0, -0.8), {}});
    problem.frame_targets.push_back(
        {"link1", 2, {}, Matrix3<double>(Eigen::AngleAxisd(0.3, Vector3<double>::UnitY()))});
    // Clearance of the tip's origin, and of a box and a cylinder on the second rod.
    problem.clearances.push_back({"tip", {}, {1, 3}, -1.0});
    VisualShape box, cylinder;
    box.size = {0.1, 0.2, 0.3};
    box.origin = {Matrix3<double>(Eigen::AngleAxisd(0.4, Vector3<double>(1, 1, 0).normalized())),
                  Vector3<double>(0.05, 0, -0.25)};
    cylinder.type = ShapeType::Cylinder;
    cylinder.radius = 0.03;
    cylinder.length = 0.4;
    cylinder.origin.translation = {0, 0.02, -0.3};
    problem.clearances.push_back({"link2", clearance_points({box, cylinder}), {2, 4}, -2.0});
  }
  instance.transcription = std::make_unique<Transcription>(*instance.model, problem);

  // A generic point: configurations near the nominal one, everything else random.
  const TrajectoryVariables& variables = instance.transcription->variables();
  std::srand(7);
  instance.x = instance.transcription->initial_guess(nominal);
  for (int k = 0; k < variables.num_knots(); ++k) {
    const VariableBlock q = variables.configuration(k), v = variables.velocity(k);
    instance.x.segment(q.offset, q.size) += 0.1 * VectorX<double>::Random(q.size);
    instance.x.segment(v.offset, v.size) = VectorX<double>::Random(v.size);
    if (k + 1 < variables.num_knots()) {
      const VariableBlock tau = variables.torque(k), lambda = variables.contact_force(k);
      instance.x.segment(tau.offset, tau.size) = 5 * VectorX<double>::Random(tau.size);
      instance.x.segment(lambda.offset, lambda.size) = 20 * VectorX<double>::Random(lambda.size);
    }
  }
  return instance;
}

MatrixX<double> dense_jacobian(Transcription& transcription, const VectorX<double>& x) {
  transcription.set_point(x);
  const VectorX<double>& values = transcription.jacobian_values();
  MatrixX<double> J = MatrixX<double>::Zero(transcription.num_constraints(), x.size());
  for (Eigen::Index e = 0; e < values.size(); ++e)
    J(transcription.jacobian_rows()[e], transcription.jacobian_columns()[e]) += values[e];
  return J;
}

MatrixX<double> dense_hessian(Transcription& transcription, const VectorX<double>& x,
                              double objective_factor, const VectorX<double>& multipliers) {
  transcription.set_point(x);
  const VectorX<double>& values = transcription.hessian_values(objective_factor, multipliers);
  MatrixX<double> H = MatrixX<double>::Zero(x.size(), x.size());
  for (Eigen::Index e = 0; e < values.size(); ++e) {
    const int row = transcription.hessian_rows()[e], column = transcription.hessian_columns()[e];
    H(row, column) += values[e];
    if (row != column) H(column, row) += values[e];
  }
  return H;
}

/// test::matches, but reporting the largest difference and where it is instead of printing
/// the matrices (too large to read here).
::testing::AssertionResult close(const MatrixX<double>& analytic, const MatrixX<double>& reference,
                                 double tolerance) {
  const double error = (analytic - reference).norm(), scale = 1 + reference.norm();
  if (error <= tolerance * scale) return ::testing::AssertionSuccess();
  Eigen::Index row, column;
  (analytic - reference).cwiseAbs().maxCoeff(&row, &column);
  return ::testing::AssertionFailure()
         << "error " << error << " > " << tolerance << " * " << scale << "; largest at (" << row
         << ", " << column << "): analytic " << analytic(row, column) << ", reference "
         << reference(row, column);
}

class TranscriptionDerivatives : public ::testing::TestWithParam<DerivativeCase> {};

TEST_P(TranscriptionDerivatives, SparsityIsUniqueAndTheHessianIsLowerTriangular) {
  Instance instance = make_instance(GetParam());
  const Transcription& t = *instance.transcription;
  std::set<std::pair<int, int>> jacobian, hessian;
  for (std::size_t e = 0; e < t.jacobian_rows().size(); ++e)
    EXPECT_TRUE(jacobian.insert({t.jacobian_rows()[e], t.jacobian_columns()[e]}).second);
  for (std::size_t e = 0; e < t.hessian_rows().size(); ++e) {
    EXPECT_GE(t.hessian_rows()[e], t.hessian_columns()[e]);
    EXPECT_TRUE(hessian.insert({t.hessian_rows()[e], t.hessian_columns()[e]}).second);
  }
}

TEST_P(TranscriptionDerivatives, JacobianPassGivesTheSameValues) {
  Instance instance = make_instance(GetParam());
  Transcription& t = *instance.transcription;
  t.set_point(instance.x);
  const VectorX<double> values = t.constraint_values();
  t.set_point(instance.x);
  t.jacobian_values();
  EXPECT_TRUE(close(t.constraint_values(), values, 1e-14));
}

TEST_P(TranscriptionDerivatives, EveryBlockJacobianMatchesFiniteDifferences) {
  Instance instance = make_instance(GetParam());
  Transcription& t = *instance.transcription;
  const MatrixX<double> reference = test::central_differences(
      [&](const VectorX<double>& x) -> VectorX<double> {
        t.set_point(x);
        return t.constraint_values();
      },
      instance.x);
  const MatrixX<double> analytic = dense_jacobian(t, instance.x);
  for (const Transcription::BlockRows& block : t.constraint_blocks())
    EXPECT_TRUE(close(analytic.middleRows(block.first_row, block.num_rows),
                      reference.middleRows(block.first_row, block.num_rows), 1e-8))
        << block.name;
}

TEST_P(TranscriptionDerivatives, EveryBlockHessianMatchesFiniteDifferencesOfItsJacobian) {
  Instance instance = make_instance(GetParam());
  Transcription& t = *instance.transcription;
  const std::vector<Transcription::BlockRows> blocks = t.constraint_blocks();
  const int n = t.num_variables();
  const VectorX<double> multipliers = VectorX<double>::Random(t.num_constraints());
  // d/dx_i of J^T mu_b for every block b, one pair of Jacobians per coordinate.
  std::vector<MatrixX<double>> reference(blocks.size(), MatrixX<double>(n, n));
  const double step = 1e-5;
  for (int i = 0; i < n; ++i) {
    VectorX<double> plus = instance.x, minus = instance.x;
    plus[i] += step;
    minus[i] -= step;
    const MatrixX<double> dJ = (dense_jacobian(t, plus) - dense_jacobian(t, minus)) / (2 * step);
    for (std::size_t b = 0; b < blocks.size(); ++b)
      reference[b].col(i) = dJ.middleRows(blocks[b].first_row, blocks[b].num_rows).transpose() *
                            multipliers.segment(blocks[b].first_row, blocks[b].num_rows);
  }
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    VectorX<double> block_multipliers = VectorX<double>::Zero(t.num_constraints());
    block_multipliers.segment(blocks[b].first_row, blocks[b].num_rows) =
        multipliers.segment(blocks[b].first_row, blocks[b].num_rows);
    const MatrixX<double> analytic = dense_hessian(t, instance.x, 0.0, block_multipliers);
    EXPECT_TRUE(close(analytic, reference[b], 1e-8)) << blocks[b].name;
  }
}

TEST_P(TranscriptionDerivatives, CostGradientAndHessianMatchFiniteDifferences) {
  Instance instance = make_instance(GetParam());
  Transcription& t = *instance.transcription;
  auto objective = [&](const VectorX<double>& x) {
    t.set_point(x);
    return VectorX<double>::Constant(1, t.objective());
  };
  auto gradient = [&](const VectorX<double>& x) -> VectorX<double> {
    t.set_point(x);
    return t.objective_gradient();
  };
  EXPECT_TRUE(close(gradient(instance.x).transpose(),
                    test::central_differences(objective, instance.x), 1e-7));
  const VectorX<double> no_multipliers = VectorX<double>::Zero(t.num_constraints());
  EXPECT_TRUE(close(dense_hessian(t, instance.x, 1.0, no_multipliers),
                    test::central_differences(gradient, instance.x), 1e-8));
}

// A block may keep what its Jacobian pass computed for its Hessian at the same point (the
// forward dynamics defect keeps FD's first derivatives); whatever was evaluated before, at
// this point or at others, the Hessian at x is the one a fresh transcription gives.
TEST_P(TranscriptionDerivatives, HessianIsTheSameWhateverWasEvaluatedBefore) {
  Instance fresh = make_instance(GetParam()), used = make_instance(GetParam());
  const VectorX<double> multipliers =
      VectorX<double>::Random(fresh.transcription->num_constraints());
  const VectorX<double> other = fresh.x + 0.01 * VectorX<double>::Random(fresh.x.size());
  const MatrixX<double> reference = dense_hessian(*fresh.transcription, fresh.x, 0.5, multipliers);
  Transcription& t = *used.transcription;
  dense_jacobian(t, other);  // derivatives kept at another point
  EXPECT_TRUE(close(dense_hessian(t, used.x, 0.5, multipliers), reference, 0))
      << "after a Jacobian elsewhere";
  dense_jacobian(t, used.x);  // at this point, then values only elsewhere
  t.set_point(other);
  t.constraint_values();
  EXPECT_TRUE(close(dense_hessian(t, used.x, 0.5, multipliers), reference, 0))
      << "after values elsewhere";
  dense_jacobian(t, used.x);  // at this point: what the Hessian reuses
  EXPECT_TRUE(close(dense_hessian(t, used.x, 0.5, multipliers), reference, 0))
      << "after a Jacobian here";
  EXPECT_FALSE(close(dense_hessian(t, other, 0.5, multipliers), reference, 1e-6)) << "elsewhere";
}

INSTANTIATE_TEST_SUITE_P(
    PendulumAndAnymal, TranscriptionDerivatives,
    ::testing::Values(DerivativeCase{"pendulum_forward", false, DynamicsFormulation::Forward},
                      DerivativeCase{"pendulum_inverse", false, DynamicsFormulation::Inverse},
                      DerivativeCase{"anymal_forward", true, DynamicsFormulation::Forward},
                      DerivativeCase{"anymal_inverse", true, DynamicsFormulation::Inverse}),
    [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace torq
