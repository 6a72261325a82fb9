// Running-buffer-minimising primitive plan (RBM) of TRLB: DFS over goal sets, one component at
// a time.
#include "rearrange/tabletop/trlb_primitive.h"

#include <algorithm>
#include <cstring>

namespace rearrange::tabletop {
namespace {

using Word = std::uint64_t;

inline bool testBit(const Word* s, int i) { return (s[i >> 6] >> (i & 63)) & 1u; }
inline void setBit(Word* s, int i) { s[i >> 6] |= Word{1} << (i & 63); }
inline void clearBit(Word* s, int i) { s[i >> 6] &= ~(Word{1} << (i & 63)); }

int popcount(const Word* s, int words) {
  int c = 0;
  for (int w = 0; w < words; ++w) c += __builtin_popcountll(s[w]);
  return c;
}

}  // namespace

std::uint64_t RunningBufferPlanner::hashSet(const Word* set) const {
  std::uint64_t h = 0x9E3779B97F4A7C15ull;
  for (int w = 0; w < words_; ++w) {
    h ^= set[w] + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
    h *= 0xBF58476D1CE4E5B9ull;
  }
  return h ^ (h >> 31);
}

int RunningBufferPlanner::findState(const Word* set) const {
  const std::size_t mask = table_.size() - 1;
  for (std::size_t slot = hashSet(set) & mask;; slot = (slot + 1) & mask) {
    const int id = table_[slot];
    if (id < 0) return -1;
    if (std::memcmp(&sets_[static_cast<std::size_t>(id) * words_], set, sizeof(Word) * words_) == 0)
      return id;
  }
}

void RunningBufferPlanner::insertState(int id) {
  // keep the load factor under one half
  if (2 * (parent_.size() + 1) > table_.size()) growTable();
  const std::size_t mask = table_.size() - 1;
  std::size_t slot = hashSet(&sets_[static_cast<std::size_t>(id) * words_]) & mask;
  while (table_[slot] >= 0) slot = (slot + 1) & mask;
  table_[slot] = id;
}

void RunningBufferPlanner::growTable() {
  std::vector<int> old;
  old.swap(table_);
  table_.assign(std::max<std::size_t>(64, old.size() * 2), -1);
  const std::size_t mask = table_.size() - 1;
  for (int id : old) {
    if (id < 0) continue;
    std::size_t slot = hashSet(&sets_[static_cast<std::size_t>(id) * words_]) & mask;
    while (table_[slot] >= 0) slot = (slot + 1) & mask;
    table_[slot] = id;
  }
}

int RunningBufferPlanner::newState(const Word* set, const Word* buffer, int parent, int last) {
  const int id = static_cast<int>(parent_.size());
  sets_.insert(sets_.end(), set, set + words_);
  buffers_.insert(buffers_.end(), buffer, buffer + words_);
  parent_.push_back(parent);
  last_.push_back(last);
  buffer_size_.push_back(popcount(buffer, words_));
  ++states_created_;
  insertState(id);
  return id;
}

int RunningBufferPlanner::search(int k, std::size_t max_states, Rng& rng, const Termination& stop) {
  sets_.clear();
  buffers_.clear();
  parent_.clear();
  last_.clear();
  buffer_size_.clear();
  stack_.clear();
  // a small table per search: most components are tiny
  table_.assign(64, -1);
  scratch_.assign(6 * static_cast<std::size_t>(words_), 0);
  Word* old_set = scratch_.data();
  Word* old_buf = old_set + words_;
  Word* next_set = old_buf + words_;
  Word* new_buf = next_set + words_;
  Word* full = new_buf + words_;
  const Word* zero = full + words_;
  for (int i = 0; i < k; ++i) setBit(full, i);

  stack_.push_back(newState(zero, zero, -1, -1));
  std::uint64_t expansions = 0;
  int found = -1;
  while (!stack_.empty() && found < 0) {
    if ((++expansions & 63) == 0 && stop.shouldStopNow()) return -1;
    const int old = stack_.back();
    stack_.pop_back();
    // copy: the pools below may reallocate
    std::memcpy(old_set, &sets_[static_cast<std::size_t>(old) * words_], sizeof(Word) * words_);
    std::memcpy(old_buf, &buffers_[static_cast<std::size_t>(old) * words_], sizeof(Word) * words_);
    const int old_size = buffer_size_[old];
    candidates_.clear();
    for (int i = 0; i < k; ++i)
      if (!testBit(old_set, i)) candidates_.push_back(i);
    shuffle(candidates_, rng);
    // an object whose remaining blockers all sit in buffers already goes to its goal without
    // growing any later buffer (buffer(S + g) = buffer(S) - g for every later S): take it
    // alone, which keeps the search exact and shrinks it a lot
    for (int next : candidates_) {
      const Word* succ = &successors_[static_cast<std::size_t>(next) * words_];
      bool free = true;
      for (int w = 0; w < words_ && free; ++w) free = (succ[w] & ~old_set[w] & ~old_buf[w]) == 0;
      if (free) {
        candidates_.assign(1, next);
        break;
      }
    }
    children_.clear();
    for (int next : candidates_) {
      std::memcpy(next_set, old_set, sizeof(Word) * words_);
      setBit(next_set, next);
      if (findState(next_set) >= 0) continue;
      // new_buffer = (buffer(S) U (DG[next] \ S)) \ {next}
      const Word* succ = &successors_[static_cast<std::size_t>(next) * words_];
      for (int w = 0; w < words_; ++w) new_buf[w] = (old_buf[w] | (succ[w] & ~old_set[w]));
      clearBit(new_buf, next);
      const int new_size = popcount(new_buf, words_);
      const int cost = std::max(old_size, new_size + (testBit(old_buf, next) ? 1 : 0));
      if (new_size > limit_) {
        // buffer(S) depends on S only: a dead end for every path at this limit
        newState(next_set, new_buf, -2, next);
        continue;
      }
      if (cost > limit_) continue;  // another path into the same set may still be cheaper
      const int id = newState(next_set, new_buf, old, next);
      if (std::memcmp(next_set, full, sizeof(Word) * words_) == 0) {
        found = id;
        break;
      }
      {
        // objects this step newly sends to a buffer: each costs an extra action
        const int added = new_size - old_size + (testBit(old_buf, next) ? 1 : 0);
        children_.push_back({added * (k + 1) + new_size, id});
      }
    }
    // the child sending the fewest new objects to buffers is expanded first, then the one with
    // the smallest buffer (ties stay random)
    std::stable_sort(children_.begin(), children_.end(),
                     [](const std::pair<int, int>& a, const std::pair<int, int>& b) {
                       return a.first > b.first;
                     });
    for (const auto& c : children_) stack_.push_back(c.second);
    if (found < 0 &&
        ((max_states > 0 && parent_.size() >= max_states) || parent_.size() >= kHardStateCap))
      return 0;
  }
  if (found < 0) return 0;
  order_.clear();
  for (int s = found; parent_[s] >= 0; s = parent_[s]) order_.push_back(last_[s]);
  std::reverse(order_.begin(), order_.end());
  return 1;
}

int RunningBufferPlanner::bufferedCount(int k) {
  buffered_.assign(k, 0);
  int count = 0;
  for (int j = 0; j < k; ++j) {
    const Word* succ = &successors_[static_cast<std::size_t>(order_[j]) * words_];
    for (int later = j + 1; later < k; ++later) {
      const int s = order_[later];
      if (!buffered_[s] && testBit(succ, s)) {
        buffered_[s] = 1;
        ++count;
      }
    }
  }
  return count;
}

bool RunningBufferPlanner::plan(const DependencyGraph& graph, Rng& rng, const Termination& stop,
                                std::vector<PrimitiveStep>& steps) {
  steps.clear();
  limit_ = 0;
  states_created_ = 0;
  const std::vector<std::vector<int>> components = stronglyConnectedComponents(graph);
  local_of_.assign(graph.successors.size(), -1);
  // a random topological order of the components (Kahn's, a random ready one each time): any
  // is valid, and the variety is what Iterative TRLB's restarts explore
  const int m = static_cast<int>(components.size());
  comp_of_.assign(graph.successors.size(), -1);
  for (int c = 0; c < m; ++c)
    for (int v : components[c]) comp_of_[v] = c;
  waiting_.assign(m, 0);
  dependents_.clear();  // (component s, component g): g waits for s
  for (int c = 0; c < m; ++c)
    for (int g : components[c])
      for (int succ : graph.successors[g])
        if (comp_of_[succ] != c) {
          dependents_.push_back({comp_of_[succ], c});
          ++waiting_[c];
        }
  std::sort(dependents_.begin(), dependents_.end());
  ready_.clear();
  for (int c = 0; c < m; ++c)
    if (waiting_[c] == 0) ready_.push_back(c);
  comp_order_.clear();
  while (!ready_.empty()) {
    const std::size_t pick = uniformIndex(rng, ready_.size());
    const int c = ready_[pick];
    ready_[pick] = ready_.back();
    ready_.pop_back();
    comp_order_.push_back(c);
    auto it = std::lower_bound(dependents_.begin(), dependents_.end(), std::make_pair(c, -1));
    for (; it != dependents_.end() && it->first == c; ++it)
      if (--waiting_[it->second] == 0) ready_.push_back(it->second);
  }
  for (int c : comp_order_) {
    const std::vector<int>& comp = components[c];
    const int k = static_cast<int>(comp.size());
    if (k == 1) {
      steps.push_back({comp[0], false});
      continue;
    }
    words_ = (k + 63) / 64;
    for (int i = 0; i < k; ++i) local_of_[comp[i]] = i;
    successors_.assign(static_cast<std::size_t>(k) * words_, 0);
    for (int i = 0; i < k; ++i)
      for (int s : graph.successors[comp[i]])
        if (local_of_[s] >= 0)
          setBit(&successors_[static_cast<std::size_t>(i) * words_], local_of_[s]);
    int result;
    // a limit the search cannot meet within its state budget is treated as unmeetable
    // (at least room for one greedy dive, k expansions of up to k children; from limit k - 1 on
    // every order is within the limit, so the last search is unbounded and succeeds)
    const std::size_t max_states =
        state_budget_ > 0
            ? std::max<std::size_t>(state_budget_, 2 * static_cast<std::size_t>(k) * k)
            : 0;
    while ((result = search(k, limit_ >= k - 1 ? 0 : max_states, rng, stop)) == 0) {
      ++limit_;
      if (stop.shouldStopNow()) {
        result = -1;
        break;
      }
    }
    // the limit is what RBM minimises; among orders within it, keep the one sending the fewest
    // objects to buffers (each costs an action)
    if (result > 0 && retries_ > 0) {
      best_order_ = order_;
      int best = bufferedCount(k);
      for (int r = 0; r < retries_ && best > 0; ++r) {
        const int again = search(k, limit_ >= k - 1 ? 0 : max_states, rng, stop);
        if (again < 0) {
          result = -1;
          break;
        }
        if (again == 0) continue;
        const int count = bufferedCount(k);
        if (count < best) {
          best = count;
          best_order_ = order_;
        }
      }
      order_.swap(best_order_);
    }
    for (int v : comp) local_of_[v] = -1;
    if (result < 0) return false;
    // blockers of order_[j] not yet placed go to a buffer just before order_[j]
    std::vector<char>& buffered = buffered_;
    buffered.assign(k, 0);
    for (int j = 0; j < k; ++j) {
      const int g = order_[j];
      const Word* succ = &successors_[static_cast<std::size_t>(g) * words_];
      for (int later = j + 1; later < k; ++later) {
        const int s = order_[later];
        if (!buffered[s] && testBit(succ, s)) {
          buffered[s] = 1;
          steps.push_back({comp[s], true});
        }
      }
      steps.push_back({comp[g], false});
    }
  }
  return true;
}

}  // namespace rearrange::tabletop
