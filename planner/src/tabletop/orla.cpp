// ORLA*: lazy A* over S/G/B object statuses; see orla.h.
#include "rearrange/tabletop/orla.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <unordered_map>
#include <utility>

#include "rearrange/common/input_error.h"
#include "rearrange/tabletop/cost.h"
#include "rearrange/tabletop/trlb.h"
#include "tabletop/buffer_allocation.h"
#include "tabletop/strap_open_list.h"
#include "tabletop/strap_refine.h"
#include "tabletop/tour_bound.h"

namespace rearrange::tabletop {
namespace {

enum Status : std::uint8_t { kStart = 0, kGoal = 1, kBuffer = 2 };

struct OrlaOptions {
  bool goal_attempt = false;
  std::int64_t goal_attempt_iterations = 20;
  bool goal_attempt_improved = true;  // ours: TrlbOptions{}; false: TrlbOptions::paper()
  bool exact = false;                   // allocation=exact: optimal within the model
  int buffer_samples = 64;              // allocation=sampled
  double allocation_gap = 1e-5;        // relative to the table's half perimeter
  std::size_t allocation_nodes = 200000;  // branch-and-bound boxes per coupled set of buffers
  std::size_t max_open = 500000;
  std::size_t max_closed = 2000000;
};

struct Node {
  std::int32_t parent = -1;
  std::int32_t object = -1;  // moved object; -1 at the root
  std::uint8_t from = kStart;  // its previous status
  std::uint8_t to = kStart;    // its new status
  bool closed = false;
  bool dead = false;
  std::int32_t buffers = 0;  // objects in a buffer; 0: deterministic state
  std::int32_t away = 0;     // objects not at their goal
  double g = 0;     // DS: the cost of the path with its buffers allocated; NDS: a lower bound
  double g_lo = 0;  // certified lower bound on the cost of any allocation of the path (<= g)
  double h = 0;
  double h_carry = 0;     // h without the empty legs: MC per move left, each start's carry to goal
  Vec2 last_known{0, 0};  // robot's last known waypoint, for the NDS lower bound
  std::uint64_t status_key = 0;  // hash of every object's status
  std::uint64_t key = 0;         // duplicate index: DS the statuses and the robot's place
  std::vector<std::pair<int, Vec2>> segment;  // DS: buffer poses fixed for the segment it closes
};

// One move of a segment, by object index, with its poses once known.
struct SegMove {
  int object;
  Status from, to;
};

// A buffered object of a segment: the action that puts it in its buffer (t) and the one that
// takes it out (i).
struct SegmentBuffer {
  int object;
  std::size_t t, i;
};

// The segment's buffers in the order they are entered; buf_of[object] indexes them (-1: none).
std::vector<SegmentBuffer> segmentBuffers(const std::vector<SegMove>& seg, std::size_t n, std::vector<int>& buf_of) {
  std::vector<SegmentBuffer> bufs;
  buf_of.assign(n, -1);
  for (std::size_t a = 0; a < seg.size(); ++a) {
    const SegMove& s = seg[a];
    if (s.to == kBuffer) {
      buf_of[s.object] = static_cast<int>(bufs.size());
      bufs.push_back({s.object, a, seg.size()});
    } else if (s.from == kBuffer) {
      bufs[buf_of[s.object]].i = a;
    }
  }
  return bufs;
}

class OrlaPlanner : public Planner {
 public:
  explicit OrlaPlanner(OrlaOptions o) : opt_(o) {}
  std::string name() const override { return "orla"; }

 protected:
  SolveStatus doSolve(SolveContext& ctx) override;

 private:
  std::uint64_t statusKey(int k, Status s) const { return deriveSeed(static_cast<std::uint64_t>(k), s); }
  // where the robot stands at a DS: at the goal of the object moved last (-1: its start)
  std::uint64_t robotKey(int object) const { return deriveSeed(static_cast<std::uint64_t>(object + 1), 0x524f424f54ull); }
  std::uint32_t newNode();
  void dropNode(std::uint32_t id);
  // statuses and path (root first) of node id
  void loadPath(std::uint32_t id);
  // fixes the buffers of the segment that ends with `last` applied on top of the loaded path;
  std::uint32_t loadSegment(const SegMove& last);
  AllocationStatus fixSegment(const SegMove& last, double travel_bound, double cutoff, Node& child);
  bool fixSegmentSampled(const SegMove& last, Node& child);
  double segmentTravelBound(const SegMove& last, std::uint32_t& ds);
  double emptyLegBound(int moved, Status moved_to);
  double segmentWalkBound(std::uint32_t ds, bool four_legs);
  // exact: the segment that ends with `last` and its completions by segmentWalkBound into
  // `walk`; true when they cannot beat `best`
  bool walkPrunes(const SegMove& last, double best, bool four_legs, double& walk) {
    const std::uint32_t ds = loadSegment(last);
    walk = segmentWalkBound(ds, four_legs);
    return walk > 0 && nodes_[ds].g_lo + walk >= best;
  }
  void buildActions(std::uint32_t id, std::vector<Action>& out) const;
  Vec2 robotAt(std::uint32_t id) const {
    const Node& nd = nodes_[id];
    return nd.object < 0 ? inst_->robot().start : inst_->disk(nd.object).goal;
  }

