#include "rearrange/bench/spec.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <map>
#include <set>
#include <type_traits>

#include "rearrange/common/input_error.h"
#include "rearrange/common/rng.h"
#include "rearrange/lattice/planner.h"
#include "rearrange/tabletop/planner.h"

namespace rearrange::bench {
namespace {

// The fields a size may replace (everything but name, family, planners and base_seed, so a
// size is the same experiment, smaller).
const std::set<std::string> kSizedFields = {"robots",     "n",     "density",      "dimensions",
                                            "buffers",    "costs", "instances",    "time_limit_s",
                                            "iterations", "runs",  "kill_grace_s", "reach"};

// FNV-1a: a stable 64-bit stream id for a text key.
std::uint64_t textHash(const std::string& s) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : s) h = (h ^ c) * 0x100000001b3ull;
  return h;
}

std::string number(double x) { return Json(x).dump(); }

std::string padded(int value, int width) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%0*d", width, value);
  return buf;
}

// A non-empty array at `key`, each element read by `read`.
template <typename T, typename Read>
std::vector<T> readList(JsonObjectReader& r, const char* key, Read read) {
  const Json& arr = requireArray(r.required(key), r.fieldPath(key));
  if (arr.empty()) throwField(r.fieldPath(key), "must not be empty");
  std::vector<T> out;
  for (std::size_t i = 0; i < arr.size(); ++i) out.push_back(read(arr[i], r.elementPath(key, i)));
  // a value twice would make two runs of one key (planners are checked by label instead)
  if constexpr (!std::is_same_v<T, PlannerSpec>) {
    std::map<T, std::size_t> first;
    for (std::size_t i = 0; i < out.size(); ++i)
      if (const auto [it, fresh] = first.emplace(out[i], i); !fresh)
        throwFieldValue(r.elementPath(key, i), "appears twice (also " + r.elementPath(key, it->second) + ")", arr[i]);
  }
  return out;
}

int positiveInt(const Json& v, const std::string& path, std::int64_t max = 1 << 20) {
  const std::int64_t x = readInteger(v, path);
  if (x < 1 || x > max)
    throwFieldValue(path, "must be an integer in [1, " + std::to_string(max) + "]", v);
  return static_cast<int>(x);
}

double positiveNumber(const Json& v, const std::string& path) {
  const double x = readFiniteNumber(v, path);
  if (!(x > 0)) throwFieldValue(path, "must be positive", v);
  return x;
}

std::string optionText(const Json& v, const std::string& path) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_boolean() || v.is_number()) return v.dump();
  throwFieldValue(path, "must be a string, number or boolean", v);
}

template <typename PlannerT>
void checkPlanner(const Registry<PlannerT>& registry, const PlannerSpec& p,
                  const std::string& path) {
  if (!registry.find(p.planner)) {
    std::string known;
    for (const auto& name : registry.names()) known += (known.empty() ? "" : ", ") + name;
    throwField(path + ".planner", "unknown planner '" + p.planner + "' (known: " + known + ")");
  }
  try {
    registry.create(p.planner, p.options);
  } catch (const InputError& e) {
    throwField(path + ".options", e.what());
  }
}

