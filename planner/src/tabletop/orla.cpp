// ORLA*: lazy A* over S/G/B object statuses; see orla.h.
#include "rearrange/tabletop/orla.h"

#include <algorithm>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <utility>

#include "rearrange/common/input_error.h"
#include "rearrange/tabletop/cost.h"
#include "tabletop/strap_open_list.h"
#include "tabletop/strap_refine.h"
#include "rearrange/tabletop/trlb.h"

namespace rearrange::tabletop {
namespace {

enum Status : std::uint8_t { kStart = 0, kGoal = 1, kBuffer = 2 };

struct OrlaOptions {
  bool goal_attempt = false;
  std::int64_t goal_attempt_iterations = 20;
  bool goal_attempt_improved = true;  // ours: TrlbOptions{}; false: TrlbOptions::paper()
  int buffer_samples = 64;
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
  double g = 0;              // exact at a DS, a lower bound at an NDS
  double h = 0;
  Vec2 last_known{0, 0};  // robot's last known waypoint, for the NDS lower bound
  std::uint64_t key = 0;
  std::vector<std::pair<int, Vec2>> segment;  // DS: buffer poses fixed for the segment it closes
};

// One move of a segment, by object index, with its poses once known.
struct SegMove {
  int object;
  Status from, to;
};

class OrlaPlanner : public Planner {
 public:
  explicit OrlaPlanner(OrlaOptions o) : opt_(o) {}
  std::string name() const override { return "orla"; }

 protected:
  SolveStatus doSolve(SolveContext& ctx) override;

