// Buffer-pose minimiser and STRAP's plan refinement (Algorithm 1); see strap_refine.h.
#include "tabletop/strap_refine.h"

#include <algorithm>
#include <cmath>

namespace rearrange::tabletop {
namespace {

double anchorCost(const TravelModel& tc, const Vec2& p, const std::vector<Vec2>& anchors) {
  double c = 0;
  for (const Vec2& a : anchors) c += tc(p, a);
  return c;
}

Vec2 clampToTable(const Table& t, double r, const Vec2& p) {
  return Vec2(std::clamp(p.x(), r, t.width - r), std::clamp(p.y(), r, t.height - r));
}

}  // namespace

std::optional<Vec2> minimiseBufferPose(const Table& table, const TravelModel& tc, double r,
                                       const std::vector<Circle>& obstacles,
                                       const std::vector<Vec2>& anchors,
                                       const std::optional<Vec2>& incumbent,
                                       const BufferSearchParams& params, Rng& rng) {
  auto feasible = [&](const Vec2& p) {
    return diskOnTable(table, p, r) && !collidesWithAny(p, r, obstacles);
  };
  std::optional<Vec2> best;
  double best_cost = 0;
  auto consider = [&](const Vec2& p) {
    if (!feasible(p)) return;
    const double c = anchorCost(tc, p, anchors);
    if (!best || c < best_cost) {
      best = p;
      best_cost = c;
    }
  };
  if (incumbent) consider(*incumbent);
  const double half = 4.0 * r;
  for (int s = 0; s < params.samples; ++s) {
    if (s % 2 == 0 || anchors.empty()) {
      consider(sampleOnTable(table, r, rng));
      continue;
    }
    // near a random convex combination of the anchors, where the optimum tends to be
    Vec2 centre(0, 0);
    double wsum = 0;
    for (const Vec2& a : anchors) {
      const double w = uniform01(rng) + 1e-9;
      centre += w * a;
      wsum += w;
    }
    centre /= wsum;
    const Vec2 p(centre.x() + uniformReal(rng, -half, half), centre.y() + uniformReal(rng, -half, half));
    consider(clampToTable(table, r, p));
  }
  if (!best) return best;
  // compass search from the best candidate
  static const double kDirs[8][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1},
                                     {0.7071067811865476, 0.7071067811865476},
                                     {-0.7071067811865476, 0.7071067811865476},
                                     {0.7071067811865476, -0.7071067811865476},
                                     {-0.7071067811865476, -0.7071067811865476}};
  for (double step = 2.0 * r; step >= r / 64.0;) {
    bool improved = false;
    for (const auto& d : kDirs) {
      const Vec2 p = clampToTable(table, r, Vec2(best->x() + step * d[0], best->y() + step * d[1]));
      if (!feasible(p)) continue;
      const double c = anchorCost(tc, p, anchors);
      if (c < best_cost - 1e-15) {
        best = p;
        best_cost = c;
        improved = true;
      }
    }
    if (!improved) step *= 0.5;
  }
  return best;
}

RefineStats refinePlan(const Instance& instance, std::vector<Action>& actions,
                       const RefineParams& params, Rng& rng, const Termination& stop) {
  RefineStats stats;
  const std::size_t n = instance.size();
  const std::size_t m = actions.size();
  const TravelModel tc(instance);
  std::vector<int> index(m);
  for (std::size_t i = 0; i < m; ++i) index[i] = instance.indexOf(actions[i].object);
  const Arrangement start = instance.startArrangement();

  Arrangement before(n);
  std::vector<Circle> obstacles;
  std::vector<Vec2> anchors;
  std::vector<long> last(n);
  double cost = planCost(instance, actions).total;
  for (int pass = 0; pass < params.max_passes; ++pass) {
    ++stats.passes;
    std::fill(last.begin(), last.end(), -1);
    for (std::size_t i = 0; i < m; ++i) {
      if (stop.shouldStopNow()) return stats;
      const int k = index[i];
      const long t = last[k];
      last[k] = static_cast<long>(i);
      // an object moved again was in a buffer, unless it had reached its goal
      if (t < 0 || samePose(actions[t].place, instance.disk(k).goal)) continue;
      // the arrangement before action t, in the plan as modified so far
      before = start;
      for (long a = 0; a < t; ++a) before[index[a]] = actions[a].place;
      obstacles.clear();
      for (std::size_t j = 0; j < n; ++j)
        if (static_cast<int>(j) != k) obstacles.push_back({before[j], instance.radius(j)});
      for (std::size_t a = t + 1; a < i; ++a) obstacles.push_back({actions[a].place, instance.radius(index[a])});
      anchors.clear();
      anchors.push_back(actions[t].pick);
      if (static_cast<std::size_t>(t) + 1 < i) {
        anchors.push_back(actions[t + 1].pick);
        anchors.push_back(actions[i - 1].place);
      }
      anchors.push_back(actions[i].place);
      const Vec2 old = actions[t].place;
      const std::optional<Vec2> p = minimiseBufferPose(instance.table(), tc, instance.radius(k),
                                                       obstacles, anchors, old, params.buffer, rng);
      if (p && anchorCost(tc, *p, anchors) < anchorCost(tc, old, anchors) - 1e-15) {
        actions[t].place = *p;
        actions[i].pick = *p;
        ++stats.moved_buffers;
      }
    }
    const double now = planCost(instance, actions).total;
    if (!(now < cost - 1e-12 * std::max(1.0, cost))) break;
    cost = now;
  }
  return stats;
}

}  // namespace rearrange::tabletop
