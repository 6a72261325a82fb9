// Lower bounds on the travel still to come in ORLA*'s model; see tour_bound.h.
#include "tabletop/tour_bound.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "rearrange/tabletop/geometry.h"

namespace rearrange::tabletop {

double leastAssignment(const std::vector<double>& cost, std::size_t rows, std::size_t cols) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> u(rows + 1, 0), v(cols + 1, 0), least(cols + 1);
  std::vector<std::size_t> match(cols + 1, 0), way(cols + 1, 0);
  std::vector<bool> used(cols + 1);
  for (std::size_t i = 1; i <= rows; ++i) {
    match[0] = i;
    std::size_t j0 = 0;
    std::fill(least.begin(), least.end(), kInf);
    std::fill(used.begin(), used.end(), false);
    do {
      used[j0] = true;
      const std::size_t i0 = match[j0];
      double delta = kInf;
      std::size_t j1 = 0;
      for (std::size_t j = 1; j <= cols; ++j) {
        if (used[j]) continue;
        const double c = cost[(i0 - 1) * cols + (j - 1)] - u[i0] - v[j];
        if (c < least[j]) {
          least[j] = c;
          way[j] = j0;
        }
        if (least[j] < delta) {
          delta = least[j];
          j1 = j;
        }
      }
      for (std::size_t j = 0; j <= cols; ++j) {
        if (used[j]) {
          u[match[j]] += delta;
          v[j] -= delta;
        } else {
          least[j] -= delta;
        }
      }
      j0 = j1;
    } while (match[j0] != 0);
    do {
      const std::size_t j1 = way[j0];
      match[j0] = match[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  double total = 0;
  for (std::size_t j = 1; j <= cols; ++j)
    if (match[j] != 0) total += cost[(match[j] - 1) * cols + (j - 1)];
  return total;
}

// min over b of TC(b, a) + TC(b, c) + TC(b, d), from below: stationary, the Fermat point's sum
// (a vertex when its angle is at least 120 degrees); mobile, half the sum of the three pairwise
// ways and the largest one, which any b exceeds by the triangle inequality.
double threeLegBound(const TravelModel& tc, const Vec2& a, const Vec2& c, const Vec2& d) {
  const double x = tc(c, d), y = tc(a, d), z = tc(a, c);
  const double pairing = std::max({0.5 * (x + y + z), x, y, z});
  if (tc.type() != RobotType::kStationary) return pairing;
  // the Torricelli length: for any b, TC(b, a) + TC(b, c) >= TC(b, d') (Ptolemy, d' the apex of
  // the equilateral triangle on a, c away from d), so the sum is at least |d d'|, with equality
  // at the Fermat point when every angle is below 120 degrees; else the blunt vertex is optimal
  const Vec2 p[3] = {a, c, d};
  for (int v = 0; v < 3; ++v) {
    const Vec2 u = p[(v + 1) % 3] - p[v], w = p[(v + 2) % 3] - p[v];
    if (u.dot(w) <= -0.5 * u.norm() * w.norm()) return std::max(pairing, u.norm() + w.norm());
  }
  const double area = 0.5 * std::abs((c - a).x() * (d - a).y() - (c - a).y() * (d - a).x());
  const double fermat =
      std::sqrt(std::max(0.0, 0.5 * (x * x + y * y + z * z) + 2 * std::sqrt(3.0) * area));
  return std::max(pairing, fermat - 1e-12 * (1 + fermat));
}

double fourLegBound(const TravelModel& tc, const Vec2& a, const Vec2& c, const Vec2& d,
                    const Vec2& e) {
  const Vec2 p[4] = {a, c, d, e};
  auto sum = [&](const Vec2& b) {
    double t = 0;
    for (const Vec2& q : p) t += tc(b, q);
    return t;
  };
  if (tc.type() != RobotType::kStationary)
    return std::max({tc(a, c) + tc(d, e), tc(a, d) + tc(c, e), tc(a, e) + tc(c, d)});
  // the sum of distances is convex, and its minimiser is a point (a vertex of the four points'
  // hull when one lies inside the triangle of the others) or the crossing of the diagonals of
  // their convex quadrilateral; every candidate is a point, so the least candidate is the least
  double best = std::numeric_limits<double>::infinity();
  for (const Vec2& q : p) best = std::min(best, sum(q));
  auto cross = [](const Vec2& u, const Vec2& v) { return u.x() * v.y() - u.y() * v.x(); };
  const int pairs[3][4] = {{0, 1, 2, 3}, {0, 2, 1, 3}, {0, 3, 1, 2}};
  for (const auto& q : pairs) {
    const Vec2 r = p[q[1]] - p[q[0]], s = p[q[3]] - p[q[2]];
    const double den = cross(r, s);
    if (std::abs(den) < 1e-15) continue;
    const double t = cross(p[q[2]] - p[q[0]], s) / den, u = cross(p[q[2]] - p[q[0]], r) / den;
    if (t >= 0 && t <= 1 && u >= 0 && u <= 1) best = std::min(best, sum(p[q[0]] + t * r));
  }
  // the crossing is computed in floating point: never above the largest pairing, which bounds
  // the least sum from below exactly
  const double pairing = std::max({tc(a, c) + tc(d, e), tc(a, d) + tc(c, e), tc(a, e) + tc(c, d)});
  return std::max(pairing, best - 1e-12 * (1 + best));
}

// Why it holds. Every completion is one walk of the robot from where it stands through the pick
// and place of every move left, in an order the model allows: an object at its start goes to its
// goal when no object at its start covers the goal, and to a buffer otherwise; an object in a
// buffer goes to its goal once no object at its start covers it. The order alone fixes which
// objects are buffered. Take a buffer b_k of an object at its start now: it is entered after s_k
// and left before the next pick p (s_k -> b_k -> p), and entered again after some place x and
// left for g_k (x -> b_k -> g_k). TC is a metric (Euclidean, or the way around the table's edge),
// so these four legs cost at least TC(s_k, p) + TC(x, g_k): the robot may as well stand at s_k
// after the first visit and go from x to g_k at the second. For an object in a buffer now, the
// carry b_j -> g_j is the caller's and x -> b_j is dropped (>= 0), so reaching g_j costs nothing
// here. A robot standing at a buffer (unknown) reaches the first pick for nothing for the same
// reason. Each completion thus costs at least the shortcut walk of its own order, and the least
// shortcut walk over every order the model allows is a lower bound; the recursion below is that
// least walk, over the same rules, by the objects left.
ShortcutTourBound::ShortcutTourBound(const Instance& instance, const TravelModel& tc)
    : inst_(instance), tc_(tc), n_(instance.size()), blockers_(instance.size(), 0) {
  for (std::size_t k = 0; k < n_ && n_ <= kMaxObjects; ++k)
    for (std::size_t j = 0; j < n_; ++j)
      if (j != k &&
          disksCollide(inst_.disk(k).goal, inst_.radius(k), inst_.disk(j).start, inst_.radius(j)))
        blockers_[k] |= 1u << j;
}

Vec2 ShortcutTourBound::location(std::size_t at) const {
  if (at < n_) return inst_.disk(at).goal;
  if (at < 2 * n_) return inst_.disk(at - n_).start;
  return inst_.robot().start;
}

double ShortcutTourBound::operator()(std::size_t robot, std::uint32_t at_start,
                                     std::uint32_t buffered) {
  return solve(robot, at_start, 0, buffered);
}

// started: objects whose start the walk has left for a buffer (their goal is still to come);
// buffered: objects in a buffer at the queried state (their goal is reached for nothing)
double ShortcutTourBound::solve(std::size_t robot, std::uint32_t at_start, std::uint32_t started,
                                std::uint32_t buffered) {
  if ((at_start | started | buffered) == 0) return 0;
  const std::uint64_t key = static_cast<std::uint64_t>(robot) |
                            static_cast<std::uint64_t>(at_start) << 6 |
                            static_cast<std::uint64_t>(started) << (6 + n_) |
                            static_cast<std::uint64_t>(buffered) << (6 + 2 * n_);
  if (const auto it = memo_.find(key); it != memo_.end()) return it->second;
  const bool anywhere = robot == atBuffer();
  const Vec2 here = anywhere ? Vec2::Zero() : location(robot);
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < n_; ++k) {
    const std::uint32_t bit = 1u << k;
    const bool covered = (at_start & blockers_[k]) != 0;
    if (at_start & bit) {
      const Vec2 s = inst_.disk(k).start;
      const double reach = anywhere ? 0.0 : tc_(here, s);
      if (reach >= best) continue;
      const double rest =
          covered ? solve(n_ + k, at_start & ~bit, started | bit, buffered)
                  : tc_(s, inst_.disk(k).goal) + solve(k, at_start & ~bit, started, buffered);
      best = std::min(best, reach + rest);
    } else if ((started | buffered) & bit) {
      if (covered) continue;  // its goal is not free yet
      const double reach = (buffered & bit) || anywhere ? 0.0 : tc_(here, inst_.disk(k).goal);
      if (reach >= best) continue;
      best = std::min(best, reach + solve(k, at_start, started & ~bit, buffered & ~bit));
    }
  }
  memo_.emplace(key, best);
  return best;
}

}  // namespace rearrange::tabletop
