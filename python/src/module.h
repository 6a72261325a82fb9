#pragma once
// The parts of the extension module _rearrange (module.cpp): each family defines its functions.
#include <stdexcept>

#include <pybind11/pybind11.h>

namespace rearrange::python {
namespace py = pybind11;

// A runtime outcome the command-line program reports with exit code 1 and no output (generate
// or lattice simulate out of time): TimeoutError in Python.
class TimedOut : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

void defineTabletop(py::module_& m);  // rearrange.*
void defineLattice(py::module_& m);   // rearrange.lattice.*
void defineBench(py::module_& m);     // rearrange.bench.*

}  // namespace rearrange::python
