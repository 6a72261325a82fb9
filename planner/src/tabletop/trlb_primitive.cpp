// Running-buffer-minimising primitive plan (RBM) of TRLB: DFS over goal sets, one component at
// a time.
#include "tabletop/trlb_primitive.h"

#include <algorithm>
#include <cstring>

namespace rearrange::tabletop {
namespace {

using Word = std::uint64_t;

inline bool testBit(const Word* s, int i) { return (s[i >> 6] >> (i & 63)) & 1u; }
inline void setBit(Word* s, int i) { s[i >> 6] |= Word{1} << (i & 63); }
inline void clearBit(Word* s, int i) { s[i >> 6] &= ~(Word{1} << (i & 63)); }

int popcount(const Word* s, int words) {
  // SWAR: the portable build has no popcnt instruction, and libgcc's call costs more
  int c = 0;
  for (int w = 0; w < words; ++w) {
    Word x = s[w];
    x -= (x >> 1) & 0x5555555555555555ull;
    x = (x & 0x3333333333333333ull) + ((x >> 2) & 0x3333333333333333ull);
    x = (x + (x >> 4)) & 0x0F0F0F0F0F0F0F0Full;
    c += static_cast<int>((x * 0x0101010101010101ull) >> 56);
  }
  return c;
}

// min(popcount(x), cap + 1): the instruction where the caller is built for it, else clearing
// at most cap + 1 bits (no popcount); either way "more than cap bits" is the result > cap
template <bool kPopcnt>
inline int bitsUpTo(Word x, int cap) {
  if constexpr (kPopcnt) {
    return __builtin_popcountll(x);
  } else {
    int bits = 0;
    for (; x != 0 && bits <= cap; ++bits) x &= x - 1;
    return bits;
  }
}

}  // namespace

RunningBufferPlanner::RunningBufferPlanner(std::size_t states_per_limit, int retries)
    : popcnt_(__builtin_cpu_supports("popcnt")), state_budget_(states_per_limit), retries_(retries) {}

// uniformIndex(rng, n) without its two 64-bit divisions: the same rejection limit, taken from
// a table, and x % n by Lemire's direct remainder (exact for 64-bit x with a 128-bit
// multiplier), so the draws and results are those of shuffle() in rng.h.
void RunningBufferPlanner::prepareDivisors(int k) {
  for (int d = static_cast<int>(divisors_.size()); d <= k; ++d) {
    Divisor div;
    const std::uint64_t n = static_cast<std::uint64_t>(std::max(d, 1));
    div.n = n;
    div.limit = UINT64_MAX - UINT64_MAX % n;
    div.magic = ~static_cast<Wide>(0) / n + 1;
    divisors_.push_back(div);
  }
}

inline std::uint64_t RunningBufferPlanner::uniform(Rng& rng, int n) const {
  const Divisor& d = divisors_[static_cast<std::size_t>(n)];
  std::uint64_t x;
  do x = rng();
  while (x >= d.limit);
  const Wide low = d.magic * x;  // the fraction x / n, 128 bits
  const Wide bottom = (static_cast<Wide>(static_cast<std::uint64_t>(low)) * d.n) >> 64;
  const Wide top = static_cast<Wide>(static_cast<std::uint64_t>(low >> 64)) * d.n;
  return static_cast<std::uint64_t>((bottom + top) >> 64);
}

template <int W>
std::uint64_t RunningBufferPlanner::hashSet(const Word* set) const {
  const int words = W > 0 ? W : words_;
  std::uint64_t h = 0x9E3779B97F4A7C15ull;
  for (int w = 0; w < words; ++w) {
    h ^= set[w] + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
    h *= 0xBF58476D1CE4E5B9ull;
  }
  return h ^ (h >> 31);
}

// The table outlives searches: a slot counts only when its stamp is the current search's, so
// starting a search clears nothing and a large table is never rebuilt for the next one.
template <int W>
int RunningBufferPlanner::findState(const Word* set, std::size_t& slot) const {
  const int words = W > 0 ? W : words_;
  const std::size_t mask = table_.size() - 1;
  for (slot = hashSet<W>(set) & mask;; slot = (slot + 1) & mask) {
    const Slot& e = table_[slot];
    if (e.stamp != stamp_) return -1;
    if (std::memcmp(&sets_[static_cast<std::size_t>(e.id) * words], set,
                    sizeof(Word) * words) == 0)
      return e.id;
  }
}

void RunningBufferPlanner::growTable() {
  std::vector<Slot> old;
  old.swap(table_);
  table_.assign(std::max<std::size_t>(64, old.size() * 2), Slot{});
  const std::size_t mask = table_.size() - 1;
  for (const Slot& e : old) {
    if (e.stamp != stamp_) continue;
    std::size_t slot = hashSet<0>(&sets_[static_cast<std::size_t>(e.id) * words_]) & mask;
    while (table_[slot].stamp == stamp_) slot = (slot + 1) & mask;
    table_[slot] = e;
  }
}

// inlined into the search: an out-of-line call spilled a dozen registers per state
template <int W>
[[gnu::always_inline]] inline int RunningBufferPlanner::newState(const Word* set, const Word* buffer, int size, int parent,
                                   int last, std::size_t slot) {
  const int words = W > 0 ? W : words_;
  const int id = static_cast<int>(meta_.size());
  for (int w = 0; w < words; ++w) {
    sets_.push_back(set[w]);
    buffers_.push_back(buffer[w]);
  }
  meta_.push_back(Meta{parent, last, size});
  ++states_created_;
  // keep the load factor under one half; `slot` (from findState) is stale after a growth
  if (2 * (meta_.size() + 1) > table_.size()) {
    growTable();
    findState<W>(set, slot);
  }
  table_[slot] = Slot{stamp_, id};
  return id;
}

// One random order of the component's objects (the draws of shuffle() in rng.h), and its
// successor sets renumbered by it: rank_[p] is the object at position p, ranked_ row p holds
// the positions of its successors.
void RunningBufferPlanner::drawRank(int k, Rng& rng) {
  rank_.resize(k);
  for (int i = 0; i < k; ++i) rank_[i] = i;
  for (int i = k; i > 1; --i) std::swap(rank_[i - 1], rank_[uniform(rng, i)]);
  position_.resize(k);
  for (int p = 0; p < k; ++p) position_[rank_[p]] = p;
  candidates_.resize(k);
  added_.resize(k);
  if (words_ == 1) {  // a row per object, built in a register
    ranked_.resize(static_cast<std::size_t>(k));
    for (int p = 0; p < k; ++p) {
      Word row = 0;
      for (Word bits = successors_[static_cast<std::size_t>(rank_[p])]; bits != 0; bits &= bits - 1)
        row |= Word{1} << position_[__builtin_ctzll(bits)];
      ranked_[static_cast<std::size_t>(p)] = row;
    }
    return;
  }
  ranked_.assign(static_cast<std::size_t>(k) * words_, 0);
  for (int p = 0; p < k; ++p) {
    const Word* succ = &successors_[static_cast<std::size_t>(rank_[p]) * words_];
    Word* row = &ranked_[static_cast<std::size_t>(p) * words_];
    for (int w = 0; w < words_; ++w)
      for (Word bits = succ[w]; bits != 0; bits &= bits - 1)
        setBit(row, position_[w * 64 + __builtin_ctzll(bits)]);
  }
}

int RunningBufferPlanner::search(int k, std::size_t max_states, Rng& rng, const Termination& stop) {
  // nearly every component fits one or two words: a fixed size lets the compiler drop the
  // word loops
  switch (words_) {
    case 1:
      return popcnt_ ? searchOneWordPopcnt(k, max_states, rng, stop)
                     : searchWords<1>(k, max_states, rng, stop);
    case 2:
      return searchWords<2>(k, max_states, rng, stop);
    default:
      return searchWords<0>(k, max_states, rng, stop);
  }
}

template <int W, bool kPopcnt>
[[gnu::always_inline]] inline int RunningBufferPlanner::searchWords(int k, std::size_t max_states, Rng& rng,
                                      const Termination& stop) {
  const int words = W > 0 ? W : words_;
  sets_.clear();
  buffers_.clear();
  meta_.clear();
  // the pools of a bounded search: reserved once, so no search copies them while growing
  if (max_states > 0) {
    // at most 64 MiB of sets up front: a component of 20000 objects has a budget of 2 k^2 =
    // 8e8 states, whose reservation threw bad_alloc before the search could even look at the
    // clock; past the cap the pools grow as needed
    const std::size_t cap = std::min(max_states + static_cast<std::size_t>(k) + 1,
                                     (std::size_t{64} << 20) / (sizeof(Word) * words));
    sets_.reserve(cap * words);
    buffers_.reserve(cap * words);
    meta_.reserve(cap);
  }
  if (table_.empty()) table_.assign(256, Slot{});  // most searches never grow it
  if (++stamp_ == 0) {  // wrapped: stale stamps could match again
    std::fill(table_.begin(), table_.end(), Slot{});
    stamp_ = 1;
  }
  scratch_.assign(6 * static_cast<std::size_t>(words), 0);
  Word* old_set = scratch_.data();
  Word* old_buf = old_set + words;
  Word* next_set = old_buf + words;
  Word* new_buf = next_set + words;
  Word* full = new_buf + words;
  const Word* zero = full + words;
  for (int i = 0; i < k; ++i) setBit(full, i);

  // ties are broken by one random order of the objects per search (a shuffle per expansion
  // would cost a draw per candidate and buys nothing a DFS needs); the search runs on the
  // objects renumbered in that order, so "in rank order" is "in bit order"
  drawRank(k, rng);
  const Word* const successors = ranked_.data();

  stack_.clear();
  std::size_t slot = 0;
  findState<W>(zero, slot);
  stack_.push_back(newState<W>(zero, zero, 0, -1, -1, slot));
  std::uint64_t expansions = 0;
  // an expansion costs O(k * words): every 64th polls the clock on small components, every
  // one on large ones (20000 objects: milliseconds each)
  const std::uint64_t poll_mask = static_cast<std::uint64_t>(k) * words > 4096 ? 0 : 63;
  std::size_t dead_ends = 0;  // met, each time: they count toward the budget like states
  int found = -1;
  while (!stack_.empty() && found < 0) {
    if ((++expansions & poll_mask) == 0 && stop.shouldStopNow()) return -1;
    const int old = stack_.back();
    stack_.pop_back();
    children_.clear();
    if constexpr (W == 1) {
      // one word: S and buffer(S) copied to registers (the pools may reallocate below, and the
      // stores to added_bits cannot alias them); the same candidates, tests and children in
      // the same order as the general case
      const Word set = sets_[static_cast<std::size_t>(old)];
      const Word buf = buffers_[static_cast<std::size_t>(old)];
      const int old_size = meta_[static_cast<std::size_t>(old)].size;
      const Word all = full[0];
      int* const candidates = candidates_.data();
      Word* const added_bits = added_.data();
      int count = 0;
      for (Word open = all & ~set; open != 0; open &= open - 1) {
        const int i = __builtin_ctzll(open);
        const Word added = successors[i] & ~set & ~buf;
        if (added == 0) {  // free: alone (see below)
          candidates[0] = i;
          added_bits[0] = 0;
          count = 1;
          break;
        }
        candidates[count] = i;
        added_bits[count++] = added;
      }
      children_weighed_ += static_cast<std::uint64_t>(count);
      for (int c = 0; c < count; ++c) {
        const int next = candidates[c];
        const Word bit = Word{1} << next;
        const int was = (buf & bit) != 0 ? 1 : 0;
        // |new buffer| = |buffer(S)| + |added| - (next was buffered); over the limit when added
        // has more than `slack` bits;
        // buffer(S) depends on S only: a dead end for every path at this limit, known again at
        // once without a state (most children are dead ends)
        const int slack = limit_ - old_size + was;
        const int bits = bitsUpTo<kPopcnt>(added_bits[c], slack);
        if (bits > slack) {
          ++dead_ends;
          continue;
        }
        const int new_size = old_size + bits - was;
        // over the limit, or a set already met: no state either way
        if (std::max(old_size, new_size + was) > limit_) continue;
        const Word next_set = set | bit;
        if (findState<1>(&next_set, slot) >= 0) continue;
        const Word new_buf = (buf | added_bits[c]) & ~bit;
        const int id = newState<1>(&next_set, &new_buf, new_size, old, next, slot);
        if (next_set == all) {
          found = id;
          break;
        }
        children_.push_back({bits * (k + 1) + new_size, id});  // bits: newly buffered
      }
    } else {
      // copy: the pools below may reallocate
      std::memcpy(old_set, &sets_[static_cast<std::size_t>(old) * words], sizeof(Word) * words);
      std::memcpy(old_buf, &buffers_[static_cast<std::size_t>(old) * words], sizeof(Word) * words);
      const int old_size = meta_[static_cast<std::size_t>(old)].size;
      // an object whose remaining blockers all sit in buffers already goes to its goal without
      // growing any later buffer (buffer(S + g) = buffer(S) - g for every later S): take it
      // alone, which keeps the search exact and shrinks it a lot
      // candidates_ is sized k once per search: filled by index, no push_back per candidate
      int* const candidates = candidates_.data();
      int count = 0;
      for (int w = 0; w < words && count >= 0; ++w)
        for (Word open = full[w] & ~old_set[w]; open != 0; open &= open - 1) {
          const int i = w * 64 + __builtin_ctzll(open);
          const Word* succ = &successors[static_cast<std::size_t>(i) * words];
          bool free = true;
          for (int u = 0; u < words && free; ++u) free = (succ[u] & ~old_set[u] & ~old_buf[u]) == 0;
          if (free) {
            candidates[0] = i;
            count = -1;  // alone
            break;
          }
          candidates[count++] = i;
        }
      if (count < 0) count = 1;
      children_weighed_ += static_cast<std::uint64_t>(count);
      for (int c = 0; c < count; ++c) {
        const int next = candidates[c];
        // new_buffer = (buffer(S) U (DG[next] \ S)) \ {next}
        const Word* succ = &successors[static_cast<std::size_t>(next) * words];
        for (int w = 0; w < words; ++w) new_buf[w] = (old_buf[w] | (succ[w] & ~old_set[w]));
        clearBit(new_buf, next);
        const int new_size = popcount(new_buf, words);
        if (new_size > limit_) {
          // buffer(S) depends on S only: a dead end for every path at this limit, known again
          // at once without a state (most children are dead ends)
          ++dead_ends;
          continue;
        }
        // over the limit, or a set already met: no state either way (the test without a lookup
        // first)
        const int cost = std::max(old_size, new_size + (testBit(old_buf, next) ? 1 : 0));
        if (cost > limit_) continue;  // another path into the same set may still be cheaper
        std::memcpy(next_set, old_set, sizeof(Word) * words);
        setBit(next_set, next);
        if (findState<W>(next_set, slot) >= 0) continue;
        const int id = newState<W>(next_set, new_buf, new_size, old, next, slot);
        if (std::memcmp(next_set, full, sizeof(Word) * words) == 0) {
          found = id;
          break;
        }
        // objects this step newly sends to a buffer: each costs an extra action
        const int added = new_size - old_size + (testBit(old_buf, next) ? 1 : 0);
        children_.push_back({added * (k + 1) + new_size, id});
      }
    }
    // the child sending the fewest new objects to buffers is expanded first, then the one with
    // the smallest buffer (ties in the search's random order); a stable insertion sort, largest
    // key first (the stack pops the smallest), with no allocation as std::stable_sort makes
    for (std::size_t i = 1; i < children_.size(); ++i) {
      const std::pair<int, int> c = children_[i];
      std::size_t j = i;
      for (; j > 0 && children_[j - 1].first < c.first; --j) children_[j] = children_[j - 1];
      children_[j] = c;
    }
    for (const auto& c : children_) stack_.push_back(c.second);
    if (found < 0 && ((max_states > 0 && meta_.size() + dead_ends >= max_states) ||
                      meta_.size() >= kHardStateCap))
      return 0;
  }
  if (found < 0) return 0;
  order_.clear();
  for (int s = found; meta_[static_cast<std::size_t>(s)].parent >= 0; s = meta_[static_cast<std::size_t>(s)].parent)
    order_.push_back(rank_[meta_[static_cast<std::size_t>(s)].last]);
  std::reverse(order_.begin(), order_.end());
  return 1;
}

template <int W, bool kPopcnt>
[[gnu::always_inline]] inline int RunningBufferPlanner::dive(int k, Rng& rng, const Termination& stop) {
  const int words = W > 0 ? W : words_;
  drawRank(k, rng);
  const Word* const successors = ranked_.data();
  order_.clear();
  // a step is O(k * words): the clock (tens of nanoseconds a read) after every 64th step on
  // small components (plan() polls between retries), after every step on large ones (20000
  // objects: k steps take minutes)
  const int poll_mask = static_cast<std::uint64_t>(k) * words > 4096 ? 0 : 63;
  if constexpr (W == 1) {
    // one word: the sets in registers; the same choices as the general case below, with
    // |cand| = size + |added| - was and added counted only up to the limit
    const Word all = k == 64 ? ~Word{0} : (Word{1} << k) - 1;
    Word set = 0, buf = 0;
    int size = 0;
    for (int step = 0; step < k; ++step) {
      if (step > 0 && (step & poll_mask) == 0 && stop.shouldStopNow()) return -1;
      // the child the search would pop first: a free object, else the smallest key, the last
      // in the search's order (bit order) among equal keys
      int best = -1, best_key = 0, best_size = 0;
      Word best_buf = 0;
      const int room = limit_ - size;  // std::max(size, new_size + was) <= limit_
      for (Word open = all & ~set; open != 0; open &= open - 1) {
        const int i = __builtin_ctzll(open);
        const Word bit = Word{1} << i;
        const Word added = successors[i] & ~set & ~buf;
        const int was = (buf & bit) != 0 ? 1 : 0;
        if (added == 0) {
          best = i;
          best_size = size - was;
          best_buf = buf & ~bit;
          break;
        }
        const int bits = bitsUpTo<kPopcnt>(added, room);
        if (bits > room) continue;
        const int key = bits * (k + 1) + size + bits - was;
        if (best < 0 || key <= best_key) {
          best = i;
          best_key = key;
          best_size = size + bits - was;
          best_buf = (buf | added) & ~bit;
        }
      }
      children_weighed_ += static_cast<std::uint64_t>(k - step);
      if (best < 0) return 0;
      set |= Word{1} << best;
      buf = best_buf;
      size = best_size;
      order_.push_back(rank_[best]);
    }
    return 1;
  }
  scratch_.assign(4 * static_cast<std::size_t>(words), 0);
  Word* set = scratch_.data();
  Word* buf = set + words;
  Word* cand = buf + words;
  Word* best_buf = cand + words;
  int size = 0;
  for (int step = 0; step < k; ++step) {
    if (step > 0 && (step & poll_mask) == 0 && stop.shouldStopNow()) return -1;
    // the child the search would pop first: a free object, else the smallest key, the last
    // in the search's order among equal keys (renumbered: bit order is the search's order)
    int best = -1, best_key = 0, best_size = 0;
    for (int i = 0; i < k; ++i) {
      if (testBit(set, i)) continue;
      const Word* succ = &successors[static_cast<std::size_t>(i) * words];
      bool free = true;
      for (int w = 0; w < words && free; ++w) free = (succ[w] & ~set[w] & ~buf[w]) == 0;
      for (int w = 0; w < words; ++w) cand[w] = buf[w] | (succ[w] & ~set[w]);
      clearBit(cand, i);
      const int new_size = popcount(cand, words);
      if (free) {
        best = i;
        best_size = new_size;
        std::memcpy(best_buf, cand, sizeof(Word) * words);
        break;
      }
      const int was = testBit(buf, i) ? 1 : 0;
      if (std::max(size, new_size + was) > limit_) continue;
      const int key = (new_size - size + was) * (k + 1) + new_size;
      if (best < 0 || key <= best_key) {
        best = i;
        best_key = key;
        best_size = new_size;
        std::memcpy(best_buf, cand, sizeof(Word) * words);
      }
    }
    children_weighed_ += static_cast<std::uint64_t>(k - step);
    if (best < 0) return 0;
    setBit(set, best);
    std::memcpy(buf, best_buf, sizeof(Word) * words);
    size = best_size;
    order_.push_back(rank_[best]);
  }
  return 1;
}

// the one-word search and dive, compiled with popcnt: the same steps, the same results (after
// their definitions: always_inline takes effect where it is seen)
[[gnu::target("popcnt")]] int RunningBufferPlanner::searchOneWordPopcnt(int k, std::size_t max_states,
                                                                        Rng& rng, const Termination& stop) {
  return searchWords<1, true>(k, max_states, rng, stop);
}

[[gnu::target("popcnt")]] int RunningBufferPlanner::diveOneWordPopcnt(int k, Rng& rng,
                                                                      const Termination& stop) {
  return dive<1, true>(k, rng, stop);
}

std::size_t RunningBufferPlanner::footprintBytes() const {
  return sizeof(Word) * (sets_.capacity() + buffers_.capacity() + successors_.capacity() + ranked_.capacity()) +
         sizeof(Meta) * meta_.capacity() + sizeof(int) * stack_.capacity() +
         sizeof(Slot) * table_.capacity();
}

int RunningBufferPlanner::bufferedCount(int k) {
  // the blockers of order_[j] not placed before it and not yet buffered go to a buffer: with
  // sets, O(k * words) instead of a test per later object
  scratch_.assign(2 * static_cast<std::size_t>(words_), 0);
  Word* placed = scratch_.data();
  Word* buffered = placed + words_;
  int count = 0;
  for (int j = 0; j < k; ++j) {
    const int g = order_[j];
    setBit(placed, g);
    const Word* succ = &successors_[static_cast<std::size_t>(g) * words_];
    for (int w = 0; w < words_; ++w) {
      const Word fresh = succ[w] & ~placed[w] & ~buffered[w];
      if (fresh == 0) continue;  // most steps buffer nothing new: no count to take
      buffered[w] |= fresh;
      count += popcount(&fresh, 1);
    }
  }
  return count;
}

bool RunningBufferPlanner::plan(const DependencyGraph& graph, Rng& rng, const Termination& stop,
                                std::vector<PrimitiveStep>& steps) {
  steps.clear();
  limit_ = 0;
  states_created_ = 0;
  children_weighed_ = 0;
  stronglyConnectedComponents(graph, scc_);
  // component c: its k objects from comp = &scc_.vertices[scc_.begin[c]]
  const auto first = [&](int c) { return scc_.vertices.data() + scc_.begin[c]; };
  const auto last = [&](int c) { return scc_.vertices.data() + scc_.begin[c + 1]; };
  local_of_.assign(graph.successors.size(), -1);
  // a random topological order of the components (Kahn's, a random ready one each time): any
  // is valid, and the variety is what Iterative TRLB's restarts explore
  const int m = static_cast<int>(scc_.components());
  comp_of_.assign(graph.successors.size(), -1);
  for (int c = 0; c < m; ++c)
    for (const int* v = first(c); v != last(c); ++v) comp_of_[*v] = c;
  waiting_.assign(m, 0);
  dependents_.clear();  // (component s, component g): g waits for s
  for (int c = 0; c < m; ++c)
    for (const int* g = first(c); g != last(c); ++g)
      for (int succ : graph.successors[*g])
        if (comp_of_[succ] != c) {
          dependents_.push_back({comp_of_[succ], c});
          ++waiting_[c];
        }
  std::sort(dependents_.begin(), dependents_.end());
  ready_.clear();
  for (int c = 0; c < m; ++c)
    if (waiting_[c] == 0) ready_.push_back(c);
  comp_order_.clear();
  prepareDivisors(m);  // uniform(): the draws of uniformIndex without its two divisions
  while (!ready_.empty()) {
    const std::size_t pick = static_cast<std::size_t>(uniform(rng, static_cast<int>(ready_.size())));
    const int c = ready_[pick];
    ready_[pick] = ready_.back();
    ready_.pop_back();
    comp_order_.push_back(c);
    auto it = std::lower_bound(dependents_.begin(), dependents_.end(), std::make_pair(c, -1));
    for (; it != dependents_.end() && it->first == c; ++it)
      if (--waiting_[it->second] == 0) ready_.push_back(it->second);
  }
  for (int c : comp_order_) {
    const int* const comp = first(c);
    const int k = static_cast<int>(last(c) - comp);
    if (k == 1) {
      steps.push_back({comp[0], false});
      continue;
    }
    words_ = (k + 63) / 64;
    prepareDivisors(k);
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
      // the spread of the count grows with the component: more tries on large ones
      const int retries = retries_ * (k >= 64 ? k / 16 : 1);
      for (int r = 0; r < retries && best > 1; ++r) {
        // a small component's dive reads no clock: every 8th retry does
        if ((r & 7) == 7 && stop.shouldStopNow()) {
          result = -1;
          break;
        }
        // a greedy dive is the search's first path at a tenth of its cost (no states); the
        // search itself only where the dive runs into a dead end
        int again = words_ == 1   ? (popcnt_ ? diveOneWordPopcnt(k, rng, stop) : dive<1>(k, rng, stop))
                    : words_ == 2 ? dive<2>(k, rng, stop)
                                  : dive<0>(k, rng, stop);
        if (again == 0) again = search(k, limit_ >= k - 1 ? 0 : max_states, rng, stop);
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
    for (int i = 0; i < k; ++i) local_of_[comp[i]] = -1;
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
