#include "targets.h"

#include <cmath>
#include <set>
#include <stdexcept>

#include "rearrange/common/input_error.h"
#include "rearrange/common/json_reader.h"
#include "rearrange/lattice/io.h"
#include "rearrange/lattice/validator.h"
#include "rearrange/tabletop/io.h"
#include "rearrange/tabletop/trlb_import.h"
#include "rearrange/tabletop/validator.h"
#include "rearrange/bench/log.h"
#include "rearrange/bench/spec.h"

namespace rearrange::fuzz {
namespace {

namespace tt = rearrange::tabletop;
namespace lat = rearrange::lattice;

void require(bool ok, const std::string& what) {
  if (!ok) throw std::logic_error("fuzz property failed: " + what);
}

// Written files read back must write the same bytes again (docs/formats.md: "a file read and
// written again is byte-identical").
template <typename FromJson, typename ToJson, typename ToText>
void roundTrip(const Json& j, FromJson from, ToJson to, ToText text) {
  const std::string once = text(to(from(j)));
  const std::string twice = text(to(from(parseJson(once, "written"))));
  require(once == twice, "round trip changed the file:\n" + once + "\n" + twice);
}

// Two documents from one input: a JSON array [first, second].
std::pair<Json, Json> pairOf(const std::string& input) {
  const Json j = parseJson(input, "input");
  requireArray(j, "(input)", 2);
  return {j[0], j[1]};
}

// A loader target: parse, read, and check the round trip.
template <auto FromJson, auto ToJson, auto ToText>
void loader(const std::string& input) {
  roundTrip(parseJson(input, "input"), FromJson, ToJson, ToText);
}

// Either family's verdict: a reason exactly when invalid, a finite cost when valid.
template <typename ValidationResult>
void checkVerdict(const ValidationResult& v) {
  require(v.valid == v.reason.empty(), "a reason exactly when invalid");
  if (v.valid) require(std::isfinite(v.cost.total) && v.cost.total >= 0, "finite cost of a valid plan");
}

void tabletopValidator(const std::string& input) {
  const auto [ij, pj] = pairOf(input);
  const tt::Instance inst = tt::instanceFromJson(ij);
  const tt::Plan plan = tt::planFromJson(pj);
  checkVerdict(tt::validatePlan(inst, plan.actions));
}

void latticeValidator(const std::string& input) {
  const auto [ij, pj] = pairOf(input);
  const lat::Instance inst = lat::instanceFromJson(ij);
  const lat::Plan plan = lat::planFromJson(pj);
  checkVerdict(lat::validatePlan(inst, plan.operations));
}

void trlbImport(const std::string& input) {
  const auto [start, goal] = pairOf(input);
  const tt::Instance inst = tt::importTrlbJson(start, goal, tt::TrlbImportDef{});
  roundTrip(tt::instanceToJson(inst), tt::instanceFromJson, tt::instanceToJson, tt::toText);
}

namespace bench = rearrange::bench;

// Sweeps small enough to list in a fuzz iteration; larger ones are only counted.
constexpr std::uint64_t kListedRuns = 5000;

// Every run of a sweep has its position as index and a key of its own.
void checkRuns(const std::vector<bench::RunDef>& runs, std::uint64_t count) {
  require(runs.size() == count, "runCount() equals the runs listed");
  std::set<std::string> keys;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    require(runs[i].index == i, "runs are indexed in order");
    require(keys.insert(runs[i].key).second, "run keys are unique");
  }
}

void benchSpec(const std::string& input) {
  const bench::Spec spec = bench::specFromJson(parseJson(input, "input"), "");
  const std::uint64_t count = bench::runCount(spec);
  require(count <= bench::kMaxRuns, "a spec read has at most kMaxRuns runs");
  if (count <= kListedRuns) checkRuns(bench::enumerateRuns(spec), count);
}

// A log read, then checked against the sweep its header names, as resume and merge do.
void benchLog(const std::string& input) {
  const bench::Log log = bench::parseLog(input, "log");
  require(log.rows.size() == log.row_lines.size(), "a line number per row");
  require(log.whole_bytes <= input.size(), "whole lines lie inside the input");
  const bench::Spec spec = bench::specFromJson(log.header["spec"], "");
  if (bench::runCount(spec) > kListedRuns) return;
  bench::checkRows(log, bench::enumerateRuns(spec), bench::headerShard(log.header, "log"), "log");
  const bench::Merged m = bench::mergeLogs({log}, {"log"});
  require(m.rows.size() + m.missing == bench::runCount(spec), "merge never invents runs");
}

// InputError is the expected answer to bad input.
template <void (*F)(const std::string&)>
void acceptingInputErrors(const std::string& input) {
  try {
    F(input);
  } catch (const InputError&) {
  }
}

}  // namespace

const std::vector<FuzzTarget>& fuzzTargets() {
  static const std::vector<FuzzTarget> targets = {
      {"tabletop_instance", acceptingInputErrors<loader<tt::instanceFromJson, tt::instanceToJson, tt::toText>>},
      {"tabletop_plan", acceptingInputErrors<loader<tt::planFromJson, tt::planToJson, tt::toText>>},
      {"lattice_instance", acceptingInputErrors<loader<lat::instanceFromJson, lat::instanceToJson, lat::toText>>},
      {"lattice_plan", acceptingInputErrors<loader<lat::planFromJson, lat::planToJson, lat::toText>>},
      {"tabletop_validator", acceptingInputErrors<tabletopValidator>},
      {"lattice_validator", acceptingInputErrors<latticeValidator>},
      {"trlb_import", acceptingInputErrors<trlbImport>},
      {"bench_spec", acceptingInputErrors<benchSpec>},
      {"bench_log", acceptingInputErrors<benchLog>},
  };
  return targets;
}

const FuzzTarget* findFuzzTarget(const std::string& name) {
  for (const FuzzTarget& t : fuzzTargets())
    if (name == t.name) return &t;
  return nullptr;
}

}  // namespace rearrange::fuzz
