// mobile-reach: A* over arrangement + object moved last + the base's stand, several actions per
// stand, STRAP's goal attempts and refinement, optimal stands on every plan; see mobile_reach.h.
#include "rearrange/tabletop/mobile_reach.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <utility>

#include "rearrange/common/input_error.h"
#include "rearrange/tabletop/cost.h"
#include "rearrange/tabletop/sampling.h"
#include "rearrange/tabletop/stands.h"
#include "rearrange/tabletop/strap.h"
#include "rearrange/tabletop/trlb.h"
#include "tabletop/point_text.h"
#include "tabletop/strap_open_list.h"
#include "tabletop/strap_refine.h"

namespace rearrange::tabletop {
namespace {

// the stand optimiser's slack: a location at exactly the reach (up to rounding) keeps its stand
constexpr double kArcSlack = 1e-9;

// At most two stands: the current one, or the nearest arc end each way round.
struct StandChoice {
  std::array<double, 2> s{0, 0};
  int count = 0;
};

// The boundary within reach of one location (perimeter coordinates) and what the search asks of
// it: the distance from a stand, and the stands a base at s performs the pick or place from.
class ReachSet {
 public:
  ReachSet() = default;
  ReachSet(const Table& table, const Vec2& location, double reach)
      : arcs_(reachableArcs(table, location, reach + kArcSlack)),
        length_(table.perimeter()),
        eps_(1e-12 * table.perimeter()) {}

  bool empty() const { return arcs_.empty(); }

  double distance(double s) const {
    double ahead = kNone, behind = kNone;
    for (const BoundaryArc& a : arcs_) {
      if (holds(a, s)) return 0;
      ahead = std::min(ahead, forward(s, a.from));
      behind = std::min(behind, forward(arcEnd(a), s));
    }
    return std::min(ahead, behind);
  }

  StandChoice stands(double s) const {
    StandChoice c;
    double ahead = kNone, behind = kNone;
    for (const BoundaryArc& a : arcs_) {
      if (holds(a, s)) {
        c.s[0] = s;
        c.count = 1;
        return c;
      }
      const double to_from = forward(s, a.from), from_end = forward(arcEnd(a), s);
      if (to_from < ahead) ahead = to_from, c.s[0] = a.from;
      if (from_end < behind) behind = from_end, c.s[1] = arcEnd(a);
    }
    c.count = std::fabs(c.s[0] - c.s[1]) <= eps_ ? 1 : 2;
    return c;
  }

 private:
  static constexpr double kNone = 1e300;
  // counter-clockwise distance from a to b
  double forward(double a, double b) const {
    const double d = b - a;
    return d < 0 ? d + length_ : d;
  }
  double arcEnd(const BoundaryArc& a) const { return std::fmod(a.from + a.length, length_); }
  bool holds(const BoundaryArc& a, double s) const {
    return forward(a.from, s) <= a.length + eps_ || forward(s, a.from) <= eps_;
  }

  std::vector<BoundaryArc> arcs_;
  double length_ = 0;
  double eps_ = 0;
};

struct Node {
  std::int32_t parent = -1;
  std::int32_t object = -1;  // object moved last; -1 at the root
  Vec2 to{0, 0};             // where it was placed
  double pick_stand = 0;     // perimeter coordinate of the stand it was picked from
  double stand = 0;          // where the base stands now: the stand it was placed from
  double g = 0;
  double h = 0;
  std::uint64_t key = 0;
  std::int32_t away = 0;  // objects not at their goal
  bool closed = false;
  bool dead = false;
};

// The counters a search reports in the plan's stats.
struct SearchStats {
  double expanded = 0, generated = 0, duplicates = 0, reexplored = 0, pruned_cost = 0,
         pruned_budget = 0;
  double goal_attempts = 0, goal_attempt_plans = 0, plans_out_of_reach = 0;
  std::vector<std::pair<const char*, double>> named() const {
    return {{"expanded", expanded},
            {"generated", generated},
            {"duplicates", duplicates},
            {"reexplored", reexplored},
            {"pruned_by_cost", pruned_cost},
            {"pruned_by_budget", pruned_budget},
            {"goal_attempts", goal_attempts},
            {"goal_attempt_plans", goal_attempt_plans},
            {"plans_out_of_reach", plans_out_of_reach}};
  }
};

struct PathMove {
  int object;
  Vec2 from, to;
  double pick_stand, place_stand;
};

class MobileReachPlanner : public Planner {
 public:
  explicit MobileReachPlanner(MobileReachParams p) : p_(std::move(p)) {}
  std::string name() const override { return "mobile-reach"; }

