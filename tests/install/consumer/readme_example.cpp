// README.md's library example, with a check of its result: forward dynamics at the torques
// inverse dynamics gave returns the acceleration it started from. Compiled without
// -march=native against a library compiled with it, it reads Data's members (Eigen's
// fixed-size types among them) at the offsets the library wrote them.
#include <cstdio>

#include "torq/algorithms/configuration.hpp"
#include "torq/algorithms/forward_dynamics.hpp"
#include "torq/algorithms/inverse_dynamics.hpp"
#include "torq/algorithms/kinematics.hpp"
#include "torq/model/robot_library.hpp"

int main() {
  torq::Robot robot = torq::load_robot("anymal_b");  // or a URDF path
  const torq::Model<double>& model = robot.model;
  torq::Data<double> data(model);  // work space, sized once
  Eigen::VectorXd q = robot.reference_configurations.at("standing");
  Eigen::VectorXd v = Eigen::VectorXd::Zero(model.nv), a = v;
  std::vector<torq::Contact> feet = {{model.frame_index("LF_FOOT"), torq::ContactType::Point}};
  Eigen::VectorXd lambda = Eigen::Vector3d(0, 0, 70);
  const Eigen::VectorXd tau = torq::inverse_dynamics(model, data, q, v, a, feet, lambda);

  const Eigen::VectorXd back = torq::forward_dynamics(model, data, q, v, tau, feet, lambda);
  torq::forward_kinematics(model, data, q);
  torq::update_frame_placements(model, data);
  const double foot_height = data.oMf[model.frame_index("LF_FOOT")].translation.z();
  std::printf("tau on the base: %.6f N up; |FD(ID(a)) - a| = %.3g; LF_FOOT at z = %.4f m\n", tau[2],
              (back - a).norm(), foot_height);
  // Standing: the base carries its weight less the foot's 70 N, and the feet touch z = 0.
  const bool consistent = (back - a).norm() < 1e-9 && std::abs(foot_height) < 1e-3 && tau[2] > 0 &&
                          tau[2] < model.total_mass() * 9.81;
  return consistent ? 0 : 1;
}