  OrlaOptions opt_;
  const Instance* inst_ = nullptr;
  Rng* rng_ = nullptr;
  std::unique_ptr<TravelModel> tc_;
  std::vector<Node> nodes_;
  std::vector<std::uint32_t> free_;
  std::unordered_map<std::uint64_t, std::uint32_t> index_;
  std::vector<std::vector<int>> start_blockers_;  // k -> j whose start overlaps k's goal
  std::vector<Status> root_status_;               // objects already at goal are G
  // scratch
  std::vector<std::uint32_t> path_;
  std::vector<Status> status_;
  std::vector<SegMove> seg_;
  std::vector<Circle> obstacles_;
  std::vector<Vec2> anchors_;
  AllocationProblem alloc_;
  AllocationParams alloc_params_;
  double allocation_nodes_ = 0;
  struct Waypoint {
    int buffer;  // >= 0: a buffer of the segment
    Vec2 at;     // else this location
  };
  std::vector<Waypoint> waypoints_;
  // segmentTravelBound's legs between waypoints (a buffer index, or -1 and a location)
  struct Leg {
    Waypoint u, v;
  };
  std::vector<Leg> legs_;
  std::vector<std::vector<Leg>> level_legs_;  // segmentTravelBound: the legs left at each depth
  std::vector<double> goal_to_start_;         // exact: TC(goal_j, start_k) at j * n + k
  std::vector<std::size_t> picks_, places_;   // emptyLegBound's scratch
  std::vector<double> assignment_cost_;
  // exact, n <= ShortcutTourBound::kMaxObjects: emptyLegBound's walk bound, for states with at
  // most kTourObjects objects away from their goal, until it holds kTourStates states
  static constexpr int kTourObjects = 9;
  static constexpr std::size_t kTourStates = 2000000;
  std::unique_ptr<ShortcutTourBound> tour_;
  std::vector<int> walk_next_pick_;  // segmentWalkBound's scratch
  double goalCarry(std::size_t k) const {
    return (*tc_)(inst_->disk(k).start, inst_->disk(k).goal);
  }
  std::vector<Status> scratch_status_;
  std::vector<Action> actions_;
};

std::uint32_t OrlaPlanner::newNode() { return acquireNode(nodes_, free_); }

void OrlaPlanner::dropNode(std::uint32_t id) { releaseNode(id, nodes_, free_, index_); }

void OrlaPlanner::loadPath(std::uint32_t id) {
  path_.clear();
  for (std::int32_t v = static_cast<std::int32_t>(id); v >= 0; v = nodes_[v].parent)
    path_.push_back(static_cast<std::uint32_t>(v));
  std::reverse(path_.begin(), path_.end());
  status_ = root_status_;
  for (std::uint32_t v : path_)
    if (nodes_[v].object >= 0) status_[nodes_[v].object] = static_cast<Status>(nodes_[v].to);
}

// The segment (the moves after the last DS on the loaded path, then `last`) into seg_; returns
// that DS.
std::uint32_t OrlaPlanner::loadSegment(const SegMove& last) {
  std::size_t begin = path_.size();
  while (begin > 1 && nodes_[path_[begin - 1]].buffers > 0) --begin;
  seg_.clear();
  for (std::size_t p = begin; p < path_.size(); ++p) {
    const Node& nd = nodes_[path_[p]];
    seg_.push_back({nd.object, static_cast<Status>(nd.from), static_cast<Status>(nd.to)});
  }
  seg_.push_back(last);
  return path_[begin - 1];
}

// The segment's buffers are allocated jointly and exactly (buffer_allocation.h): the robot's
// waypoints run from the DS the segment starts at through every pick and place; a pair of
// waypoints with one buffer is an anchor of it, a pair with two is a link.
AllocationStatus OrlaPlanner::fixSegment(const SegMove& last, double travel_bound, double cutoff,
                                         Node& child) {
  const Instance& in = *inst_;
  const std::size_t n = in.size();
  const std::uint32_t ds = loadSegment(last);
  const std::size_t L = seg_.size();

  // buffers: every one is entered and left within the segment
  std::vector<int> buf_of;
  const std::vector<SegmentBuffer> bufs = segmentBuffers(seg_, n, buf_of);
  AllocationProblem& prob = alloc_;
  prob.table = in.table();
  prob.robot = in.robot().type;
  prob.buffers.assign(bufs.size(), AllocationBuffer{});
  prob.links.clear();
  prob.disjoint.clear();
  const TravelModel& tc = *tc_;
  std::vector<Waypoint>& wp = waypoints_;
  wp.clear();
  wp.push_back({-1, robotAt(ds)});
  for (const SegMove& s : seg_) {
    if (s.from == kBuffer) wp.push_back({buf_of[s.object], Vec2::Zero()});
    else wp.push_back({-1, in.disk(s.object).start});
    if (s.to == kBuffer) wp.push_back({buf_of[s.object], Vec2::Zero()});
    else wp.push_back({-1, in.disk(s.object).goal});
  }
  double fixed_travel = 0;
  for (std::size_t w = 1; w < wp.size(); ++w) {
    const Waypoint &u = wp[w - 1], &v = wp[w];
    if (u.buffer < 0 && v.buffer < 0) fixed_travel += tc(u.at, v.at);
    else if (u.buffer < 0) prob.buffers[v.buffer].anchors.push_back(u.at);
    else if (v.buffer < 0) prob.buffers[u.buffer].anchors.push_back(v.at);
    else if (u.buffer != v.buffer) prob.links.emplace_back(u.buffer, v.buffer);
  }
  // obstacles: every object at its start or goal when k enters the buffer, and every goal
  // placed before k leaves it; buffers occupied at the same time must not overlap
  std::vector<Status> at0(status_);
  for (const SegMove& s : seg_) at0[s.object] = kStart;
  std::vector<Status>& st = scratch_status_;
  for (std::size_t b = 0; b < bufs.size(); ++b) {
    const SegmentBuffer& buf = bufs[b];
    const int k = buf.object;
    AllocationBuffer& ab = prob.buffers[b];
    ab.radius = in.radius(k);
    st = at0;
    for (std::size_t a = 0; a < buf.t; ++a) st[seg_[a].object] = seg_[a].to;
    for (std::size_t j = 0; j < n; ++j) {
      if (static_cast<int>(j) == k) continue;
      if (st[j] == kStart) ab.obstacles.push_back({in.disk(j).start, in.radius(j)});
      else if (st[j] == kGoal) ab.obstacles.push_back({in.disk(j).goal, in.radius(j)});
    }
    for (std::size_t a = buf.t + 1; a < buf.i; ++a)
      if (seg_[a].to == kGoal) ab.obstacles.push_back({in.disk(seg_[a].object).goal, in.radius(seg_[a].object)});
    for (std::size_t c = b + 1; c < bufs.size(); ++c)
      if (bufs[c].t < buf.i && buf.t < bufs[c].i) prob.disjoint.emplace_back(static_cast<int>(b), static_cast<int>(c));
  }
  // the sampled allocation starts the branch and bound with an incumbent
  prob.incumbent.clear();
  Node sampled;
  if (fixSegmentSampled(last, sampled)) {
    prob.incumbent.assign(bufs.size(), Vec2::Zero());
    for (const auto& [object, pose] : sampled.segment) prob.incumbent[buf_of[object]] = pose;
  }
  loadSegment(last);
  const double fixed = static_cast<double>(L) * in.manipulationCost() + fixed_travel;
  const Node& start_ds = nodes_[ds];
  // an allocation that would put the state at or above the cutoff is not wanted
  AllocationParams params = alloc_params_;
  params.cutoff = cutoff - start_ds.g_lo - fixed;
  const AllocationResult r = allocateBuffers(prob, params);
  allocation_nodes_ += static_cast<double>(r.nodes);
  // the pairing bound (segmentTravelBound) holds too, and is the stronger one on a box bound
  // the node budget cut short
  child.g_lo =
      start_ds.g_lo + std::max(fixed + r.lower_bound,
                               static_cast<double>(L) * in.manipulationCost() + travel_bound);
  if (r.status != AllocationStatus::kOptimal && r.status != AllocationStatus::kFeasible)
    return r.status;
  child.g = start_ds.g + fixed + r.cost;
  child.segment.clear();
  for (std::size_t b = 0; b < bufs.size(); ++b) child.segment.emplace_back(bufs[b].object, r.poses[b]);
  return r.status;
}

// allocation=sampled (the earlier stand-in): one buffer at a time by minimiseBufferPose, in action
// order, then once more with every neighbour known; no certificate.
bool OrlaPlanner::fixSegmentSampled(const SegMove& last, Node& child) {
  const Instance& in = *inst_;
  const std::size_t n = in.size();
  const std::uint32_t ds = loadSegment(last);
  const std::size_t L = seg_.size();

  // statuses at the segment's start: everything moved in it was at its start
  std::vector<Status> at0(status_);
  for (const SegMove& s : seg_) at0[s.object] = kStart;
  // buffered objects, and each one's pose once fixed
  std::vector<int> buf_of;
  const std::vector<SegmentBuffer> bufs = segmentBuffers(seg_, n, buf_of);
  std::vector<std::optional<Vec2>> pose(bufs.size());
  auto knownPose = [&](int k, Status s, Vec2& out) {
    if (s == kStart) out = in.disk(k).start;
    else if (s == kGoal) out = in.disk(k).goal;
    else {
      const std::optional<Vec2>& b = pose[static_cast<std::size_t>(buf_of[k])];
      if (!b) return false;
      out = *b;
    }
    return true;
  };
  auto pickOf = [&](std::size_t a, Vec2& out) { return knownPose(seg_[a].object, seg_[a].from, out); };
  auto placeOf = [&](std::size_t a, Vec2& out) { return knownPose(seg_[a].object, seg_[a].to, out); };

  const TravelModel& tc = *tc_;
  BufferSearchParams bp;
  bp.samples = opt_.buffer_samples;
  std::vector<Status> st(n);
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t bi = 0; bi < bufs.size(); ++bi) {
      const SegmentBuffer& b = bufs[bi];
      const int k = b.object;
      // everything at a known pose when k enters the buffer, then every place until it leaves
      st = at0;
      for (std::size_t a = 0; a < b.t; ++a) st[seg_[a].object] = seg_[a].to;
      obstacles_.clear();
      Vec2 p;
      for (std::size_t j = 0; j < n; ++j)
        if (static_cast<int>(j) != k && knownPose(static_cast<int>(j), st[j], p))
          obstacles_.push_back({p, in.radius(j)});
      for (std::size_t a = b.t + 1; a < b.i; ++a)
        if (placeOf(a, p)) obstacles_.push_back({p, in.radius(seg_[a].object)});
      anchors_.clear();
      anchors_.push_back(in.disk(k).start);
      if (b.t + 1 < b.i) {
        if (pickOf(b.t + 1, p)) anchors_.push_back(p);
        if (placeOf(b.i - 1, p)) anchors_.push_back(p);
      }
      anchors_.push_back(in.disk(k).goal);
      const std::optional<Vec2> best =
          minimiseBufferPose(in.table(), tc, in.radius(k), obstacles_, anchors_, pose[bi], bp, *rng_);
      if (!best) return false;
      pose[bi] = *best;
    }
  }
  // exact cost of the segment from the robot's pose at its DS
  const Node& start_ds = nodes_[ds];
  Vec2 robot = robotAt(ds);
  double g = start_ds.g;
  for (std::size_t a = 0; a < L; ++a) {
    Vec2 pick, place;
    pickOf(a, pick);
    placeOf(a, place);
    g += in.manipulationCost() + tc(robot, pick) + tc(pick, place);
    robot = place;
  }
  child.g = child.g_lo = g;
  child.segment.clear();
  for (std::size_t b = 0; b < bufs.size(); ++b) child.segment.emplace_back(bufs[b].object, *pose[b]);
  return true;
}

