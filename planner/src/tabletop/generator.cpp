#include "rearrange/tabletop/generator.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "rearrange/common/input_error.h"
#include "rearrange/tabletop/sampling.h"

namespace rearrange::tabletop {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kPlacementAttempts = 200;   // per disk, random sequential placement
constexpr int kRelaxationSweeps = 4000;   // per restart
constexpr int kRelaxationRestarts = 8;

// Disks with their "effective" radii (true radius times the separation factor) in a uniform
// grid of cells one effective diameter wide.
class Grid {
 public:
  // at most 1024 cells a side: tiny disks (--density 1e-12) would otherwise ask for 10^13 cells
  Grid(const Table& t, double cell) : cell_(std::max(cell, std::max(t.width, t.height) / 1024)) {
    nx_ = std::max(1, static_cast<int>(std::ceil(t.width / cell_)));
    ny_ = std::max(1, static_cast<int>(std::ceil(t.height / cell_)));
    cells_.assign(static_cast<std::size_t>(nx_) * ny_, {});
  }
  void clear() {
    for (auto& c : cells_) c.clear();
  }
  void insert(int i, const Vec2& p) { cells_[cellOf(p)].push_back(i); }
  template <typename F>
  void forNeighbours(const Vec2& p, F&& f) const {
    const int cx = clampX(p.x()), cy = clampY(p.y());
    for (int x = std::max(0, cx - 1); x <= std::min(nx_ - 1, cx + 1); ++x)
      for (int y = std::max(0, cy - 1); y <= std::min(ny_ - 1, cy + 1); ++y)
        for (int j : cells_[static_cast<std::size_t>(y) * nx_ + x]) f(j);
  }

 private:
  int clampX(double x) const { return std::clamp(static_cast<int>(std::floor(x / cell_)), 0, nx_ - 1); }
  int clampY(double y) const { return std::clamp(static_cast<int>(std::floor(y / cell_)), 0, ny_ - 1); }
  std::size_t cellOf(const Vec2& p) const {
    return static_cast<std::size_t>(clampY(p.y())) * nx_ + clampX(p.x());
  }
  double cell_;
  int nx_ = 1, ny_ = 1;
  std::vector<std::vector<int>> cells_;
};

struct Bounds {
  double lo_x, hi_x, lo_y, hi_y;
};

Bounds boundsFor(const Table& t, double e) { return {e, t.width - e, e, t.height - e}; }

Vec2 clampInto(const Bounds& b, const Vec2& p) {
  return Vec2(std::clamp(p.x(), b.lo_x, b.hi_x), std::clamp(p.y(), b.lo_y, b.hi_y));
}

// Why a placement ended without an arrangement.
enum class Placement { kDone, kFailed, kStopped };

// Random sequential placement: each disk in turn at the first free uniform sample.
Placement sequentialPlacement(const Table& t, const std::vector<double>& e, Rng& rng,
                              const Termination& stop, Arrangement& out) {
  const std::size_t n = e.size();
  Grid grid(t, 2 * *std::max_element(e.begin(), e.end()));
  out.assign(n, Vec2::Zero());
  for (std::size_t i = 0; i < n; ++i) {
    if ((i & 1023) == 1023 && stop.shouldStopNow()) return Placement::kStopped;
    const Bounds b = boundsFor(t, e[i]);
    bool placed = false;
    for (int k = 0; k < kPlacementAttempts && !placed; ++k) {
      const Vec2 p(uniformReal(rng, b.lo_x, b.hi_x), uniformReal(rng, b.lo_y, b.hi_y));
      bool free = true;
      grid.forNeighbours(p, [&](int j) {
        if (free && disksCollide(p, e[i], out[j], e[j])) free = false;
      });
      if (free) {
        out[i] = p;
        grid.insert(static_cast<int>(i), p);
        placed = true;
      }
    }
    if (!placed) return Placement::kFailed;
  }
  return Placement::kDone;
}

// Relaxation: start from uniform random centres and repeatedly push every overlapping pair
// apart along the line between the centres (a little beyond contact), clamping to the table,
// until no pair overlaps. Converges quickly below random close packing (D ~ 0.8).
Placement relaxation(const Table& t, const std::vector<double>& e, Rng& rng, const Termination& stop,
                     Arrangement& out) {
  const std::size_t n = e.size();
  Grid grid(t, 2 * *std::max_element(e.begin(), e.end()));
  out.assign(n, Vec2::Zero());
  for (std::size_t i = 0; i < n; ++i) {
    const Bounds b = boundsFor(t, e[i]);
    out[i] = Vec2(uniformReal(rng, b.lo_x, b.hi_x), uniformReal(rng, b.lo_y, b.hi_y));
  }
  for (int sweep = 0; sweep < kRelaxationSweeps; ++sweep) {
    grid.clear();
    for (std::size_t i = 0; i < n; ++i) grid.insert(static_cast<int>(i), out[i]);
    bool any = false;
    for (std::size_t i = 0; i < n; ++i) {
      // a sweep over 100000 disks takes tens of milliseconds: poll inside it too
      if ((i & 1023) == 1023 && stop.shouldStopNow()) return Placement::kStopped;
      grid.forNeighbours(out[i], [&](int j) {
        if (static_cast<std::size_t>(j) <= i) return;
        Vec2 d = out[j] - out[i];
        const double reach = e[i] + e[j];
        const double dist = d.norm();
        if (dist >= reach) return;
        any = true;
        if (dist < 1e-12) {
          const double a = uniformReal(rng, 0, 2 * kPi);
          d = Vec2(std::cos(a), std::sin(a));
        } else {
          d /= dist;
        }
        // overshoot slightly so that pairs end clear of each other, not exactly touching
        const double push = 0.5 * (reach - dist) * 1.02 + 1e-9 * reach;
        out[i] = clampInto(boundsFor(t, e[i]), out[i] - push * d);
        out[j] = clampInto(boundsFor(t, e[j]), out[j] + push * d);
      });
    }
    if (!any) return Placement::kDone;
  }
  return Placement::kFailed;
}

// randomArrangement within `stop`: std::nullopt when it fired.
std::optional<Arrangement> arrangementWithin(const Table& table, const std::vector<double>& radii,
                                             double separation, Rng& rng, const Termination& stop) {
  if (radii.empty()) return Arrangement{};
  std::vector<double> e(radii.size());
  for (std::size_t i = 0; i < radii.size(); ++i) {
    e[i] = radii[i] * separation;
    // a separation the table cannot hold for this disk falls back to touching the edges
    if (2 * e[i] > std::min(table.width, table.height)) e[i] = radii[i];
  }
  Arrangement out;
  double covered = 0;
  for (double r : e) covered += kPi * r * r;
  // sequential placement is unbiased and fast while the table is sparse; past D ~ 0.35 it
  // stalls, and relaxation takes over
  if (covered / table.area() < 0.35) {
    const Placement p = sequentialPlacement(table, e, rng, stop, out);
    if (p == Placement::kDone) return out;
    if (p == Placement::kStopped) return std::nullopt;
  }
  for (int restart = 0; restart < kRelaxationRestarts; ++restart) {
    const Placement p = relaxation(table, e, rng, stop, out);
    if (p == Placement::kDone) return out;
    if (p == Placement::kStopped) return std::nullopt;
  }
  std::ostringstream ss;
  ss << "could not place " << radii.size() << " disks at effective density " << covered / table.area()
     << " (lower the density or the separation)";
  throw InputError(ss.str());
}

}  // namespace

