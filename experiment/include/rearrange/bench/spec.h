#pragma once
// An experiment spec (scenes/experiments/*.json, docs/results.md): planners x robots x n x
// density x instances x time limits x runs for the tabletop family, or planners x dimensions x
// n x buffers x costs x instances x time limits x runs for the lattice family. Read strictly:
// every error names the field. A spec may carry named sizes ("smoke", "local", ...) whose
// fields replace the top-level ones; the top level is the paper's size.
//
// enumerateRuns() lists every run in one fixed order; each run's key, instance seed and
// planner seed depend only on what the run is (deriveSeed over its parts), never on the order,
// the shard or what ran before.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "rearrange/common/json_reader.h"

namespace rearrange::bench {

enum class Family { kTabletop, kLattice };

struct PlannerSpec {
  std::string label;                 // how logs and plots name it (unique in the spec)
  std::string planner;               // registry name ("command" for an external command)
  std::vector<std::string> options;  // "name=value", checked against the registry
  Json options_json = Json::object();
  // An external planner in any language (docs/results.md, "External planners"): the program
  // and its arguments, run once per run with the instance on stdin and the plan on stdout.
  std::vector<std::string> command;
  // "stands": "optimal" (a spec with reach only): the planner plans on the instance without
  // reach (today's closest-point model) and its plan gets the optimal stands (stands.h).
  bool optimal_stands = false;
};

// Instances: `count` seeded ones per cell, or public TRLB suite pairs (a, a+1), a < count,
// read from suite_dir/D=<density>/n=<n>/ (a path relative to the spec file's folder).
struct InstanceSource {
  int count = 1;
  std::string suite_dir;  // empty: seeded
};

// "time_limit_s": {"relative_to": LABEL, "multiples": [0.1, ..., 100], "reference_s": T}: the
// reference planner runs with T; every other planner runs once per multiple, its limit the
// multiple times the reference's mean planning time over the instances of the cell (robot, n,
// density, reach): the STRAP paper's Fig. 6, each point a run of its own. The sweep runs the
// reference first (sweep.h).
struct RelativeLimits {
  std::string reference;  // a planner's label
  std::vector<double> multiples;
  double reference_s = 0;
};

// A cell's part of a run key ("mobile/n=007/D=0.2") -> the reference's mean planning time [s].
using ReferenceTimes = std::map<std::string, double>;

struct Spec {
  std::string name;
  Family family = Family::kTabletop;
  std::uint64_t base_seed = 1;
  std::vector<PlannerSpec> planners;
  std::vector<int> n;
  InstanceSource instances;
  std::vector<double> time_limits_s;              // with relative limits: {reference_s}
  std::optional<RelativeLimits> relative_limits;  // tabletop only
  std::optional<std::uint64_t> iterations;  // budget per run, besides the time limit
  int runs = 1;
  double kill_grace_s = 30;  // a run is killed past twice its time limit plus this
  // tabletop
  std::vector<std::string> robots;
  std::vector<double> densities;
  std::optional<std::pair<double, double>> table;  // generated instances' table [w, h]
  std::vector<double> reaches;  // robot.reach axis (mobile only; instance units); empty: none
  // lattice
  std::vector<int> dimensions;
  std::vector<int> buffers;
  std::vector<std::pair<double, double>> costs;  // (c_p, c_t)
  Json resolved;  // the spec as run: top level with the chosen size applied, sizes removed
  std::string base_dir;  // the spec file's folder: suite paths and external commands start there
};

// Reads `path`, applies size `size` (empty: the top level) and checks everything, planner names
// and options included. Throws InputError naming the field.
Spec readSpec(const std::string& path, const std::string& size);
// The same from a spec document already parsed (sizes included); `what` names it in messages
// as readSpec names the file ("spec: planners[0].planner: ..."), `base_dir` resolves suite
// paths and external commands.
Spec specFromDocument(Json document, const std::string& size, const std::string& base_dir,
                      const std::string& what);
// The same from JSON already read (a log header's "spec"); `base_dir` resolves suite paths.
Spec specFromJson(const Json& resolved, const std::string& base_dir);

// One run of the sweep.
struct RunDef {
  std::size_t index = 0;  // position in enumerateRuns()
  std::string key;        // unique, sortable, e.g. "stationary/n=07/D=0.2/i=003/t=300/STRAP/r=0"
  const PlannerSpec* planner = nullptr;
  int n = 0;
  int instance = 0;
  double time_limit_s = 0;
  double time_multiple = 0;  // relative limits, not the reference: the multiple of its mean time
  std::string cell;          // the key's cell ("mobile/n=007/D=0.2"): ReferenceTimes' key
  int run = 0;
  std::string robot;                           // tabletop
  double density = 0;                          // tabletop
  double reach = 0;                            // tabletop; 0: the instance has no reach
  int dimension = 0;                           // lattice
  int buffers = 0;                             // lattice
  double pick_swap_cost = 0, travel_cost = 0;  // lattice
  std::uint64_t instance_seed = 0;  // same for every planner, robot, reach, limit, buffer count
  std::uint64_t seed = 0;                      // the planner's: (base seed, instance, planner, run)
};

// With relative limits the runs other than the reference's have time_limit_s 0 (not known yet)
// until applyReferenceTimes() sets it; their keys and indices do not depend on it.
std::vector<RunDef> enumerateRuns(const Spec& spec);
// The reference's mean planning time per cell, from its logged rows (other rows are ignored).
ReferenceTimes referenceTimes(const Spec& spec, const std::vector<Json>& rows);
// Sets every relative run's limit: its multiple times its cell's mean. InputError naming a cell
// the times do not have.
void applyReferenceTimes(std::vector<RunDef>& runs, const ReferenceTimes& times);

// Runs in the whole sweep, without listing them; a spec may have at most kMaxRuns.
constexpr std::uint64_t kMaxRuns = 1000000;
std::uint64_t runCount(const Spec& spec);

// "I/N" with 1 <= I <= N; throws InputError naming --shard.
struct Shard {
  int index = 1, count = 1;
};
Shard parseShard(const std::string& text);
bool inShard(const RunDef& run, const Shard& shard);
// InputError naming --shard for a spec with relative limits cut into shards: the other planners'
// limits need every run of the reference, so shards need them from a log (`with_reference`:
// --reference LOG, sweep.h).
void checkShardable(const Spec& spec, const Shard& shard, bool with_reference = false);

}  // namespace rearrange::bench
