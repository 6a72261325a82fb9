#pragma once
// TRLB's primitive plan (Gao et al., ICRA 2022): the order in which the objects of a dependency
// graph reach their goals, found by a depth-first search over the set S of objects already at
// their goals that keeps the running buffer (how many objects sit in buffers at once) within a
// limit. The limit starts at 0 and grows by one until a component is solvable; it carries over
// to the next strongly connected component, which are solved in a random topological order.
// The goal order becomes steps: (object, goal), with (blocker, buffer) inserted just before the
// first step whose goal overlaps the blocker.
//
// Beyond the public code, three things keep the search fast on large dense components:
//  - an object whose remaining blockers all sit in buffers is placed at once without
//    branching (it never makes a later buffer larger, so the search stays exact);
//  - children are tried fewest-new-buffers first (ties in one random order of the objects
//    per search), so a feasible order is found early when one exists;
//  - an optional state budget per limit: a limit not met within it counts as unmeetable, which
//    may cost one running buffer but bounds time and memory; retries at the final limit keep
//    the order with the fewest buffered objects.
#include <cstdint>
#include <utility>
#include <vector>

#include "rearrange/common/rng.h"
#include "rearrange/common/termination.h"
#include "rearrange/tabletop/dependency_graph.h"

namespace rearrange::tabletop {

struct PrimitiveStep {
  int object = 0;          // object index (a vertex of the graph)
  bool to_buffer = false;  // true: from where it is to a buffer; false: to its goal
};

// Owns its scratch memory, so repeated calls allocate nothing once warmed up.
class RunningBufferPlanner {
 public:
  // states_per_limit: search states one component may create at one limit before the limit is
  // raised (0: unbounded, exact RBM); each child met whose buffer is over the limit counts as
  // one too (such dead ends are not stored, so one met twice counts twice). The exhaustive
  // proof that a limit is too small grows exponentially with the component; the budget trades
  // an occasional extra running buffer for bounded time and memory.
  // retries: further searches at the final limit, keeping the order with the fewest buffered
  // objects (k / 16 times as many on a component of k >= 64 objects; none once a single
  // object is buffered, the least a cycle needs; each a greedy dive first, the full search
  // only where the dive dead-ends). Whatever the budget, one search stops at kHardStateCap
  // states (memory).
  explicit RunningBufferPlanner(std::size_t states_per_limit = 0, int retries = 0);
  void setStateBudget(std::size_t states_per_limit) { state_budget_ = states_per_limit; }
  void setRetries(int retries) { retries_ = retries; }
  // Counts bits with the popcnt instruction where the CPU has it (the default); off: the
  // portable counting, the same plans (a test compares the two).
  void usePopcnt(bool on) { popcnt_ = on && __builtin_cpu_supports("popcnt"); }
  static constexpr std::size_t kHardStateCap = std::size_t{1} << 22;

  // Plans over graph.objects; successors[g] lists the s that must leave before g is placed.
  // Returns false only when `stop.shouldStopNow()` interrupted the search (steps are then
  // incomplete). Random tie-breaking comes from rng, so the result is deterministic given it.
  bool plan(const DependencyGraph& graph, Rng& rng, const Termination& stop,
            std::vector<PrimitiveStep>& steps);

  // Running buffer size the last plan needed (the final limit).
  int runningBuffer() const { return limit_; }
  // Search states created by the last plan, over all components and limits.
  std::uint64_t statesCreated() const { return states_created_; }
  // Children weighed by the last plan's searches and dives (a work counter).
  std::uint64_t childrenWeighed() const { return children_weighed_; }
  // Bytes its scratch memory holds (what a pool of planners would keep).
  std::size_t footprintBytes() const;

 private:
  using Word = std::uint64_t;
  // DFS over subsets of one component (local vertex ids 0..k-1) within the current limit;
  // fills order_ on success. 1: found, 0: not within the limit, -1: stopped.
  int search(int k, std::size_t max_states, Rng& rng, const Termination& stop);
  // W words per set, 0: words_; kPopcnt: bits counted by the popcnt instruction (one word only,
  // inlined into a function built for it, where the CPU has it: the build is portable)
  template <int W, bool kPopcnt = false>
  int searchWords(int k, std::size_t max_states, Rng& rng, const Termination& stop);
  int searchOneWordPopcnt(int k, std::size_t max_states, Rng& rng, const Termination& stop);
  int diveOneWordPopcnt(int k, Rng& rng, const Termination& stop);
  bool popcnt_;  // the CPU has popcnt
  // findState: the state with this set, or -1 and the free slot where newState puts it
  template <int W>
  int newState(const Word* set, const Word* buffer, int size, int parent, int last,
               std::size_t slot);
  template <int W>
  int findState(const Word* set, std::size_t& slot) const;
  void growTable();
  template <int W>
  std::uint64_t hashSet(const Word* set) const;
  // uniformIndex(rng, n) of rng.h, the same draws, with precomputed divisors for n <= k
  void prepareDivisors(int k);
  void drawRank(int k, Rng& rng);  // rank_, position_ and ranked_ for one search or dive
  std::uint64_t uniform(Rng& rng, int n) const;
  __extension__ typedef unsigned __int128 Wide;
  struct Divisor {
    std::uint64_t n = 1, limit = 0;
    Wide magic = 0;  // 2^128 / n rounded up
  };
  std::vector<Divisor> divisors_;
  struct Slot {
    std::uint32_t stamp = 0;  // the search that filled it
    int id = -1;
  };
  std::uint32_t stamp_ = 0;

  // One greedy path at the current limit, the search's first: 1 with order_ filled, 0 at a
  // dead end.
  template <int W, bool kPopcnt = false>
  int dive(int k, Rng& rng, const Termination& stop);  // -1: stopped
  int bufferedCount(int k);  // of order_
  std::size_t state_budget_ = 0;
  int retries_ = 0;
  int words_ = 1;  // per set
  int limit_ = 0;
  std::uint64_t states_created_ = 0;
  std::uint64_t children_weighed_ = 0;
  std::vector<int> local_of_;     // object index -> local id in the current component
  std::vector<Word> successors_;  // k * words_: intra-component successors
  std::vector<Word> ranked_;      // the same, renumbered by rank_ (drawRank)
  std::vector<int> position_;     // local id -> its position in rank_
  std::vector<Word> added_;       // per candidate of an expansion: the blockers it buffers anew
  std::vector<Word> sets_;     // per state: S (words_ each)
  std::vector<Word> buffers_;  // per state: buffer(S) (words_ each)
  struct Meta {
    int parent, last, size;  // the state before, the object placed last, |buffer(S)|
  };
  std::vector<Meta> meta_;  // per state: one push_back where there were three
  std::vector<Slot> table_;  // open addressing over state ids
  std::vector<int> stack_, candidates_, order_, best_order_, rank_;
  std::vector<char> buffered_;
  SccWorkspace scc_;
  std::vector<int> comp_of_, waiting_, ready_, comp_order_;
  std::vector<std::pair<int, int>> dependents_;
  std::vector<std::pair<int, int>> children_;  // (order key, state)
  std::vector<Word> scratch_;                  // 6 * words_
};

}  // namespace rearrange::tabletop