PlannerSpec readPlanner(const Json& v, const std::string& path, Family family) {
  JsonObjectReader r(v, path);
  PlannerSpec p;
  if (const Json* cmd = r.optional("command")) {
    const std::string cpath = r.fieldPath("command");
    requireArray(*cmd, cpath);
    if (cmd->empty()) throwField(cpath, "must name a program (an array of strings)");
    for (std::size_t i = 0; i < cmd->size(); ++i)
      p.command.push_back(readString((*cmd)[i], cpath + "[" + std::to_string(i) + "]"));
    if (p.command[0].empty()) throwField(cpath + "[0]", "must not be empty");
    if (r.optional("planner")) throwField(r.fieldPath("planner"), "a planner has a planner or a command, not both");
    if (r.optional("options")) throwField(r.fieldPath("options"), "an external command takes its options in its arguments");
    if (r.optional("stands"))
      throwField(r.fieldPath("stands"), "an external command chooses its own stands");
    p.planner = "command";
    p.label = readString(r.required("label"), r.fieldPath("label"));
    if (p.label.empty() || p.label.find('/') != std::string::npos)
      throwFieldValue(r.fieldPath("label"), "must be non-empty and without '/'", p.label);
    r.finish();
    return p;
  }
  p.planner = readString(r.required("planner"), r.fieldPath("planner"));
  const Json* label = r.optional("label");
  p.label = label ? readString(*label, r.fieldPath("label")) : p.planner;
  if (p.label.empty() || p.label.find('/') != std::string::npos)
    throwFieldValue(r.fieldPath("label"), "must be non-empty and without '/'", p.label);
  if (const Json* opts = r.optional("options")) {
    if (!opts->is_object()) throwFieldValue(r.fieldPath("options"), "must be an object", *opts);
    p.options_json = *opts;
    for (auto it = opts->begin(); it != opts->end(); ++it)
      p.options.push_back(it.key() + "=" +
                          optionText(it.value(), r.fieldPath("options") + "." + it.key()));
  }
  if (const Json* stands = r.optional("stands")) {
    if (family != Family::kTabletop)
      throwField(r.fieldPath("stands"), "stands are the tabletop mobile base's");
    if (readString(*stands, r.fieldPath("stands")) != "optimal")
      throwFieldValue(r.fieldPath("stands"), "must be \"optimal\"", *stands);
    p.optimal_stands = true;
  }
  r.finish();
  if (family == Family::kTabletop)
    checkPlanner(tabletop::tabletopPlanners(), p, path);
  else
    checkPlanner(lattice::latticePlanners(), p, path);
  return p;
}

InstanceSource readInstances(const Json& v, const std::string& path, const std::string& base_dir) {
  InstanceSource s;
  if (v.is_number()) {
    s.count = positiveInt(v, path);
    return s;
  }
  if (!v.is_object()) throwFieldValue(path, "must be a count or {\"suite\": DIR, \"pairs\": K}", v);
  JsonObjectReader r(v, path);
  const std::string dir = readString(r.required("suite"), r.fieldPath("suite"));
  if (dir.empty()) throwField(r.fieldPath("suite"), "must not be empty");
  s.suite_dir = dir.front() == '/' || base_dir.empty() ? dir : base_dir + "/" + dir;
  s.count = positiveInt(r.required("pairs"), r.fieldPath("pairs"), 19);
  r.finish();
  return s;
}

}  // namespace

