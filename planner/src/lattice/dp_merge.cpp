#include "lattice/dp_merge.h"

#include <cstdint>
#include <limits>
#include <memory>

#include "rearrange/lattice/cost.h"

namespace rearrange::lattice {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::uint16_t kFromRest = std::numeric_limits<std::uint16_t>::max();
constexpr std::size_t kEntryBytes = sizeof(double) + sizeof(std::uint16_t);

// prod (|s| + 1) over non-empty sequences, saturating; 0 on overflow.
std::size_t tableRows(const std::vector<const std::vector<Operation>*>& seqs) {
  std::size_t rows = 1;
  for (const auto* s : seqs) {
    const std::size_t r = s->size() + 1;
    if (rows > std::numeric_limits<std::size_t>::max() / r) return 0;
    rows *= r;
  }
  return rows;
}

std::vector<const std::vector<Operation>*> nonEmpty(const std::vector<std::vector<Operation>>& s) {
  std::vector<const std::vector<Operation>*> out;
  for (const auto& q : s)
    if (!q.empty()) out.push_back(&q);
  return out;
}

std::size_t bytesFor(std::size_t rows, std::size_t k) {
  if (rows == 0 || (k > 0 && rows > std::numeric_limits<std::size_t>::max() / (k * kEntryBytes)))
    return std::numeric_limits<std::size_t>::max();
  return rows * k * kEntryBytes;
}

}  // namespace

std::size_t mergeTableRows(const std::vector<std::vector<Operation>>& sequences) {
  const std::size_t rows = tableRows(nonEmpty(sequences));
  return rows == 0 ? std::numeric_limits<std::size_t>::max() : rows;
}

std::size_t mergeTableBytes(const std::vector<std::vector<Operation>>& sequences) {
  const auto seqs = nonEmpty(sequences);
  if (seqs.size() <= 1) return 0;  // nothing to interleave
  return bytesFor(tableRows(seqs), seqs.size());
}

std::optional<std::vector<Operation>> mergeTaskSequences(
    const Instance& inst, const std::vector<std::vector<Operation>>& sequences,
    std::size_t memory_budget_bytes, const std::function<bool()>& should_stop) {
  const auto seqs = nonEmpty(sequences);
  const int k = static_cast<int>(seqs.size());
  if (k == 0) return std::vector<Operation>{};
  if (k == 1) return *seqs[0];
  if (k >= kFromRest) return std::nullopt;
  const std::size_t rows = tableRows(seqs);
  if (bytesFor(rows, k) > memory_budget_bytes) return std::nullopt;

  // mixed-radix row index: row(T) = sum_j T[j] * stride[j]
  std::vector<std::size_t> stride(k), len(k);
  for (int j = 0; j < k; ++j) {
    len[j] = seqs[j]->size();
    stride[j] = j == 0 ? 1 : stride[j - 1] * (len[j - 1] + 1);
  }
  const int cols = inst.cols();
  const auto cellOf = [&](int j, std::size_t t) { return (*seqs[j])[t - 1].cell; };
  // left uninitialised: filling up to the memory budget (512 MiB) up front would take longer
  // than the stop promise allows; the polled loop below writes every entry before it is read
  const std::unique_ptr<double[]> cost(new double[rows * k]);
  const std::unique_ptr<std::uint16_t[]> prev(new std::uint16_t[rows * k]);

  std::vector<std::size_t> t(k, 0);  // T of the current row
  for (std::size_t row = 1; row < rows; ++row) {
    // odometer increment of T
    for (int j = 0; j < k; ++j) {
      if (++t[j] <= len[j]) break;
      t[j] = 0;
    }
    if ((row & 4095) == 0 && should_stop && should_stop()) return std::nullopt;
    for (int f = 0; f < k; ++f) {
      if (t[f] == 0) {
        cost[row * k + f] = kInf;
        prev[row * k + f] = kFromRest;
        continue;
      }
      const int here = cellOf(f, t[f]);
      const std::size_t from = row - stride[f];
      double best = kInf;
      std::uint16_t arg = kFromRest;
      if (from == 0) {
        best = cellDistance(cols, kRestCell, here);
      } else {
        // T' = T - e_f; its last task belongs to some g with T'[g] >= 1
        for (int g = 0; g < k; ++g) {
          const std::size_t tg = g == f ? t[f] - 1 : t[g];
          if (tg == 0) continue;
          const double c = cost[from * k + g] + cellDistance(cols, cellOf(g, tg), here);
          if (c < best) best = c, arg = static_cast<std::uint16_t>(g);
        }
      }
      cost[row * k + f] = best;
      prev[row * k + f] = arg;
    }
  }

  // close the tour at rest, then walk the table back
  const std::size_t last = rows - 1;
  int f_best = 0;
  double best = kInf;
  for (int f = 0; f < k; ++f) {
    const double c = cost[last * k + f] + cellDistance(cols, cellOf(f, len[f]), kRestCell);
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
    const std::uint16_t g = prev[row * k + f];
    row -= stride[f];
    --at[f];
    if (g == kFromRest) break;
    f = g;
  }
  return ops;
}

}  // namespace rearrange::lattice
