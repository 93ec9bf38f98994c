#pragma once
// What a Python `torq.Data` holds: the work space of the algorithms and the model it was sized
// for, so that every call can check the two belong together (a Data of another model would be
// read out of bounds).
#include <string>

#include "torq/model/data.hpp"

namespace torq::python {

struct ModelData {
  explicit ModelData(const Model<double>& sized_for)
      : model(&sized_for),
        data(sized_for),
        generalized_force(VectorX<double>::Zero(sized_for.nv)) {}

  /// Throws std::invalid_argument (ValueError) unless this Data was made for `other`.
  void check_model(const Model<double>& other) const {
    if (&other != model)
      throw std::invalid_argument("data: made for model '" + model->name +
                                  "', not for this model '" + other.name +
                                  "' (make one with torq.Data(model))");
  }

  const Model<double>* model;  // kept alive by the Python Data (pybind11::keep_alive)
  Data<double> data;
  /// S^T tau when forward dynamics is given actuated torques: sized once, so calls allocate
  /// nothing in C++.
  VectorX<double> generalized_force;
};

}  // namespace torq::python