// A lower bound on the robot's travel in the segment that ends with `last`, whatever its buffers
// are: the legs through its waypoints, plus, for every buffer still occupied after `last`, the
// carry from it to the object's goal that every completion must make (h counts no travel for
// a buffered object). Each buffer b is eliminated by pairing the legs that meet at it, since
// TC(u, b) + TC(b, v) >= TC(u, v) (both travel models are metrics); the best pairing of every
// buffer is taken jointly (exhaustively up to 5 buffers, greedily beyond). This is what makes
// deep non-deterministic states cost what their buffers imply: the bound of the legs through
// known waypoints alone lets a state with four objects in buffers look as cheap as one with one.
double OrlaPlanner::segmentTravelBound(const SegMove& last, std::uint32_t& ds) {
  const Instance& in = *inst_;
  ds = loadSegment(last);
  std::vector<int> buf_of;
  const std::vector<SegmentBuffer> bufs = segmentBuffers(seg_, in.size(), buf_of);
  std::vector<Waypoint>& wp = waypoints_;
  wp.clear();
  wp.push_back({-1, robotAt(ds)});
  for (const SegMove& m : seg_) {
    wp.push_back(m.from == kBuffer ? Waypoint{buf_of[m.object], Vec2::Zero()}
                                   : Waypoint{-1, in.disk(m.object).start});
    wp.push_back(m.to == kBuffer ? Waypoint{buf_of[m.object], Vec2::Zero()}
                                 : Waypoint{-1, in.disk(m.object).goal});
  }
  const TravelModel& tc = *tc_;
  double fixed = 0;
  legs_.clear();
  for (std::size_t w = 1; w < wp.size(); ++w) {
    if (wp[w - 1].buffer < 0 && wp[w].buffer < 0)
      fixed += tc(wp[w - 1].at, wp[w].at);
    else if (wp[w - 1].buffer != wp[w].buffer)
      legs_.push_back({wp[w - 1], wp[w]});
  }
  for (std::size_t b = 0; b < bufs.size(); ++b)
    if (bufs[b].i == seg_.size())
      legs_.push_back({{static_cast<int>(b), Vec2::Zero()}, {-1, in.disk(bufs[b].object).goal}});
  const int nb = static_cast<int>(bufs.size());
  // the pairings of the legs at a buffer, by its degree (at most 4: it is entered and left
  // twice, and a pairing elsewhere keeps the degrees); an odd leg out is dropped
  struct Pairing {
    int pairs;
    int leg[2][2];
  };
  static constexpr Pairing kPairings[5][3] = {
      {{0, {}}},
      {{0, {}}},
      {{1, {{0, 1}}}},
      {{1, {{0, 1}}}, {1, {{0, 2}}}, {1, {{1, 2}}}},
      {{2, {{0, 1}, {2, 3}}}, {2, {{0, 2}, {1, 3}}}, {2, {{0, 3}, {1, 2}}}}};
  static constexpr int kCount[5] = {1, 1, 1, 3, 3};
  // Legs with both ends known are summed at once; the others go to the next depth's list.
  if (level_legs_.size() < static_cast<std::size_t>(nb) + 1)
    level_legs_.resize(static_cast<std::size_t>(nb) + 1);
  level_legs_[0] = legs_;
  auto eliminate = [&](int b, const Pairing& pairing, const int* at, double& sum) {
    const std::vector<Leg>& legs = level_legs_[b];
    std::vector<Leg>& out = level_legs_[b + 1];
    out.clear();
    for (std::size_t l = 0; l < legs.size(); ++l)
      if (legs[l].u.buffer != b && legs[l].v.buffer != b) out.push_back(legs[l]);
    auto far = [&](const Leg& l) { return l.u.buffer == b ? l.v : l.u; };
    for (int q = 0; q < pairing.pairs; ++q) {
      const Waypoint u = far(legs[at[pairing.leg[q][0]]]), v = far(legs[at[pairing.leg[q][1]]]);
      if (u.buffer < 0 && v.buffer < 0)
        sum += tc(u.at, v.at);
      else if (u.buffer != v.buffer)
        out.push_back({u, v});
    }
  };
  auto incident = [&](int b, int* at) {
    int d = 0;
    const std::vector<Leg>& legs = level_legs_[b];
    for (std::size_t l = 0; l < legs.size(); ++l)
      if (legs[l].u.buffer == b || legs[l].v.buffer == b) {
        if (d < 4) at[d] = static_cast<int>(l);
        ++d;
      }
    return d;
  };
  double best = 0;
  if (nb <= 5) {
    auto search = [&](auto&& self, int b, double sum) -> void {
      if (b == nb) {
        best = std::max(best, sum);
        return;
      }
      int at[4];
      const int degree = incident(b, at);
      if (degree > 4) {  // not expected; dropping every leg at b stays a bound
        eliminate(b, kPairings[0][0], at, sum);
        self(self, b + 1, sum);
        return;
      }
      for (int c = 0; c < kCount[degree]; ++c) {
        double with = sum;
        eliminate(b, kPairings[degree][c], at, with);
        self(self, b + 1, with);
      }
    };
    search(search, 0, 0.0);
  } else {
    // greedily: at each buffer the pairing whose known legs sum most
    std::vector<Leg> chosen;
    for (int b = 0; b < nb; ++b) {
      int at[4];
      const int degree = std::min(incident(b, at), 5);
      const int options = degree > 4 ? 1 : kCount[degree];
      double pick = -1;  // every sum is >= 0, so the first pairing is always taken
      for (int c = 0; c < options; ++c) {
        double with = 0;
        eliminate(b, degree > 4 ? kPairings[0][0] : kPairings[degree][c], at, with);
        if (with > pick) {
          pick = with;
          chosen = level_legs_[b + 1];
        }
      }
      best += std::max(pick, 0.0);
      level_legs_[b + 1] = chosen;
    }
  }
  return fixed + best;
}

