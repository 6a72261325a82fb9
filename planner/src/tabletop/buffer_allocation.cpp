// Exact buffer allocation by spatial branch and bound; see buffer_allocation.h.
#include "tabletop/buffer_allocation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <queue>

#include "rearrange/tabletop/cost.h"

namespace rearrange::tabletop {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Box {
  double lo[2], hi[2];
  double extent() const { return std::max(hi[0] - lo[0], hi[1] - lo[1]); }
  Vec2 centre() const { return Vec2(0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1])); }
};

// Arc [lo, hi] of perimeter coordinates, lo <= hi.
struct Arc {
  double lo, hi;
};

// One set of buffers coupled by links or by overlapping occupancy, solved jointly.
class CoupledSet {
 public:
  CoupledSet(const AllocationProblem& p, std::vector<int> members, const AllocationParams& params)
      : p_(p), members_(std::move(members)), params_(params), tc_(p.robot, p.table) {
    const std::size_t m = members_.size();
    std::vector<int> local(p.buffers.size(), -1);
    for (std::size_t i = 0; i < m; ++i) local[members_[i]] = static_cast<int>(i);
    for (const auto& [a, b] : p.links)
      if (local[a] >= 0) links_.emplace_back(local[a], local[b]);
    for (const auto& [a, b] : p.disjoint)
      if (local[a] >= 0 && local[b] >= 0) disjoint_.emplace_back(local[a], local[b]);
    perimeter_ = p.table.perimeter();
    mobile_ = p.robot == RobotType::kMobile;
    if (mobile_)
      for (int k : members_) {
        std::vector<double> s;
        for (const Vec2& a : p.buffers[k].anchors)
          s.push_back(perimeterCoordinate(p.table, closestBoundaryPoint(p.table, a)));
        anchor_s_.push_back(std::move(s));
      }
    min_extent_ = 1e-9 * (p.table.width + p.table.height);
    // stationary: an anchor inside an obstacle's reach is at least the way out of it away
    for (int k : members_) {
      std::vector<double> out;
      for (const Vec2& a : p.buffers[k].anchors) {
        double least = 0;
        for (const Circle& o : p.buffers[k].obstacles)
          least = std::max(least, p.buffers[k].radius + o.radius - kContactTolerance - (a - o.centre).norm());
        out.push_back(least);
      }
      anchor_floor_.push_back(std::move(out));
    }
  }

  // Fills the members' poses in `out` and returns this set's part of the result.
  AllocationResult solve(std::vector<Vec2>& out);

 private:
  const AllocationBuffer& buf(std::size_t i) const { return p_.buffers[members_[i]]; }
  double cost(const std::vector<Vec2>& b) const;
  double lowerBound(const std::vector<Box>& boxes) const;
  bool provenInfeasible(const std::vector<Box>& boxes) const;
  bool tighten(std::vector<Box>& boxes) const;
  bool candidate(const std::vector<Box>& boxes, std::vector<Vec2>& pts) const;
  bool placeAlongNormal(std::size_t i, std::vector<Vec2>& pts) const;
  // The longer side, except that a mobile box on one side of the table is split along that
  // side first: the travel depends on that coordinate only, the other matters for feasibility.
  int splitAxis(const Box& b) const {
    double w = b.hi[0] - b.lo[0], h = b.hi[1] - b.lo[1];
    if (mobile_) {
      Arc arcs[4];
      const int n = arcsOf(b, arcs);
      bool along_x = n > 0, along_y = n > 0;
      const double W = p_.table.width;
      for (int a = 0; a < n; ++a) {
        const bool vertical_side = arcs[a].lo >= W && arcs[a].hi <= W + p_.table.height;
        const bool left_side = arcs[a].lo >= 2 * W + p_.table.height;
        if (vertical_side || left_side) along_x = false;
        else along_y = false;
      }
      if (along_x) w *= kAlongSide;
      if (along_y) h *= kAlongSide;
    }
    return w >= h ? 0 : 1;
  }
  static constexpr double kAlongSide = 4.0;
  int arcsOf(const Box& b, Arc* arcs) const;
  double leastOnArc(const std::vector<double>& anchors, const Arc& arc) const;
  double circ(double a, double b) const {
    const double d = std::fabs(a - b);
    return std::min(d, perimeter_ - d);
  }

