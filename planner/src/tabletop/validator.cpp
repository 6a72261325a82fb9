#include "rearrange/tabletop/validator.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "rearrange/tabletop/cost.h"
#include "tabletop/point_text.h"

namespace rearrange::tabletop {
namespace {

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
    case Violation::kStandOnStationary: return "stand_on_stationary";
    case Violation::kStandOffBoundary: return "stand_off_boundary";
    case Violation::kOutOfReach: return "out_of_reach";
  }
  return "?";
}

namespace {

// Euclidean distance from p to the rectangle's boundary (inside: to the nearest side).
double distanceToBoundary(const Table& t, const Vec2& p) {
  const double out_x = std::max({-p.x(), 0.0, p.x() - t.width});
  const double out_y = std::max({-p.y(), 0.0, p.y() - t.height});
  if (out_x > 0 || out_y > 0) return std::hypot(out_x, out_y);
  return std::min({p.x(), t.width - p.x(), p.y(), t.height - p.y()});
}

bool finiteStand(const std::optional<Vec2>& stand) { return !stand || stand->allFinite(); }

// The stand of one pick or place: given only to a mobile base, on the boundary, and within reach
// of the location (a location without a stand is served from its closest boundary point).
std::optional<ValidationResult> checkStand(const Instance& instance, const Action& a, int ak,
                                           const char* what, const Vec2& location,
                                           const std::optional<Vec2>& stand) {
  // the message's head is built only for a failure: the re-check runs on every plan offered
  const auto head = [&] { return "action " + std::to_string(ak) + ": " + what; };
  const Robot& robot = instance.robot();
  if (!stand && !robot.reach) return std::nullopt;
  if (stand && robot.type != RobotType::kMobile)
    return fail(Violation::kStandOnStationary, ak, a.object,
                head() + "_stand " + pointText(*stand) + " is given, but the robot is stationary");
  if (stand && distanceToBoundary(instance.table(), *stand) > kPoseTolerance)
    return fail(Violation::kStandOffBoundary, ak, a.object,
                head() + "_stand " + pointText(*stand) + " is not on the table's boundary");
  if (!robot.reach) return std::nullopt;
  const double distance =
      stand ? (location - *stand).norm() : distanceToBoundary(instance.table(), location);
  if (distance > *robot.reach + kPoseTolerance)
    return fail(Violation::kOutOfReach, ak, a.object,
                head() + " " + pointText(location) + " is " + numberText(distance) + " from its stand " +
                    (stand ? pointText(*stand) : std::string("(its closest boundary point)")) +
                    ", beyond robot.reach " + numberText(*robot.reach));
  return std::nullopt;
}

ValidationResult replay(const Instance& instance, const std::vector<Action>& actions) {
  Arrangement at = instance.startArrangement();
  const std::size_t n = instance.size();
  std::vector<double> radii(n);
  for (std::size_t j = 0; j < n; ++j) radii[j] = instance.radius(j);
  for (std::size_t k = 0; k < actions.size(); ++k) {
    const Action& a = actions[k];
    const int ak = static_cast<int>(k);
    const auto head = [k] { return "action " + std::to_string(k) + ": "; };  // failures only
    if (!a.pick.allFinite() || !a.place.allFinite())
      return fail(Violation::kNonFinite, ak, a.object, head() + "pick or place is not finite");
    if (!finiteStand(a.pick_stand) || !finiteStand(a.place_stand))
      return fail(Violation::kNonFinite, ak, a.object, head() + "a stand is not finite");
    const int i = instance.indexOf(a.object);
    if (i < 0)
      return fail(Violation::kUnknownObject, ak, a.object,
                  head() + "unknown object " + std::to_string(a.object));
    if (!samePose(at[i], a.pick))
      return fail(Violation::kNotAtPick, ak, a.object,
                  head() + "object " + std::to_string(a.object) + " is not at its pick point " +
                      pointText(a.pick) + " (it is at " + pointText(at[i]) + ")");
    if (auto bad = checkStand(instance, a, ak, "pick", a.pick, a.pick_stand)) return *bad;
    const double r = instance.radius(i);
    if (!diskOnTable(instance.table(), a.place, r))
      return fail(Violation::kPlaceOffTable, ak, a.object,
                  head() + "place " + pointText(a.place) + " of object " + std::to_string(a.object) +
                      " is not fully on the table");
    // every other object in index order (the first overlap is the one reported); the radii
    // read from one array, not from the instance's disks a stride apart
    for (std::size_t j = 0; j < n; ++j) {
      if (!disksCollide(a.place, r, at[j], radii[j]) || static_cast<int>(j) == i) continue;
      const int other = instance.disk(j).id;
      return fail(Violation::kPlaceOverlaps, ak, a.object,
                  head() + "place " + pointText(a.place) + " of object " + std::to_string(a.object) +
                      " overlaps object " + std::to_string(other) + " at " + pointText(at[j]),
                  other);
    }
    if (auto bad = checkStand(instance, a, ak, "place", a.place, a.place_stand)) return *bad;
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
