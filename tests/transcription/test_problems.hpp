#pragma once
// Small robots and problems shared by the transcription and solver tests: pendulums from
// URDF strings and ANYmal standing with its feet on the ground.
#include <string>

#include "torq/algorithms/kinematics.hpp"
#include "torq/model/robot_library.hpp"
#include "torq/model/urdf.hpp"
#include "torq/transcription/trajectory_problem.hpp"

namespace torq::test {

/// A pendulum hanging from the world origin, rotating about world y, with `links` rods of
/// length 0.5 m and mass 1 kg each (a point mass at the far end of each rod), the last
/// ending in a frame `tip`. Torque limit `effort` per joint.
inline std::string pendulum_urdf(int links, double effort = 100.0) {
  std::string urdf = "<robot name='pendulum" + std::to_string(links) + "'>\n<link name='base'/>\n";
  std::string parent = "base";
  for (int i = 1; i <= links; ++i) {
    const std::string link = "link" + std::to_string(i);
    const std::string origin = i == 1 ? "0 0 0" : "0 0 -0.5";
    urdf +=
        "<link name='" + link +
        "'><inertial><origin xyz='0 0 -0.5'/><mass value='1'/>"
        "<inertia ixx='1e-4' iyy='1e-4' izz='1e-4' ixy='0' ixz='0' iyz='0'/></inertial></link>\n";
    urdf += "<joint name='joint" + std::to_string(i) + "' type='revolute'><parent link='" + parent +
            "'/><child link='" + link + "'/><origin xyz='" + origin +
            "'/><axis xyz='0 1 0'/><limit lower='-10' upper='10' velocity='50' effort='" +
            std::to_string(effort) + "'/></joint>\n";
    parent = link;
  }
  urdf += "<link name='tip'/><joint name='tip_joint' type='fixed'><parent link='" + parent +
          "'/><child link='tip'/><origin xyz='0 0 -0.5'/></joint>\n</robot>\n";
  return urdf;
}

inline Model<double> pendulum_model(int links, double effort = 100.0) {
  return model_from_urdf_string(pendulum_urdf(links, effort), ModelOptions{}, "pendulum");
}

/// The world position of a frame at configuration q.
inline Vector3<double> frame_position(const Model<double>& model, const VectorX<double>& q,
                                      const std::string& frame) {
  Data<double> data(model);
  forward_kinematics(model, data, q);
  return frame_placement(model, data, model.frame_index(frame)).translation;
}

/// The world orientation of a frame at configuration q.
inline Matrix3<double> frame_rotation(const Model<double>& model, const VectorX<double>& q,
                                      const std::string& frame) {
  Data<double> data(model);
  forward_kinematics(model, data, q);
  return frame_placement(model, data, model.frame_index(frame)).rotation;
}

inline const char* const kAnymalFeet[] = {"LF_FOOT", "RF_FOOT", "LH_FOOT", "RH_FOOT"};

/// ANYmal's `standing` pose with the base lowered or raised so that the feet touch z = 0.
inline VectorX<double> anymal_standing(const Robot& anymal) {
  VectorX<double> q = anymal.reference_configurations.at("standing");
  double lowest = 1e9;
  for (const char* foot : kAnymalFeet)
    lowest = std::min(lowest, frame_position(anymal.model, q, foot).z());
  q[2] -= lowest;
  return q;
}

/// A point contact of `frame` in stance at `knots`, held where it is at configuration q.
inline ContactSchedule point_contact_at(const Model<double>& model, const VectorX<double>& q,
                                        const std::string& frame, std::vector<int> knots) {
  ContactSchedule contact;
  contact.frame = frame;
  contact.type = ContactType::Point;
  contact.stances = {{std::move(knots), frame_position(model, q, frame), Matrix3<double>::Identity()}};
  return contact;
}

}  // namespace torq::test