  const AllocationProblem& p_;
  std::vector<int> members_;
  AllocationParams params_;
  TravelModel tc_;
  std::vector<std::pair<int, int>> links_, disjoint_;
  std::vector<std::vector<double>> anchor_s_;  // mobile: anchors' perimeter coordinates
  std::vector<std::vector<double>> anchor_floor_;  // least distance of any feasible point
  double perimeter_ = 0, min_extent_ = 0;
  bool mobile_ = false;
};

double CoupledSet::cost(const std::vector<Vec2>& b) const {
  double c = 0;
  for (std::size_t i = 0; i < members_.size(); ++i)
    for (const Vec2& a : buf(i).anchors) c += tc_(b[i], a);
  for (const auto& [i, j] : links_) c += tc_(b[i], b[j]);
  return c;
}

// The perimeter arcs that points of the box may project onto: a side is possible when no other
// side is strictly nearer at every point of the box (each difference of distances is linear, so
// its least value is at a corner), and the box's extent along it bounds the projection.
int CoupledSet::arcsOf(const Box& b, Arc* arcs) const {
  const double W = p_.table.width, H = p_.table.height;
  // distance to side s at (x, y): bottom y, right W - x, top H - y, left x
  auto minDiff = [&](int s, int t) {
    double best = kInf;
    for (double x : {b.lo[0], b.hi[0]})
      for (double y : {b.lo[1], b.hi[1]}) {
        const double d[4] = {y, W - x, H - y, x};
        best = std::min(best, d[s] - d[t]);
      }
    return best;
  };
  int n = 0;
  for (int s = 0; s < 4; ++s) {
    bool possible = true;
    for (int t = 0; t < 4 && possible; ++t)
      if (t != s && minDiff(s, t) > 0) possible = false;
    if (!possible) continue;
    switch (s) {
      case 0: arcs[n++] = {b.lo[0], b.hi[0]}; break;
      case 1: arcs[n++] = {W + b.lo[1], W + b.hi[1]}; break;
      case 2: arcs[n++] = {2 * W + H - b.hi[0], 2 * W + H - b.lo[0]}; break;
      default: arcs[n++] = {2 * W + 2 * H - b.hi[1], 2 * W + 2 * H - b.lo[1]}; break;
    }
  }
  return n;
}

// sum_j circ(s, anchors_j) is piecewise linear in s with breakpoints at the anchors and their
// antipodes: its least value over the arc is at an end or at a breakpoint inside (exact, so a
// flat optimum is pruned at once).
double CoupledSet::leastOnArc(const std::vector<double>& anchors, const Arc& arc) const {
  auto value = [&](double s) {
    double v = 0;
    for (double a : anchors) v += circ(s, a);
    return v;
  };
  double best = std::min(value(arc.lo), value(arc.hi));
  for (double a : anchors)
    for (double b : {a, a + 0.5 * perimeter_, a - 0.5 * perimeter_})
      if (b > arc.lo && b < arc.hi) best = std::min(best, value(b));
  return best;
}

