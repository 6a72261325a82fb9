#include "lattice/dp_merge.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <memory>
#include <type_traits>

#include "rearrange/lattice/cost.h"

namespace rearrange::lattice {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::size_t kMax = std::numeric_limits<std::size_t>::max();

std::vector<const std::vector<Operation>*> nonEmpty(const std::vector<std::vector<Operation>>& s) {
  std::vector<const std::vector<Operation>*> out;
  for (const auto& q : s)
    if (!q.empty()) out.push_back(&q);
  return out;
}

// Bits that name one of k buffers (k >= 2).
int linkBits(std::size_t k) {
  int b = 1;
  while ((std::size_t{1} << b) < k) ++b;
  return b;
}

// Where each sequence's digit sits in the row index, and the sizes of the two arrays.
struct Layout {
  std::size_t rows = 0;              // prod (|s_j| + 1); 0 on overflow
  std::vector<std::size_t> stride;   // row(T) = sum_j T[j] * stride[j]
  std::vector<int> digit_order;      // sequences from the fastest digit to the slowest
  std::size_t window = 0;            // cost rows kept, a power of two above the largest stride
  int bits = 0;                      // per link
  std::size_t link_words = 0;        // 64-bit words of packed links
  std::size_t bytes = kMax;          // links + cost window; kMax on overflow
};

Layout layoutFor(const std::vector<const std::vector<Operation>*>& seqs) {
  Layout l;
  const std::size_t k = seqs.size();
  l.stride.assign(k, 0);
  l.digit_order.resize(k);
  for (std::size_t j = 0; j < k; ++j) l.digit_order[j] = static_cast<int>(j);
  // the longest sequence as the slowest digit keeps the largest stride, hence the window, least
  std::stable_sort(l.digit_order.begin(), l.digit_order.end(),
                   [&](int a, int b) { return seqs[a]->size() < seqs[b]->size(); });
  std::size_t rows = 1;
  for (int j : l.digit_order) {
    l.stride[j] = rows;
    const std::size_t r = seqs[j]->size() + 1;
    if (rows > kMax / r) return l;
    rows *= r;
  }
  l.rows = rows;
  if (k < 2) return l;
  const std::size_t largest = l.stride[l.digit_order.back()];
  l.window = 1;
  while (l.window <= largest) l.window <<= 1;
  l.bits = linkBits(k);
  const std::size_t per_row = k * static_cast<std::size_t>(l.bits);
  if (rows > (kMax - 63) / per_row) return l;
  l.link_words = (rows * per_row + 63) / 64;
  const std::size_t link_bytes = l.link_words * sizeof(std::uint64_t);
  if (l.window > kMax / (k * sizeof(double))) return l;
  const std::size_t window_bytes = l.window * k * sizeof(double);
  if (link_bytes > kMax - window_bytes) return l;
  l.bytes = link_bytes + window_bytes;
  return l;
}

// A cell as (row, col); the distance is cellDistance's, bit for bit.
struct Pos {
  int r, c;
};

inline double distance(Pos a, Pos b) {
  const int dr = a.r - b.r, dc = a.c - b.c;
  if (dr == 0) return std::abs(dc);
  if (dc == 0) return std::abs(dr);
  return std::sqrt(static_cast<double>(dr) * dr + static_cast<double>(dc) * dc);
}

// Links written in row order, n <= 64 bits at a time, without zero-filling the array first.
class LinkWriter {
 public:
  explicit LinkWriter(std::uint64_t* words) : words_(words) {}
  void put(std::uint64_t v, int n) {
    acc_ |= v << used_;
    used_ += n;
    if (used_ >= 64) {
      *words_++ = acc_;
      used_ -= 64;
      acc_ = used_ == 0 ? 0 : v >> (n - used_);
    }
  }
  void flush() {
    if (used_ > 0) *words_++ = acc_;
    acc_ = 0, used_ = 0;
  }

