// STRAP: A* over robot pose + object poses, goal attempting with TRLB, plan refinement; see
// strap.h.
#include "rearrange/tabletop/strap.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <unordered_map>

#include "rearrange/common/input_error.h"
#include "rearrange/tabletop/cost.h"
#include "rearrange/tabletop/sampling.h"
#include "tabletop/strap_open_list.h"
#include "tabletop/strap_refine.h"
#include "rearrange/tabletop/trlb.h"

namespace rearrange::tabletop {
namespace {

struct Node {
  std::int32_t parent = -1;
  std::int32_t object = -1;  // object moved last (the robot stands at its pose); -1 at the root
  Vec2 to{0, 0};             // where it was placed
  double g = 0;
  double h = 0;
  std::uint64_t key = 0;
  std::int32_t away = 0;  // objects not at their goal
  bool closed = false;
  bool dead = false;
};

// One move of the path to the state being expanded, by object index.
struct PathMove {
  int object;
  Vec2 from, to;
};

class StrapPlanner : public Planner {
 public:
  explicit StrapPlanner(StrapParams p) : p_(std::move(p)) {}
  std::string name() const override { return "strap"; }

 protected:
  SolveStatus doSolve(SolveContext& ctx) override;

 private:
  // Zobrist codes: an object's condition (start, goal, buffer cell) and the object moved last
  std::uint64_t poseCode(int k, const Vec2& p) const;
  std::uint64_t lastCode(int k) const { return deriveSeed(0x5157A9ull + static_cast<std::uint64_t>(k + 1), 7); }
  std::uint32_t newNode();
  void dropNode(std::uint32_t id);
  // path moves, current arrangement and each object's last move index for node id
  void loadPath(std::uint32_t id);
  void pathActions(std::vector<Action>& out) const;
  void addChild(SolveContext& ctx, std::uint32_t parent, int k, const Vec2& to, bool to_goal);
  void pruneToBest(SolveContext& ctx);

  StrapParams p_;
  const Instance* inst_ = nullptr;
  std::unique_ptr<TravelModel> tc_;
  double cell_ = 1e-3;
  std::vector<Node> nodes_;
  std::vector<std::uint32_t> free_;
  std::unordered_map<std::uint64_t, std::uint32_t> index_;
  OpenList open_;
  // scratch for the state being expanded
  std::vector<PathMove> moves_;
  Arrangement arr_, anc_;
  std::vector<int> last_move_;
  Vec2 robot_{0, 0};
  std::vector<Action> actions_;
  // stats
  double generated_ = 0, duplicates_ = 0, pruned_cost_ = 0, pruned_budget_ = 0;
};

std::uint64_t StrapPlanner::poseCode(int k, const Vec2& p) const {
  const Disk& d = inst_->disk(k);
  const std::uint64_t base = static_cast<std::uint64_t>(k) * 4;
  if (samePose(p, d.goal)) return deriveSeed(base + 1, 1);
  if (samePose(p, d.start)) return deriveSeed(base, 1);
  const auto qx = static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(p.x() / cell_)));
  const auto qy = static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(p.y() / cell_)));
  return deriveSeed(deriveSeed(base + 2, qx), qy);
}

std::uint32_t StrapPlanner::newNode() { return acquireNode(nodes_, free_); }

void StrapPlanner::dropNode(std::uint32_t id) { releaseNode(id, nodes_, free_, index_); }

void StrapPlanner::loadPath(std::uint32_t id) {
  moves_.clear();
  for (std::int32_t v = static_cast<std::int32_t>(id); nodes_[v].object >= 0; v = nodes_[v].parent)
    moves_.push_back({nodes_[v].object, Vec2(0, 0), nodes_[v].to});
  std::reverse(moves_.begin(), moves_.end());
  arr_ = inst_->startArrangement();
  std::fill(last_move_.begin(), last_move_.end(), -1);
  for (std::size_t i = 0; i < moves_.size(); ++i) {
    PathMove& m = moves_[i];
    m.from = arr_[m.object];
    arr_[m.object] = m.to;
    last_move_[m.object] = static_cast<int>(i);
  }
  robot_ = moves_.empty() ? inst_->robot().start : moves_.back().to;
}

void StrapPlanner::pathActions(std::vector<Action>& out) const {
  out.clear();
  for (const PathMove& m : moves_) out.push_back({inst_->disk(m.object).id, m.from, m.to});
}

void StrapPlanner::pruneToBest(SolveContext& ctx) {
  pruned_cost_ += static_cast<double>(open_.pruneAbove(
      ctx.bestCost(),
      [&](const OpenEntry& e) {
        const Node& nd = nodes_[e.node];
        return !nd.dead && !nd.closed && nd.g == e.g;
      },
      [&](std::uint32_t v) { dropNode(v); }));
}