// A lower bound on the empty legs still to come (exact allocation only), after `moved` went to
// `moved_to` on the loaded statuses: the robot reaches every object at its start from the place
// before it, and each place precedes one pick at most. The places are where the robot stands
// now, the goals still to be filled (not a pick's own), and the buffers still to be used, which
// may lie anywhere: one per start whose goal is covered, one more for the robot standing at a
// buffer, each free. The least assignment of picks to places bounds the empty legs. The walk
// bound (ShortcutTourBound, less the carries h counts) is another bound on them with the
// carries; the larger one is taken.
double OrlaPlanner::emptyLegBound(int moved, Status moved_to) {
  const Instance& in = *inst_;
  const std::size_t n = in.size();
  if (goal_to_start_.size() != n * n) return 0;
  auto st = [&](std::size_t j) { return static_cast<int>(j) == moved ? moved_to : status_[j]; };
  std::size_t free_places = moved_to == kBuffer ? 1 : 0;
  picks_.clear();
  places_.clear();
  for (std::size_t k = 0; k < n; ++k) {
    if (st(k) == kGoal) continue;
    places_.push_back(k);
    if (st(k) != kStart) continue;
    picks_.push_back(k);
    for (int j : start_blockers_[k])
      if (st(static_cast<std::size_t>(j)) == kStart) {
        ++free_places;
        break;
      }
  }
  const bool robot_known = moved_to == kGoal;
  // the least shortcut walk over the model's move orders (tour_bound.cpp), less the carries h
  // counts; memoised over the solve, for states with few objects left
  double tour = 0;
  if (tour_) {
    std::uint32_t at_start = 0, buffered = 0;
    double carries = 0;
    for (std::size_t k = 0; k < n; ++k) {
      if (st(k) == kStart) {
        at_start |= 1u << k;
        carries += goalCarry(k);
      } else if (st(k) == kBuffer) {
        buffered |= 1u << k;
      }
    }
    if (__builtin_popcount(at_start | buffered) <= kTourObjects && tour_->states() < kTourStates) {
      const std::size_t robot =
          moved_to == kGoal ? static_cast<std::size_t>(moved) : tour_->atBuffer();
      tour = (*tour_)(robot, at_start, buffered) - carries;
    }
  }
  if (free_places >= picks_.size()) return std::max(0.0, tour);
  const std::size_t rows = picks_.size(),
                    cols = places_.size() + (robot_known ? 1 : 0) + free_places;
  // a pick's own goal cannot come before it: a cost above any assignment that avoids it
  const double forbidden = 4 * (in.table().width + in.table().height) * static_cast<double>(n + 1);
  assignment_cost_.assign(rows * cols, 0.0);
  for (std::size_t r = 0; r < rows; ++r) {
    const std::size_t k = picks_[r];
    double* row = &assignment_cost_[r * cols];
    for (std::size_t c = 0; c < places_.size(); ++c)
      row[c] = places_[c] == k ? forbidden : goal_to_start_[places_[c] * n + k];
    if (robot_known) row[places_.size()] = goal_to_start_[static_cast<std::size_t>(moved) * n + k];
  }
  const double least = leastAssignment(assignment_cost_, rows, cols);
  return std::max({least >= forbidden ? 0.0 : least, tour, 0.0});
}

