// The double instantiation, compiled once here (the header declares it extern).
#include "torq/model/data.hpp"

namespace torq {

template struct Data<double>;

}  // namespace torq