Spec specFromJson(const Json& resolved, const std::string& base_dir) {
  JsonObjectReader r(resolved, "");
  Spec s;
  s.resolved = resolved;
  s.base_dir = base_dir;
  s.name = readString(r.required("name"), "name");
  r.optional("description");
  const std::string family = readString(r.required("family"), "family");
  if (family == "tabletop")
    s.family = Family::kTabletop;
  else if (family == "lattice")
    s.family = Family::kLattice;
  else
    throwFieldValue("family", "must be tabletop or lattice", family);
  if (const Json* seed = r.optional("base_seed")) {
    if (!seed->is_number_unsigned())
      throwFieldValue("base_seed", "must be a non-negative integer", *seed);
    s.base_seed = seed->get<std::uint64_t>();
  }
  s.planners = readList<PlannerSpec>(r, "planners", [&](const Json& v, const std::string& p) {
    return readPlanner(v, p, s.family);
  });
  std::set<std::string> labels;
  for (std::size_t i = 0; i < s.planners.size(); ++i)
    if (!labels.insert(s.planners[i].label).second)
      throwFieldValue("planners[" + std::to_string(i) + "].label", "must be unique",
                      s.planners[i].label);
  s.n = readList<int>(
      r, "n", [](const Json& v, const std::string& p) { return positiveInt(v, p, 100000); });
  s.instances = readInstances(r.required("instances"), "instances", base_dir);
  if (const Json* limits = r.optional("time_limit_s"); limits && limits->is_object()) {
    JsonObjectReader lr(*limits, "time_limit_s");
    RelativeLimits rel;
    rel.reference = readString(lr.required("relative_to"), lr.fieldPath("relative_to"));
    if (!labels.count(rel.reference))
      throwFieldValue(lr.fieldPath("relative_to"), "must be a planner's label", rel.reference);
    rel.multiples = readList<double>(lr, "multiples", positiveNumber);
    rel.reference_s = positiveNumber(lr.required("reference_s"), lr.fieldPath("reference_s"));
    lr.finish();
    if (s.family != Family::kTabletop)
      throwField("time_limit_s", "relative limits are the tabletop family's");
    if (s.planners.size() < 2)
      throwField("time_limit_s", "relative limits need a planner besides the reference");
    s.time_limits_s = {rel.reference_s};
    s.relative_limits = rel;
  } else {
    s.time_limits_s = readList<double>(r, "time_limit_s", positiveNumber);
  }
  if (const Json* it = r.optional("iterations"))
    s.iterations =
        static_cast<std::uint64_t>(positiveInt(*it, "iterations", std::int64_t{1} << 40));
  if (const Json* runs = r.optional("runs")) s.runs = positiveInt(*runs, "runs", 1000);
  if (const Json* grace = r.optional("kill_grace_s")) {
    s.kill_grace_s = readFiniteNumber(*grace, "kill_grace_s");
    if (s.kill_grace_s < 0 || s.kill_grace_s > 86400)
      throwFieldValue("kill_grace_s", "must be in [0, 86400] seconds", *grace);
  }
  if (s.family == Family::kTabletop) {
    s.robots = readList<std::string>(r, "robots", [](const Json& v, const std::string& p) {
      const std::string robot = readString(v, p);
      if (robot != "stationary" && robot != "mobile")
        throwFieldValue(p, "must be stationary or mobile", v);
      return robot;
    });
    s.densities = readList<double>(r, "density", [](const Json& v, const std::string& p) {
      const double d = readFiniteNumber(v, p);
      if (!(d > 0 && d <= 0.7)) throwFieldValue(p, "must be in (0, 0.7]", v);
      return d;
    });
    if (const Json* table = r.optional("table")) {
      if (!s.instances.suite_dir.empty())
        throwField("table", "the public suite's instances have their own table");
      requireArray(*table, "table", 2);
      const double w = readFiniteNumber((*table)[0], "table[0]"),
                   h = readFiniteNumber((*table)[1], "table[1]");
      if (!(w > 0 && h > 0 && w <= 1000 && h <= 1000))
        throwFieldValue("table", "must be [width, height], both in (0, 1000]", *table);
      s.table = std::make_pair(w, h);
    }
    if (r.optional("reach")) {
      s.reaches = readList<double>(r, "reach", positiveNumber);
      for (const std::string& robot : s.robots)
        if (robot != "mobile") throwField("reach", "is the mobile robot's; robots has " + robot);
    }
    for (std::size_t i = 0; i < s.planners.size(); ++i)
      if (s.planners[i].optimal_stands && s.reaches.empty())
        throwField("planners[" + std::to_string(i) + "].stands",
                   "needs the spec's reach (stands fit a plan to it)");
  } else {
    if (!s.instances.suite_dir.empty())
      throwField("instances", "the public suite is tabletop only");
    s.dimensions = readList<int>(
        r, "dimensions", [](const Json& v, const std::string& p) { return positiveInt(v, p, 2); });
    s.buffers = readList<int>(
        r, "buffers", [](const Json& v, const std::string& p) { return positiveInt(v, p, 64); });
    s.costs =
        readList<std::pair<double, double>>(r, "costs", [](const Json& v, const std::string& p) {
          requireArray(v, p, 2);
          const double cp = readFiniteNumber(v[0], p + "[0]"),
                       ct = readFiniteNumber(v[1], p + "[1]");
          if (cp < 0 || ct < 0) throwFieldValue(p, "must be [c_p, c_t], both >= 0", v);
          if (cp > lattice::kMaxUnitCost || ct > lattice::kMaxUnitCost)
            throwFieldValue(p, "must be [c_p, c_t], both at most 1000000", v);
          return std::make_pair(cp, ct);
        });
  }
  r.finish();
  if (runCount(s) > kMaxRuns)
    throwField("(spec)", "the sweep has " + std::to_string(runCount(s)) + " runs, at most " +
                             std::to_string(kMaxRuns) + " (planners x n x instances x ... x runs)");
  return s;
}