 protected:
  SolveStatus doSolve(SolveContext& ctx) override;

 private:
  // the closest-point model and the stationary robot: STRAP itself
  SolveStatus solveAsStrap(SolveContext& ctx);
  std::uint64_t poseCode(int k, const Vec2& p) const;
  std::uint64_t lastCode(int k) const {
    return deriveSeed(0x3EAC4ull + static_cast<std::uint64_t>(k + 1), 11);
  }
  std::uint64_t standCode(double s) const {
    return deriveSeed(0x57A2Dull,
                      static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(s / cell_))));
  }
  void loadPath(std::uint32_t id);
  void pathActions(std::vector<Action>& out) const;
  // MC * away + the farthest reach set (pose or goal) of an object not at goal, from stand s;
  // object `moved` is taken at `moved_set` (at its goal when moved_home)
  double heuristic(int moved, const ReachSet& moved_set, bool moved_home, double s, int away) const;
  void addChildren(SolveContext& ctx, std::uint32_t parent, int k, const Vec2& to, bool to_goal,
                   const ReachSet& to_set);
  // optimal stands for the sequence, then offered; false when no stand reaches a location
  bool offerWithStands(SolveContext& ctx, const std::vector<Action>& actions);
  Vec2 sampleNear(const Vec2& stand, double r, Rng& rng) const;
  // resets the search; false (with the message set) when a location no stand reaches must be used
  bool setUp(SolveContext& ctx);
  // TRLB from the loaded state, the base at its stand, then optimal stands for the whole plan;
  // false when TRLB proved that no plan exists
  bool goalAttempt(SolveContext& ctx, const Termination& budget);
  // the children of loaded state s that move object k (STRAP's decision policy)
  void explore(SolveContext& ctx, std::uint32_t s, int k);
  void refineBest(SolveContext& ctx);
  void pruneToBest(SolveContext& ctx);
  // an open-list entry of a node still open at that g (others are stale)
  bool isLive(const OpenEntry& e) const {
    const Node& nd = nodes_[e.node];
    return !nd.dead && !nd.closed && nd.g == e.g;
  }

  MobileReachParams p_;
  const Instance* inst_ = nullptr;
  double reach_ = 0;
  double cell_ = 1e-3;
  std::vector<ReachSet> start_sets_, goal_sets_;
  std::vector<Node> nodes_;
  std::vector<std::uint32_t> free_;
  std::unordered_map<std::uint64_t, std::uint32_t> index_;
  OpenList open_;
  // scratch for the state being expanded
  std::vector<PathMove> moves_;
  Arrangement arr_, anc_;
  std::vector<ReachSet> cur_sets_;
  std::vector<int> last_move_;
  double stand_ = 0;
  std::vector<Action> actions_;
  std::unique_ptr<TrlbSolver> local_;
  TrlbResult local_result_;
  int samples_ = 0, near_samples_ = 0;
  SearchStats stats_;
};

SolveStatus MobileReachPlanner::solveAsStrap(SolveContext& ctx) {
  // STRAP counts its iterations against the same budget; each of its improvements is offered
  // here at the iteration it was found
  const auto catchUp = [&ctx](std::uint64_t iterations) {
    while (ctx.iterations() < iterations) ctx.countIteration();
  };
  const Plan plan = makeStrapPlanner(p_.strap)->solve(ctx.instance(), ctx.termination(), ctx.rng(),
                                                      [&](const Plan& best) {
                                                        catchUp(best.stats.iterations);
                                                        ctx.offer(best.actions);
                                                      });
  catchUp(plan.stats.iterations);
  for (const auto& [key, value] : plan.stats.counters) ctx.setCounter(key, value);
  ctx.setCounter("closest_point_model", 1);
  if (plan.status != SolveStatus::kSolved) ctx.setMessage(plan.stats.message);
  return plan.status;
}

