// The derivative harness: every routine of the catalogue (derivative_routines.hpp) against
// central finite differences, on the bundled robots and on random trees with every joint
// type and both base types. First-order routines are compared with differences of the
// function, second-order ones with differences of the analytical gradient.
#include "torq/algorithms/derivative_routines.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <stdexcept>

#include "support/finite_differences.hpp"
#include "support/robots.hpp"
#include "torq/algorithms/configuration.hpp"
#include "torq/algorithms/forward_dynamics_derivatives.hpp"
#include "torq/algorithms/inverse_dynamics_gradient.hpp"
#include "torq/algorithms/second_order_derivatives.hpp"

namespace torq {
namespace {

/// One check: at `point`, `derivative` must equal the central differences of `reference`.
struct DerivativeCheck {
  std::string what;
  VectorX<double> point;
  std::function<VectorX<double>(const VectorX<double>&)> reference;
  std::function<MatrixX<double>(const VectorX<double>&)> derivative;
};

VectorX<double> join(std::initializer_list<VectorX<double>> parts) {
  int n = 0;
  for (const auto& p : parts) n += static_cast<int>(p.size());
  VectorX<double> z(n);
  int k = 0;
  for (const auto& p : parts) {
    z.segment(k, p.size()) = p;
    k += static_cast<int>(p.size());
  }
  return z;
}

MatrixX<double> join_columns(std::initializer_list<MatrixX<double>> blocks) {
  int cols = 0;
  for (const auto& b : blocks) cols += static_cast<int>(b.cols());
  MatrixX<double> M(blocks.begin()->rows(), cols);
  int k = 0;
  for (const auto& b : blocks) {
    M.middleCols(k, b.cols()) = b;
    k += static_cast<int>(b.cols());
  }
  return M;
}

/// The fixture shared by every check on one robot: a random state, contact forces at two
/// tip frames (a point and a surface contact), weights, and a frame with an orientation
/// target near its current orientation.
struct CheckPoint {
  explicit CheckPoint(const Model<double>& m) : model(m), data(m), second_order(m) {
    std::mt19937 rng(2024);
    state = test::random_state(model, rng);
    const int n = static_cast<int>(model.frames.size());
    contacts = {{n - 1, ContactType::Point}, {n - 2, ContactType::Surface}};
    lambda = VectorX<double>::Random(contact_dimension(contacts)) * 20;
    mu = VectorX<double>::Random(model.nv);
    mu_q = VectorX<double>::Random(model.nq);
    mu3 = Vector3<double>(0.3, -1.2, 0.7);
    frame = n - 1;
    forward_kinematics(model, data, state.q);
    reference_rotation = frame_placement(model, data, frame).rotation *
                         rotation_about_axis<double>(Vector3<double>(0, 0.6, 0.8), 0.5);
  }
  int nq() const { return model.nq; }
  int nv() const { return model.nv; }
  int nl() const { return static_cast<int>(lambda.size()); }
  // z = (q, v, x, lambda) with x = a or tau.
  VectorX<double> q_of(const VectorX<double>& z) const { return z.head(nq()); }
  VectorX<double> v_of(const VectorX<double>& z) const { return z.segment(nq(), nv()); }
  VectorX<double> x_of(const VectorX<double>& z) const { return z.segment(nq() + nv(), nv()); }
  VectorX<double> lambda_of(const VectorX<double>& z) const { return z.tail(nl()); }