std::uint64_t runCount(const Spec& s) {
  // each factor is bounded by its field's limit, so the product of a few stays in 64 bits
  // until it is checked; saturate rather than wrap
  std::uint64_t count = 1;
  const auto times = [&](std::uint64_t f) {
    count = (f != 0 && count > UINT64_MAX / f) ? UINT64_MAX : count * f;
  };
  // relative limits: the reference once, every other planner once per multiple
  times(s.relative_limits ? 1 + (s.planners.size() - 1) * s.relative_limits->multiples.size()
                          : s.planners.size());
  times(s.n.size());
  times(static_cast<std::uint64_t>(s.instances.count));
  times(s.relative_limits ? 1 : s.time_limits_s.size());
  times(static_cast<std::uint64_t>(s.runs));
  if (s.family == Family::kTabletop) {
    times(s.robots.size());
    times(s.densities.size());
    times(std::max<std::size_t>(1, s.reaches.size()));
  } else {
    times(s.dimensions.size());
    times(s.buffers.size());
    times(s.costs.size());
  }
  return count;
}

Spec readSpec(const std::string& path, const std::string& size) {
  const std::size_t slash = path.find_last_of('/');
  return specFromDocument(readJsonFile(path), size,
                          slash == std::string::npos ? "." : path.substr(0, slash), path);
}

Spec specFromDocument(Json j, const std::string& size, const std::string& base_dir,
                      const std::string& what) {
  if (!j.is_object()) throwFieldValue(what, "must be a JSON object", j);
  if (j.contains("sizes")) {
    const Json sizes = j["sizes"];
    j.erase("sizes");
    if (!sizes.is_object()) throwFieldValue("sizes", "must be an object of named sizes", sizes);
    for (auto it = sizes.begin(); it != sizes.end(); ++it) {
      if (!it.value().is_object())
        throwFieldValue("sizes." + it.key(), "must be an object", it.value());
      for (auto f = it.value().begin(); f != it.value().end(); ++f)
        if (!kSizedFields.count(f.key()))
          throwField("sizes." + it.key() + "." + f.key(), "not a field a size may set");
    }
    if (!size.empty()) {
      if (!sizes.contains(size)) {
        std::string known;
        for (auto it = sizes.begin(); it != sizes.end(); ++it)
          known += (known.empty() ? "" : ", ") + it.key();
        throw InputError("--size: the spec has no size '" + size + "' (sizes: " + known + ")");
      }
      for (auto f = sizes[size].begin(); f != sizes[size].end(); ++f) j[f.key()] = f.value();
    }
  } else if (!size.empty()) {
    throw InputError("--size: the spec has no sizes");
  }
  try {
    return specFromJson(j, base_dir);
  } catch (const InputError& e) {
    throw InputError(what + ": " + e.what());
  }
}

