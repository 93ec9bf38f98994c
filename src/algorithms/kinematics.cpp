// The double instantiation, compiled once here (the header declares it extern).
#include "torq/algorithms/kinematics.hpp"

namespace torq {

template void forward_kinematics<double>(const Model<double>&, Data<double>&,
                                         const ConstVectorRef<double>&);
template void update_frame_placements<double>(const Model<double>&, Data<double>&);

}  // namespace torq