std::uint64_t MobileReachPlanner::poseCode(int k, const Vec2& p) const {
  const Disk& d = inst_->disk(k);
  const std::uint64_t base = static_cast<std::uint64_t>(k) * 4;
  if (samePose(p, d.goal)) return deriveSeed(base + 1, 3);
  if (samePose(p, d.start)) return deriveSeed(base, 3);
  const auto qx = static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(p.x() / cell_)));
  const auto qy = static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(p.y() / cell_)));
  return deriveSeed(deriveSeed(base + 2, qx) ^ 0x9E37ull, qy);
}

void MobileReachPlanner::loadPath(std::uint32_t id) {
  const Instance& in = *inst_;
  moves_.clear();
  for (std::int32_t v = static_cast<std::int32_t>(id); nodes_[v].object >= 0; v = nodes_[v].parent)
    moves_.push_back(
        {nodes_[v].object, Vec2(0, 0), nodes_[v].to, nodes_[v].pick_stand, nodes_[v].stand});
  std::reverse(moves_.begin(), moves_.end());
  arr_ = in.startArrangement();
  std::fill(last_move_.begin(), last_move_.end(), -1);
  for (std::size_t i = 0; i < moves_.size(); ++i) {
    PathMove& m = moves_[i];
    m.from = arr_[m.object];
    arr_[m.object] = m.to;
    last_move_[m.object] = static_cast<int>(i);
  }
  stand_ = nodes_[id].stand;
  for (std::size_t k = 0; k < in.size(); ++k) {
    if (last_move_[k] < 0)
      cur_sets_[k] = start_sets_[k];
    else if (samePose(arr_[k], in.disk(k).goal))
      cur_sets_[k] = goal_sets_[k];
    else
      cur_sets_[k] = ReachSet(in.table(), arr_[k], reach_);
  }
}

void MobileReachPlanner::pathActions(std::vector<Action>& out) const {
  const Table& t = inst_->table();
  out.clear();
  for (const PathMove& m : moves_)
    out.emplace_back(inst_->disk(m.object).id, m.from, m.to, boundaryPoint(t, m.pick_stand),
                     boundaryPoint(t, m.place_stand));
}

double MobileReachPlanner::heuristic(int moved, const ReachSet& moved_set, bool moved_home,
                                     double s, int away) const {
  if (away == 0) return 0;
  double farthest = 0;
  for (std::size_t kk = 0; kk < inst_->size(); ++kk) {
    const int k = static_cast<int>(kk);
    const bool home = k == moved ? moved_home : samePose(arr_[k], inst_->disk(k).goal);
    if (home) continue;
    const ReachSet& here = k == moved ? moved_set : cur_sets_[k];
    farthest = std::max({farthest, here.distance(s), goal_sets_[k].distance(s)});
  }
  return inst_->manipulationCost() * away + farthest;
}

bool MobileReachPlanner::offerWithStands(SolveContext& ctx, const std::vector<Action>& actions) {
  // MC per action is paid whatever the stands: a plan that cannot beat the best is not fitted
  if (inst_->manipulationCost() * static_cast<double>(actions.size()) >= ctx.bestCost())
    return false;
  const StandsResult fitted = optimizeStands(*inst_, actions);
  if (!fitted.feasible) {
    ++stats_.plans_out_of_reach;
    return false;
  }
  return ctx.offer(fitted.actions);
}

void MobileReachPlanner::pruneToBest(SolveContext& ctx) {
  stats_.pruned_cost += static_cast<double>(open_.pruneAbove(
      ctx.bestCost(), [this](const OpenEntry& e) { return isLive(e); },
      [&](std::uint32_t v) { releaseNode(v, nodes_, free_, index_); }));
}