void StrapPlanner::addChild(SolveContext& ctx, std::uint32_t parent_id, int k, const Vec2& to,
                            bool to_goal) {
  const Instance& in = *inst_;
  const TravelModel& tc = *tc_;
  const double mc = in.manipulationCost();
  const Node& parent = nodes_[parent_id];
  const Vec2& from = arr_[k];
  const Vec2& goal = in.disk(k).goal;
  ++generated_;
  Node c;
  c.parent = static_cast<std::int32_t>(parent_id);
  c.object = k;
  c.to = to;
  c.g = parent.g + mc + tc(robot_, from) + tc(from, to);
  c.away = parent.away - (to_goal ? 1 : 0);
  c.h = c.away == 0 ? 0.0 : std::max(0.0, parent.h - (mc + tc(from, goal)) + (to_goal ? 0.0 : mc + tc(to, goal)));
  if (c.g + c.h >= ctx.bestCost()) {
    ++pruned_cost_;
    return;
  }
  if (c.away == 0) {
    // the goal arrangement: a complete plan, and nothing below it is cheaper
    pathActions(actions_);
    actions_.push_back({in.disk(k).id, from, to});
    if (ctx.offer(actions_)) pruneToBest(ctx);
    return;
  }
  c.key = parent.key ^ poseCode(k, from) ^ poseCode(k, to) ^ lastCode(parent.object) ^ lastCode(k);
  auto it = index_.find(c.key);
  std::uint32_t id;
  if (it != index_.end()) {
    const Node& old = nodes_[it->second];
    ++duplicates_;
    if (old.closed || old.g <= c.g) return;
    id = it->second;  // an open duplicate with a higher f: replaced (its entry goes stale)
  } else {
    id = newNode();
    index_[c.key] = id;
  }
  nodes_[id] = c;
  open_.push({c.g + c.h, c.g, id});
}

