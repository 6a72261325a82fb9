#include "convert.h"

#include <cctype>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <limits>
#include <mutex>
#include <thread>

namespace rearrange::python {
namespace {

// Where a value sits in the tree, rendered only for a message.
struct Path {
  const Path* parent = nullptr;
  const std::string* key = nullptr;  // object member
  std::size_t index = 0;             // array element, when key is null

  std::string text() const {
    if (!parent) return "(document)";
    std::string up = parent->parent ? parent->text() : "";
    return key ? (up.empty() ? *key : up + "." + *key) : up + "[" + std::to_string(index) + "]";
  }
};

[[noreturn]] void unsupported(py::handle value, const Path& path) {
  throw InputError(path.text() + ": must be a dict, list, str, int, float, bool or None, got " +
                   std::string(py::str(py::type::handle_of(value).attr("__name__"))));
}

Json integer(py::handle value, const Path& path) {
  int overflow = 0;
  const long long v = PyLong_AsLongLongAndOverflow(value.ptr(), &overflow);
  if (overflow == 0) {
    if (v == -1 && PyErr_Occurred()) throw py::error_already_set();
    return Json(static_cast<std::int64_t>(v));
  }
  if (overflow > 0) {
    const unsigned long long u = PyLong_AsUnsignedLongLong(value.ptr());
    if (!(u == static_cast<unsigned long long>(-1) && PyErr_Occurred()))
      return Json(static_cast<std::uint64_t>(u));
    PyErr_Clear();
  }
  throw InputError(path.text() + ": is too large (at most 64-bit integers), got " +
                   std::string(py::str(value)));
}

Json convert(py::handle value, const Path& path) {
  PyObject* o = value.ptr();
  if (o == Py_None) return Json(nullptr);
  if (PyBool_Check(o)) return Json(o == Py_True);
  if (PyLong_Check(o)) return integer(value, path);
  if (PyFloat_Check(o)) return Json(PyFloat_AS_DOUBLE(o));
  if (PyUnicode_Check(o)) {
    Py_ssize_t size = 0;
    const char* s = PyUnicode_AsUTF8AndSize(o, &size);
    if (!s) throw py::error_already_set();
    return Json(std::string(s, static_cast<std::size_t>(size)));
  }
  if (PyDict_Check(o)) {
    Json out = Json::object();
    PyObject *k = nullptr, *v = nullptr;
    Py_ssize_t pos = 0;
    while (PyDict_Next(o, &pos, &k, &v)) {
      if (!PyUnicode_Check(k))
        throw InputError(path.text() + ": keys must be str, got " +
                         std::string(py::str(py::type::handle_of(k).attr("__name__"))));
      const std::string key = py::reinterpret_borrow<py::str>(k);
      const Path member{&path, &key, 0};
      out[key] = convert(v, member);
    }
    return out;
  }
  if (PyList_Check(o) || PyTuple_Check(o)) {
    Json out = Json::array();
    const py::sequence seq = py::reinterpret_borrow<py::sequence>(value);
    const std::size_t n = seq.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Path element{&path, nullptr, i};
      out.push_back(
          convert(PyList_Check(o) ? PyList_GET_ITEM(o, i) : PyTuple_GET_ITEM(o, i), element));
    }
    return out;
  }
  // numpy: arrays by their nested lists, integer scalars by __index__, float scalars by __float__
  if (py::hasattr(value, "tolist") && !py::isinstance<py::str>(value)) {
    const py::object list = value.attr("tolist")();
    if (PyList_Check(list.ptr()) || PyLong_Check(list.ptr()) || PyFloat_Check(list.ptr()) ||
        PyBool_Check(list.ptr()))
      return convert(list, path);
  }
  if (PyIndex_Check(o)) return integer(py::reinterpret_steal<py::object>(PyNumber_Index(o)), path);
  unsupported(value, path);
}

void appendPython(std::string& out, const std::string& flag) {
  if (flag == "tolerance")
    out += "tolerance_mm";
  else if (flag == "render")
    out += "render_dir";
  else
    for (char c : flag) out += c == '-' ? '_' : c;
}

}  // namespace

Json toJson(py::handle value) { return convert(value, Path{}); }

