// rearrange.bench.run / check / merge: experiment specs run as `rearrange bench` runs them
// (docs/python.md, "Experiments"). The sweep forks every run from the calling thread with the
// GIL released; that thread takes the GIL between runs and at least every 0.2 s to run Python's
// signal handlers, and a handler that raises (Ctrl-C) stops the sweep as SIGINT stops the command.
#include <csignal>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "convert.h"
#include "module.h"
#include "rearrange/bench/log.h"
#include "rearrange/bench/sweep.h"
#include "rearrange/common/file_io.h"

namespace rearrange::python {
namespace {

// A file name: str or os.PathLike (None: `none_ok` gives ""). TypeError for anything else.
std::string pathArgument(py::handle value, const char* name, bool none_ok) {
  if (none_ok && value.is_none()) return "";
  if (!py::isinstance<py::str>(value) && !py::hasattr(value, "__fspath__"))
    throw py::type_error(std::string(name) + ": must be a path (str or os.PathLike), got " +
                         std::string(py::str(py::type::of(value).attr("__name__"))));
  const py::object path = py::module_::import("os").attr("fspath")(value);
  if (!py::isinstance<py::str>(path))
    throw py::type_error(std::string(name) + ": must be a str path, got bytes");
  const std::string text = path.cast<std::string>();
  if (text.empty()) throw InputError(std::string(name) + ": must name a file, got ''");
  return text;
}

struct SpecArgument {
  bench::Spec spec;
  std::string path;  // the header's spec_path: the file as given, "" for a dict
  std::string size;
};

// spec: a spec file's path, or the spec's JSON object as a dict (suite paths and commands then
// start from the working directory).
SpecArgument specArgument(py::handle spec, const std::optional<std::string>& size) {
  SpecArgument out;
  out.size = size.value_or("");
  if (py::isinstance<py::dict>(spec)) {
    Json doc;
    try {
      // through its text, so that numbers have the types a file's have (2 is unsigned there)
      doc = Json::parse(toJson(spec).dump());
    } catch (const InputError& e) {
      throw InputError(std::string("spec: ") + e.what());
    }
    out.spec = bench::specFromDocument(std::move(doc), out.size, ".", "spec");
    return out;
  }
  if (!py::isinstance<py::str>(spec) && !py::hasattr(spec, "__fspath__"))
    throw py::type_error("spec: must be a path (str or os.PathLike) or a dict, got " +
                         std::string(py::str(py::type::of(spec).attr("__name__"))));
  out.path = pathArgument(spec, "spec", false);
  out.spec = bench::readSpec(out.path, out.size);
  return out;
}

// shard: (I, N) or "I/N", checked as --shard.
bench::Shard shardArgument(py::handle shard) {
  if (py::isinstance<py::str>(shard)) return bench::parseShard(shard.cast<std::string>());
  if ((py::isinstance<py::tuple>(shard) || py::isinstance<py::list>(shard)) &&
      py::len(shard) == 2) {
    const py::sequence s = py::reinterpret_borrow<py::sequence>(shard);
    if (py::isinstance<py::int_>(s[0]) && py::isinstance<py::int_>(s[1]) &&
        !py::isinstance<py::bool_>(s[0]) && !py::isinstance<py::bool_>(s[1]))
      return bench::parseShard(std::string(py::str(s[0])) + "/" + std::string(py::str(s[1])));
  }
  throw py::type_error("shard: must be (I, N) or 'I/N', got " + std::string(py::repr(shard)));
}

py::dict counts(const bench::SweepResult& r) {
  py::dict d;
  d["runs_in_shard"] = r.runs_in_shard;
  d["resumed"] = r.resumed;
  d["from_reference"] = r.from_reference;
  d["ran"] = r.ran;
  d["failed"] = r.failed;
  d["interrupted"] = r.interrupted;
  d["exit_code"] = r.exitCode();
  return d;
}

// What the sweep says on std::cerr in the command (torn tails, interrupted runs, too many jobs),
// passed on to sys.stderr; with the GIL held.
void passOn(std::ostringstream& messages) {
  const std::string text = messages.str();
  if (text.empty()) return;
  messages.str("");
  const py::object err = py::module_::import("sys").attr("stderr");
  err.attr("write")(text);
  err.attr("flush")();
}

// A Python exception (a signal handler's, on_run's) held while the sweep unwinds without the GIL.
class HeldError {
 public:
  void fetch() {
    PyErr_Fetch(&type_, &value_, &traceback_);
    PyErr_NormalizeException(&type_, &value_, &traceback_);
  }
  bool held() const { return type_ != nullptr; }
  bool isKeyboardInterrupt() const {
    return type_ && PyErr_GivenExceptionMatches(type_, PyExc_KeyboardInterrupt);
  }
  std::string typeName() const {
    return type_ ? reinterpret_cast<PyTypeObject*>(type_)->tp_name : "";
  }
  // Raises it, with `result` as its attribute when given.
  [[noreturn]] void raise(const py::object& result = py::object()) {
    if (result && value_) PyObject_SetAttrString(value_, "result", result.ptr());
    PyErr_Restore(type_, value_, traceback_);
    type_ = value_ = traceback_ = nullptr;
    throw py::error_already_set();
  }
  ~HeldError() {
    Py_XDECREF(type_);
    Py_XDECREF(value_);
    Py_XDECREF(traceback_);
  }

