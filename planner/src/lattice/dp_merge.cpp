#include "lattice/dp_merge.h"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <memory>
#include <new>

#include "rearrange/lattice/cost.h"

namespace rearrange::lattice {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::size_t kNoFit = std::numeric_limits<std::size_t>::max();

std::vector<const std::vector<Operation>*> nonEmpty(const std::vector<std::vector<Operation>>& s) {
  std::vector<const std::vector<Operation>*> out;
  for (const auto& q : s)
    if (!q.empty()) out.push_back(&q);
  return out;
}

// How the table is laid out for k non-empty sequences (see dp_merge.h). The sequences are the
// digits of a mixed-radix row index, the longest one most significant, so that the largest
// stride, and with it the window of rows whose costs must be kept, is the product of the
// shorter sequences' sizes.
struct Layout {
  int k = 0;
  std::vector<std::size_t> len, stride;  // per sequence, in the caller's order
  std::vector<int> digit;                // sequences from least to most significant digit
  std::size_t rows = 0;                  // prod (len + 1); 0 on overflow
  std::size_t window = 0;                // cost rows kept: a power of two > the largest stride
  int bits = 0;                          // per back pointer: 1, 2, 4, 8 or 16
  std::size_t words = 0;                 // 64-bit words of back pointers
  std::size_t bytes = kNoFit;            // cost window + back pointers; kNoFit on overflow
};

Layout layoutOf(const std::vector<const std::vector<Operation>*>& seqs) {
  Layout l;
  l.k = static_cast<int>(seqs.size());
  const int k = l.k;
  l.len.resize(k);
  l.stride.assign(k, 0);
  l.digit.resize(k);
  for (int j = 0; j < k; ++j) l.len[j] = seqs[j]->size(), l.digit[j] = j;
  std::stable_sort(l.digit.begin(), l.digit.end(),
                   [&](int a, int b) { return l.len[a] < l.len[b]; });
  constexpr std::size_t kMax = std::numeric_limits<std::size_t>::max();
  std::size_t rows = 1;
  for (int d : l.digit) {
    l.stride[d] = rows;
    const std::size_t r = l.len[d] + 1;
    if (rows > kMax / r) return l;  // rows stays 0
    rows *= r;
  }
  l.rows = rows;
  if (k < 2) return l;
  // a back pointer names the previous task's sequence g in [0, k): bits a power of two, so that
  // no pointer straddles two words
  l.bits = 1;
  while (l.bits < 16 && (std::size_t{1} << l.bits) < static_cast<std::size_t>(k)) l.bits *= 2;
  if ((std::size_t{1} << l.bits) < static_cast<std::size_t>(k)) return l;
  const std::size_t largest = l.stride[l.digit[k - 1]];
  std::size_t window = 1;
  while (window <= largest) window *= 2;  // largest < rows, so this cannot overflow
  l.window = window;
  const std::size_t per_row_bits = static_cast<std::size_t>(k) * l.bits;
  if (rows > kMax / per_row_bits - 63) return l;
  l.words = (rows * per_row_bits + 63) / 64;
  const std::size_t cost_cells = window * static_cast<std::size_t>(k);
  if (cost_cells > kMax / sizeof(double)) return l;
  const std::size_t cost_bytes = cost_cells * sizeof(double);
  if (l.words > (kMax - cost_bytes) / sizeof(std::uint64_t)) return l;
  l.bytes = cost_bytes + l.words * sizeof(std::uint64_t);
  return l;
}

struct FreeDeleter {
  void operator()(void* p) const { std::free(p); }
};

}  // namespace

std::size_t mergeTableRows(const std::vector<std::vector<Operation>>& sequences) {
  const std::size_t rows = layoutOf(nonEmpty(sequences)).rows;
  return rows == 0 ? kNoFit : rows;
}

std::size_t mergeTableBytes(const std::vector<std::vector<Operation>>& sequences) {
  const auto seqs = nonEmpty(sequences);
  if (seqs.size() <= 1) return 0;  // nothing to interleave
  return layoutOf(seqs).bytes;
}

