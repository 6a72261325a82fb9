#pragma once
// The module's boundary: Python values <-> JSON (the published formats are the Python API's
// dicts), argument checks, and the run of long C++ work with the GIL released and Ctrl-C
// turned into the planner's stop flag (docs/python.md).
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>

#include <pybind11/pybind11.h>

#include "rearrange/common/input_error.h"
#include "rearrange/common/json_reader.h"

namespace rearrange::python {
namespace py = pybind11;

// A tree of dict (str keys), list, tuple, str, int, float, bool and None as JSON; numpy arrays
// and scalars are taken by their tolist() / __index__ / __float__. Throws InputError naming
// the element's path ("objects[3].radius: must be ...") for anything else, and for integers
// beyond 64 bits.
Json toJson(py::handle value);
py::object toPython(const Json& value);

// Reads a JSON argument with `read` (a family's strict reader); InputError is prefixed with the
// argument's name, as the command-line program prefixes the file name:
// "instance: objects[3].radius: must be positive, got -0.1".
template <typename T, typename Read>
T readArgument(py::handle value, const char* argument, Read&& read) {
  try {
    return read(toJson(value));
  } catch (const InputError& e) {
    throw InputError(std::string(argument) + ": " + e.what());
  }
}

// seed: a non-negative integer below 2^64 ("seed: must be a non-negative integer, got -1").
std::uint64_t seedArgument(py::handle seed);
// "NAME: must be positive, got X" unless x > 0.
double positiveArgument(double x, const char* name);

// InputError messages of the library name command-line flags ("--time-limit: ..."); at the
// Python boundary the flags at the message's start are spelled as the keyword arguments
// ("time_limit: ..."): dashes become underscores, --tolerance is tolerance_mm, --render is
// render_dir, --option NAME is options['NAME'].
std::string pythonMessage(const std::string& message);

// Runs `work` on a worker thread with the GIL released; meanwhile this thread takes the GIL
// every 20 ms to run Python's signal handlers (PyErr_CheckSignals). When a handler raises
// (Ctrl-C: KeyboardInterrupt), `stop` is set and the work is awaited; then, with `keep_result`
// true for a KeyboardInterrupt the exception is dropped (the work's result stands), otherwise
// it is raised. An exception of the work itself is rethrown here.
class Interruptible {
 public:
  // Returns true when a signal handler raised while the work ran.
  bool run(const std::function<void()>& work, std::atomic<bool>& stop);
  // After run(): raise the handler's exception unless it was a KeyboardInterrupt and the
  // result is kept.
  void finish(bool keep_result);
  ~Interruptible();

 private:
  PyObject* type_ = nullptr;
  PyObject* value_ = nullptr;
  PyObject* traceback_ = nullptr;
};

}  // namespace rearrange::python