 private:
  std::uint64_t statusKey(int k, Status s) const { return deriveSeed(static_cast<std::uint64_t>(k), s); }
  std::uint32_t newNode();
  void dropNode(std::uint32_t id);
  // statuses and path (root first) of node id
  void loadPath(std::uint32_t id);
  // fixes the buffers of the segment that ends with `last` applied on top of the loaded path;
  // returns false when some buffer cannot be allocated
  bool fixSegment(const SegMove& last, Node& child);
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

bool OrlaPlanner::fixSegment(const SegMove& last, Node& child) {
  const Instance& in = *inst_;
  const std::size_t n = in.size();
  // the segment: moves after the last DS on the path, then `last`
  std::size_t begin = path_.size();
  while (begin > 1 && nodes_[path_[begin - 1]].buffers > 0) --begin;
  // path_[begin - 1] is the DS the segment starts from
  const std::uint32_t ds = path_[begin - 1];
  seg_.clear();
  for (std::size_t p = begin; p < path_.size(); ++p) {
    const Node& nd = nodes_[path_[p]];
    seg_.push_back({nd.object, static_cast<Status>(nd.from), static_cast<Status>(nd.to)});
  }
  seg_.push_back(last);
  const std::size_t L = seg_.size();

  // statuses at the segment's start: everything moved in it was at its start
  std::vector<Status> at0(status_);
  for (const SegMove& s : seg_) at0[s.object] = kStart;
  // buffered objects: to-buffer index t, from-buffer index i, pose once fixed
  struct Buf {
    int object;
    std::size_t t, i;
    bool fixed = false;
    Vec2 pose{0, 0};
  };
  std::vector<Buf> bufs;
  std::vector<int> buf_of(n, -1);
  for (std::size_t a = 0; a < L; ++a) {
    const SegMove& s = seg_[a];
    if (s.to == kBuffer) {
      buf_of[s.object] = static_cast<int>(bufs.size());
      bufs.push_back({s.object, a, L, false, Vec2(0, 0)});
    } else if (s.from == kBuffer) {
      bufs[buf_of[s.object]].i = a;
    }
  }
  auto knownPose = [&](int k, Status s, Vec2& out) {
    if (s == kStart) out = in.disk(k).start;
    else if (s == kGoal) out = in.disk(k).goal;
    else {
      const Buf& b = bufs[buf_of[k]];
      if (!b.fixed) return false;
      out = b.pose;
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
    for (Buf& b : bufs) {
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
      std::optional<Vec2> incumbent;
      if (b.fixed) incumbent = b.pose;
      const std::optional<Vec2> best =
          minimiseBufferPose(in.table(), tc, in.radius(k), obstacles_, anchors_, incumbent, bp, *rng_);
      if (!best) return false;
      b.pose = *best;
      b.fixed = true;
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
  child.g = g;
  child.segment.clear();
  for (const Buf& b : bufs) child.segment.emplace_back(b.object, b.pose);
  return true;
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
  const std::size_t n = in.size();
  const double mc = in.manipulationCost();
  nodes_.clear();
  free_.clear();
  index_.clear();
  status_.assign(n, kStart);
  start_blockers_.assign(n, {});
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
    r.h = lowerBound(in);
  }
  root_status_.assign(n, kStart);
  for (std::size_t k = 0; k < n; ++k) {
    if (samePose(in.disk(k).start, in.disk(k).goal)) root_status_[k] = kGoal;
    else ++nodes_[root].away;
    nodes_[root].key ^= statusKey(static_cast<int>(k), root_status_[k]);
  }
  if (nodes_[root].away == 0) {
    ctx.offer({});
    return SolveStatus::kSolved;
  }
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
  double pruned_cost = 0, pruned_budget = 0, alloc_failures = 0, duplicates = 0;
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
      if (ctx.shouldStopNow()) break;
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
      child.key = parent.key ^ statusKey(k, from) ^ statusKey(k, to);
      // h: MC + distance for an object at its start, MC for an undecided buffer
      const double h_from = mc + (from == kStart ? tc(in.disk(k).start, in.disk(k).goal) : 0.0);
      const double h_to = to == kGoal ? 0.0 : mc;
      child.h = child.away == 0 ? 0.0 : std::max(0.0, parent.h - h_from + h_to);
      if (child.buffers == 0) {
        if (!fixSegment({k, from, to}, child)) {
          ++alloc_failures;
          continue;
        }
        child.last_known = in.disk(k).goal;
      } else {
        // lower bound: travel through the known waypoints only
        double g = parent.g + mc;
        Vec2 last = parent.last_known;
        if (from == kStart) {
          g += tc(last, in.disk(k).start);
          last = in.disk(k).start;
        }
        if (to == kGoal) {
          g += tc(last, in.disk(k).goal);
          last = in.disk(k).goal;
        }
        child.g = g;
        child.last_known = last;
      }
      const double f = child.g + child.h;
      if (f >= ctx.bestCost()) {
        ++pruned_cost;
        continue;
      }
      // duplicates keep the lower f (the same statuses give the same h)
      auto it = index_.find(child.key);
      std::uint32_t id;
      if (it != index_.end()) {
        Node& old = nodes_[it->second];
        // a closed complete state is a leaf: a cheaper path to it may replace it
        if ((old.closed && old.away != 0) || old.g <= child.g) {
          ++duplicates;
          continue;
        }
        id = it->second;
        ++duplicates;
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
          break;
        }
        id = newNode();
        index_[child.key] = id;
      }
      nodes_[id] = std::move(child);
      Node& c = nodes_[id];
      if (c.away == 0) {
        // a complete plan: offer it; nothing below it can be cheaper
        buildActions(id, actions_);
        if (ctx.offer(actions_)) pruneToBest();
        c.closed = true;
        continue;
      }
      open.push({c.g + c.h, c.g, id});
    }
    if (open.size() > opt_.max_open) {
      pruned_budget += static_cast<double>(
          open.shrinkTo(opt_.max_open / 2, live, drop));
      ctx.addCounter("open_budget_prunes");
    }
  }
  if (result == SolveStatus::kSolved && !ctx.hasSolution())
    ctx.setMessage("search space exhausted without a plan (" + std::to_string(static_cast<long>(alloc_failures)) +
                   " states whose buffer poses could not be fixed); not a proof of infeasibility");
  ctx.setCounter("pruned_by_cost", pruned_cost);
  ctx.setCounter("pruned_by_budget", pruned_budget);
  ctx.setCounter("buffer_allocation_failures", alloc_failures);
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
      {"buffer_samples", OptionType::kInt, "64", "random candidates per buffer pose when fixing"},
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
  opt.buffer_samples = static_cast<int>(std::min<std::int64_t>(positive("buffer_samples"), 1000000));
  opt.max_open = static_cast<std::size_t>(std::max<std::int64_t>(positive("max_open"), 2));
  opt.max_closed = static_cast<std::size_t>(positive("max_closed"));
  return std::make_unique<OrlaPlanner>(opt);
}

}  // namespace rearrange::tabletop
