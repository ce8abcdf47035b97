// The Python module `bmds` (docs/python.md): errors of bad input become bmds.InputError (a
// ValueError), a training that cannot produce a model bmds.TrainingError (a RuntimeError),
// both with the messages the `bmds` tool prints.
#include "bindings.hpp"
#include "bmds/model/input_error.hpp"
#include "bmds/trainer/train.hpp"

#ifndef BMDS_VERSION_STRING
#error "BMDS_VERSION_STRING must be defined by the build"
#endif

namespace bmds::python {
namespace {
py::exception<model::InputError>* input_error_type = nullptr;  // set when the module loads
}  // namespace

py::object to_python(const std::string& json_text) {
  return py::module_::import("json").attr("loads")(json_text);
}

void raise_input_error(const std::string& message) {
  PyErr_SetString(input_error_type->ptr(), message.c_str());
  throw py::error_already_set();
}

}  // namespace bmds::python

PYBIND11_MODULE(bmds, m) {
  namespace py = pybind11;
  m.doc() =
      "Binary Merging (Khansari-Zadeh & Billard, ICRA 2010): learn a stable dynamical system "
      "from demonstrations, evaluate it with the malloc-free runtime's evaluator, write its "
      "model file and its constexpr C++ header.";
  m.attr("__version__") = BMDS_VERSION_STRING;
  bmds::python::input_error_type =
      &py::register_exception<bmds::model::InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<bmds::trainer::TrainingError>(m, "TrainingError", PyExc_RuntimeError);
  bmds::python::add_demonstrations(m);
  bmds::python::add_model(m);
  bmds::python::add_train(m);
}
