// The double instantiation, compiled once here (the header declares it extern).
#include "torq/algorithms/energy.hpp"

namespace torq {

template double kinetic_energy<double>(const Model<double>&, Data<double>&,
                                       const ConstVectorRef<double>&,
                                       const ConstVectorRef<double>&);
template double potential_energy<double>(const Model<double>&, Data<double>&,
                                         const ConstVectorRef<double>&);

}  // namespace torq