std::optional<std::vector<Operation>> mergeTaskSequences(
    const Instance& inst, const std::vector<std::vector<Operation>>& sequences,
    std::size_t memory_budget_bytes, const std::function<bool()>& should_stop) {
  const auto seqs = nonEmpty(sequences);
  const int k = static_cast<int>(seqs.size());
  if (k == 0) return std::vector<Operation>{};
  if (k == 1) return *seqs[0];
  const Layout l = layoutOf(seqs);
  if (l.bytes > memory_budget_bytes) return std::nullopt;

  const int cols = inst.cols();
  const std::vector<std::size_t>& len = l.len;
  const std::vector<std::size_t>& stride = l.stride;
  // cells[j][t]: the cell of task t (1-based) of sequence j, and its row and column, so that
  // the inner loop measures offsets without dividing
  std::vector<std::vector<int>> cells(k), rowOf(k), colOf(k);
  for (int j = 0; j < k; ++j) {
    cells[j].resize(len[j] + 1, kRestCell);
    for (std::size_t t = 1; t <= len[j]; ++t) cells[j][t] = (*seqs[j])[t - 1].cell;
    for (int c : cells[j]) rowOf[j].push_back((c - 1) / cols), colOf[j].push_back((c - 1) % cols);
  }
  // costs of the last `window` rows (ring), back pointers of every row (packed, zeroed lazily
  // by the allocator, so a large table costs nothing before the polled loop below writes it)
  const std::size_t ring = l.window - 1;
  const std::unique_ptr<double[]> cost(new double[l.window * k]);
  const std::unique_ptr<std::uint64_t, FreeDeleter> prev_words(
      static_cast<std::uint64_t*>(std::calloc(l.words, sizeof(std::uint64_t))));
  if (!prev_words) throw std::bad_alloc();
  std::uint64_t* const prev = prev_words.get();
  const int bits = l.bits;
  const auto prevOf = [&](std::size_t row, int f) {
    const std::size_t p = (row * k + f) * bits;
    return static_cast<int>((prev[p >> 6] >> (p & 63)) & ((std::uint64_t{1} << bits) - 1));
  };

  std::vector<std::size_t> t(k, 0);  // T of the current row
  for (std::size_t row = 1; row < l.rows; ++row) {
    // odometer increment of T, least significant digit first
    for (int d : l.digit) {
      if (++t[d] <= len[d]) break;
      t[d] = 0;
    }
    if ((row & 4095) == 0 && should_stop && should_stop()) return std::nullopt;
    double* const here_cost = &cost[(row & ring) * k];
    for (int f = 0; f < k; ++f) {
      if (t[f] == 0) {
        here_cost[f] = kInf;  // never read: only (T', g) with T'[g] >= 1 are
        continue;
      }
      const int here = cells[f][t[f]], here_r = rowOf[f][t[f]], here_c = colOf[f][t[f]];
      const std::size_t from = row - stride[f];
      double best = kInf;
      int arg = 0;
      if (from == 0) {
        best = cellDistance(cols, kRestCell, here);  // the first task; traced back by row 0
      } else {
        // T' = T - e_f; its last task belongs to some g with T'[g] >= 1
        const double* const from_cost = &cost[(from & ring) * k];
        for (int g = 0; g < k; ++g) {
          const std::size_t tg = g == f ? t[f] - 1 : t[g];
          if (tg == 0) continue;
          const double c =
              from_cost[g] + offsetDistance(rowOf[g][tg] - here_r, colOf[g][tg] - here_c);
          if (c < best) best = c, arg = g;
        }
      }
      here_cost[f] = best;
      const std::size_t p = (row * k + f) * bits;
      prev[p >> 6] |= static_cast<std::uint64_t>(arg) << (p & 63);
    }
  }

  // close the tour at rest, then walk the back pointers
  const std::size_t last = l.rows - 1;
  int f_best = 0;
  double best = kInf;
  for (int f = 0; f < k; ++f) {
    const double c = cost[(last & ring) * k + f] + cellDistance(cols, cells[f][len[f]], kRestCell);
    if (c < best) best = c, f_best = f;
  }
  std::size_t total_ops = 0;
  for (int j = 0; j < k; ++j) total_ops += len[j];
  std::vector<Operation> ops(total_ops);
  std::vector<std::size_t> at = len;
  std::size_t row = last;
  int f = f_best;
  for (std::size_t n = total_ops; n-- > 0;) {
    ops[n] = (*seqs[f])[at[f] - 1];
    const int g = prevOf(row, f);
    row -= stride[f];
    --at[f];
    if (row == 0) break;
    f = g;
  }
  return ops;
}

}  // namespace rearrange::lattice