// After loadSegment loaded the segment from `ds`: the segment's moves and every completion
// from `ds`, by ShortcutTourBound with the segment's moves in their order first, plus MC per
// move (each object in a buffer has one move left, each at its start at least one); 0 when the
// walk bound is not used.
double OrlaPlanner::segmentWalkBound(std::uint32_t ds, bool four_legs) {
  if (!tour_) return 0;
  const Instance& in = *inst_;
  const TravelModel& tc = *tc_;
  std::uint32_t at_start = 0, started = 0;
  for (std::size_t k = 0; k < in.size(); ++k)
    if (status_[k] == kStart) at_start |= 1u << k;
  for (const SegMove& m : seg_) at_start |= 1u << m.object;
  // the segment, shortcut at its buffers as the walk bound does
  std::size_t robot =
      nodes_[ds].object < 0 ? tour_->robotStart() : static_cast<std::size_t>(nodes_[ds].object);
  const std::size_t n = in.size();
  double walk = 0;
  // With four_legs: a buffer entered and left within the segment whose four neighbours are
  // fixed points (the move after its entry picks from a start, the move before its exit placed
  // at a goal or is the DS's) is charged TC(s_k, p) + TC(x, g_k) by the walk; its four legs cost
  // at least fourLegBound of them, so the difference is added. (The caller asks for it at a DS
  // child, before its allocation. At an NDS it raised f but the search then allocated more
  // segments and ran slower on the bench's stationary tasks.)
  std::vector<int>& next_pick = walk_next_pick_;  // k -> the start picked right after k's entry
  next_pick.assign(n, -1);
  int entered = -1;  // the object entered into a buffer by the previous move
  for (const SegMove& m : seg_) {
    const std::size_t k = static_cast<std::size_t>(m.object);
    if (entered >= 0 && m.from == kStart) next_pick[static_cast<std::size_t>(entered)] = m.object;
    entered = m.to == kBuffer ? m.object : -1;
    if (m.from == kStart) {
      walk += tc(tour_->location(robot), in.disk(k).start);
      at_start &= ~(1u << k);
      if (m.to == kBuffer) {
        started |= 1u << k;
        robot = n + k;
      } else {
        walk += tc(in.disk(k).start, in.disk(k).goal);
        robot = k;
      }
    } else {
      const Vec2 x = tour_->location(robot);
      const double charged = tc(x, in.disk(k).goal);
      walk += charged;
      if (four_legs && next_pick[k] >= 0 && (robot < n || robot == tour_->robotStart())) {
        const Vec2 s = in.disk(k).start, p = in.disk(static_cast<std::size_t>(next_pick[k])).start;
        walk += std::max(0.0, fourLegBound(tc, s, p, x, in.disk(k).goal) - tc(s, p) - charged);
      }
      started &= ~(1u << k);
      robot = k;
    }
  }
  if (__builtin_popcount(at_start | started) > kTourObjects || tour_->states() >= kTourStates)
    return 0;
  const double moves = static_cast<double>(seg_.size() + __builtin_popcount(at_start | started));
  double rest = tour_->afterStarted(robot, at_start, started);
  // An occupied buffer whose entry was followed by a pick from a start p has three of its four
  // legs fixed (s_k -> b -> p, b -> g_k): charged threeLegBound of them and its fourth leg
  // (x -> b) dropped, its goal is then reached for nothing, in place of TC(s_k, p) now and
  // TC(x, g_k) later. Either way is a bound, for each such buffer apart, so the largest over
  // every choice is taken.
  {
    std::uint32_t open = 0;
    for (std::size_t k = 0; k < n; ++k)
      if ((started >> k & 1) && next_pick[k] >= 0) open |= 1u << k;
    if (__builtin_popcount(open) <= 4)
      for (std::uint32_t sub = open; sub != 0; sub = (sub - 1) & open) {
        double extra = 0;
        for (std::size_t k = 0; k < n; ++k)
          if (sub >> k & 1) {
            const Vec2 s = in.disk(k).start,
                       p = in.disk(static_cast<std::size_t>(next_pick[k])).start;
            extra += threeLegBound(tc, s, p, in.disk(k).goal) - tc(s, p);
          }
        rest = std::max(rest, extra + tour_->afterStarted(robot, at_start, started & ~sub, sub));
      }
  }
  return moves * in.manipulationCost() + walk + rest;
}

void OrlaPlanner::buildActions(std::uint32_t id, std::vector<Action>& out) const {
  const Instance& in = *inst_;
  out.clear();
  std::vector<std::uint32_t> path;
  for (std::int32_t v = static_cast<std::int32_t>(id); nodes_[v].object >= 0; v = nodes_[v].parent)
    path.push_back(static_cast<std::uint32_t>(v));
  // walking up, the buffer poses of a move are those of the nearest DS at or below it
  const std::vector<std::pair<int, Vec2>>* poses = nullptr;
  auto bufferPose = [&](int k) {
    for (const auto& kp : *poses)
      if (kp.first == k) return kp.second;
    return in.disk(k).start;  // unreachable for paths that end at a DS
  };
  std::vector<Action> rev;
  for (std::uint32_t v : path) {
    const Node& nd = nodes_[v];
    if (nd.object < 0) break;
    if (nd.buffers == 0) poses = &nd.segment;
    const int k = nd.object;
    Action a;
    a.object = in.disk(k).id;
    if (nd.to == kBuffer) {
      a.pick = in.disk(k).start;
      a.place = bufferPose(k);
    } else {
      const bool was_buffered =
          std::any_of(poses->begin(), poses->end(), [&](const auto& kp) { return kp.first == k; });
      a.pick = was_buffered ? bufferPose(k) : in.disk(k).start;
      a.place = in.disk(k).goal;
    }
    rev.push_back(a);
  }
  out.assign(rev.rbegin(), rev.rend());
}

