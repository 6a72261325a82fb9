#pragma once
// What `rearrange` and `rearrange.lattice` share: planners(), plan() (a registered planner with
// the GIL released and Ctrl-C as its stop flag, or a Python function whose plan the validator
// re-checks) and validate(), over a family's formats, registry and validator.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "convert.h"
#include "rearrange/common/options.h"
#include "rearrange/common/rng.h"
#include "rearrange/common/termination.h"
#include "rearrange/lattice/io.h"
#include "rearrange/lattice/planner.h"
#include "rearrange/tabletop/io.h"
#include "rearrange/tabletop/planner.h"

namespace rearrange::python {

struct TabletopIo {
  using Instance = tabletop::Instance;
  using Plan = tabletop::Plan;
  static const tabletop::PlannerRegistry& planners() { return tabletop::tabletopPlanners(); }
  static Instance instance(const Json& j) { return tabletop::instanceFromJson(j); }
  static Json instanceJson(const Instance& i) { return tabletop::instanceToJson(i); }
  static Plan plan(const Json& j) { return tabletop::planFromJson(j); }
  static Json planJson(const Plan& p) { return tabletop::planToJson(p); }
  static tabletop::ValidationResult validate(const Instance& i, const Plan& p) {
    return tabletop::validatePlan(i, p.actions);
  }
  static Json validationJson(const tabletop::ValidationResult& v) {
    return tabletop::validationToJson(v);
  }
};

struct LatticeIo {
  using Instance = lattice::Instance;
  using Plan = lattice::Plan;
  static const lattice::PlannerRegistry& planners() { return lattice::latticePlanners(); }
  static Instance instance(const Json& j) { return lattice::instanceFromJson(j); }
  static Json instanceJson(const Instance& i) { return lattice::instanceToJson(i); }
  static Plan plan(const Json& j) { return lattice::planFromJson(j); }
  static Json planJson(const Plan& p) { return lattice::planToJson(p); }
  static lattice::ValidationResult validate(const Instance& i, const Plan& p) {
    return lattice::validatePlan(i, p.operations);
  }
  static Json validationJson(const lattice::ValidationResult& v) {
    return lattice::validationToJson(v);
  }
};

template <typename Io>
typename Io::Instance instanceArgument(py::handle instance) {
  return readArgument<typename Io::Instance>(instance, "instance",
                                             [](const Json& j) { return Io::instance(j); });
}
template <typename Io>
typename Io::Plan planArgument(py::handle plan, const char* argument = "plan") {
  return readArgument<typename Io::Plan>(plan, argument, [](const Json& j) { return Io::plan(j); });
}

// [{"name", "summary", "options": [{"name", "type", "default", "help"}]}], defaults typed.
template <typename Io>
py::list plannerList() {
  py::list out;
  for (const auto& e : Io::planners().entries()) {
    py::list options;
    for (const OptionSpec& o : e.options) {
      py::dict d;
      d["name"] = o.name;
      d["type"] = optionTypeName(o.type);
      d["default"] =
          std::visit([](const auto& v) -> py::object { return py::cast(v); },
                     parseOptionValue(o.type, o.default_value, e.name + " option " + o.name));
      d["help"] = o.help;
      // the value under profile=paper, None where it is the default
      d["paper"] = o.paper_value.empty()
                       ? py::object(py::none())
                       : std::visit([](const auto& v) -> py::object { return py::cast(v); },
                                    parseOptionValue(o.type, o.paper_value, e.name + " option " + o.name));
      options.append(d);
    }
    py::dict d;
    d["name"] = e.name;
    d["summary"] = e.summary;
    d["options"] = options;
    out.append(d);
  }
  return out;
}

// {"name": value} -> "name=value" as the command line gives them (values are type-checked by
// the planner's declarations).
inline std::vector<std::string> optionOverrides(const std::optional<py::dict>& options) {
  std::vector<std::string> out;
  if (!options) return out;
  for (const auto& [k, v] : *options) {
    if (!py::isinstance<py::str>(k)) throw InputError("options: keys must be option names (str)");
    const std::string name = py::str(k);
    std::string text;
    if (PyBool_Check(v.ptr()))
      text = v.ptr() == Py_True ? "true" : "false";
    else if (PyLong_Check(v.ptr()) || PyFloat_Check(v.ptr()))
      text = py::repr(v);
    else if (py::isinstance<py::str>(v))
      text = py::str(v);
    else
      throw InputError("options['" + name + "']: must be a bool, int, float or str, got " +
                       std::string(py::str(py::type::handle_of(v).attr("__name__"))));
    out.push_back(name + "=" + text);
  }
  return out;
}

// What `rearrange plan` does with a planner created by name: a fresh generator from the seed,
// which the plan records.
template <typename Io, typename Planner>
typename Io::Plan solve(Planner& planner, const typename Io::Instance& inst,
                        const Termination& termination, std::uint64_t seed) {
  Rng rng(seed);
  typename Io::Plan plan = planner.solve(inst, termination, rng);
  plan.stats.seed = seed;
  return plan;
}

// A Python function as the planner: f(instance, time_limit, seed) -> plan dict. Its plan is read
// strictly and, when it says solved, re-checked by the validator; the cost is the validator's
// when the plan gives none, and must agree with it when it does.
template <typename Io>
py::object planWithFunction(const py::object& f, py::handle instance,
                            const typename Io::Instance& inst, double time_limit,
                            std::uint64_t seed) {
  const std::string name =
      py::hasattr(f, "__name__") ? std::string(py::str(f.attr("__name__"))) : "python";
  const auto start = std::chrono::steady_clock::now();
  const py::object returned = f(instance, time_limit, seed);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::string what = "planner " + name + ": its plan";
  Json j;
  typename Io::Plan plan;
  try {
    j = toJson(returned);
    plan = Io::plan(j);
  } catch (const InputError& e) {
    throw InputError(what + ": " + e.what());
  }
  if (plan.planner.empty()) plan.planner = name;
  plan.stats.seed = seed;
  plan.stats.planning_time_s = seconds;
  if (plan.status == SolveStatus::kSolved) {
    const auto v = Io::validate(inst, plan);
    if (!v.valid) throw InputError("planner " + name + ": the plan is invalid: " + v.reason);
    if (!j.contains("cost")) {
      plan.cost = v.cost;
    } else if (std::abs(plan.cost.total - v.cost.total) >
               1e-6 * std::max(1.0, std::abs(v.cost.total))) {
      throw InputError("planner " + name + ": cost mismatch: the plan says " +
                       Json(plan.cost.total).dump() + ", the validator says " +
                       Json(v.cost.total).dump());
    }
  }
  return toPython(Io::planJson(plan));
}

// plan(instance, planner="NAME" | function, time_limit, seed, iterations, options).
// Ctrl-C stops a registered planner: its best plan so far is returned; without one the
// KeyboardInterrupt is raised.
template <typename Io>
py::object plan(const py::dict& instance, const py::object& planner, double time_limit,
                const py::object& seed_arg, std::optional<std::int64_t> iterations,
                const std::optional<py::dict>& options) {
  const typename Io::Instance inst = instanceArgument<Io>(instance);
  positiveArgument(time_limit, "time_limit");
  if (iterations && *iterations < 1)
    throw InputError("iterations: must be a positive integer, got " + std::to_string(*iterations));
  const std::uint64_t seed = seedArgument(seed_arg);
  if (!py::isinstance<py::str>(planner)) {
    if (!PyCallable_Check(planner.ptr()))
      throw py::type_error(
          "planner: must be a planner's name (str) or a function f(instance, time_limit, seed)");
    if (options)
      throw InputError("options: a Python function planner takes its options in its own arguments");
    if (iterations)
      throw InputError(
          "iterations: a Python function planner is called as f(instance, time_limit, seed), "
          "without an iteration budget");
    return planWithFunction<Io>(planner, instance, inst, time_limit, seed);
  }
  const std::string name = py::str(planner);
  const std::vector<std::string> overrides = optionOverrides(options);
  const auto created =
      Io::planners().create(name, overrides);  // a bad name or option: before any work
  std::atomic<bool> stop{false};
  Termination termination = Termination::timeLimit(time_limit).withStopFlag(&stop);
  if (iterations) termination = termination.withIterations(static_cast<std::uint64_t>(*iterations));
  typename Io::Plan result;
  Interruptible run;
  run.run([&] { result = solve<Io>(*created, inst, termination, seed); }, stop);
  run.finish(result.status == SolveStatus::kSolved);
  return toPython(Io::planJson(result));
}

template <typename Io>
py::object validate(const py::dict& instance, const py::dict& plan) {
  const typename Io::Instance inst = instanceArgument<Io>(instance);
  const typename Io::Plan p = planArgument<Io>(plan);
  return toPython(Io::validationJson(Io::validate(inst, p)));
}

// Seconds of each of n C++ calls (planner created, solved) on one instance: the overhead
// benchmark's reference (bench/python_overhead.py).
template <typename Io>
std::vector<double> timePlanCpp(const py::dict& instance, int n, const std::string& name,
                                double time_limit, std::uint64_t seed) {
  const typename Io::Instance inst = instanceArgument<Io>(instance);
  std::vector<double> out;
  const py::gil_scoped_release release;
  for (int i = 0; i < n; ++i) {
    const auto start = std::chrono::steady_clock::now();
    const auto created = Io::planners().create(name);
    const typename Io::Plan p = solve<Io>(*created, inst, Termination::timeLimit(time_limit), seed);
    out.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    if (p.status != SolveStatus::kSolved)
      throw std::runtime_error(name + ": no plan in the timing run");
  }
  return out;
}

// The functions both families define the same way, on module m.
template <typename Io>
void defineFamily(py::module_& m, const char* default_planner) {
  m.def("planners", &plannerList<Io>,
        "Every registered planner: [{name, summary, options: [{name, type, default, help}]}].");
  m.def(
      "plan", &plan<Io>, py::arg("instance"), py::arg("planner") = default_planner,
      py::arg("time_limit") = 10.0, py::arg("seed") = 0, py::arg("iterations") = py::none(),
      py::arg("options") = py::none(),
      "Plans the instance (a dict in the published format) and returns the plan dict. planner: a\n"
      "registered name, or a function f(instance, time_limit, seed) returning a plan dict, which "
      "is\n"
      "re-checked by the validator (ValueError when invalid). Ctrl-C stops a registered planner:\n"
      "the best plan so far is returned, or KeyboardInterrupt raised when it had none.");
  m.def("validate", &validate<Io>, py::arg("instance"), py::arg("plan"),
        "Replays the plan on the instance: {valid, reason, actions|operations, cost} as the "
        "command's.");
  m.def("_time_plan_cpp", &timePlanCpp<Io>, py::arg("instance"), py::arg("n"),
        py::arg("planner") = "trlb", py::arg("time_limit") = 10.0, py::arg("seed") = 0);
}

}  // namespace rearrange::python