void MobileReachPlanner::addChildren(SolveContext& ctx, std::uint32_t parent_id, int k,
                                     const Vec2& to, bool to_goal, const ReachSet& to_set) {
  const Instance& in = *inst_;
  const double mc = in.manipulationCost();
  const double length = in.table().perimeter();
  const auto distance = [length](double a, double b) {
    const double d = std::fabs(a - b);
    return std::min(d, length - d);
  };
  // the parent's fields, copied: adding a node may move the node vector
  const Node parent = nodes_[parent_id];
  const Vec2 from = arr_[k];
  const StandChoice picks = cur_sets_[k].stands(stand_);
  for (int i = 0; i < picks.count; ++i) {
    const double ps = picks.s[i];
    const StandChoice places = to_set.stands(ps);
    for (int j = 0; j < places.count; ++j) {
      const double qs = places.s[j];
      ++stats_.generated;
      Node c;
      c.parent = static_cast<std::int32_t>(parent_id);
      c.object = k;
      c.to = to;
      c.pick_stand = ps;
      c.stand = qs;
      c.g = parent.g + mc + distance(stand_, ps) + distance(ps, qs);
      c.away = parent.away - (to_goal ? 1 : 0);
      c.h = heuristic(k, to_set, to_goal, qs, c.away);
      if (c.g + c.h >= ctx.bestCost()) {
        ++stats_.pruned_cost;
        continue;
      }
      if (c.away == 0) {
        // the goal arrangement: the stands of this sequence are the optimiser's, whichever
        // stands the search chose, so one offer serves every choice
        pathActions(actions_);
        actions_.emplace_back(in.disk(k).id, from, to, boundaryPoint(in.table(), ps),
                              boundaryPoint(in.table(), qs));
        if (offerWithStands(ctx, actions_)) pruneToBest(ctx);
        return;
      }
      c.key = parent.key ^ poseCode(k, from) ^ poseCode(k, to) ^ lastCode(parent.object) ^
              lastCode(k) ^ standCode(parent.stand) ^ standCode(qs);
      std::uint32_t id;
      const auto it = index_.find(c.key);
      if (it != index_.end()) {
        ++stats_.duplicates;
        const Node& old = nodes_[it->second];
        if (old.g <= c.g) continue;
        if (old.closed) {
          // re-exploration: a closed state reached more cheaply is searched again as a new node
          // (the old one keeps its children's paths)
          ++stats_.reexplored;
          id = acquireNode(nodes_, free_);
          index_[c.key] = id;
        } else {
          id = it->second;  // an open duplicate with a higher g: replaced (its entry goes stale)
        }
      } else {
        id = acquireNode(nodes_, free_);
        index_[c.key] = id;
      }
      nodes_[id] = c;
      open_.push({c.g + c.h, c.g, id});
    }
  }
}

Vec2 MobileReachPlanner::sampleNear(const Vec2& stand, double r, Rng& rng) const {
  // uniform in the reach disk around the stand, clipped to the centres a disk of radius r may
  // take; a few rejections, then a uniform sample on the table
  const Table& t = inst_->table();
  const double x0 = std::max(r, stand.x() - reach_), x1 = std::min(t.width - r, stand.x() + reach_);
  const double y0 = std::max(r, stand.y() - reach_),
               y1 = std::min(t.height - r, stand.y() + reach_);
  if (x0 <= x1 && y0 <= y1) {
    for (int attempt = 0; attempt < 8; ++attempt) {
      const Vec2 p(uniformReal(rng, x0, x1), uniformReal(rng, y0, y1));
      if ((p - stand).norm() <= reach_) return p;
    }
  }
  return sampleOnTable(t, r, rng);
}

