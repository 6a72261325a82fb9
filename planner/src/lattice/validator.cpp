#include "rearrange/lattice/validator.h"

#include "rearrange/lattice/cost.h"

namespace rearrange::lattice {
namespace {

ValidationResult fail(Violation v, int op, int cell, int object, std::string reason) {
  ValidationResult r;
  r.violation = v;
  r.operation_index = op;
  r.cell = cell;
  r.object = object;
  r.reason = std::move(reason);
  return r;
}

std::string str(int x) { return std::to_string(x); }

// Thrown out of replay() when abandon() turns true.
struct Abandoned {};

ValidationResult replay(const Instance& inst, const std::vector<Operation>& ops, const std::function<bool()>& abandon) {
  const int m = inst.cells();
  const int k = inst.buffers();
  // content[c]: object in cell c (kNoObject: empty); held[o]: object o is on the arm
  std::vector<int> content(m + 1, kNoObject);
  for (int c = 1; c <= m; ++c) content[c] = inst.startObject(c);
  std::vector<char> held(m + 1, 0);
  int held_count = 0;
  const auto isHeld = [&](int o) { return o >= 1 && o <= m && held[o]; };

  for (std::size_t i = 0; i < ops.size(); ++i) {
    if (abandon && (i & 0x3FFF) == 0x3FFF && abandon()) throw Abandoned{};
    const Operation& op = ops[i];
    const int oi = static_cast<int>(i);
    // built only for a message: a string per operation was most of the replay's time
    const auto head = [i] { return "operation " + std::to_string(i) + ": "; };
    if (op.cell < 1 || op.cell > m)
      return fail(Violation::kInvalidCell, oi, op.cell, -1,
                  head() + "cell " + str(op.cell) + " is not in 1.." + str(m));
    if (op.pick == kNoObject && op.place == kNoObject)
      return fail(Violation::kEmptyOperation, oi, op.cell, -1, head() + "neither picks nor places");
    const int here = content[op.cell];
    if (op.pick != kNoObject && op.pick != here)
      return fail(Violation::kPickNotInCell, oi, op.cell, op.pick,
                  head() + "picks object " + str(op.pick) + " but cell " + str(op.cell) +
                      (here == kNoObject ? " is empty" : " holds object " + str(here)));
    // the placed object must be on the arm before the operation, not the one just lifted
    if (op.place != kNoObject && !isHeld(op.place))
      return fail(Violation::kPlaceNotHeld, oi, op.cell, op.place,
                  head() + "places object " + str(op.place) + ", which the arm does not hold");
    if (op.place != kNoObject && op.pick == kNoObject && here != kNoObject)
      return fail(Violation::kCellOccupied, oi, op.cell, here,
                  head() + "places object " + str(op.place) + " into cell " + str(op.cell) +
                      ", which still holds object " + str(here));
    if (op.pick != kNoObject) {
      held[op.pick] = 1;
      ++held_count;
      content[op.cell] = kNoObject;
    }
    if (op.place != kNoObject) {
      held[op.place] = 0;
      --held_count;
      content[op.cell] = op.place;
    }
    if (held_count > k)
      return fail(Violation::kBufferOverflow, oi, op.cell, op.pick,
                  head() + "the arm holds " + str(held_count) + " objects, more than its " + str(k) +
                      " buffer" + (k == 1 ? "" : "s"));
  }
  if (held_count > 0) {
    int first = 0;
    for (int o = 1; o <= m && !first; ++o)
      if (held[o]) first = o;
    return fail(Violation::kStillHeld, -1, -1, first,
                "final state: the arm still holds " + str(held_count) + " object" +
                    (held_count == 1 ? "" : "s") + " (first: object " + str(first) + ")");
  }
  for (int c = 1; c <= m; ++c)
    if (content[c] != inst.goalObject(c))
      return fail(Violation::kFinalNotGoal, -1, c, content[c],
                  "final arrangement: cell " + str(c) + " holds object " + str(content[c]) +
                      ", not its goal object " + str(inst.goalObject(c)));
  ValidationResult ok;
  ok.valid = true;
  ok.cost = planCost(inst, ops);
  return ok;
}

}  // namespace

const char* violationName(Violation v) {
  switch (v) {
    case Violation::kNone: return "none";
    case Violation::kInvalidCell: return "invalid_cell";
    case Violation::kEmptyOperation: return "empty_operation";
    case Violation::kPickNotInCell: return "pick_not_in_cell";
    case Violation::kPlaceNotHeld: return "place_not_held";
    case Violation::kCellOccupied: return "cell_occupied";
    case Violation::kBufferOverflow: return "buffer_overflow";
    case Violation::kStillHeld: return "still_held";
    case Violation::kFinalNotGoal: return "final_not_goal";
  }
  return "?";
}

ValidationResult validatePlan(const Instance& instance, const std::vector<Operation>& ops) {
  return *validatePlan(instance, ops, {});
}

std::optional<ValidationResult> validatePlan(const Instance& instance, const std::vector<Operation>& ops,
                                             const std::function<bool()>& abandon) {
  try {
    ValidationResult r = replay(instance, ops, abandon);
    r.operations = ops.size();
    return r;
  } catch (const Abandoned&) {
    return std::nullopt;
  }
}

}  // namespace rearrange::lattice