Arrangement randomArrangement(const Table& table, const std::vector<double>& radii, double separation,
                              Rng& rng) {
  return *arrangementWithin(table, radii, separation, rng, Termination());
}

std::optional<Instance> generateInstanceWithin(const GeneratorDef& def, Rng& rng) {
  if (def.objects < 1 || def.objects > 100000)
    throw InputError("--objects: must be between 1 and 100000, got " + std::to_string(def.objects));
  if (!(def.density > 0 && def.density <= 0.7))
    throw InputError("--density: must be in (0, 0.7], got " + std::to_string(def.density));
  if (!(std::isfinite(def.table.width) && std::isfinite(def.table.height) && def.table.width > 0 &&
        def.table.height > 0 && def.table.width <= 1000 && def.table.height <= 1000))
    throw InputError("--table: sides must be positive and at most 1000 m");
  if (!(def.separation >= 1.0 && def.separation <= 1.5))
    throw InputError("separation: must be in [1, 1.5], got " + std::to_string(def.separation));
  if (!(std::isfinite(def.manipulation_cost) && def.manipulation_cost >= 0))
    throw InputError("--manipulation-cost: must be a non-negative number");

  const int n = def.objects;
  const double r = std::sqrt(def.density * def.table.area() / (kPi * n));
  if (2 * r > std::min(def.table.width, def.table.height))
    throw InputError("--objects: too few disks for this density (a disk would not fit on the table)");
  const std::vector<double> radii(n, r);
  const auto start = arrangementWithin(def.table, radii, def.separation, rng, def.termination);
  if (!start) return std::nullopt;
  const auto goal = arrangementWithin(def.table, radii, def.separation, rng, def.termination);
  if (!goal) return std::nullopt;

  InstanceDef inst;
  inst.name = def.name;
  inst.table = def.table;
  inst.robot.type = def.robot;
  inst.robot.start = def.robot_start.value_or(Vec2(def.table.width / 2, 0.0));
  inst.robot.reach = def.reach;
  inst.manipulation_cost = def.manipulation_cost;
  for (int i = 0; i < n; ++i) inst.disks.push_back(Disk{i, r, (*start)[i], (*goal)[i]});
  return Instance::create(std::move(inst));
}

Instance generateInstance(const GeneratorDef& def, Rng& rng) {
  std::optional<Instance> inst = generateInstanceWithin(def, rng);
  if (!inst) throw std::logic_error("generateInstance: stopped by def.termination (use generateInstanceWithin)");
  return std::move(*inst);
}

}  // namespace rearrange::tabletop