SolveStatus StrapPlanner::doSolve(SolveContext& ctx) {
  const Instance& in = ctx.instance();
  inst_ = &in;
  tc_ = std::make_unique<TravelModel>(in);
  const std::size_t n = in.size();
  const Table& table = in.table();
  cell_ = p_.duplicate_tolerance * std::max(table.width, table.height);
  if (!(cell_ > 0)) cell_ = kPoseTolerance;
  const int samples = p_.samplesPerBlockedObject(n);
  nodes_.clear();
  free_.clear();
  index_.clear();
  open_.clear();
  last_move_.assign(n, -1);
  generated_ = duplicates_ = pruned_cost_ = pruned_budget_ = 0;

  const std::uint32_t root = newNode();
  {
    Node& r = nodes_[root];
    r.h = lowerBound(in);
    r.key = lastCode(-1);
    for (std::size_t k = 0; k < n; ++k) {
      r.key ^= poseCode(static_cast<int>(k), in.disk(k).start);
      if (!samePose(in.disk(k).start, in.disk(k).goal)) ++r.away;
    }
    if (r.away == 0) {
      ctx.offer({});
      return SolveStatus::kSolved;
    }
    index_[r.key] = root;
    open_.push({r.h, 0, root});
  }

  std::unique_ptr<TrlbSolver> local;
  TrlbResult local_result;
  if (p_.goal_attempt)
    local = std::make_unique<TrlbSolver>(in, p_.goal_attempt_improved ? TrlbOptions{} : TrlbOptions::paper());
  auto live = [&](const OpenEntry& e) {
    const Node& nd = nodes_[e.node];
    return !nd.dead && !nd.closed && nd.g == e.g;
  };
  Rng& rng = ctx.rng();
  std::size_t closed = 0;
  double goal_attempts = 0, goal_attempt_plans = 0;
  SolveStatus result = SolveStatus::kSolved;
  bool local_infeasible = false;
  // goal attempting from the loaded state with TRLB's local solver; false when it proved
  // the instance infeasible
  auto goalAttempt = [&](const Termination& budget, std::uint64_t iterations_before) {
    ++goal_attempts;
    const TrlbStatus st = local->solve(arr_, robot_, budget, rng, local_result, iterations_before);
    if (st == TrlbStatus::kSolved) {
      ++goal_attempt_plans;
      pathActions(actions_);
      actions_.insert(actions_.end(), local_result.actions.begin(), local_result.actions.end());
      postProcessActions(actions_);  // TRLB's own clean-up, for the junction
      if (ctx.offer(actions_)) pruneToBest(ctx);
    }
    return st != TrlbStatus::kInfeasible;
  };

  while (!open_.empty()) {
    if (ctx.shouldStop()) {
      result = SolveStatus::kTimedOut;
      break;
    }
    const OpenEntry top = open_.pop();
    if (!live(top)) continue;
    if (top.f >= ctx.bestCost()) {
      dropNode(top.node);
      ++pruned_cost_;
      continue;
    }
    if (closed >= p_.max_closed) {
      ctx.setCounter("closed_budget_reached", 1);
      result = SolveStatus::kTimedOut;
      break;
    }
    ctx.countIteration();
    ++closed;
    const std::uint32_t s = top.node;
    nodes_[s].closed = true;
    loadPath(s);
    const int last = nodes_[s].object;
    // the root's attempt comes first and runs under the planner's own limit, with the generator
    // as TRLB alone would find it: STRAP's first plan is then TRLB's plan
    if (local && s == root && !goalAttempt(ctx.termination(), 0)) {
      local_infeasible = true;  // proven from the start: no plan exists
      break;
    }

    // exploration: every object not at its goal, except the one moved last (rule 1)
    bool interrupted = false;
    for (std::size_t kk = 0; kk < n && !interrupted; ++kk) {
      const int k = static_cast<int>(kk);
      const Disk& d = in.disk(k);
      if (k == last || samePose(arr_[k], d.goal)) continue;
      if (ctx.shouldStopNow()) {
        interrupted = true;
        break;
      }
      const double r = d.radius;
      auto collidesIn = [&](const Arrangement& a, const Vec2& p) {
        for (std::size_t j = 0; j < n; ++j)
          if (j != kk && disksCollide(p, r, a[j], in.radius(j))) return true;
        return false;
      };
      if (!collidesIn(arr_, d.goal)) {
        addChild(ctx, s, k, d.goal, true);
        continue;
      }
      // rule 2: an object in a buffer is re-buffered only where it would have collided in the
      // state it left for that buffer
      const int t = last_move_[k];
      if (t >= 0) {
        anc_ = in.startArrangement();
        for (int i = 0; i < t; ++i) anc_[moves_[i].object] = moves_[i].to;
      }
      const bool fixed = !p_.candidate_buffers.empty();
      const int count = fixed ? static_cast<int>(p_.candidate_buffers.size()) : samples;
      for (int q = 0; q < count; ++q) {
        const Vec2 p = fixed ? p_.candidate_buffers[q] : sampleOnTable(table, r, rng);
        if (!diskOnTable(table, p, r) || samePose(p, arr_[k])) continue;
        if (t >= 0 && !collidesIn(anc_, p)) continue;
        if (collidesIn(arr_, p)) continue;
        addChild(ctx, s, k, p, false);
      }
    }
    if (interrupted) {
      result = SolveStatus::kTimedOut;
      break;
    }

    // goal attempting after the expansion, with a small budget
    if (local && s != root)
      goalAttempt(ctx.termination().withIterations(static_cast<std::uint64_t>(p_.goal_attempt_iterations)), 0);

    // memory budget
    if (open_.size() > p_.max_open) {
      pruned_budget_ += static_cast<double>(
          open_.shrinkTo(p_.max_open / 2, live, [&](std::uint32_t v) { dropNode(v); }));
    }
  }

  // plan refinement (Algorithm 1), repeated while the cost improves
  if (p_.refine && ctx.hasSolution() && !ctx.bestSteps().empty()) {
    const Termination& t = ctx.termination();
    const Termination refine_stop =
        t.hasTimeLimit() ? t.withTimeLimit(std::max(t.timeLimitSeconds(), ctx.elapsedSeconds()) + p_.refine_time_s) : t;
    RefineParams rp;
    rp.buffer.samples = p_.refine_samples;
    rp.max_passes = p_.refine_passes;
    std::vector<Action> plan = ctx.bestSteps();
    const RefineStats rs = refinePlan(in, plan, rp, rng, refine_stop);
    ctx.offer(plan);
    ctx.setCounter("refine_passes", rs.passes);
    ctx.setCounter("refined_buffers", rs.moved_buffers);
  }

  ctx.setCounter("expanded", static_cast<double>(closed));
  ctx.setCounter("generated", generated_);
  ctx.setCounter("duplicates", duplicates_);
  ctx.setCounter("pruned_by_cost", pruned_cost_);
  ctx.setCounter("pruned_by_budget", pruned_budget_);
  ctx.setCounter("goal_attempts", goal_attempts);
  ctx.setCounter("goal_attempt_plans", goal_attempt_plans);
  ctx.setCounter("nodes", static_cast<double>(nodes_.size()));
  if (local_infeasible && !ctx.hasSolution()) return SolveStatus::kInfeasible;
  // an open list that ran empty ends the search (the paper: STRAP may stop early)
  return result;
}

}  // namespace

