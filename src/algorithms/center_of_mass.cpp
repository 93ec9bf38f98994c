// The double instantiation, compiled once here (the header declares it extern).
#include "torq/algorithms/center_of_mass.hpp"

namespace torq {

template const Vector3<double>& center_of_mass<double>(const Model<double>&, Data<double>&,
                                                       const ConstVectorRef<double>&);

}  // namespace torq
