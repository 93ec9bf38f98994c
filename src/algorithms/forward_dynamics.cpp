// The double instantiation, compiled once here (the header declares it extern).
#include "torq/algorithms/forward_dynamics.hpp"

namespace torq {

template const VectorX<double>& forward_dynamics<double>(const Model<double>&, Data<double>&,
                                                         const ConstVectorRef<double>&,
                                                         const ConstVectorRef<double>&,
                                                         const ConstVectorRef<double>&, ContactList,
                                                         const ConstVectorRef<double>&);
template const VectorX<double>& forward_dynamics<double>(const Model<double>&, Data<double>&,
                                                         const ConstVectorRef<double>&,
                                                         const ConstVectorRef<double>&,
                                                         const ConstVectorRef<double>&);

}  // namespace torq