py::object toPython(const Json& j) {
  switch (j.type()) {
    case Json::value_t::null:
      return py::none();
    case Json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case Json::value_t::number_integer:
      return py::int_(j.get<std::int64_t>());
    case Json::value_t::number_unsigned:
      return py::int_(j.get<std::uint64_t>());
    case Json::value_t::number_float:
      return py::float_(j.get<double>());
    case Json::value_t::string:
      return py::str(j.get_ref<const std::string&>());
    case Json::value_t::array: {
      py::list out(j.size());
      std::size_t i = 0;
      for (const Json& e : j) out[i++] = toPython(e);
      return std::move(out);
    }
    case Json::value_t::object: {
      py::dict out;
      for (const auto& [k, v] : j.items()) out[py::str(k)] = toPython(v);
      return std::move(out);
    }
    default:
      throw std::logic_error("toPython: a JSON value of an unexpected type");
  }
}

std::uint64_t seedArgument(py::handle seed) {
  if (PyBool_Check(seed.ptr()) || !PyIndex_Check(seed.ptr()))
    throw py::type_error("seed: must be an int, got " +
                         std::string(py::str(py::type::handle_of(seed).attr("__name__"))));
  const py::object v = py::reinterpret_steal<py::object>(PyNumber_Index(seed.ptr()));
  if (!v) throw py::error_already_set();
  const unsigned long long u = PyLong_AsUnsignedLongLong(v.ptr());
  if (u == static_cast<unsigned long long>(-1) && PyErr_Occurred()) {
    PyErr_Clear();
    const std::string text = py::str(v);
    throw InputError(text.rfind('-', 0) == 0
                         ? "seed: must be a non-negative integer, got " + text
                         : "seed: is out of range (at most 2^64 - 1), got " + text);
  }
  return u;
}

double positiveArgument(double x, const char* name) {
  if (!(x > 0)) throw InputError(std::string(name) + ": must be positive, got " + Json(x).dump());
  return x;
}

std::string pythonMessage(const std::string& m) {
  if (m.rfind("--", 0) != 0) return m;
  // "--option NAME: ..." names one planner option
  if (m.rfind("--option ", 0) == 0) {
    const std::size_t end = m.find(':');
    if (end != std::string::npos) return "options['" + m.substr(9, end - 9) + "']" + m.substr(end);
  }
  const std::size_t head = std::min(m.find(':'), m.size());
  std::string out;
  for (std::size_t i = 0; i < head;) {
    if (m.compare(i, 2, "--") == 0 && i + 2 < head &&
        std::islower(static_cast<unsigned char>(m[i + 2]))) {
      std::size_t j = i + 2;
      while (j < head && (std::islower(static_cast<unsigned char>(m[j])) || m[j] == '-')) ++j;
      appendPython(out, m.substr(i + 2, j - i - 2));
      i = j;
    } else {
      out += m[i++];
    }
  }
  return out + m.substr(head);
}

bool Interruptible::run(const std::function<void()>& work, std::atomic<bool>& stop) {
  std::mutex mutex;
  std::condition_variable cv;
  bool done = false;
  std::exception_ptr error;
  bool interrupted = false;
  {
    const py::gil_scoped_release release;
    std::thread worker([&] {
      try {
        work();
      } catch (...) {
        error = std::current_exception();
      }
      const std::lock_guard<std::mutex> lock(mutex);
      done = true;
      cv.notify_one();
    });
    std::unique_lock<std::mutex> lock(mutex);
    while (!cv.wait_for(lock, std::chrono::milliseconds(20), [&] { return done; })) {
      if (interrupted) continue;
      lock.unlock();
      {
        const py::gil_scoped_acquire acquire;
        if (PyErr_CheckSignals() != 0) {
          interrupted = true;
          PyErr_Fetch(&type_, &value_, &traceback_);
          stop.store(true);
        }
      }
      lock.lock();
    }
    lock.unlock();
    worker.join();
  }
  if (error) std::rethrow_exception(error);
  return interrupted;
}

void Interruptible::finish(bool keep_result) {
  if (!type_) return;
  if (keep_result && PyErr_GivenExceptionMatches(type_, PyExc_KeyboardInterrupt)) {
    Py_CLEAR(type_);
    Py_CLEAR(value_);
    Py_CLEAR(traceback_);
    return;
  }
  PyErr_Restore(type_, value_, traceback_);
  type_ = value_ = traceback_ = nullptr;
  throw py::error_already_set();
}

Interruptible::~Interruptible() {
  Py_XDECREF(type_);
  Py_XDECREF(value_);
  Py_XDECREF(traceback_);
}

}  // namespace rearrange::python
