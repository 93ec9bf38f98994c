// The double instantiation, compiled once here (the header declares it extern).
#include "torq/algorithms/inverse_dynamics_gradient.hpp"

namespace torq {

template void inverse_dynamics_gradient<double>(
    const Model<double>&, Data<double>&, const ConstVectorRef<double>&,
    const ConstVectorRef<double>&, const ConstVectorRef<double>&, ContactList,
    const ConstVectorRef<double>&, const ConstVectorRef<double>&, Eigen::Ref<VectorX<double>>);
template void inverse_dynamics_velocity_hessian<double>(const Model<double>&, Data<double>&,
                                                        Eigen::Ref<MatrixX<double>>);

}  // namespace torq
