// The double instantiation, compiled once here (the header declares it extern).
#include "torq/algorithms/mass_matrix.hpp"

namespace torq {

template const MatrixX<double>& mass_matrix<double>(const Model<double>&, Data<double>&,
                                                    const ConstVectorRef<double>&);

}  // namespace torq