bool MobileReachPlanner::setUp(SolveContext& ctx) {
  const Instance& in = ctx.instance();
  const std::size_t n = in.size();
  const Table& table = in.table();
  inst_ = &in;
  reach_ = *in.robot().reach;
  cell_ = p_.strap.duplicate_tolerance * std::max(table.width, table.height);
  if (!(cell_ > 0)) cell_ = kPoseTolerance;
  samples_ = p_.strap.samplesPerBlockedObject(n);
  near_samples_ = static_cast<int>(std::lround(p_.reachable_buffer_share * samples_));
  nodes_.clear();
  free_.clear();
  index_.clear();
  open_.clear();
  last_move_.assign(n, -1);
  cur_sets_.assign(n, ReachSet());
  start_sets_.clear();
  goal_sets_.clear();
  stats_ = {};
  local_.reset();
  if (p_.strap.goal_attempt)
    local_ = std::make_unique<TrlbSolver>(
        in, p_.strap.goal_attempt_improved ? TrlbOptions{} : TrlbOptions::paper());
  // where each object may be picked at its start and placed at its goal; an object that must
  // move from or to a location no stand reaches has no plan
  for (std::size_t k = 0; k < n; ++k) {
    const Disk& d = in.disk(k);
    start_sets_.emplace_back(table, d.start, reach_);
    goal_sets_.emplace_back(table, d.goal, reach_);
    if (samePose(d.start, d.goal)) continue;
    const bool start_out = start_sets_.back().empty();
    if (start_out || goal_sets_.back().empty()) {
      ctx.setMessage("object " + std::to_string(d.id) + ": its " +
                     (start_out ? "start " : "goal ") + pointText(start_out ? d.start : d.goal) +
                     " is farther than robot.reach " + numberText(reach_) +
                     " from every point of the table's boundary");
      return false;
    }
  }
  // the root: the start arrangement, the base at the boundary point closest to its start
  Node r;
  r.stand = perimeterCoordinate(table, closestBoundaryPoint(table, in.robot().start));
  r.key = lastCode(-1) ^ standCode(r.stand);
  for (std::size_t k = 0; k < n; ++k) {
    r.key ^= poseCode(static_cast<int>(k), in.disk(k).start);
    r.away += samePose(in.disk(k).start, in.disk(k).goal) ? 0 : 1;
  }
  const std::uint32_t root = acquireNode(nodes_, free_);
  nodes_[root] = r;
  loadPath(root);
  nodes_[root].h = heuristic(-1, ReachSet(), false, r.stand, r.away);
  index_[r.key] = root;
  open_.push({nodes_[root].h, 0, root});
  return true;
}

bool MobileReachPlanner::goalAttempt(SolveContext& ctx, const Termination& budget) {
  ++stats_.goal_attempts;
  const TrlbStatus st = local_->solve(arr_, boundaryPoint(inst_->table(), stand_), budget,
                                      ctx.rng(), local_result_, 0);
  if (st == TrlbStatus::kSolved) {
    ++stats_.goal_attempt_plans;
    pathActions(actions_);
    actions_.insert(actions_.end(), local_result_.actions.begin(), local_result_.actions.end());
    postProcessActions(actions_);
    if (offerWithStands(ctx, actions_)) pruneToBest(ctx);
  }
  return st != TrlbStatus::kInfeasible;
}

void MobileReachPlanner::explore(SolveContext& ctx, std::uint32_t s, int k) {
  const Instance& in = *inst_;
  const Table& table = in.table();
  const std::size_t n = in.size();
  const double r = in.radius(k);
  const auto clear = [&](const Arrangement& a, const Vec2& p) {
    for (std::size_t j = 0; j < n; ++j)
      if (static_cast<int>(j) != k && disksCollide(p, r, a[j], in.radius(j))) return false;
    return true;
  };
  // to the goal when it is free
  if (clear(arr_, in.disk(k).goal)) {
    addChildren(ctx, s, k, in.disk(k).goal, true, goal_sets_[k]);
    return;
  }
  // else to buffers; STRAP's rule 2: an object in a buffer is re-buffered only where it
  // collided in the state it left for that buffer
  const int t = last_move_[k];
  if (t >= 0) {
    anc_ = in.startArrangement();
    for (int i = 0; i < t; ++i) anc_[moves_[i].object] = moves_[i].to;
  }
  const std::vector<Vec2>& fixed = p_.strap.candidate_buffers;
  const StandChoice picks = cur_sets_[k].stands(stand_);
  const int count = fixed.empty() ? samples_ : static_cast<int>(fixed.size());
  for (int q = 0; q < count; ++q) {
    // the first samples within reach of a stand the object is picked from
    Vec2 p;
    if (!fixed.empty())
      p = fixed[q];
    else if (q < near_samples_)
      p = sampleNear(boundaryPoint(table, picks.s[q % picks.count]), r, ctx.rng());
    else
      p = sampleOnTable(table, r, ctx.rng());
    const bool usable = diskOnTable(table, p, r) && !samePose(p, arr_[k]) &&
                        (t < 0 || !clear(anc_, p)) && clear(arr_, p);
    if (!usable) continue;
    const ReachSet to_set(table, p, reach_);
    if (!to_set.empty()) addChildren(ctx, s, k, p, false, to_set);
  }
}

