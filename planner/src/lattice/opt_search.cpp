// A* over plans with N = N* (see opt.h for the model and the heuristic).
#include <algorithm>
#include <cstring>
#include <queue>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "rearrange/lattice/cost.h"
#include "rearrange/lattice/opt.h"
#include "rearrange/lattice/structure.h"

namespace rearrange::lattice {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kEps = 1e-9;

// Per-cycle code: kUnstarted, kDone, or kOpen + entry * L + progress (carries done).
constexpr std::uint16_t kUnstarted = 0, kDone = 1, kOpen = 2;
constexpr std::uint16_t kNone = 0xFFFF;  // no parked object

class Search {
 public:
  Search(const Instance& inst, double ub, std::size_t max_states, const std::function<bool()>& stop)
      : inst_(inst), cycles_(nonTrivialCycles(inst)), n_(static_cast<int>(cycles_.size())),
        k_(inst.buffers()), ub_(ub), max_states_(max_states), stop_(stop) {
    if (inst.cells() >= kNone) throw std::invalid_argument("opt: too many cells for exact search");
    for (const Cycle& c : cycles_) {
      const int L = c.size();
      if (kOpen + static_cast<long>(L) * L >= kNone)
        throw std::invalid_argument("opt: cycle too long for exact search");
      // prefix[x] = length of carries c_0 -> c_1 -> ... -> c_x, cyclically, x in 0..2L
      std::vector<double> prefix(2 * L + 1, 0.0);
      for (int x = 0; x < 2 * L; ++x)
        prefix[x + 1] = prefix[x] + dist(c.cells[x % L], c.cells[(x + 1) % L]);
      prefix_.push_back(std::move(prefix));
      tour_.push_back(prefix_.back()[L]);
    }
  }

  OptSearchResult run() {
    OptSearchResult r;
    // state: n cycle codes, n parked slots, arm cell
    std::vector<std::uint16_t> s(2 * n_ + 1, kUnstarted);
    for (int i = 0; i < n_; ++i) s[n_ + i] = kNone;
    s[2 * n_] = static_cast<std::uint16_t>(kRestCell);
    push(s, 0.0, kNoParent, Operation{});
    std::vector<std::uint16_t> cur(s.size());
    while (!open_.empty()) {
      const Entry top = open_.top();
      open_.pop();
      Node& node = nodes_[top.id];
      if (node.closed || top.g > node.g + kEps) continue;
      node.closed = true;
      std::memcpy(cur.data(), node.key->data(), node.key->size());
      if (isGoal(cur)) {
        r.distance = node.g + dist(cur[2 * n_], kRestCell);
        for (std::uint32_t id = top.id; nodes_[id].parent != kNoParent; id = nodes_[id].parent)
          r.operations.push_back(nodes_[id].op);
        std::reverse(r.operations.begin(), r.operations.end());
        r.complete = true;
        break;
      }
      ++r.expanded;
      if ((r.expanded & 1023) == 0 && stop_ && stop_()) break;
      if (nodes_.size() > max_states_) {
        r.out_of_states = true;
        break;
      }
      expand(cur, top.id);
    }
    // an empty queue means every plan under the bound was pruned: the bound is optimal
    if (open_.empty() && r.operations.empty()) r.complete = true;
    r.stored = nodes_.size();
    return r;
  }

 private:
  static constexpr std::uint32_t kNoParent = 0xFFFFFFFFu;
  struct Node {
    const std::string* key;
    double g;
    std::uint32_t parent;
    Operation op;
    bool closed = false;
  };
  struct Entry {
    double f, g;
    std::uint64_t seq;
    std::uint32_t id;
    // min f, then deeper (larger g) first, then first pushed: deterministic
    bool operator<(const Entry& o) const {
      if (f != o.f) return f > o.f;
      if (g != o.g) return g < o.g;
      return seq > o.seq;
    }
  };

  double dist(int a, int b) const { return cellDistance(inst_, a, b); }
  int len(int i) const { return cycles_[i].size(); }
  int cell(int i, int x) const { return cycles_[i].cells[x % len(i)]; }
  bool open(std::uint16_t code) const { return code >= kOpen; }
  int entryOf(int i, std::uint16_t code) const { return (code - kOpen) / len(i); }
  int progressOf(int i, std::uint16_t code) const { return (code - kOpen) % len(i); }
  // the object cycle i carries now: the one that started in its current cell
  int inFlight(int i, std::uint16_t code) const {
    return inst_.startObject(cell(i, entryOf(i, code) + progressOf(i, code)));
  }

  bool isGoal(const std::vector<std::uint16_t>& s) const {
    for (int i = 0; i < n_; ++i)
      if (s[i] != kDone) return false;
    return true;
  }

