#include "rearrange/tabletop/validator.h"

#include <cmath>
#include <sstream>

#include "rearrange/tabletop/cost.h"

namespace rearrange::tabletop {
namespace {

std::string pointText(const Vec2& p) {
  std::ostringstream ss;
  ss.precision(9);
  ss << "[" << p.x() << ", " << p.y() << "]";
  return ss.str();
}

ValidationResult fail(Violation v, int action, int object, std::string reason, int other = -1) {
  ValidationResult r;
  r.valid = false;
  r.violation = v;
  r.action_index = action;
  r.object_id = object;
  r.other_id = other;
  r.reason = std::move(reason);
  return r;
}

}  // namespace

const char* violationName(Violation v) {
  switch (v) {
    case Violation::kNone: return "none";
    case Violation::kUnknownObject: return "unknown_object";
    case Violation::kNotAtPick: return "not_at_pick";
    case Violation::kPlaceOffTable: return "place_off_table";
    case Violation::kPlaceOverlaps: return "place_overlaps";
    case Violation::kNonFinite: return "non_finite";
    case Violation::kFinalNotGoal: return "final_not_goal";
  }
  return "?";
}

namespace {

ValidationResult replay(const Instance& instance, const std::vector<Action>& actions) {
  Arrangement at = instance.startArrangement();
  const std::size_t n = instance.size();
  for (std::size_t k = 0; k < actions.size(); ++k) {
    const Action& a = actions[k];
    const int ak = static_cast<int>(k);
    const std::string head = "action " + std::to_string(k) + ": ";
    if (!a.pick.allFinite() || !a.place.allFinite())
      return fail(Violation::kNonFinite, ak, a.object, head + "pick or place is not finite");
    const int i = instance.indexOf(a.object);
    if (i < 0)
      return fail(Violation::kUnknownObject, ak, a.object,
                  head + "unknown object " + std::to_string(a.object));
    if (!samePose(at[i], a.pick))
      return fail(Violation::kNotAtPick, ak, a.object,
                  head + "object " + std::to_string(a.object) + " is not at its pick point " +
                      pointText(a.pick) + " (it is at " + pointText(at[i]) + ")");
    const double r = instance.radius(i);
    if (!diskOnTable(instance.table(), a.place, r))
      return fail(Violation::kPlaceOffTable, ak, a.object,
                  head + "place " + pointText(a.place) + " of object " + std::to_string(a.object) +
                      " is not fully on the table");
    for (std::size_t j = 0; j < n; ++j) {
      if (static_cast<int>(j) == i) continue;
      if (disksCollide(a.place, r, at[j], instance.radius(j))) {
        const int other = instance.disk(j).id;
        return fail(Violation::kPlaceOverlaps, ak, a.object,
                    head + "place " + pointText(a.place) + " of object " + std::to_string(a.object) +
                        " overlaps object " + std::to_string(other) + " at " + pointText(at[j]),
                    other);
      }
    }
    at[i] = a.place;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Disk& d = instance.disk(i);
    if (!samePose(at[i], d.goal))
      return fail(Violation::kFinalNotGoal, -1, d.id,
                  "final arrangement: object " + std::to_string(d.id) + " is at " + pointText(at[i]) +
                      ", not at its goal " + pointText(d.goal));
  }
  ValidationResult ok;
  ok.valid = true;
  ok.cost = planCost(instance, actions);
  return ok;
}

}  // namespace

ValidationResult validatePlan(const Instance& instance, const std::vector<Action>& actions) {
  ValidationResult r = replay(instance, actions);
  r.actions = actions.size();
  return r;
}

}  // namespace rearrange::tabletop