double CoupledSet::lowerBound(const std::vector<Box>& boxes) const {
  const std::size_t m = members_.size();
  double bound = 0;
  if (mobile_) {
    // a point projects onto one side, so the bound takes one arc per buffer jointly: the least,
    // over the choices of arcs, of the anchors' and the links' arc distances (a separable bound
    // would let a box on a diagonal take each anchor's side at once and never tighten)
    std::vector<Arc> arcs(4 * m);
    std::vector<double> anchor_part(4 * m);
    std::vector<int> count(m);
    for (std::size_t i = 0; i < m; ++i) {
      count[i] = arcsOf(boxes[i], &arcs[4 * i]);
      for (int a = 0; a < count[i]; ++a) anchor_part[4 * i + a] = leastOnArc(anchor_s_[i], arcs[4 * i + a]);
    }
    auto arcToArc = [&](const Arc& u, const Arc& v) {
      if (u.lo <= v.hi && v.lo <= u.hi) return 0.0;
      return std::min({circ(u.lo, v.lo), circ(u.lo, v.hi), circ(u.hi, v.lo), circ(u.hi, v.hi)});
    };
    std::vector<int> choice(m, 0);
    double best = kInf;
    // Where no term's concave kink (an anchor's antipode, or the links' s_i - s_j = P/2 mod P)
    // lies inside the chosen arcs, the travel is convex in the arcs' coordinates and its
    // linearisation at their middles bounds it; this makes the bound exact on a flat optimum.
    // Two buffers: the travel is piecewise linear on the product of their arcs, its pieces cut
    // by s_0 = anchor breakpoints, s_1 = anchor breakpoints and s_0 - s_1 = k P / 2, so its
    // least value is at a vertex of that arrangement: enumerated, the bound is exact.
    auto exactPair = [&]() -> double {
      const Arc &a0 = arcs[choice[0]], &a1 = arcs[4 + choice[1]];
      auto cuts = [&](const Arc& arc, const std::vector<double>& anchors, std::vector<double>& out) {
        out = {arc.lo, arc.hi};
        for (double a : anchors)
          for (double b : {a, a + 0.5 * perimeter_, a - 0.5 * perimeter_})
            if (b > arc.lo && b < arc.hi) out.push_back(b);
      };
      std::vector<double> c0, c1;
      cuts(a0, anchor_s_[0], c0);
      cuts(a1, anchor_s_[1], c1);
      auto value = [&](double s0, double s1) {
        double v = 0;
        for (double a : anchor_s_[0]) v += circ(s0, a);
        for (double a : anchor_s_[1]) v += circ(s1, a);
        for (std::size_t l = 0; l < links_.size(); ++l) v += circ(s0, s1);
        return v;
      };
      double least = kInf;
      for (double s0 : c0)
        for (double s1 : c1) least = std::min(least, value(s0, s1));
      if (!links_.empty())
        for (double k = -2; k <= 2; k += 1) {
          const double d = 0.5 * k * perimeter_;
          for (double s0 : c0)
            if (s0 - d >= a1.lo && s0 - d <= a1.hi) least = std::min(least, value(s0, s0 - d));
          for (double s1 : c1)
            if (s1 + d >= a0.lo && s1 + d <= a0.hi) least = std::min(least, value(s1 + d, s1));
        }
      return least;
    };
    std::vector<double> grad(m);
    auto wrap = [&](double d) {
      d = std::fmod(d, perimeter_);
      if (d > 0.5 * perimeter_) d -= perimeter_;
      if (d <= -0.5 * perimeter_) d += perimeter_;
      return d;
    };
    auto sign = [](double d) { return d > 0 ? 1.0 : (d < 0 ? -1.0 : 0.0); };
    auto linearised = [&]() -> double {
      double value = 0;
      std::fill(grad.begin(), grad.end(), 0.0);
      for (std::size_t i = 0; i < m; ++i) {
        const Arc& arc = arcs[4 * i + choice[i]];
        const double mid = 0.5 * (arc.lo + arc.hi);
        for (double a : anchor_s_[i]) {
          const double anti = std::fmod(a + 0.5 * perimeter_, perimeter_);
          if (anti > arc.lo && anti < arc.hi) return -kInf;
          const double d = wrap(mid - a);
          value += std::fabs(d);
          grad[i] += sign(d);
        }
      }
      for (const auto& [u, v] : links_) {
        const Arc &au = arcs[4 * u + choice[u]], &av = arcs[4 * v + choice[v]];
        const double lo = au.lo - av.hi, hi = au.hi - av.lo;
        for (double k : {-1.5, -0.5, 0.5, 1.5})
          if (k * perimeter_ > lo && k * perimeter_ < hi) return -kInf;
        const double d = wrap(0.5 * (au.lo + au.hi) - 0.5 * (av.lo + av.hi));
        value += std::fabs(d);
        grad[u] += sign(d);
        grad[v] -= sign(d);
      }
      for (std::size_t i = 0; i < m; ++i) {
        const Arc& arc = arcs[4 * i + choice[i]];
        value -= 0.5 * std::fabs(grad[i]) * (arc.hi - arc.lo);
      }
      return value;
    };
    // depth-first over the choices; links count once both ends are chosen
    auto choose = [&](auto&& self, std::size_t i, double sum) -> void {
      if (sum >= best) return;
      if (i == m) {
        best = std::min(best, std::max(sum, m == 2 ? exactPair() : linearised()));
        return;
      }
      for (int a = 0; a < count[i]; ++a) {
        choice[i] = a;
        double add = anchor_part[4 * i + a];
        for (const auto& [u, v] : links_) {
          const std::size_t other = static_cast<std::size_t>(u) == i ? v : (static_cast<std::size_t>(v) == i ? u : m);
          if (other < i) add += arcToArc(arcs[4 * i + a], arcs[4 * other + choice[other]]);
        }
        self(self, i + 1, sum + add);
      }
    };
    choose(choose, 0, 0.0);
    return best;
  }
  // stationary: distances to the boxes ...
  auto gap = [](double lo, double hi, double v) { return v < lo ? lo - v : (v > hi ? v - hi : 0.0); };
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t j = 0; j < buf(i).anchors.size(); ++j) {
      const Vec2& a = buf(i).anchors[j];
      bound += std::max(anchor_floor_[i][j], std::hypot(gap(boxes[i].lo[0], boxes[i].hi[0], a.x()),
                                                        gap(boxes[i].lo[1], boxes[i].hi[1], a.y())));
    }
  for (const auto& [i, j] : links_) {
    const double gx = std::max({0.0, boxes[i].lo[0] - boxes[j].hi[0], boxes[j].lo[0] - boxes[i].hi[0]});
    const double gy = std::max({0.0, boxes[i].lo[1] - boxes[j].hi[1], boxes[j].lo[1] - boxes[i].hi[1]});
    bound += std::hypot(gx, gy);
  }
  // ... and the linearisation of the convex travel at the centres (a subgradient bound)
  std::vector<Vec2> c(m), g(m, Vec2::Zero());
  for (std::size_t i = 0; i < m; ++i) c[i] = boxes[i].centre();
  double fc = 0;
  auto unit = [](const Vec2& d) { const double n = d.norm(); return n > 0 ? Vec2(d / n) : Vec2(Vec2::Zero()); };
  for (std::size_t i = 0; i < m; ++i)
    for (const Vec2& a : buf(i).anchors) {
      fc += (c[i] - a).norm();
      g[i] += unit(c[i] - a);
    }
  for (const auto& [i, j] : links_) {
    fc += (c[i] - c[j]).norm();
    const Vec2 u = unit(c[i] - c[j]);
    g[i] += u;
    g[j] -= u;
  }
  double linear = fc;
  for (std::size_t i = 0; i < m; ++i)
    linear -= 0.5 * (std::fabs(g[i].x()) * (boxes[i].hi[0] - boxes[i].lo[0]) +
                     std::fabs(g[i].y()) * (boxes[i].hi[1] - boxes[i].lo[1]));
  return std::max(bound, linear);
}