void MobileReachPlanner::refineBest(SolveContext& ctx) {
  // STRAP's Algorithm 1 moves the buffers (under the closest-point model, whose plans ignore
  // the stands), then the stands are fitted again; kept when cheaper
  const Termination& t = ctx.termination();
  const Termination stop =
      t.hasTimeLimit() ? t.withTimeLimit(std::max(t.timeLimitSeconds(), ctx.elapsedSeconds()) +
                                         p_.strap.refine_time_s)
                       : t;
  InstanceDef def = inst_->definition();
  def.robot.reach.reset();
  const Instance closest_point = Instance::create(std::move(def));
  RefineParams rp;
  rp.buffer.samples = p_.strap.refine_samples;
  rp.max_passes = p_.strap.refine_passes;
  std::vector<Action> plan = ctx.bestSteps();
  for (Action& a : plan) a.pick_stand = a.place_stand = std::nullopt;
  const RefineStats rs = refinePlan(closest_point, plan, rp, ctx.rng(), stop);
  offerWithStands(ctx, plan);
  ctx.setCounter("refine_passes", rs.passes);
  ctx.setCounter("refined_buffers", rs.moved_buffers);
}

SolveStatus MobileReachPlanner::doSolve(SolveContext& ctx) {
  const Instance& in = ctx.instance();
  if (in.robot().type != RobotType::kMobile || !in.robot().reach) return solveAsStrap(ctx);
  if (!setUp(ctx)) return SolveStatus::kInfeasible;
  const std::uint32_t root = 0;  // setUp's first node
  if (nodes_[root].away == 0) {
    ctx.offer({});
    return SolveStatus::kSolved;
  }
  const auto live = [this](const OpenEntry& e) { return isLive(e); };
  SolveStatus result = SolveStatus::kSolved;
  bool proven_infeasible = false;
  while (!open_.empty() && result == SolveStatus::kSolved) {
    if (ctx.shouldStop()) {
      result = SolveStatus::kTimedOut;
      break;
    }
    const OpenEntry top = open_.pop();
    if (!live(top)) continue;
    if (top.f >= ctx.bestCost()) {
      ++stats_.pruned_cost;
      releaseNode(top.node, nodes_, free_, index_);
      continue;
    }
    if (stats_.expanded >= static_cast<double>(p_.strap.max_closed)) {
      ctx.setCounter("closed_budget_reached", 1);
      result = SolveStatus::kTimedOut;
      break;
    }
    ctx.countIteration();
    ++stats_.expanded;
    nodes_[top.node].closed = true;
    loadPath(top.node);
    // the root's attempt runs under the planner's own limit: the first plan is TRLB's, with
    // optimal stands for it
    if (local_ && top.node == root && !goalAttempt(ctx, ctx.termination())) {
      proven_infeasible = true;
      break;
    }
    // every object not at its goal except the one moved last (STRAP's rule 1)
    for (std::size_t k = 0; k < in.size(); ++k) {
      if (static_cast<int>(k) == nodes_[top.node].object || samePose(arr_[k], in.disk(k).goal))
        continue;
      if (ctx.shouldStopNow()) {
        result = SolveStatus::kTimedOut;
        break;
      }
      explore(ctx, top.node, static_cast<int>(k));
    }
    if (result != SolveStatus::kSolved) break;
    if (local_ && top.node != root)
      goalAttempt(ctx, ctx.termination().withIterations(
                           static_cast<std::uint64_t>(p_.strap.goal_attempt_iterations)));
    if (open_.size() > p_.strap.max_open)
      stats_.pruned_budget +=
          static_cast<double>(open_.shrinkTo(p_.strap.max_open / 2, live, [&](std::uint32_t v) {
            releaseNode(v, nodes_, free_, index_);
          }));
  }
  if (p_.strap.refine && ctx.hasSolution() && !ctx.bestSteps().empty()) refineBest(ctx);
  for (const auto& [key, value] : stats_.named()) ctx.setCounter(key, value);
  ctx.setCounter("nodes", static_cast<double>(nodes_.size()));
  if (proven_infeasible && !ctx.hasSolution()) return SolveStatus::kInfeasible;
  return result;
}

}  // namespace