  double heuristic(const std::vector<std::uint16_t>& s) const {
    const int arm = s[2 * n_];
    double h = dist(arm, kRestCell);
    for (int i = 0; i < n_; ++i) {
      const std::uint16_t code = s[i];
      if (code == kDone) continue;
      if (code == kUnstarted) {
        double best = kInf;
        for (int e = 0; e < len(i); ++e)
          best = std::min(best, dist(arm, cell(i, e)) + dist(cell(i, e), kRestCell));
        h = std::max(h, best + tour_[i]);
        continue;
      }
      const int e = entryOf(i, code), p = progressOf(i, code), L = len(i);
      const double rest_of_cycle = prefix_[i][e + L] - prefix_[i][e + p + 1];
      h = std::max(h, dist(arm, cell(i, e + p + 1)) + rest_of_cycle + dist(cell(i, e), kRestCell));
    }
    return h;
  }

  void push(const std::vector<std::uint16_t>& s, double g, std::uint32_t parent, const Operation& op) {
    const double f = g + heuristic(s);
    if (f > ub_ + kEps) return;
    std::string key(reinterpret_cast<const char*>(s.data()), s.size() * sizeof(std::uint16_t));
    auto [it, inserted] = index_.try_emplace(std::move(key), 0u);
    if (inserted) {
      it->second = static_cast<std::uint32_t>(nodes_.size());
      nodes_.push_back(Node{&it->first, g, parent, op});
    } else {
      Node& node = nodes_[it->second];
      if (node.closed || g >= node.g - kEps) return;
      node.g = g;
      node.parent = parent;
      node.op = op;
    }
    open_.push(Entry{f, g, seq_++, it->second});
  }

  void expand(const std::vector<std::uint16_t>& s, std::uint32_t id) {
    const double g = nodes_[id].g;
    const int arm = s[2 * n_];
    std::vector<char> suspended(n_, 0);
    int held = 0;
    for (int i = 0; i < n_; ++i)
      if (s[n_ + i] != kNone) suspended[s[n_ + i]] = 1;
    for (int i = 0; i < n_; ++i) held += open(s[i]) && !suspended[i];
    std::vector<std::uint16_t> t;
    const auto go = [&](int to, const Operation& op) {
      t[2 * n_] = static_cast<std::uint16_t>(to);
      push(t, g + dist(arm, to), id, op);
    };
    for (int i = 0; i < n_; ++i) {
      const std::uint16_t code = s[i];
      if (code == kDone || (open(code) && suspended[i])) continue;
      const int L = len(i);
      if (open(code)) {
        const int e = entryOf(i, code), p = progressOf(i, code);
        t = s;
        if (p + 1 < L) {
          // carry on: put the carried object home, lift the next one
          const int to = cell(i, e + p + 1);
          t[i] = static_cast<std::uint16_t>(code + 1);
          go(to, Operation{to, inst_.startObject(to), inFlight(i, code)});
        } else {
          // close at the entry; take back the object parked there, if any
          const int to = cell(i, e);
          const std::uint16_t parked = s[n_ + i];
          t[i] = kDone;
          t[n_ + i] = kNone;
          const int pick = parked == kNone ? kNoObject : inFlight(parked, s[parked]);
          go(to, Operation{to, pick, inFlight(i, code)});
        }
        continue;
      }
      // start cycle i at any entry, with a free buffer or parking a held object there
      for (int e = 0; e < L; ++e) {
        const int to = cell(i, e);
        const std::uint16_t started = static_cast<std::uint16_t>(kOpen + e * L);
        if (held < k_) {
          t = s;
          t[i] = started;
          go(to, Operation{to, inst_.startObject(to), kNoObject});
        }
        for (int d = 0; d < n_; ++d) {
          if (!open(s[d]) || suspended[d]) continue;
          t = s;
          t[i] = started;
          t[n_ + i] = static_cast<std::uint16_t>(d);
          go(to, Operation{to, inst_.startObject(to), inFlight(d, s[d])});
        }
      }
    }
  }

  const Instance& inst_;
  std::vector<Cycle> cycles_;
  int n_, k_;
  double ub_;
  std::size_t max_states_;
  const std::function<bool()>& stop_;
  std::vector<std::vector<double>> prefix_;
  std::vector<double> tour_;
  std::unordered_map<std::string, std::uint32_t> index_;
  std::vector<Node> nodes_;
  std::priority_queue<Entry> open_;
  std::uint64_t seq_ = 0;
};

}  // namespace

OptSearchResult searchOptimalAtMinOperations(const Instance& inst, double upper_bound,
                                             std::size_t max_states,
                                             const std::function<bool()>& should_stop) {
  return Search(inst, upper_bound, max_states, should_stop).run();
}

}  // namespace rearrange::lattice