// Shrinks each box to exclude what an obstacle covers of it along a whole side: where both
// corners of a side lie inside an obstacle's reach, so does the side (a disk is convex), and
// the strip between it and the nearer of the rim's two crossings of the adjacent sides is
// covered too (the rim is concave seen from outside). False when a box is covered.
bool CoupledSet::tighten(std::vector<Box>& boxes) const {
  for (std::size_t i = 0; i < members_.size(); ++i) {
    Box& b = boxes[i];
    const double r = buf(i).radius;
    for (const Circle& o : buf(i).obstacles) {
      const double reach = r + o.radius - kContactTolerance;
      if (reach <= 0) continue;
      const double R2 = reach * reach;
      auto inside = [&](double x, double y) {
        const double dx = x - o.centre.x(), dy = y - o.centre.y();
        return dx * dx + dy * dy < R2;
      };
      // half the chord at offset d from the centre
      auto half = [&](double d) { return std::sqrt(std::max(0.0, R2 - d * d)); };
      for (int axis = 0; axis < 2; ++axis) {
        const int other = 1 - axis;
        const double c = o.centre[axis], co = o.centre[other];
        auto corner = [&](double along, double across) {
          return axis == 0 ? inside(along, across) : inside(across, along);
        };
        // the low side along `axis`
        if (corner(b.lo[axis], b.lo[other]) && corner(b.lo[axis], b.hi[other])) {
          const double moved = c + std::min(half(b.lo[other] - co), half(b.hi[other] - co));
          b.lo[axis] = std::max(b.lo[axis], moved);
        }
        if (b.lo[axis] > b.hi[axis]) return false;
        if (corner(b.hi[axis], b.lo[other]) && corner(b.hi[axis], b.hi[other])) {
          const double moved = c - std::min(half(b.lo[other] - co), half(b.hi[other] - co));
          b.hi[axis] = std::min(b.hi[axis], moved);
        }
        if (b.lo[axis] > b.hi[axis]) return false;
      }
    }
  }
  return true;
}

