#pragma once
// The robot model: an immutable kinematic tree with inertias, frames and limits. Algorithms
// read it and write into a Data (see data.hpp). Body 0 is the world; body i > 0 is moved by
// joint i relative to body parents[i] < i, so a forward sweep over i visits parents first.
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "torq/model/frame.hpp"
#include "torq/model/joint.hpp"
#include "torq/spatial/inertia.hpp"

namespace torq {

template <typename S>
struct Model {
  std::string name;
  int nq = 0;
  int nv = 0;
  bool floating_base = false;  // body 1 is moved by a FloatingBaseMRP joint

  // Per body, index 0 = world (its entries are unused placeholders).
  std::vector<int> parents{-1};
  std::vector<JointType> joint_types{JointType::Revolute};
  std::vector<Vector3<S>> joint_axes{Vector3<S>::Zero()};
  std::vector<SE3<S>> joint_placements{SE3<S>()};  // parentMjoint at q = 0
  std::vector<Inertia<S>> inertias{Inertia<S>()};  // in the body frame
  std::vector<int> idx_q{0}, idx_v{0};
  std::vector<std::string> body_names{"world"};
  std::vector<std::string> joint_names{"universe"};

  std::vector<Frame<S>> frames;

  // Limits, by configuration / velocity index. Unbounded entries are +-infinity.
  VectorX<S> lower_position_limit, upper_position_limit;
  VectorX<S> velocity_limit, effort_limit;

  /// Gravity as a spatial acceleration of the world (linear part -9.81 along z).
  Motion<S> gravity{Vector3<S>(S(0), S(0), S(-9.81)), Vector3<S>::Zero()};

  /// Joints locked at fixed values when the model was built (name -> value).
  std::map<std::string, double> locked_joints;

  int num_bodies() const { return static_cast<int>(parents.size()); }
  /// Number of actuated velocity coordinates (all but the floating base's six).
  int num_actuated() const { return nv - (floating_base ? 6 : 0); }
  int first_actuated_dof() const { return floating_base ? 6 : 0; }

  /// Names of the joints of v after the base, in v order.
  std::vector<std::string> actuated_joint_names() const {
    std::vector<std::string> names;
    for (int i = 1; i < num_bodies(); ++i)
      if (joint_types[i] != JointType::FloatingBaseMRP) names.push_back(joint_names[i]);
    return names;
  }

  bool has_frame(const std::string& frame_name) const { return find_frame(frame_name) >= 0; }
  /// Index of the frame with that name, or -1.
  int find_frame(const std::string& frame_name) const {
    for (std::size_t f = 0; f < frames.size(); ++f)
      if (frames[f].name == frame_name) return static_cast<int>(f);
    return -1;
  }
  /// Index of the frame with that name; throws std::invalid_argument naming it otherwise.
  int frame_index(const std::string& frame_name) const {
    const int f = find_frame(frame_name);
    if (f < 0)
      throw std::invalid_argument("unknown frame '" + frame_name + "' in model '" + name + "'");
    return f;
  }
  /// Index of the body moved by the joint with that name, or -1.
  int find_joint(const std::string& joint_name) const {
    for (int i = 1; i < num_bodies(); ++i)
      if (joint_names[i] == joint_name) return i;
    return -1;
  }

  S total_mass() const {
    S m(0);
    for (const auto& inertia : inertias) m += inertia.mass;
    return m;
  }

  /// The same model with another scalar type (e.g. for automatic differentiation).
  template <typename T>
  Model<T> cast() const {
    Model<T> m;
    m.name = name;
    m.nq = nq;
    m.nv = nv;
    m.floating_base = floating_base;
    m.parents = parents;
    m.joint_types = joint_types;
    m.joint_axes.clear();
    for (const auto& a : joint_axes) m.joint_axes.push_back(a.template cast<T>());
    m.joint_placements.clear();
    for (const auto& p : joint_placements) m.joint_placements.push_back(p.template cast<T>());
    m.inertias.clear();
    for (const auto& i : inertias) m.inertias.push_back(i.template cast<T>());
    m.idx_q = idx_q;
    m.idx_v = idx_v;
    m.body_names = body_names;
    m.joint_names = joint_names;
    for (const auto& f : frames) m.frames.push_back(f.template cast<T>());
    m.lower_position_limit = lower_position_limit.template cast<T>();
    m.upper_position_limit = upper_position_limit.template cast<T>();
    m.velocity_limit = velocity_limit.template cast<T>();
    m.effort_limit = effort_limit.template cast<T>();
    m.gravity = {gravity.linear.template cast<T>(), gravity.angular.template cast<T>()};
    m.locked_joints = locked_joints;
    return m;
  }
};

}  // namespace torq