std::vector<OptionSpec> mobileReachOptionSpecs() {
  // STRAP's options, whose settings mobile-reach shares, and the share of reachable buffers; our
  // own planner has no paper of its own, so profile=paper changes nothing
  std::vector<OptionSpec> specs;
  for (OptionSpec spec : strapOptionSpecs()) {
    if (spec.name == kProfileOption) continue;
    spec.paper_value.clear();
    specs.push_back(std::move(spec));
    if (specs.back().name == "buffer_samples_factor")
      specs.push_back({"reachable_buffer_share", OptionType::kDouble, "0.5",
                       "share of the buffer samples drawn within robot.reach of the stand the "
                       "object is picked from"});
  }
  specs.push_back(profileOptionSpec());
  return specs;
}

std::unique_ptr<Planner> makeMobileReachPlanner(const MobileReachParams& params) {
  return std::make_unique<MobileReachPlanner>(params);
}

std::unique_ptr<Planner> makeMobileReachPlanner(const PlannerOptions& o) {
  const auto range = [](const std::string& name, const std::string& interval,
                        const std::string& got) {
    return InputError("--option " + name + ": must be in " + interval + " for mobile-reach, got " +
                      got);
  };
  const auto whole = [&](const char* name, std::int64_t lo, std::int64_t hi) {
    const std::int64_t v = o.getInt(name);
    if (v < lo || v > hi)
      throw range(name, "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]",
                  std::to_string(v));
    return v;
  };
  // a real number in [lo, hi], or (lo, hi) when `open`
  const auto real = [&](const char* name, double lo, double hi, bool open) {
    const double v = o.getDouble(name);
    const bool inside = open ? v > lo && v < hi : v >= lo && v <= hi;
    if (!inside)
      throw range(name,
                  (open ? "(" : "[") + numberText(lo) + ", " + numberText(hi) + (open ? ")" : "]"),
                  numberText(v));
    return v;
  };
  MobileReachParams p;
  StrapParams& s = p.strap;
  s.goal_attempt = o.getBool("goal_attempt");
  s.goal_attempt_improved = o.getBool("goal_attempt_improved");
  s.refine = o.getBool("refine");
  s.goal_attempt_iterations = whole("goal_attempt_iterations", 1, 1000000000);
  s.buffer_samples = static_cast<int>(whole("buffer_samples", 0, 100000));
  s.buffer_samples_factor = static_cast<int>(whole("buffer_samples_factor", 1, 1000));
  s.buffer_samples_min = static_cast<int>(whole("buffer_samples_min", 0, 100000));
  s.refine_samples = static_cast<int>(whole("refine_samples", 1, 1000000));
  s.refine_passes = static_cast<int>(whole("refine_passes", 0, 1000));
  s.max_open = static_cast<std::size_t>(whole("max_open", 2, 1000000000));
  s.max_closed = static_cast<std::size_t>(whole("max_closed", 1, 1000000000));
  s.duplicate_tolerance = real("duplicate_tolerance", 0, 1, true);
  s.refine_time_s = real("refine_time_s", 0, 10, false);
  p.reachable_buffer_share = real("reachable_buffer_share", 0, 1, false);
  return std::make_unique<MobileReachPlanner>(std::move(p));
}

}  // namespace rearrange::tabletop
