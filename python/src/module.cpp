// The extension module _rearrange behind the Python package `rearrange` (python/rearrange): the
// library's functions over dicts in the published formats (docs/python.md). Errors at the
// boundary: bad input (InputError) is ValueError with the message the command-line program
// prints, its flags spelled as keywords; a run out of time is TimeoutError; anything else
// from C++ is RuntimeError (MemoryError for bad_alloc). Nothing crosses as a crash.
#include <new>
#include <string>

#include <pybind11/pybind11.h>

#include "convert.h"
#include "module.h"
#include "rearrange/robots/data_directory.h"

namespace py = pybind11;
using rearrange::python::pythonMessage;

PYBIND11_MODULE(_rearrange, m) {
  m.doc() =
      "rearrange: tabletop and lattice rearrangement planning, validation, physics and rendering";
  m.attr("__version__") = REARRANGE_VERSION;
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const rearrange::InputError& e) {
      PyErr_SetString(PyExc_ValueError, pythonMessage(e.what()).c_str());
    } catch (const rearrange::python::TimedOut& e) {
      PyErr_SetString(PyExc_TimeoutError, e.what());
    } catch (const py::builtin_exception&) {
      throw;  // pybind11's own (TypeError, ...)
    } catch (const py::error_already_set&) {
      throw;  // a Python exception on its way back (KeyboardInterrupt, a planner function's error)
    } catch (const std::bad_alloc&) {
      PyErr_SetString(PyExc_MemoryError, "out of memory");
    } catch (const std::exception& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    }
  });
  // the package's __init__ sets the folder of its tree ($REARRANGE_DATA_DIR still overrides it)
  m.def("_set_data_directory", &rearrange::robots::setDataDirectory, py::arg("path"));
  m.def("_data_directory", &rearrange::robots::dataDirectory);
  rearrange::python::defineTabletop(m);
  py::module_ lattice =
      m.def_submodule("lattice", "The lattice family: pick-n-swaps with k buffers");
  rearrange::python::defineLattice(lattice);
  py::module_ bench = m.def_submodule(
      "bench", "Experiments: specs run into resumable logs, shards and their merge");
  rearrange::python::defineBench(bench);
}
