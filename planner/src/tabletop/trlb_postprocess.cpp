// TRLB's post-processing, and plan cost from an arbitrary robot position.
#include "rearrange/tabletop/cost.h"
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