bool CoupledSet::provenInfeasible(const std::vector<Box>& boxes) const {
  auto farthest2 = [](const Box& b, const Vec2& c) {
    const double dx = std::max(std::fabs(b.lo[0] - c.x()), std::fabs(b.hi[0] - c.x()));
    const double dy = std::max(std::fabs(b.lo[1] - c.y()), std::fabs(b.hi[1] - c.y()));
    return dx * dx + dy * dy;
  };
  for (std::size_t i = 0; i < members_.size(); ++i) {
    const double r = buf(i).radius;
    for (const Circle& o : buf(i).obstacles) {
      const double reach = r + o.radius - kContactTolerance;
      if (reach > 0 && farthest2(boxes[i], o.centre) < reach * reach) return true;
    }
  }
  for (const auto& [i, j] : disjoint_) {
    const Box &a = boxes[i], &b = boxes[j];
    const double dx = std::max(a.hi[0] - b.lo[0], b.hi[0] - a.lo[0]);
    const double dy = std::max(a.hi[1] - b.lo[1], b.hi[1] - a.lo[1]);
    const double reach = buf(i).radius + buf(j).radius - kContactTolerance;
    if (dx * dx + dy * dy < reach * reach) return true;
  }
  return false;
}

// Box centres, each pushed out of the obstacles it hits onto their rims (a few rounds) and kept
// on the table; true when the result is a feasible allocation.
bool CoupledSet::candidate(const std::vector<Box>& boxes, std::vector<Vec2>& pts) const {
  const std::size_t m = members_.size();
  pts.resize(m);
  const Table& t = p_.table;
  for (std::size_t i = 0; i < m; ++i) {
    const double r = buf(i).radius;
    Vec2 q = boxes[i].centre();
    bool clear = false;
    for (int round = 0; round < 4 && !clear; ++round) {
      clear = true;
      for (const Circle& o : buf(i).obstacles) {
        if (!disksCollide(q, r, o.centre, o.radius)) continue;
        clear = false;
        const Vec2 d = q - o.centre;
        const double n = d.norm();
        q = o.centre + (n > 0 ? Vec2(d / n) : Vec2(1, 0)) * (r + o.radius);
        q.x() = std::clamp(q.x(), r, t.width - r);
        q.y() = std::clamp(q.y(), r, t.height - r);
      }
    }
    pts[i] = q;
    if (mobile_ && !placeAlongNormal(i, pts)) return false;
    if (collidesWithAny(pts[i], r, buf(i).obstacles)) return false;
  }
  for (const auto& [i, j] : disjoint_)
    if (disksCollide(pts[i], buf(i).radius, pts[j], buf(j).radius)) return false;
  return true;
}

