// The double instantiations of the algorithms, compiled once here so that users of the
// library do not pay their compile time (the headers declare them extern).
#include "torq/algorithms/center_of_mass.hpp"
#include "torq/algorithms/energy.hpp"
#include "torq/algorithms/forward_dynamics.hpp"
#include "torq/algorithms/inverse_dynamics.hpp"
#include "torq/algorithms/jacobian.hpp"
#include "torq/algorithms/kinematics.hpp"
#include "torq/algorithms/mass_matrix.hpp"

namespace torq {

template struct Data<double>;
template void forward_kinematics<double>(const Model<double>&, Data<double>&, const ConstVectorRef<double>&);
template void update_frame_placements<double>(const Model<double>&, Data<double>&);
template void compute_joint_jacobians<double>(const Model<double>&, Data<double>&, const ConstVectorRef<double>&);
template const Vector3<double>& center_of_mass<double>(const Model<double>&, Data<double>&,
                                                       const ConstVectorRef<double>&);
template double kinetic_energy<double>(const Model<double>&, Data<double>&, const ConstVectorRef<double>&,
                                       const ConstVectorRef<double>&);
template double potential_energy<double>(const Model<double>&, Data<double>&, const ConstVectorRef<double>&);
template const VectorX<double>& inverse_dynamics<double>(const Model<double>&, Data<double>&,
                                                         const ConstVectorRef<double>&,
                                                         const ConstVectorRef<double>&,
                                                         const ConstVectorRef<double>&, ContactList,
                                                         const ConstVectorRef<double>&);
template const VectorX<double>& inverse_dynamics<double>(const Model<double>&, Data<double>&,
                                                         const ConstVectorRef<double>&,
                                                         const ConstVectorRef<double>&,
                                                         const ConstVectorRef<double>&);
template const VectorX<double>& nonlinear_effects<double>(const Model<double>&, Data<double>&,
                                                          const ConstVectorRef<double>&,
                                                          const ConstVectorRef<double>&);
template const VectorX<double>& gravity_terms<double>(const Model<double>&, Data<double>&,
                                                      const ConstVectorRef<double>&);
template const VectorX<double>& forward_dynamics<double>(const Model<double>&, Data<double>&,
                                                         const ConstVectorRef<double>&,
                                                         const ConstVectorRef<double>&,
                                                         const ConstVectorRef<double>&, ContactList,
                                                         const ConstVectorRef<double>&);
template const VectorX<double>& forward_dynamics<double>(const Model<double>&, Data<double>&,
                                                         const ConstVectorRef<double>&,
                                                         const ConstVectorRef<double>&,
                                                         const ConstVectorRef<double>&);
template const MatrixX<double>& mass_matrix<double>(const Model<double>&, Data<double>&,
                                                    const ConstVectorRef<double>&);

}  // namespace torq
