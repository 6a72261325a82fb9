// TRLB's post-processing, and plan cost from an arbitrary robot position.
#include <algorithm>

#include "rearrange/tabletop/cost.h"
#include "rearrange/tabletop/geometry.h"
#include "rearrange/tabletop/trlb.h"

namespace rearrange::tabletop {

void postProcessActions(std::vector<Action>& actions) {
  // one pass with the output as a stack: a move of the object just moved merges into the
  // previous move (nothing else happened in between, so the merged place was free), and a
  // move that ends where it began is dropped, which may expose another merge
  std::size_t top = 0;
  for (std::size_t i = 0; i < actions.size(); ++i) {
    const Action a = actions[i];
    if (samePose(a.pick, a.place)) continue;
    if (top > 0 && actions[top - 1].object == a.object) {
      actions[top - 1].place = a.place;
      if (samePose(actions[top - 1].pick, actions[top - 1].place)) --top;
      continue;
    }
    actions[top++] = a;
  }
  actions.resize(top);
}

bool mergeRepeatedMoves(const Instance& instance, const Arrangement& start, const Vec2& robot,
                        std::vector<Action>& actions, const Termination& stop) {
  bool changed_any = false;
  std::vector<int> index(actions.size());
  // next[k]: the next action of the same object (actions.size(): none), one backward pass
  // where a scan from every action was quadratic
  std::vector<std::size_t> next(actions.size()), seen(instance.size());
  Arrangement at;
  std::vector<Action> trial;
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t k = 0; k < actions.size(); ++k) index[k] = instance.indexOf(actions[k].object);
    std::fill(seen.begin(), seen.end(), actions.size());
    for (std::size_t k = actions.size(); k-- > 0;) {
      if (index[k] < 0) {
        next[k] = actions.size();
        continue;
      }
      next[k] = seen[static_cast<std::size_t>(index[k])];
      seen[static_cast<std::size_t>(index[k])] = k;
    }
    const double before = actionsCost(instance, robot, actions).total;
    for (std::size_t k1 = 0; k1 < actions.size() && !changed; ++k1) {
      // the clock (tens of nanoseconds a read) every 16th action: each is O(actions + objects)
      if ((k1 & 15) == 0 && stop.shouldStopNow()) return changed_any;
      const int o = index[k1];
      const std::size_t k2 = next[k1];
      if (k2 >= actions.size()) continue;
      const double r = instance.radius(o);
      const Vec2 a = actions[k1].pick, c = actions[k2].place;
      // (1) o waits at A until k2: nothing placed in between may overlap A
      bool wait = true, early = true;
      for (std::size_t t = k1 + 1; t < k2 && wait; ++t)
        wait = !disksCollide(actions[t].place, instance.radius(index[t]), a, r);
      // (2) o goes to C at k1: C is free then and nothing placed in between overlaps it
      for (std::size_t t = k1 + 1; t < k2 && early; ++t)
        early = !disksCollide(actions[t].place, instance.radius(index[t]), c, r);
      if (early) {
        at = start;
        for (std::size_t t = 0; t < k1; ++t) at[index[t]] = actions[t].place;
        for (std::size_t j = 0; j < at.size() && early; ++j)
          early = static_cast<int>(j) == o || !disksCollide(c, r, at[j], instance.radius(j));
      }
      for (int option = 0; option < 2 && !changed; ++option) {
        if (option == 0 ? !wait : !early) continue;
        trial = actions;
        if (option == 0) {
          trial[k2].pick = a;
          if (samePose(a, c)) trial.erase(trial.begin() + static_cast<long>(k2));
          trial.erase(trial.begin() + static_cast<long>(k1));
        } else {
          trial[k1].place = c;
          trial.erase(trial.begin() + static_cast<long>(k2));
          if (samePose(a, c)) trial.erase(trial.begin() + static_cast<long>(k1));
        }
        // fewer actions, and never a dearer plan (the robot's path changes too)
        if (actionsCost(instance, robot, trial).total <= before) {
          actions.swap(trial);
          changed = changed_any = true;
        }
      }
    }
  }
  return changed_any;
}

PlanCost actionsCost(const Instance& instance, const Vec2& robot,
                     const std::vector<Action>& actions) {
  const TravelModel travel(instance);
  PlanCost c;
  Vec2 at = robot;
  for (const Action& a : actions) {
    c.travel += travel(at, a.pick) + travel(a.pick, a.place);
    at = a.place;
  }
  c.manipulation = instance.manipulationCost() * static_cast<double>(actions.size());
  c.total = c.travel + c.manipulation;
  return c;
}

}  // namespace rearrange::tabletop