int StrapParams::samplesPerBlockedObject(std::size_t n) const {
  if (buffer_samples > 0) return buffer_samples;
  return std::max(buffer_samples_min,
                  buffer_samples_factor * static_cast<int>(std::max<std::size_t>(n, 1)));
}

std::vector<OptionSpec> strapOptionSpecs() {
  const StrapParams d;
  return {
      {"goal_attempt", OptionType::kBool, "true", "TRLB goal attempt after every expansion"},
      {"goal_attempt_iterations", OptionType::kInt, "20", "TRLB iterations per goal attempt"},
      {"goal_attempt_improved", OptionType::kBool, "true",
       "ours: goal attempts run TRLB with its repeated-move merge and fewest-buffer retries "
       "(false: TRLB as its paper)",
       "false"},
      {"refine", OptionType::kBool, "true", "plan refinement (Algorithm 1) after termination"},
      {"buffer_samples", OptionType::kInt, "0",
       "buffer samples per blocked object (0: buffer_samples_factor * n)"},
      {"buffer_samples_factor", OptionType::kInt, "1",
       "with buffer_samples 0: samples per blocked object, per object of the instance"},
      {"buffer_samples_min", OptionType::kInt, std::to_string(d.buffer_samples_min),
       "ours, with buffer_samples 0: at least this many samples per blocked object (0: none, as "
       "its paper)",
       "0"},
      {"duplicate_tolerance", OptionType::kDouble, "0.001",
       "buffer poses in one grid cell of this side (fraction of the longer table side) are equal"},
      {"refine_samples", OptionType::kInt, "64", "candidates per buffer pose in the refinement"},
      {"refine_passes", OptionType::kInt, "10", "refinement passes at most"},
      {"refine_time_s", OptionType::kDouble, "0.01",
       "refinement time allowed past a time limit [s]"},
      {"max_open", OptionType::kInt, std::to_string(d.max_open),
       "open-list budget: beyond it the worst half is pruned"},
      {"max_closed", OptionType::kInt, std::to_string(d.max_closed),
       "expanded-state budget: the search ends there"},
      profileOptionSpec(),
  };
}

std::unique_ptr<Planner> makeStrapPlanner(const StrapParams& params) {
  return std::make_unique<StrapPlanner>(params);
}

std::unique_ptr<Planner> makeStrapPlanner(const PlannerOptions& o) {
  StrapParams p;
  auto intIn = [&](const char* name, std::int64_t lo, std::int64_t hi) {
    const std::int64_t v = o.getInt(name);
    if (v < lo || v > hi)
      throw InputError(std::string("--option ") + name + ": must be in [" + std::to_string(lo) + ", " +
                       std::to_string(hi) + "] for strap, got " + std::to_string(v));
    return v;
  };
  p.goal_attempt = o.getBool("goal_attempt");
  p.goal_attempt_iterations = intIn("goal_attempt_iterations", 1, 1000000000);
  p.goal_attempt_improved = o.getBool("goal_attempt_improved");
  p.refine = o.getBool("refine");
  p.buffer_samples = static_cast<int>(intIn("buffer_samples", 0, 100000));
  p.buffer_samples_factor = static_cast<int>(intIn("buffer_samples_factor", 1, 1000));
  p.buffer_samples_min = static_cast<int>(intIn("buffer_samples_min", 0, 100000));
  p.duplicate_tolerance = o.getDouble("duplicate_tolerance");
  if (!(p.duplicate_tolerance > 0 && p.duplicate_tolerance < 1))
    throw InputError("--option duplicate_tolerance: must be in (0, 1) for strap, got " + std::to_string(p.duplicate_tolerance));
  p.refine_samples = static_cast<int>(intIn("refine_samples", 1, 1000000));
  p.refine_passes = static_cast<int>(intIn("refine_passes", 0, 1000));
  p.refine_time_s = o.getDouble("refine_time_s");
  if (!(p.refine_time_s >= 0 && p.refine_time_s <= 10))
    throw InputError("--option refine_time_s: must be in [0, 10] for strap, got " + std::to_string(p.refine_time_s));
  p.max_open = static_cast<std::size_t>(intIn("max_open", 2, 1000000000));
  p.max_closed = static_cast<std::size_t>(intIn("max_closed", 1, 1000000000));
  return std::make_unique<StrapPlanner>(std::move(p));
}

}  // namespace rearrange::tabletop
