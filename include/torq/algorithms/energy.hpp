#pragma once
// Kinetic and potential energy, for checks such as the power balance
// d/dt (T + V) = v^T (tau + J^T lambda).
#include "torq/algorithms/detail/joint_motion.hpp"

namespace torq {

/// T = 1/2 v^T M(q) v, summed body by body. Result in data.kinetic_energy.
template <typename S>
S kinetic_energy(const Model<S>& model, Data<S>& data, const ConstVectorRef<S>& q,
                 const ConstVectorRef<S>& v) {
  detail::propagate_kinematics(model, data, q, v);
  S energy(0);
  for (int i = 1; i < model.num_bodies(); ++i)
    energy += model.inertias[i].kinetic_energy(data.v[i]);
  data.kinetic_energy = energy;
  return energy;
}

/// V = -sum_i m_i g . c_i (zero at the world origin). Result in data.potential_energy.
template <typename S>
S potential_energy(const Model<S>& model, Data<S>& data, const ConstVectorRef<S>& q) {
  forward_kinematics(model, data, q);
  S energy(0);
  for (int i = 1; i < model.num_bodies(); ++i)
    energy -=
        model.inertias[i].mass * model.gravity.linear.dot(data.oMi[i].act(model.inertias[i].com));
  data.potential_energy = energy;
  return energy;
}

extern template double kinetic_energy<double>(const Model<double>&, Data<double>&,
                                              const ConstVectorRef<double>&,
                                              const ConstVectorRef<double>&);
extern template double potential_energy<double>(const Model<double>&, Data<double>&,
                                                const ConstVectorRef<double>&);

}  // namespace torq