  MatrixX<double> contact_jacobian_transpose_at() {
    MatrixX<double> JT(nv(), nl());
    contact_jacobian_transpose(model, data, contacts, JT);
    return JT;
  }
  // The analytical gradients of the weighted functions, for the second-order checks.
  VectorX<double> inverse_dynamics_gradient(const VectorX<double>& z) {
    inverse_dynamics_derivatives(model, data, q_of(z), v_of(z), x_of(z), contacts, lambda_of(z));
    return join({data.dtau_dq.transpose() * mu, data.dtau_dv.transpose() * mu,
                 data.mass_matrix * mu, -contact_jacobian_transpose_at().transpose() * mu});
  }
  VectorX<double> forward_dynamics_gradient(const VectorX<double>& z) {
    forward_dynamics_derivatives(model, data, q_of(z), v_of(z), x_of(z), contacts, lambda_of(z));
    MatrixX<double> ddq_dlambda(nv(), nl());
    forward_dynamics_contact_derivative(model, data, contacts, ddq_dlambda);
    return join({data.ddq_dq.transpose() * mu, data.ddq_dv.transpose() * mu,
                 data.ddq_dtau.transpose() * mu, ddq_dlambda.transpose() * mu});
  }
  MatrixX<double> frame_position_jacobian(const VectorX<double>& q) {
    Matrix6X<double> J6(6, nv());
    Matrix3X<double> D(3, nq());
    compute_joint_jacobians(model, data, q);
    frame_position_derivative(model, data, q, frame, J6, D);
    return D;
  }
  MatrixX<double> frame_orientation_jacobian(const VectorX<double>& q) {
    Matrix6X<double> J6(6, nv());
    Matrix3X<double> D(3, nq());
    compute_joint_jacobians(model, data, q);
    frame_orientation_error_derivative(model, data, q, frame, reference_rotation, J6, D);
    return D;
  }
  /// The weighted point of the frame's body: weight 0.7, an offset off every axis.
  Vector3<double> body_point(const VectorX<double>& q) {
    forward_kinematics(model, data, q);
    const SE3<double>& oMb = data.oMi[model.frames[frame].body];
    return point_weight * oMb.translation + oMb.rotation * point_offset;
  }
  MatrixX<double> body_point_jacobian(const VectorX<double>& q) {
    Matrix3X<double> D(3, nq());
    const int body = model.frames[frame].body;
    compute_supporting_joint_jacobians(model, data, q, body);
    body_point_derivative(model, data, q, body, point_weight, point_offset, D);
    return D;
  }
  VectorX<double> configuration_rate_gradient(const VectorX<double>& z) {
    const VectorX<double> q = z.head(nq()), v = z.tail(nv());
    return join({configuration_rate_derivative(model, q, v).transpose() * mu_q,
                 configuration_rate_matrix(model, q).transpose() * mu_q});
  }

