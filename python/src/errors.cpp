#include <Python.h>

#include "bindings.hpp"
#include "torq/common/error.hpp"

namespace torq::python {

void bind_errors(pybind11::module_&) {
  // Most derived first: pybind11 tries the translators in the reverse order of registration,
  // and a MissingFileError is an InputError too.
  pybind11::register_exception_translator([](std::exception_ptr error) {
    try {
      if (error) std::rethrow_exception(error);
    } catch (const InputError& input_error) {
      PyErr_SetString(PyExc_ValueError, input_error.what());
    }
  });
  pybind11::register_exception_translator([](std::exception_ptr error) {
    try {
      if (error) std::rethrow_exception(error);
    } catch (const MissingFileError& missing) {
      PyErr_SetString(PyExc_FileNotFoundError, missing.what());
    }
  });
}

}  // namespace torq::python