SolveStatus OrlaPlanner::doSolve(SolveContext& ctx) {
  const Instance& in = ctx.instance();
  inst_ = &in;
  rng_ = &ctx.rng();
  tc_ = std::make_unique<TravelModel>(in);
  const TravelModel& tc = *tc_;
  alloc_params_.gap = opt_.allocation_gap * (in.table().width + in.table().height);
  alloc_params_.max_nodes = opt_.allocation_nodes;
  alloc_params_.termination = &ctx.termination();
  allocation_nodes_ = 0;
  const std::size_t n = in.size();
  const double mc = in.manipulationCost();
  nodes_.clear();
  free_.clear();
  index_.clear();
  status_.assign(n, kStart);
  start_blockers_.assign(n, {});
  // exact: the empty-leg bound's distances (beyond a few hundred objects it is left out)
  goal_to_start_.clear();
  tour_.reset();
  if (opt_.exact && n <= ShortcutTourBound::kMaxObjects)
    tour_ = std::make_unique<ShortcutTourBound>(in, tc);
  if (opt_.exact && n <= 256) {
    goal_to_start_.resize(n * n);
    for (std::size_t j = 0; j < n; ++j)
      for (std::size_t k = 0; k < n; ++k)
        goal_to_start_[j * n + k] = tc(in.disk(j).goal, in.disk(k).start);
  }
  // O(n^2): on tens of thousands of objects this alone takes seconds, so it polls the stop
  for (std::size_t k = 0; k < n; ++k) {
    if ((k & 63) == 63 && ctx.shouldStopNow()) return SolveStatus::kTimedOut;
    for (std::size_t j = 0; j < n; ++j)
      if (j != k && disksCollide(in.disk(k).goal, in.radius(k), in.disk(j).start, in.radius(j)))
        start_blockers_[k].push_back(static_cast<int>(j));
  }

  // root: objects already at their goal count as G
  const std::uint32_t root = newNode();
  {
    Node& r = nodes_[root];
    r.last_known = in.robot().start;
    r.h = r.h_carry = lowerBound(in);
  }
  root_status_.assign(n, kStart);
  for (std::size_t k = 0; k < n; ++k) {
    if (samePose(in.disk(k).start, in.disk(k).goal)) root_status_[k] = kGoal;
    else ++nodes_[root].away;
    nodes_[root].status_key ^= statusKey(static_cast<int>(k), root_status_[k]);
  }
  if (nodes_[root].away == 0) {
    ctx.offer({});
    return SolveStatus::kSolved;
  }
  // Exact: the sampled search's plan (milliseconds, and in the model) is the first incumbent,
  // so that the allocations of segments that cannot beat it stop at its cost (the cutoff). It
  // may take half the time: it ends by itself in well under a second up to n = 13, and an
  // exact search without an incumbent rarely has a plan before its own end.
  if (opt_.exact) {
    OrlaOptions sampled = opt_;
    sampled.exact = false;
    sampled.goal_attempt = false;
    OrlaPlanner first(sampled);
    // its own expansions do not count against this search's (it ends by itself, within max_closed)
    Termination t = ctx.termination().withIterations(std::numeric_limits<std::uint64_t>::max());
    if (t.hasTimeLimit()) t = t.withTimeLimit(0.5 * std::max(0.0, t.remainingSeconds()));
    const Plan p = first.solve(in, t, *rng_);
    if (p.status == SolveStatus::kSolved && ctx.offer(p.actions))
      ctx.setCounter("incumbent_from_sampled", p.cost.total);
  }
  nodes_[root].key = nodes_[root].status_key ^ (opt_.exact ? robotKey(-1) : 0);
  index_[nodes_[root].key] = root;
  OpenList open;
  open.push({nodes_[root].h, 0, root});

  std::unique_ptr<TrlbSolver> local;
  TrlbResult local_result;
  if (opt_.goal_attempt)
    local = std::make_unique<TrlbSolver>(in, opt_.goal_attempt_improved ? TrlbOptions{} : TrlbOptions::paper());

  auto live = [&](const OpenEntry& e) {
    const Node& nd = nodes_[e.node];
    return !nd.dead && !nd.closed && nd.g == e.g;
  };
  double pruned_cost = 0, pruned_budget = 0, infeasible = 0, unresolved = 0, duplicates = 0;
  // The certificate: no plan of the model costs less than min(best plan, floor). floor takes
  // the bound of everything set aside without a proof that it cannot beat the best plan: states
  // cut by the open-list budget, unresolved allocations, a cheaper path to a state already
  // expanded, and the certified bound of every complete plan found.
  double floor = std::numeric_limits<double>::infinity();
  std::size_t closed = 0;
  // Dropping a node erases it from the hash index, and an open-list shrink drops a quarter
  // million: once the limit is reached the rest stay where they are (unreachable garbage, the
  // search ends at the next check).
  std::size_t drops = 0;
  bool dropping = true;
  auto drop = [&](std::uint32_t v) {
    if (dropping && (++drops & 4095) == 0 && ctx.shouldStopNow()) dropping = false;
    if (dropping) dropNode(v);
  };
  auto dropForBudget = [&](std::uint32_t v) {
    floor = std::min(floor, nodes_[v].g_lo + nodes_[v].h);
    drop(v);
  };
  auto pruneToBest = [&] { pruned_cost += static_cast<double>(open.pruneAbove(ctx.bestCost(), live, drop)); };
  Arrangement arrangement(n);
  SolveStatus result = SolveStatus::kSolved;

  bool growth_stop = false;
  while (!open.empty()) {
    if (ctx.shouldStop() || growth_stop) {
      result = SolveStatus::kTimedOut;
      break;
    }
    const OpenEntry top = open.pop();
    if (!live(top)) continue;
    if (top.f >= ctx.bestCost()) {
      dropNode(top.node);
      ++pruned_cost;
      continue;
    }
    ctx.countIteration();
    nodes_[top.node].closed = true;
    if (++closed >= opt_.max_closed) {
      ctx.setCounter("closed_budget_reached", 1);
      result = SolveStatus::kTimedOut;
      break;
    }
    const std::uint32_t s = top.node;
    loadPath(s);

    // goal attempting at deterministic states (Fig. 8 ablation)
    if (local && nodes_[s].buffers == 0) {
      for (std::size_t k = 0; k < n; ++k)
        arrangement[k] = status_[k] == kGoal ? in.disk(k).goal : in.disk(k).start;
      const Termination budget = ctx.termination().withIterations(
          static_cast<std::uint64_t>(opt_.goal_attempt_iterations));
      if (local->solve(arrangement, robotAt(s), budget, *rng_, local_result) == TrlbStatus::kSolved) {
        buildActions(s, actions_);
        actions_.insert(actions_.end(), local_result.actions.begin(), local_result.actions.end());
        ctx.addCounter("goal_attempt_plans");
        if (ctx.offer(actions_)) pruneToBest();
      }
      ctx.addCounter("goal_attempts");
    }

    const Node parent = nodes_[s];  // copy: nodes_ may grow below
    for (std::size_t kk = 0; kk < n; ++kk) {
      if (ctx.shouldStopNow()) {
        // the children not generated stay under the parent's bound
        floor = std::min(floor, parent.g_lo + parent.h);
        break;
      }
      const int k = static_cast<int>(kk);
      const Status from = status_[k];
      if (from == kGoal || k == parent.object) continue;
      bool goal_free = true;
      for (int j : start_blockers_[k])
        if (status_[j] == kStart) {
          goal_free = false;
          break;
        }
      Status to;
      if (goal_free) to = kGoal;
      else if (from == kStart) to = kBuffer;
      else continue;

      Node child;
      child.parent = static_cast<std::int32_t>(s);
      child.object = k;
      child.from = from;
      child.to = to;
      child.away = parent.away - (to == kGoal ? 1 : 0);
      child.buffers = parent.buffers + (to == kBuffer ? 1 : 0) - (from == kBuffer ? 1 : 0);
      child.status_key = parent.status_key ^ statusKey(k, from) ^ statusKey(k, to);
      // h: MC + distance for an object at its start, MC for an undecided buffer
      const double h_from = mc + (from == kStart ? tc(in.disk(k).start, in.disk(k).goal) : 0.0);
      const double h_to = to == kGoal ? 0.0 : mc;
      double walk = 0;  // exact: segmentWalkBound from the segment's DS
      child.h_carry = child.away == 0 ? 0.0 : std::max(0.0, parent.h_carry - h_from + h_to);
      child.h = child.h_carry + (opt_.exact && child.away > 0 ? emptyLegBound(k, to) : 0.0);
      if (child.buffers == 0 && !opt_.exact) {
        if (!fixSegmentSampled({k, from, to}, child)) {
          ++unresolved;
          continue;
        }
        child.last_known = in.disk(k).goal;
        child.key = child.status_key;
      } else if (child.buffers == 0) {
        // the walk bound, then the pairing bound: most segments they prune never need their
        // allocation
        if (walkPrunes({k, from, to}, ctx.bestCost(), true, walk)) {
          ++pruned_cost;
          continue;
        }
        std::uint32_t ds = 0;
        const double travel = segmentTravelBound({k, from, to}, ds);
        if (nodes_[ds].g_lo + static_cast<double>(seg_.size()) * mc + travel + child.h >=
            ctx.bestCost()) {
          ++pruned_cost;
          continue;
        }
        const AllocationStatus a =
            fixSegment({k, from, to}, travel, ctx.bestCost() - child.h, child);
        if (a == AllocationStatus::kAboveCutoff) {
          ++pruned_cost;
          continue;
        }
        if (a == AllocationStatus::kInfeasible) {
          ++infeasible;
          continue;
        }
        if (a == AllocationStatus::kUnresolved) {
          ++unresolved;
          floor = std::min(floor, child.g_lo + child.h);
          continue;
        }
        child.last_known = in.disk(k).goal;
        child.key = child.status_key ^ robotKey(k);
      } else if (opt_.exact) {
        if (walkPrunes({k, from, to}, ctx.bestCost(), false, walk)) {
          ++pruned_cost;
          continue;
        }
        std::uint32_t ds = 0;
        const double travel = segmentTravelBound({k, from, to}, ds);
        child.g = child.g_lo = nodes_[ds].g_lo + static_cast<double>(seg_.size()) * mc + travel;
        // the shortcut walk from the DS, through the segment in its order and then every order
        // the model allows (tour_bound.cpp), bounds the segment and its completions jointly: it
        // charges the way to a buffered object's goal, which the pairing bound and h leave free
        if (walk > 0) child.h = std::max(child.h, nodes_[ds].g_lo + walk - child.g_lo);
        child.last_known =
            to == kGoal ? in.disk(k).goal : (from == kStart ? in.disk(k).start : parent.last_known);
        child.key = child.status_key;
      } else {
        // lower bound: travel through the known waypoints only
        double g = parent.g_lo + mc;
        Vec2 last = parent.last_known;
        if (from == kStart) {
          g += tc(last, in.disk(k).start);
          last = in.disk(k).start;
        }
        if (to == kGoal) {
          g += tc(last, in.disk(k).goal);
          last = in.disk(k).goal;
        }
        child.g = child.g_lo = g;
        child.last_known = last;
        child.key = child.status_key;
      }
      const double f = child.g_lo + child.h;
      if (f >= ctx.bestCost()) {
        ++pruned_cost;
        continue;
      }
      std::uint32_t id;
      // Duplicates: a DS is its statuses and the robot's place, and its future depends on
      // nothing else, so the cheaper path is kept. An NDS's future depends on the buffers of
      // its segment, which are not fixed yet: NDSs are never merged.
      auto it = child.buffers == 0 || !opt_.exact ? index_.find(child.key) : index_.end();
      if (it != index_.end()) {
        Node& old = nodes_[it->second];
        ++duplicates;
        if (old.g <= child.g) {
          // a cheaper certified bound on the path set aside must stay in the certificate
          if (child.g_lo < old.g_lo) floor = std::min(floor, f);
          continue;
        }
        // an expanded state keeps its subtree; the cheaper path's bound is kept in the floor
        if (old.closed && old.away != 0) {
          floor = std::min(floor, f);
          continue;
        }
        id = it->second;
      } else {
        // growing the node vector or rehashing the duplicate index moves every entry (up to
        // 120 ms in one child on 1000 objects): when one is due and would outlast the limit,
        // stop now instead (a deque of nodes avoids the move but takes longer to free)
        const bool rehash_due =
            static_cast<double>(index_.size() + 1) > index_.bucket_count() * index_.max_load_factor();
        const bool growth_due = free_.empty() && nodes_.size() == nodes_.capacity();
        if ((rehash_due || growth_due) &&
            ctx.termination().remainingSeconds() < 2e-7 * static_cast<double>(nodes_.size())) {
          growth_stop = true;
          floor = std::min(floor, f);
          break;
        }
        id = newNode();
        if (child.buffers == 0 || !opt_.exact) index_[child.key] = id;
      }
      nodes_[id] = std::move(child);
      Node& c = nodes_[id];
      if (c.away == 0) {
        // a complete plan: offer it; nothing below it can be cheaper
        floor = std::min(floor, c.g_lo);
        buildActions(id, actions_);
        if (ctx.offer(actions_)) pruneToBest();
        c.closed = true;
        continue;
      }
      open.push({f, c.g, id});
    }
    if (open.size() > opt_.max_open) {
      pruned_budget += static_cast<double>(open.shrinkTo(opt_.max_open / 2, live, dropForBudget));
      ctx.addCounter("open_budget_prunes");
    }
  }
  // what is still open bounds the rest
  while (!open.empty()) {
    const OpenEntry e = open.pop();
    if (live(e)) {
      floor = std::min(floor, e.f);
      break;
    }
  }
  const double bound = std::min(floor, ctx.bestCost());
  if (opt_.exact && std::isfinite(bound)) {
    ctx.setCounter("certified_lower_bound", bound);
    if (ctx.hasSolution()) {
      const double gap = ctx.bestCost() - bound;
      ctx.setCounter("optimality_gap", gap);
      ctx.setOptimal(result == SolveStatus::kSolved && gap <= alloc_params_.gap * static_cast<double>(n));
    }
  }
  if (result == SolveStatus::kSolved && !ctx.hasSolution()) {
    if (opt_.exact && unresolved == 0 && pruned_budget == 0) {
      ctx.setMessage("no plan exists in ORLA*'s model (" + std::to_string(static_cast<long>(infeasible)) +
                     " buffer allocations proven infeasible)");
      result = SolveStatus::kInfeasible;
    } else {
      ctx.setMessage("search space exhausted without a plan (" + std::to_string(static_cast<long>(unresolved)) +
                     (opt_.exact ? " buffer allocations unresolved within allocation_nodes"
                                 : " states whose buffer poses the samples could not fix") +
                     "); not a proof of infeasibility");
    }
  }
  ctx.setCounter("pruned_by_cost", pruned_cost);
  ctx.setCounter("pruned_by_budget", pruned_budget);
  ctx.setCounter("buffer_allocations_infeasible", infeasible);
  ctx.setCounter("buffer_allocations_unresolved", unresolved);
  ctx.setCounter("allocation_nodes", allocation_nodes_);
  ctx.setCounter("duplicates", duplicates);
  ctx.setCounter("expanded", static_cast<double>(closed));
  ctx.setCounter("nodes", static_cast<double>(nodes_.size()));
  return result;
}

}  // namespace

