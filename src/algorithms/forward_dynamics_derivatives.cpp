// The double instantiation, compiled once here (the header declares it extern).
#include "torq/algorithms/forward_dynamics_derivatives.hpp"

namespace torq {

template void forward_dynamics_derivatives<double>(const Model<double>&, Data<double>&,
                                                   const ConstVectorRef<double>&,
                                                   const ConstVectorRef<double>&,
                                                   const ConstVectorRef<double>&, ContactList,
                                                   const ConstVectorRef<double>&);

}  // namespace torq