 private:
  PyObject* type_ = nullptr;
  PyObject* value_ = nullptr;
  PyObject* traceback_ = nullptr;
};

// Thrown through the sweep when on_run raised: the pool kills its children as it unwinds.
struct CallbackRaised {};

py::object run(py::handle spec_arg, py::handle log_arg, std::optional<std::string> size,
               py::handle shard_arg, int jobs, py::handle on_run, py::handle reference_arg) {
  const SpecArgument sa = specArgument(spec_arg, size);
  bench::SweepDef def;
  def.spec_path = sa.path;
  def.size = sa.size;
  def.shard = shardArgument(shard_arg);
  def.jobs = jobs;
  def.log_path = pathArgument(log_arg, "log", true);
  def.reference_path = pathArgument(reference_arg, "reference", true);
  if (!on_run.is_none() && !PyCallable_Check(on_run.ptr()))
    throw py::type_error("on_run: must be callable, got " +
                         std::string(py::str(py::type::of(on_run).attr("__name__"))));
  std::ostringstream stream, messages;
  def.stream = &stream;
  def.messages = &messages;
  // Python's own handlers stay: the sweep asks them between runs instead
  def.stop_on_signals = false;
  HeldError handler_error, callback_error;
  def.stop_requested = [&]() -> std::string {
    const py::gil_scoped_acquire acquire;
    if (PyErr_CheckSignals() == 0) return "";
    handler_error.fetch();
    return "the sweep got " + handler_error.typeName();
  };
  def.on_run = [&](const bench::RunDef&, const Json& row, const bench::SweepResult& so_far) {
    const py::gil_scoped_acquire acquire;
    passOn(messages);
    if (on_run.is_none()) return;
    try {
      on_run(toPython(row), counts(so_far));
    } catch (py::error_already_set& e) {
      e.restore();
      callback_error.fetch();
      throw CallbackRaised{};
    }
  };
  bench::SweepResult result;
  bool raised = false;
  {
    const py::gil_scoped_release release;
    try {
      result = bench::runSweep(sa.spec, def);
    } catch (const CallbackRaised&) {
      raised = true;
    }
  }
  passOn(messages);
  if (raised) callback_error.raise();
  py::dict out = counts(result);
  if (handler_error.isKeyboardInterrupt()) out["exit_code"] = 128 + SIGINT;  // as the command's
  if (def.log_path.empty()) {
    // the command's standard output: the header line, then a row per logged run
    std::istringstream lines(stream.str());
    py::list rows;
    std::string line;
    for (bool first = true; std::getline(lines, line); first = false) {
      const py::object value = toPython(Json::parse(line));
      if (first)
        out["header"] = value;
      else
        rows.append(value);
    }
    out["rows"] = rows;
  }
  if (handler_error.held()) handler_error.raise(out);
  return out;
}

py::object check(py::handle spec_arg, std::optional<std::string> size, py::handle shard_arg,
                 py::handle reference_arg) {
  const SpecArgument sa = specArgument(spec_arg, size);
  const bench::Shard shard = shardArgument(shard_arg);
  const std::string reference = pathArgument(reference_arg, "reference", true);
  bench::checkShardable(sa.spec, shard, !reference.empty());
  if (!reference.empty()) bench::referenceRows(sa.spec, sa.size, reference);
  std::size_t total = 0, in_shard = 0;
  for (const bench::RunDef& r : bench::enumerateRuns(sa.spec)) {
    ++total;
    if (bench::inShard(r, shard)) ++in_shard;
  }
  py::dict out;
  out["runs_total"] = total;
  out["runs_in_shard"] = in_shard;
  return out;
}

py::object merge(const py::iterable& logs_arg, py::handle out_arg) {
  const std::string out = pathArgument(out_arg, "out", false);
  std::vector<std::string> paths;
  for (py::handle log : logs_arg) paths.push_back(pathArgument(log, "logs", false));
  std::vector<bench::Log> logs;
  std::ostringstream messages;
  for (const std::string& path : paths) {
    logs.push_back(bench::readLog(path));
    if (logs.back().torn_tail)
      messages << "bench merge: " << path << ": dropped a torn last line\n";
  }
  passOn(messages);
  const bench::Merged m = bench::mergeLogs(logs, paths);
  writeOutputFile(out, bench::logText(m.header, m.rows));
  py::dict result;
  result["runs_total"] = m.header["runs_total"].get<std::size_t>();
  result["rows"] = m.rows.size();
  result["missing"] = m.missing;
  return result;
}

}  // namespace

void defineBench(py::module_& m) {
  m.def("run", &run, py::arg("spec"), py::arg("log") = py::none(), py::arg("size") = py::none(),
        py::arg("shard") = py::make_tuple(1, 1), py::arg("jobs") = 1,
        py::arg("on_run") = py::none(), py::arg("reference") = py::none(),
        "Runs an experiment spec (a path or a dict) as `rearrange bench`: into the resumable log "
        "`log`, or, without it, returning the header and rows; returns the counts.");
  m.def("check", &check, py::arg("spec"), py::arg("size") = py::none(),
        py::arg("shard") = py::make_tuple(1, 1), py::arg("reference") = py::none(),
        "Checks a spec as `rearrange bench --check`: {runs_total, runs_in_shard}.");
  m.def("merge", &merge, py::arg("logs"), py::arg("out"),
        "Merges the logs of a sweep's shards into `out`, as `rearrange bench merge`: "
        "{runs_total, rows, missing}.");
}

}  // namespace rearrange::python