std::vector<OptionSpec> orlaOptionSpecs() {
  return {
      {"goal_attempt", OptionType::kBool, "false",
       "TRLB goal attempt at every expanded deterministic state (STRAP paper, Fig. 8)"},
      {"goal_attempt_iterations", OptionType::kInt, "20", "TRLB iterations per goal attempt"},
      {"goal_attempt_improved", OptionType::kBool, "true",
       "ours: goal attempts run TRLB with its repeated-move merge and fewest-buffer retries "
       "(false: TRLB as its paper)",
       "false"},
      {"allocation", OptionType::kString, "sampled",
       "buffer poses at deterministic states: sampled (a sampling minimiser, one buffer at a time, "
       "no certificate) or exact (every buffer of the segment jointly by branch and bound, the "
       "robot's place in the duplicate key, NDSs never merged: optimal within ORLA*'s model, "
       "stats.optimal when proved)"},
      {"buffer_samples", OptionType::kInt, "64", "allocation=sampled: random candidates per buffer pose"},
      {"allocation_gap", OptionType::kDouble, "1e-5",
       "optimality gap of each buffer allocation, relative to the table's half perimeter"},
      {"allocation_nodes", OptionType::kInt, "200000",
       "branch-and-bound boxes per coupled set of buffers; beyond it the allocation reports its gap"},
      {"max_open", OptionType::kInt, "500000", "open-list budget: beyond it the worst half is pruned"},
      {"max_closed", OptionType::kInt, "2000000", "expanded-state budget: the search ends there"},
      profileOptionSpec(),
  };
}