 private:
  std::uint64_t* words_;
  std::uint64_t acc_ = 0;
  int used_ = 0;
};

int readLink(const std::uint64_t* words, std::size_t index, int bits) {
  const std::size_t bit = index * static_cast<std::size_t>(bits);
  const std::size_t w = bit >> 6;
  const int off = static_cast<int>(bit & 63);
  std::uint64_t v = words[w] >> off;
  if (off + bits > 64) v |= words[w + 1] << (64 - off);
  return static_cast<int>(v & ((std::uint64_t{1} << bits) - 1));
}

// What the fill reads and writes.
struct Table {
  int k;
  const Layout& l;
  const std::vector<int>& len;
  const std::vector<std::vector<Pos>>& pos;
  Pos rest;
  double* cost;          // the window, l.window * k
  std::uint64_t* links;  // l.link_words
};

// Fills the links and the cost window row by row; false when stopped. K = 2, 3, 4 fixes k at
// compile time (the loops over buffers unroll and T stays in registers); K = 0 takes table.k.
template <int K>
bool fill(const Table& table, const std::function<bool()>& should_stop) {
  const int k = K > 0 ? K : table.k;
  using Digits = std::conditional_t<(K > 0), std::array<int, (K > 0 ? K : 1)>, std::vector<int>>;
  using Strides = std::conditional_t<(K > 0), std::array<std::size_t, (K > 0 ? K : 1)>, std::vector<std::size_t>>;
  using Cells = std::conditional_t<(K > 0), std::array<const Pos*, (K > 0 ? K : 1)>, std::vector<const Pos*>>;
  Digits t{}, len{}, order{};
  Strides stride{};
  Cells pos{};
  if constexpr (K == 0) t.resize(k), len.resize(k), order.resize(k), stride.resize(k), pos.resize(k);
  for (int j = 0; j < k; ++j) {
    t[j] = 0;
    len[j] = table.len[j];
    order[j] = table.l.digit_order[j];
    stride[j] = table.l.stride[j];
    pos[j] = table.pos[j].data();
  }
  const Pos rest = table.rest;
  const std::size_t rows = table.l.rows, mask = table.l.window - 1;
  const int bits = table.l.bits;
  // k <= 4: a row's links (at most 8 bits) go in one write; otherwise one by one
  const int row_bits = k * bits;
  constexpr bool per_row = K > 0;
  LinkWriter writer(table.links);
  for (int f = 0; f < k; ++f) writer.put(0, bits);  // row 0: nothing done, never read
  for (std::size_t row = 1; row < rows; ++row) {
    // odometer increment of T, fastest digit first
    for (int d = 0; d < k; ++d) {
      const int j = order[d];
      if (++t[j] <= len[j]) break;
      t[j] = 0;
    }
    if ((row & 4095) == 0 && should_stop && should_stop()) return false;
    double* here_cost = table.cost + (row & mask) * k;
    std::uint64_t row_links = 0;
    for (int f = 0; f < k; ++f) {
      double best = kInf;
      int arg = 0;
      if (t[f] > 0) {
        const Pos here = pos[f][t[f]];
        const std::size_t from = row - stride[f];
        if (from == 0) {
          best = distance(rest, here);
        } else {
          // T' = T - e_f; its last task belongs to some g with T'[g] >= 1; the lowest g wins
          // a tie
          const double* from_cost = table.cost + (from & mask) * k;
          for (int g = 0; g < k; ++g) {
            const int tg = g == f ? t[f] - 1 : t[g];
            if (tg == 0) continue;
            const double c = from_cost[g] + distance(pos[g][tg], here);
            if (c < best) best = c, arg = g;
          }
        }
      }
      here_cost[f] = best;
      if constexpr (per_row)
        row_links |= static_cast<std::uint64_t>(arg) << (f * bits);
      else
        writer.put(static_cast<std::uint64_t>(arg), bits);
    }
    if constexpr (per_row) writer.put(row_links, row_bits);
  }
  writer.flush();
  return true;
}

}  // namespace

std::size_t mergeTableRows(const std::vector<std::vector<Operation>>& sequences) {
  const std::size_t rows = layoutFor(nonEmpty(sequences)).rows;
  return rows == 0 ? kMax : rows;
}

std::size_t mergeTableBytes(const std::vector<std::vector<Operation>>& sequences) {
  const auto seqs = nonEmpty(sequences);
  if (seqs.size() <= 1) return 0;  // nothing to interleave
  return layoutFor(seqs).bytes;
}

std::optional<std::vector<Operation>> mergeTaskSequences(
    const Instance& inst, const std::vector<std::vector<Operation>>& sequences,
    std::size_t memory_budget_bytes, const std::function<bool()>& should_stop) {
  const auto seqs = nonEmpty(sequences);
  const int k = static_cast<int>(seqs.size());
  if (k == 0) return std::vector<Operation>{};
  if (k == 1) return *seqs[0];
  const Layout l = layoutFor(seqs);
  if (l.bytes > memory_budget_bytes) return std::nullopt;

  // every task's cell as (row, col), index t = 1..|s_j| (0 unused)
  const int cols = inst.cols();
  const auto posOf = [cols](int cell) { return Pos{(cell - 1) / cols, (cell - 1) % cols}; };
  const Pos rest = posOf(kRestCell);
  std::vector<int> len(k);
  std::vector<std::vector<Pos>> pos(k);
  for (int j = 0; j < k; ++j) {
    len[j] = static_cast<int>(seqs[j]->size());
    pos[j].resize(len[j] + 1, rest);
    for (int t = 1; t <= len[j]; ++t) pos[j][t] = posOf((*seqs[j])[t - 1].cell);
  }
  // both left uninitialised (filling them would be unpolled work): the fill writes every link
  // word in order, and every cost of a row before a later row reads it
  const std::unique_ptr<std::uint64_t[]> links(new std::uint64_t[l.link_words]);
  const std::unique_ptr<double[]> cost(new double[l.window * k]);  // [(row & mask) * k + f]
  const Table table{k, l, len, pos, rest, cost.get(), links.get()};
  const bool done = k == 2   ? fill<2>(table, should_stop)
                    : k == 3 ? fill<3>(table, should_stop)
                    : k == 4 ? fill<4>(table, should_stop)
                             : fill<0>(table, should_stop);
  if (!done) return std::nullopt;
  const std::vector<std::size_t>& stride = l.stride;
  const std::size_t mask = l.window - 1;

  // close the tour at rest, then follow the links back
  const std::size_t last = l.rows - 1;
  int f_best = 0;
  double best = kInf;
  for (int f = 0; f < k; ++f) {
    const double c = cost[(last & mask) * k + f] + distance(pos[f][len[f]], rest);
    if (c < best) best = c, f_best = f;
  }
  std::size_t total_ops = 0;
  for (int j = 0; j < k; ++j) total_ops += len[j];
  std::vector<Operation> ops(total_ops);
  std::vector<int> at = len;
  std::size_t row = last;
  int f = f_best;
  for (std::size_t n = total_ops; n-- > 0;) {
    ops[n] = (*seqs[f])[at[f] - 1];
    const std::size_t from = row - stride[f];
    if (from == 0) break;  // task T[f] = 1 of f was the first, from rest
    const int g = readLink(links.get(), row * static_cast<std::size_t>(k) + f, l.bits);
    row = from;
    --at[f];
    f = g;
  }
  return ops;
}

}  // namespace rearrange::lattice