  const Model<double>& model;
  Data<double> data;
  SecondOrderDerivatives second_order;
  test::RandomState state;
  std::vector<Contact> contacts;
  VectorX<double> lambda, mu, mu_q;
  Vector3<double> mu3;
  int frame = 0;
  Matrix3<double> reference_rotation;
  double point_weight = 0.7;
  Vector3<double> point_offset{0.12, -0.05, 0.31};
};

/// The check of one catalogue entry. Every entry must have a case here.
DerivativeCheck make_check(DerivativeRoutine routine, CheckPoint& s) {
  const auto& x = s.state;
  const VectorX<double> z_id = join({x.q, x.v, x.a, s.lambda}),
                        z_fd = join({x.q, x.v, x.tau, s.lambda});
  const VectorX<double> z_qv = join({x.q, x.v});
  switch (routine) {
    case DerivativeRoutine::InverseDynamics:
      return {"d ID / d(q, v, a, lambda)", z_id,
              [&s](const VectorX<double>& z) -> VectorX<double> {
                return inverse_dynamics(s.model, s.data, s.q_of(z), s.v_of(z), s.x_of(z),
                                        s.contacts, s.lambda_of(z));
              },
              [&s](const VectorX<double>& z) {
                inverse_dynamics_derivatives(s.model, s.data, s.q_of(z), s.v_of(z), s.x_of(z),
                                             s.contacts, s.lambda_of(z));
                return join_columns({s.data.dtau_dq, s.data.dtau_dv, s.data.mass_matrix,
                                     -s.contact_jacobian_transpose_at()});
              }};
    case DerivativeRoutine::ForwardDynamics:
      return {"d FD / d(q, v, tau, lambda)", z_fd,
              [&s](const VectorX<double>& z) -> VectorX<double> {
                return forward_dynamics(s.model, s.data, s.q_of(z), s.v_of(z), s.x_of(z),
                                        s.contacts, s.lambda_of(z));
              },
              [&s](const VectorX<double>& z) {
                forward_dynamics_derivatives(s.model, s.data, s.q_of(z), s.v_of(z), s.x_of(z),
                                             s.contacts, s.lambda_of(z));
                MatrixX<double> ddq_dlambda(s.nv(), s.nl());
                forward_dynamics_contact_derivative(s.model, s.data, s.contacts, ddq_dlambda);
                return join_columns({s.data.ddq_dq, s.data.ddq_dv, s.data.ddq_dtau, ddq_dlambda});
              }};
    case DerivativeRoutine::FramePosition:
      return {"d p / dq", x.q,
              [&s](const VectorX<double>& q) -> VectorX<double> {
                forward_kinematics(s.model, s.data, q);
                return frame_placement(s.model, s.data, s.frame).translation;
              },
              [&s](const VectorX<double>& q) { return s.frame_position_jacobian(q); }};
    case DerivativeRoutine::FrameOrientationError:
      return {
          "d log(R_ref^T R) / dq", x.q,
          [&s](const VectorX<double>& q) -> VectorX<double> {
            forward_kinematics(s.model, s.data, q);
            return rotation_log_vector<double>(s.reference_rotation.transpose() *
                                               frame_placement(s.model, s.data, s.frame).rotation);
          },
          [&s](const VectorX<double>& q) { return s.frame_orientation_jacobian(q); }};
    case DerivativeRoutine::BodyPoint:
      return {"d (w p_b + R_b c) / dq", x.q,
              [&s](const VectorX<double>& q) -> VectorX<double> { return s.body_point(q); },
              [&s](const VectorX<double>& q) { return s.body_point_jacobian(q); }};
    case DerivativeRoutine::ConfigurationRate:
      return {"d G(q) v / d(q, v)", z_qv,
              [&s](const VectorX<double>& z) -> VectorX<double> {
                return configuration_rate(s.model, z.head(s.nq()), z.tail(s.nv()));
              },
              [&s](const VectorX<double>& z) {
                const VectorX<double> q = z.head(s.nq()), v = z.tail(s.nv());
                return join_columns({configuration_rate_derivative(s.model, q, v),
                                     configuration_rate_matrix(s.model, q)});
              }};
    case DerivativeRoutine::InverseDynamicsGradient:
      return {"d mu^T ID / d(q, v, a, lambda)", z_id,
              [&s](const VectorX<double>& z) -> VectorX<double> {
                const VectorX<double>& tau = inverse_dynamics(
                    s.model, s.data, s.q_of(z), s.v_of(z), s.x_of(z), s.contacts, s.lambda_of(z));
                return VectorX<double>::Constant(1, s.mu.dot(tau));
              },
              [&s](const VectorX<double>& z) -> MatrixX<double> {
                VectorX<double> gradient(z.size());
                inverse_dynamics_gradient(s.model, s.data, s.q_of(z), s.v_of(z), s.x_of(z),
                                          s.contacts, s.lambda_of(z), s.mu, gradient);
                return gradient.transpose();
              }};
    case DerivativeRoutine::InverseDynamicsVelocityHessian:
      return {"d2 mu^T ID / dv2", x.v,
              [&s, &x](const VectorX<double>& v) -> VectorX<double> {
                VectorX<double> gradient(s.nq() + 2 * s.nv() + s.nl());
                inverse_dynamics_gradient(s.model, s.data, x.q, v, x.a, s.contacts, s.lambda, s.mu,
                                          gradient);
                return gradient.segment(s.nq(), s.nv());
              },
              [&s, &x](const VectorX<double>& v) {
                VectorX<double> gradient(s.nq() + 2 * s.nv() + s.nl());
                inverse_dynamics_gradient(s.model, s.data, x.q, v, x.a, s.contacts, s.lambda, s.mu,
                                          gradient);
                MatrixX<double> H_vv(s.nv(), s.nv());
                inverse_dynamics_velocity_hessian(s.model, s.data, H_vv);
                return H_vv;
              }};
    case DerivativeRoutine::InverseDynamicsHessian:
      return {"d2 mu^T ID", z_id,
              [&s](const VectorX<double>& z) { return s.inverse_dynamics_gradient(z); },
              [&s](const VectorX<double>& z) {
                return MatrixX<double>(s.second_order.inverse_dynamics_hessian(
                    s.q_of(z), s.v_of(z), s.x_of(z), s.contacts, s.lambda_of(z), s.mu));
              }};
    case DerivativeRoutine::ForwardDynamicsHessian:
      return {"d2 mu^T FD", z_fd,
              [&s](const VectorX<double>& z) { return s.forward_dynamics_gradient(z); },
              [&s](const VectorX<double>& z) {
                return MatrixX<double>(s.second_order.forward_dynamics_hessian(
                    s.q_of(z), s.v_of(z), s.x_of(z), s.contacts, s.lambda_of(z), s.mu));
              }};
    case DerivativeRoutine::FramePositionHessian:
      return {"d2 mu^T p", x.q,
              [&s](const VectorX<double>& q) -> VectorX<double> {
                return s.frame_position_jacobian(q).transpose() * s.mu3;
              },
              [&s](const VectorX<double>& q) {
                return MatrixX<double>(s.second_order.frame_position_hessian(q, s.frame, s.mu3));
              }};
    case DerivativeRoutine::FrameOrientationErrorHessian:
      return {"d2 mu^T log(R_ref^T R)", x.q,
              [&s](const VectorX<double>& q) -> VectorX<double> {
                return s.frame_orientation_jacobian(q).transpose() * s.mu3;
              },
              [&s](const VectorX<double>& q) {
                return MatrixX<double>(s.second_order.frame_orientation_error_hessian(
                    q, s.frame, s.reference_rotation, s.mu3));
              }};
    case DerivativeRoutine::BodyPointHessian:
      return {"d2 mu^T (w p_b + R_b c)", x.q,
              [&s](const VectorX<double>& q) -> VectorX<double> {
                return s.body_point_jacobian(q).transpose() * s.mu3;
              },
              [&s](const VectorX<double>& q) {
                return MatrixX<double>(s.second_order.body_point_hessian(
                    q, s.model.frames[s.frame].body, s.point_weight, s.point_offset, s.mu3));
              }};
    case DerivativeRoutine::ConfigurationRateHessian:
      return {"d2 mu^T G(q) v", z_qv,
              [&s](const VectorX<double>& z) { return s.configuration_rate_gradient(z); },
              [&s](const VectorX<double>& z) {
                return MatrixX<double>(s.second_order.configuration_rate_hessian(
                    z.head(s.nq()), z.tail(s.nv()), s.mu_q));
              }};
    case DerivativeRoutine::Count:
      break;
  }
  throw std::logic_error("derivative routine '" + std::string(derivative_routine_name(routine)) +
                         "' has no finite-difference check in the harness");
}

struct HarnessCase {
  test::TestRobot robot;
  DerivativeRoutine routine;
};

std::vector<HarnessCase> every_routine_on_every_robot() {
  std::vector<HarnessCase> cases;
  for (const auto& robot : test::robots_under_test())
    for (DerivativeRoutine routine : kDerivativeRoutines) cases.push_back({robot, routine});
  return cases;
}

void PrintTo(const HarnessCase& c, std::ostream* out) {
  *out << c.robot.name << " " << derivative_routine_name(c.routine);
}

class DerivativeHarness : public ::testing::TestWithParam<HarnessCase> {};

TEST_P(DerivativeHarness, MatchesCentralDifferences) {
  CheckPoint setup(GetParam().robot.model);
  const DerivativeCheck check = make_check(GetParam().routine, setup);
  const MatrixX<double> expected = test::central_differences(check.reference, check.point);
  const MatrixX<double> analytic = check.derivative(check.point);
  EXPECT_TRUE(test::matches(analytic, expected, 1e-6)) << check.what;
  if (analytic.rows() == analytic.cols() &&
      GetParam().routine >= DerivativeRoutine::InverseDynamicsHessian) {
    EXPECT_LT((analytic - analytic.transpose()).norm(), 1e-9 * (1 + analytic.norm()))
        << "Hessian not symmetric";
  }
}

INSTANTIATE_TEST_SUITE_P(Catalogue, DerivativeHarness,
                         ::testing::ValuesIn(every_routine_on_every_robot()), [](const auto& info) {
                           return info.param.robot.name + "_" +
                                  std::string(derivative_routine_name(info.param.routine));
                         });

TEST(DerivativeHarness, CoversTheWholeCatalogue) {
  EXPECT_EQ(kDerivativeRoutines.size(), static_cast<std::size_t>(DerivativeRoutine::Count));
  CheckPoint setup(test::bundled_robots()[0].model);
  for (DerivativeRoutine routine : kDerivativeRoutines) EXPECT_NO_THROW(make_check(routine, setup));
}

TEST(RotationLog, IsExactNearTheIdentityAndInvertsExp) {
  for (double angle : {1e-9, 1e-5, 0.3, 2.0, 3.0}) {
    const Vector3<double> axis = Vector3<double>(0.3, -0.5, 0.8).normalized();
    EXPECT_LT((rotation_log_vector(rotation_about_axis<double>(axis, angle)) - axis * angle).norm(),
              1e-12 * (1 + angle))
        << angle;
  }
}

}  // namespace
}  // namespace torq
