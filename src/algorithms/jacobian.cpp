// The double instantiation, compiled once here (the header declares it extern).
#include "torq/algorithms/jacobian.hpp"

namespace torq {

template void compute_joint_jacobians<double>(const Model<double>&, Data<double>&,
                                              const ConstVectorRef<double>&);
template void compute_supporting_joint_jacobians<double>(const Model<double>&, Data<double>&,
                                                         const ConstVectorRef<double>&, int);

}  // namespace torq