std::vector<RunDef> enumerateRuns(const Spec& s) {
  std::vector<RunDef> out;
  const auto push = [&](RunDef r, const PlannerSpec& p, int run, double t,
                        const std::string& limit_key, const std::string& setting,
                        const std::string& instance_key) {
    r.index = out.size();
    r.planner = &p;
    r.time_limit_s = t;
    r.run = run;
    r.cell = setting;
    r.seed =
        deriveSeed(deriveSeed(deriveSeed(s.base_seed, textHash(instance_key)), textHash(p.label)),
                   static_cast<std::uint64_t>(run));
    r.key = setting + "/i=" + padded(r.instance, 3) + "/t=" + limit_key + "/" + p.label +
            "/r=" + std::to_string(run);
    out.push_back(r);
  };
  // the instance's own part of the key: what fixes its arrangement
  auto add = [&](RunDef base, const std::string& setting, const std::string& instance_key) {
    base.instance_seed = deriveSeed(s.base_seed, textHash("instance/" + instance_key));
    if (!s.relative_limits) {
      for (double t : s.time_limits_s)
        for (const PlannerSpec& p : s.planners)
          for (int run = 0; run < s.runs; ++run)
            push(base, p, run, t, number(t), setting, instance_key);
      return;
    }
    const RelativeLimits& rel = *s.relative_limits;
    for (const PlannerSpec& p : s.planners) {
      if (p.label == rel.reference) {
        for (int run = 0; run < s.runs; ++run)
          push(base, p, run, rel.reference_s, number(rel.reference_s), setting, instance_key);
        continue;
      }
      for (double m : rel.multiples)
        for (int run = 0; run < s.runs; ++run) {
          RunDef r = base;
          r.time_multiple = m;
          push(r, p, run, 0, "x" + number(m), setting, instance_key);
        }
    }
  };
  for (int n : s.n)
    for (int i = 0; i < s.instances.count; ++i) {
      RunDef base;
      base.n = n;
      base.instance = i;
      if (s.family == Family::kTabletop) {
        // no reach axis: one pass with none, and the keys as they were before it existed
        const std::vector<double> reaches = s.reaches.empty() ? std::vector<double>{0} : s.reaches;
        for (double d : s.densities)
          for (const std::string& robot : s.robots)
            for (double reach : reaches) {
              base.robot = robot;
              base.density = d;
              base.reach = reach;
              add(base,
                  robot + "/n=" + padded(n, 3) + "/D=" + number(d) +
                      (reach > 0 ? "/R=" + number(reach) : ""),
                  "n=" + std::to_string(n) + "/D=" + number(d) + "/i=" + std::to_string(i));
            }
      } else {
        for (int dim : s.dimensions)
          for (int k : s.buffers)
            for (const auto& [cp, ct] : s.costs) {
              base.dimension = dim;
              base.buffers = k;
              base.pick_swap_cost = cp;
              base.travel_cost = ct;
              add(base,
                  std::to_string(dim) + "d/n=" + padded(n, 4) + "/k=" + std::to_string(k) +
                      "/c=" + number(cp) + ":" + number(ct),
                  std::to_string(dim) + "d/n=" + std::to_string(n) + "/i=" + std::to_string(i));
            }
      }
    }
  return out;
}

ReferenceTimes referenceTimes(const Spec& s, const std::vector<Json>& rows) {
  ReferenceTimes out;
  if (!s.relative_limits) return out;
  std::map<std::string, std::pair<double, int>> sums;
  for (const Json& row : rows) {
    if (row.value("planner", "") != s.relative_limits->reference ||
        !row.contains("planning_time_s") || !row["planning_time_s"].is_number())
      continue;
    const std::string key = row["key"].get<std::string>();
    auto& [sum, count] = sums[key.substr(0, key.find("/i="))];
    sum += row["planning_time_s"].get<double>();
    ++count;
  }
  for (const auto& [cell, sc] : sums) out[cell] = sc.first / sc.second;
  return out;
}

void applyReferenceTimes(std::vector<RunDef>& runs, const ReferenceTimes& times) {
  for (RunDef& r : runs) {
    if (!(r.time_multiple > 0)) continue;
    const auto mean = times.find(r.cell);
    if (mean == times.end())
      throw InputError("time_limit_s.relative_to: no run of the reference in " + r.cell);
    // a reference that returned at once still leaves the others a time to plan in
    r.time_limit_s = r.time_multiple * std::max(mean->second, 1e-6);
  }
}

Shard parseShard(const std::string& text) {
  Shard s;
  int used = 0;
  if (std::sscanf(text.c_str(), "%d/%d%n", &s.index, &s.count, &used) != 2 ||
      used != static_cast<int>(text.size()) || s.count < 1 || s.index < 1 || s.index > s.count)
    throw InputError("--shard: must be I/N with 1 <= I <= N, got '" + text + "'");
  return s;
}

// Round-robin, so every shard gets a share of each planner and size.
bool inShard(const RunDef& run, const Shard& shard) {
  return run.index % static_cast<std::size_t>(shard.count) ==
         static_cast<std::size_t>(shard.index - 1);
}

void checkShardable(const Spec& spec, const Shard& shard, bool with_reference) {
  if (spec.relative_limits && shard.count > 1 && !with_reference)
    throw InputError(
        "--shard: a spec with relative time limits (time_limit_s.relative_to) runs unsharded "
        "unless --reference LOG gives the reference's runs: the other planners' limits come from "
        "them");
}

}  // namespace rearrange::bench
