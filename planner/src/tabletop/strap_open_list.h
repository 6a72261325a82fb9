#pragma once
// The A* open list STRAP and ORLA* share: a binary heap of (f, g, node) entries with lazy
// deletion. An entry is stale when its node was closed, dropped, or re-entered with a lower g
// (the planner says which through `live`). Two operations drop entries, both rebuild the heap:
// pruneAbove() removes every entry whose f cannot beat a known plan's cost, shrinkTo() removes
// the worst entries when the list outgrows its memory budget. Ties on f go to the larger g
// (deeper states, nearer a plan), then to the smaller node id, so the order is deterministic.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace rearrange::tabletop {

struct OpenEntry {
  double f = 0;
  double g = 0;
  std::uint32_t node = 0;
};

class OpenList {
 public:
  bool empty() const { return heap_.empty(); }
  std::size_t size() const { return heap_.size(); }
  void clear() { heap_.clear(); }

  void push(const OpenEntry& e) {
    heap_.push_back(e);
    std::push_heap(heap_.begin(), heap_.end(), after);
  }
  OpenEntry pop() {
    std::pop_heap(heap_.begin(), heap_.end(), after);
    const OpenEntry e = heap_.back();
    heap_.pop_back();
    return e;
  }

  // Drops every entry with f >= bound and every stale one; drop(node) is called once for each
  // live entry removed. Returns the number of live entries removed.
  template <typename Live, typename Drop>
  std::size_t pruneAbove(double bound, Live live, Drop drop) {
    std::size_t removed = 0;
    std::size_t out = 0;
    for (const OpenEntry& e : heap_) {
      if (!live(e)) continue;
      if (e.f >= bound) {
        drop(e.node);
        ++removed;
        continue;
      }
      heap_[out++] = e;
    }
    heap_.resize(out);
    std::make_heap(heap_.begin(), heap_.end(), after);
    return removed;
  }

  // Keeps the `keep` best live entries, dropping the rest (drop(node) for each live one).
  template <typename Live, typename Drop>
  std::size_t shrinkTo(std::size_t keep, Live live, Drop drop) {
    std::size_t out = 0;
    for (const OpenEntry& e : heap_)
      if (live(e)) heap_[out++] = e;
    heap_.resize(out);
    std::size_t removed = 0;
    if (heap_.size() > keep) {
      std::nth_element(heap_.begin(), heap_.begin() + static_cast<std::ptrdiff_t>(keep), heap_.end(),
                       before);
      for (std::size_t i = keep; i < heap_.size(); ++i) drop(heap_[i].node);
      removed = heap_.size() - keep;
      heap_.resize(keep);
    }
    std::make_heap(heap_.begin(), heap_.end(), after);
    return removed;
  }

 private:
  // a is served before b
  static bool before(const OpenEntry& a, const OpenEntry& b) {
    if (a.f != b.f) return a.f < b.f;
    if (a.g != b.g) return a.g > b.g;
    return a.node < b.node;
  }
  // heap comparator (std heaps keep the "largest" on top): a is served after b
  static bool after(const OpenEntry& a, const OpenEntry& b) { return before(b, a); }

  std::vector<OpenEntry> heap_;
};

// Search nodes live in a vector with recycled slots (ORLA*, STRAP): a dropped node is marked
// dead, leaves the duplicate index if it is the entry there, and its slot is reused.
template <typename Node>
std::uint32_t acquireNode(std::vector<Node>& nodes, std::vector<std::uint32_t>& free_slots) {
  if (!free_slots.empty()) {
    const std::uint32_t id = free_slots.back();
    free_slots.pop_back();
    nodes[id] = Node();
    return id;
  }
  nodes.emplace_back();
  return static_cast<std::uint32_t>(nodes.size() - 1);
}

template <typename Node>
void releaseNode(std::uint32_t id, std::vector<Node>& nodes, std::vector<std::uint32_t>& free_slots,
                 std::unordered_map<std::uint64_t, std::uint32_t>& index) {
  Node& nd = nodes[id];
  nd.dead = true;
  auto it = index.find(nd.key);
  if (it != index.end() && it->second == id) index.erase(it);
  free_slots.push_back(id);
}

}  // namespace rearrange::tabletop