// A mobile base's travel depends only on the side point a location projects onto, so a blocked
// candidate may slide along its side's normal at no cost: the free point of that normal (clear
// of the obstacles and of the buffers placed before it) nearest to where it was.
bool CoupledSet::placeAlongNormal(std::size_t i, std::vector<Vec2>& pts) const {
  const double r = buf(i).radius;
  auto clear = [&](const Vec2& q) {
    if (collidesWithAny(q, r, buf(i).obstacles)) return false;
    for (const auto& [u, v] : disjoint_) {
      const std::size_t other = static_cast<std::size_t>(u) == i ? v : (static_cast<std::size_t>(v) == i ? u : i);
      if (other < i && disksCollide(q, r, pts[other], buf(other).radius)) return false;
    }
    return true;
  };
  const Vec2 q = pts[i];
  if (clear(q)) return true;
  const Table& t = p_.table;
  const Vec2 b = closestBoundaryPoint(t, q);
  const double depth_now = (q - b).norm();
  const Vec2 inward = depth_now > 0 ? Vec2((q - b) / depth_now)
                                    : Vec2(b.y() <= 0 ? Vec2(0, 1) : b.x() >= t.width ? Vec2(-1, 0) : b.y() >= t.height ? Vec2(0, -1) : Vec2(1, 0));
  // the normal stays on the side while it is no farther from the side than from the others
  const double limit = 0.5 * std::min(t.width, t.height);
  constexpr int kSteps = 48;
  double best = kInf;
  Vec2 chosen = q;
  for (int s = 0; s <= kSteps; ++s) {
    const double depth = r + (limit - r) * s / kSteps;
    const Vec2 c = b + inward * depth;
    if (!diskOnTable(t, c, r) || !samePose(closestBoundaryPoint(t, c), b)) continue;
    if (std::fabs(depth - depth_now) < best && clear(c)) {
      best = std::fabs(depth - depth_now);
      chosen = c;
    }
  }
  pts[i] = chosen;
  return best < kInf;
}

struct Node {
  double bound;
  std::size_t index;  // into the box store
  bool operator>(const Node& o) const { return bound > o.bound; }
};

AllocationResult CoupledSet::solve(std::vector<Vec2>& out) {
  const std::size_t m = members_.size();
  AllocationResult res;
  std::vector<std::vector<Box>> store;
  std::priority_queue<Node, std::vector<Node>, std::greater<Node>> open;
  std::vector<Box> root(m);
  for (std::size_t i = 0; i < m; ++i) {
    const double r = buf(i).radius;
    root[i] = Box{{r, r}, {p_.table.width - r, p_.table.height - r}};
    if (root[i].lo[0] > root[i].hi[0] || root[i].lo[1] > root[i].hi[1]) {
      res.status = AllocationStatus::kInfeasible;  // the disk does not fit on the table
      return res;
    }
  }
  double best = kInf;
  std::vector<Vec2> best_pts, pts;
  if (p_.incumbent.size() == p_.buffers.size()) {
    pts.resize(m);
    bool feasible = true;
    for (std::size_t i = 0; i < m; ++i) {
      pts[i] = p_.incumbent[members_[i]];
      feasible = feasible && diskOnTable(p_.table, pts[i], buf(i).radius) &&
                 !collidesWithAny(pts[i], buf(i).radius, buf(i).obstacles);
    }
    for (const auto& [i, j] : disjoint_)
      feasible = feasible && !disksCollide(pts[i], buf(i).radius, pts[j], buf(j).radius);
    if (feasible) {
      best = cost(pts);
      best_pts = pts;
    }
  }
  // least bound of what was set aside unproven (boxes too small to split) or cut by the budget
  double floor = kInf;
  bool unresolved = false;
  auto consider = [&](std::vector<Box>&& boxes) {
    ++res.nodes;
    if (!tighten(boxes) || provenInfeasible(boxes)) return;
    const double lb = lowerBound(boxes);
    if (candidate(boxes, pts)) {
      const double c = cost(pts);
      if (c < best) {
        best = c;
        best_pts = pts;
      }
    }
    if (lb >= best - params_.gap || lb >= params_.cutoff) {
      floor = std::min(floor, lb);
      return;
    }
    store.push_back(std::move(boxes));
    open.push({lb, store.size() - 1});
  };
  consider(std::move(root));
  std::size_t splits = 0;
  while (!open.empty()) {
    const Node top = open.top();
    if (top.bound >= best - params_.gap || top.bound >= params_.cutoff) break;
    if (res.nodes >= params_.max_nodes) break;
    if ((++splits & 127) == 0 && params_.termination && params_.termination->shouldStopNow()) break;
    open.pop();
    std::vector<Box> boxes = std::move(store[top.index]);
    // split the largest box across its longer side
    std::size_t k = 0;
    for (std::size_t i = 1; i < m; ++i)
      if (boxes[i].extent() > boxes[k].extent()) k = i;
    if (boxes[k].extent() < min_extent_) {
      unresolved = true;
      floor = std::min(floor, top.bound);
      continue;
    }
    const int axis = splitAxis(boxes[k]);
    const double mid = 0.5 * (boxes[k].lo[axis] + boxes[k].hi[axis]);
    std::vector<Box> other = boxes;
    boxes[k].hi[axis] = mid;
    other[k].lo[axis] = mid;
    consider(std::move(boxes));
    consider(std::move(other));
  }
  if (!open.empty()) floor = std::min(floor, open.top().bound);
  if (best >= params_.cutoff && floor >= params_.cutoff &&
      !(floor == kInf && best == kInf && !unresolved)) {
    res.lower_bound = floor;
    res.status = AllocationStatus::kAboveCutoff;
  } else if (best < kInf) {
    res.cost = best;
    res.lower_bound = std::min(floor, best);
    res.status = best - res.lower_bound <= params_.gap ? AllocationStatus::kOptimal : AllocationStatus::kFeasible;
    for (std::size_t i = 0; i < m; ++i) out[members_[i]] = best_pts[i];
  } else {
    res.lower_bound = floor;
    res.status = open.empty() && !unresolved ? AllocationStatus::kInfeasible : AllocationStatus::kUnresolved;
  }
  return res;
}

}  // namespace

