// The double instantiation, compiled once here (the header declares it extern).
#include "torq/algorithms/inverse_dynamics.hpp"

namespace torq {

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

}  // namespace torq
