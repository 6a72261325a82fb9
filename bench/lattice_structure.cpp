// The structural claims of Gao and Yu on random permutations, measured:
//   1. the largest cycle holds lambda = 0.62433 of the objects on average (Golomb-Dickman), the
//      2nd and 3rd about 0.209 and 0.0883; the top three cover about 95%; E[#cycles] = H_m;
//   2. D_k / D_1 (distance at N = N* with k buffers over one buffer) for k = 1..5 in 1D and 2D:
//      diminishing returns, little gain beyond three buffers; with the N* lower bound
//      (largest cycle's tour plus its way from rest, any k) to show what any k could reach.
// Usage: lattice_structure [--quick] [--seed S]. Prints plain tables.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numeric>
#include <string>
#include <vector>

#include "rearrange/lattice/cost.h"
#include "rearrange/lattice/dp.h"
#include "rearrange/lattice/generator.h"
#include "rearrange/lattice/structure.h"

using namespace rearrange;
using namespace rearrange::lattice;

namespace {

// Cycle lengths of a random m-permutation, fixed points included, largest first.
std::vector<int> cycleLengths(int m, Rng& rng) {
  std::vector<int> p(m);
  std::iota(p.begin(), p.end(), 0);
  shuffle(p, rng);
  std::vector<char> seen(m, 0);
  std::vector<int> out;
  for (int i = 0; i < m; ++i) {
    if (seen[i]) continue;
    int n = 0;
    for (int x = i; !seen[x]; x = p[x]) seen[x] = 1, ++n;
    out.push_back(n);
  }
  std::sort(out.rbegin(), out.rend());
  return out;
}

void cycleTable(bool quick, std::uint64_t seed) {
  std::printf("## Cycle structure of random m-permutations (seed %llu)\n",
              static_cast<unsigned long long>(seed));
  std::printf("%8s %7s %9s %9s %9s %9s %9s %9s\n", "m", "trials", "largest", "2nd", "3rd", "top3",
              "cycles", "H_m");
  const std::vector<int> ms = quick ? std::vector<int>{10, 100, 1000}
                                    : std::vector<int>{10, 30, 100, 300, 1000, 3000, 10000, 100000};
  for (int m : ms) {
    const int trials = quick ? 200 : (m <= 10000 ? 5000 : 1000);
    Rng rng(deriveSeed(seed, static_cast<std::uint64_t>(m)));
    double l1 = 0, l2 = 0, l3 = 0, top3 = 0, count = 0;
    for (int t = 0; t < trials; ++t) {
      const std::vector<int> c = cycleLengths(m, rng);
      const auto at = [&](std::size_t i) { return i < c.size() ? c[i] / static_cast<double>(m) : 0.0; };
      l1 += at(0), l2 += at(1), l3 += at(2);
      top3 += at(0) + at(1) + at(2);
      count += static_cast<double>(c.size());
    }
    double h = 0;
    for (int i = 1; i <= m; ++i) h += 1.0 / i;
    std::printf("%8d %7d %9.4f %9.4f %9.4f %9.4f %9.3f %9.3f\n", m, trials, l1 / trials, l2 / trials,
                l3 / trials, top3 / trials, count / trials, h);
    std::fflush(stdout);
  }
  std::printf("%8s %7s %9.4f %9.4f %9.4f %9.4f   (reference, m -> infinity)\n\n", "limit", "",
              0.62433, 0.20958, 0.08831, 0.62433 + 0.20958 + 0.08831);
}

// Any k, N = N*: the largest of tour(C) + 2 * d(rest, C) over cycles and 2 * the farthest
// misplaced cell (lattice.md, "Structure"); the displacement / k term is left out on purpose.
double anyBufferBound(const Instance& inst) {
  double b = 0;
  for (const Cycle& c : nonTrivialCycles(inst)) {
    double nearest = 1e300, farthest = 0;
    for (int x : c.cells) {
      nearest = std::min(nearest, cellDistance(inst, kRestCell, x));
      farthest = std::max(farthest, cellDistance(inst, kRestCell, x));
    }
    b = std::max({b, cycleTour(inst, c) + 2 * nearest, 2 * farthest});
  }
  return b;
}

void bufferTable(bool quick, std::uint64_t seed) {
  const int trials = quick ? 10 : 30;
  std::printf("## D_k / D_1 with dp at N = N* (%d instances per row, seed %llu)\n", trials,
              static_cast<unsigned long long>(seed));
  std::printf("%4s %6s %8s %8s %8s %8s %8s %10s %8s\n", "dim", "m", "k=1", "k=2", "k=3", "k=4", "k=5",
              "N*-bound", "time_s");
  for (int dim : {1, 2}) {
    for (int m : quick ? std::vector<int>{50} : std::vector<int>{20, 50, 100}) {
      const int side = static_cast<int>(std::ceil(std::sqrt(m)));
      double ratio[6] = {0}, bound = 0;
      const auto t0 = std::chrono::steady_clock::now();
      for (int t = 0; t < trials; ++t) {
        Rng rng(deriveSeed(seed, static_cast<std::uint64_t>(dim * 100000 + m * 100 + t)));
        const GeneratorDef def = dim == 1 ? GeneratorDef{1, m, 1, 1, 1} : GeneratorDef{side, side, 1, 1, 1};
        const Instance inst = generateInstance(def, rng);
        const double d1 = planDistance(inst, singleBufferPlan(inst));
        if (d1 <= 0) {
          for (double& r : ratio) r += 1;
          bound += 1;
          continue;
        }
        for (int k = 1; k <= 5; ++k) {
          DpOptions o;
          o.buffers = k;
          const DpResult r = planDp(inst, o);
          ratio[k] += std::min(d1, planDistance(inst, r.operations)) / d1;
        }
        bound += anyBufferBound(inst) / d1;
      }
      const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::printf("%4d %6d", dim, dim == 1 ? m : side * side);
      for (int k = 1; k <= 5; ++k) std::printf(" %8.4f", ratio[k] / trials);
      std::printf(" %10.4f %8.2f\n", bound / trials, secs);
      std::fflush(stdout);
    }
  }
  std::printf("(2D rows: ceil(sqrt m)^2 cells. N*-bound: mean of max(largest cycle tour + 2 * its\n"
              " distance from rest, 2 * farthest misplaced cell) / D_1, below D_k for every k.)\n");
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  std::uint64_t seed = 1;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--quick")) quick = true;
    else if (!std::strcmp(argv[i], "--seed") && i + 1 < argc) seed = std::stoull(argv[++i]);
    else {
      std::fprintf(stderr, "usage: lattice_structure [--quick] [--seed S]\n");
      return 2;
    }
  }
  cycleTable(quick, seed);
  bufferTable(quick, seed);
  return 0;
}