std::unique_ptr<Planner> makeOrlaPlanner(const PlannerOptions& o) {
  OrlaOptions opt;
  auto positive = [&](const char* name) {
    const std::int64_t v = o.getInt(name);
    if (v < 1) throw InputError(std::string("--option ") + name + ": must be >= 1 for orla, got " + std::to_string(v));
    return v;
  };
  opt.goal_attempt = o.getBool("goal_attempt");
  opt.goal_attempt_iterations = positive("goal_attempt_iterations");
  opt.goal_attempt_improved = o.getBool("goal_attempt_improved");
  const std::string allocation = o.getString("allocation");
  if (allocation != "sampled" && allocation != "exact")
    throw InputError("--option allocation: must be sampled or exact for orla, got " + allocation);
  opt.exact = allocation == "exact";
  opt.buffer_samples = static_cast<int>(std::min<std::int64_t>(positive("buffer_samples"), 1000000));
  opt.allocation_gap = o.getDouble("allocation_gap");
  if (!(opt.allocation_gap > 0) || opt.allocation_gap > 1)
    throw InputError("--option allocation_gap: must be in (0, 1] for orla, got " + std::to_string(opt.allocation_gap));
  opt.allocation_nodes = static_cast<std::size_t>(positive("allocation_nodes"));
  opt.max_open = static_cast<std::size_t>(std::max<std::int64_t>(positive("max_open"), 2));
  opt.max_closed = static_cast<std::size_t>(positive("max_closed"));
  return std::make_unique<OrlaPlanner>(opt);
}

}  // namespace rearrange::tabletop
