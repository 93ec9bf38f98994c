#pragma once
#include "torq/algorithms/kinematics.hpp"

namespace torq {

/// The centre of mass of the whole robot in the world. Result in data.center_of_mass.
template <typename S>
const Vector3<S>& center_of_mass(const Model<S>& model, Data<S>& data, const ConstVectorRef<S>& q) {
  forward_kinematics(model, data, q);
  Vector3<S> weighted = Vector3<S>::Zero();
  S mass(0);
  for (int i = 1; i < model.num_bodies(); ++i) {
    weighted += model.inertias[i].mass * data.oMi[i].act(model.inertias[i].com);
    mass += model.inertias[i].mass;
  }
  data.center_of_mass = weighted / mass;
  return data.center_of_mass;
}

extern template const Vector3<double>& center_of_mass<double>(const Model<double>&, Data<double>&,
                                                              const ConstVectorRef<double>&);

}  // namespace torq
