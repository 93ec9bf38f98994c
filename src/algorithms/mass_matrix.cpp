// The double instantiations, compiled once here (the header declares them extern).
#include "torq/algorithms/mass_matrix.hpp"

namespace torq {

template const MatrixX<double>& mass_matrix_from_kinematics<double>(const Model<double>&,
                                                                    Data<double>&,
                                                                    MassMatrixTriangles);
template const MatrixX<double>& mass_matrix<double>(const Model<double>&, Data<double>&,
                                                    const ConstVectorRef<double>&,
                                                    MassMatrixTriangles);

}  // namespace torq