AllocationResult allocateBuffers(const AllocationProblem& problem, const AllocationParams& params) {
  const std::size_t m = problem.buffers.size();
  // Sets of buffers solved jointly. Links couple the travel, so they always join; buffers
  // occupied at the same time only constrain each other, so they start apart and are joined
  // only when their separate optima overlap: dropping a constraint relaxes the problem, and a
  // relaxed optimum that satisfies it is the optimum (a joint branch and bound over separable
  // travel would refine the product of the boxes instead of each box).
  std::vector<int> parent(m);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (const auto& [a, b] : problem.links) parent[find(a)] = find(b);

  // every set gets the same share of the gap, so the sum stays within it however sets join
  AllocationParams share = params;
  if (m > 1) share.gap = params.gap / static_cast<double>(m);
  AllocationResult total;
  total.poses.assign(m, Vec2::Zero());
  std::vector<AllocationResult> solved(m);  // by set root
  std::vector<bool> fresh(m, true);         // the set must be solved (again)
  for (;;) {
    for (std::size_t k = 0; k < m; ++k) {
      const int root = find(static_cast<int>(k));
      if (root != static_cast<int>(k) || !fresh[k]) continue;
      // the sets already solved take their bounds out of the cutoff
      double others = 0;
      for (std::size_t j = 0; j < m; ++j)
        if (j != k && find(static_cast<int>(j)) == static_cast<int>(j) && !fresh[j])
          others += solved[j].lower_bound;
      share.cutoff = params.cutoff - others;
      std::vector<int> members;
      for (std::size_t j = 0; j < m; ++j)
        if (find(static_cast<int>(j)) == root) members.push_back(static_cast<int>(j));
      CoupledSet set(problem, std::move(members), share);
      const AllocationResult r = set.solve(total.poses);
      total.nodes += r.nodes;
      solved[k] = r;
      fresh[k] = false;
      if (r.status == AllocationStatus::kInfeasible || r.status == AllocationStatus::kUnresolved ||
          r.status == AllocationStatus::kAboveCutoff) {
        // a relaxation with no allocation (or none found, or none below the cutoff) says the
        // same of the whole problem
        total.status = r.status;
        total.lower_bound = r.lower_bound + others;
        total.poses.clear();
        return total;
      }
    }
    std::vector<int> joined;
    for (const auto& [a, b] : problem.disjoint) {
      const int ra = find(a), rb = find(b);
      if (ra == rb || !disksCollide(total.poses[a], problem.buffers[a].radius, total.poses[b],
                                    problem.buffers[b].radius))
        continue;
      parent[ra] = rb;
      joined.push_back(rb);
    }
    if (joined.empty()) break;
    for (int r : joined) fresh[find(r)] = true;
  }
  total.status = AllocationStatus::kOptimal;
  for (std::size_t k = 0; k < m; ++k) {
    if (find(static_cast<int>(k)) != static_cast<int>(k)) continue;
    total.cost += solved[k].cost;
    total.lower_bound += solved[k].lower_bound;
    if (solved[k].status == AllocationStatus::kFeasible) total.status = AllocationStatus::kFeasible;
  }
  return total;
}

}  // namespace rearrange::tabletop
