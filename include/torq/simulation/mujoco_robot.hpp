#pragma once
// A torq robot compiled into MuJoCo from its MJCF (mjcf.hpp), with the map between torq's
// coordinates and MuJoCo's:
// - a floating base: torq's q = [r, psi (MRP)] is MuJoCo's free-joint qpos = [r, quaternion
//   w x y z]; torq's v = [v_B (world), w_B (base frame)] is exactly the free joint's qvel
//   (linear velocity of the body origin in world axes, angular velocity in body axes);
// - every other joint by name (one qpos and one qvel entry each).
// MuJoCo's own types are only declared here; src/simulation is the only code that includes
// MuJoCo's headers.
#include <memory>
#include <string>
#include <vector>

#include "torq/simulation/mjcf.hpp"

struct mjModel_;
struct mjData_;

namespace torq::simulation {

/// The force a contact frame receives from the ground, as a plan's lambda holds it
/// (FORMULATION.md): a point contact's force in world axes; a surface contact's wrench about
/// the frame's origin in the frame's axes.
struct ContactReading {
  VectorX<double> lambda;  // stacked over the contacts, in their order
  /// Ground contacts of geoms that belong to no contact frame: the links that touched.
  std::vector<std::string> other_links;
};

class MujocoRobot {
 public:
  /// Compiles the MJCF of `robot`. Throws InputError when MuJoCo rejects it, with its message.
  MujocoRobot(const Robot& robot, const MjcfOptions& options);
  ~MujocoRobot();
  MujocoRobot(const MujocoRobot&) = delete;
  MujocoRobot& operator=(const MujocoRobot&) = delete;

  const Model<double>& model() const { return model_; }
  const Mjcf& mjcf() const { return mjcf_; }
  mjModel_* mujoco_model() const { return m_; }
  mjData_* mujoco_data() const { return d_; }

  /// Sets MuJoCo's state to torq's (q, v) and runs mj_forward.
  void set_state(const VectorX<double>& q, const VectorX<double>& v);
  /// MuJoCo's current state in torq's coordinates.
  VectorX<double> configuration() const;
  VectorX<double> velocity() const;

  /// MuJoCo's joint-space mass matrix and bias forces (qfrc_bias) at the current state, in
  /// torq's order of v (valid after set_state or a step).
  MatrixX<double> mass_matrix() const;
  VectorX<double> bias_forces() const;

  /// Sets the actuated joints' torques (in torq's order; clamped by MuJoCo to the limits).
  void set_joint_torques(const VectorX<double>& tau);
  /// One step of MuJoCo's integrator.
  void step();
  /// The contact forces of the state last computed (after set_state, forward() or a step: the
  /// forces of the step's start).
  ContactReading contact_forces() const;
  /// Recomputes MuJoCo's derived quantities (contacts, forces) at the current state.
  void forward();

  double time_step() const;

 private:
  Model<double> model_;
  Mjcf mjcf_;
  std::vector<ContactGeometry> contacts_;
  mjModel_* m_ = nullptr;
  mjData_* d_ = nullptr;
  std::vector<int> qpos_address_;     // per torq body (index 0 unused)
  std::vector<int> mujoco_dof_;       // per entry of torq's v
  std::vector<int> actuator_;         // per actuated joint, MuJoCo's actuator index
  std::vector<int> contact_frame_;    // per contact, torq's frame index
  std::vector<GeomRole> geom_roles_;  // per MuJoCo geom id
};

}  // namespace torq::simulation
