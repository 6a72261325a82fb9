#pragma once
// JSON formats of lattice instances and plans (issue 2, "Lattice instance and plan formats").
// Reading is strict and throws InputError naming the field; writing produces the same format,
// numbers with full precision so that a round trip is exact.
#include <string>

#include "rearrange/common/json_reader.h"
#include "rearrange/lattice/instance.h"
#include "rearrange/lattice/plan.h"
#include "rearrange/lattice/validator.h"

namespace rearrange::lattice {

// {"type": "lattice", "shape": [R, C], "buffers": k, "pick_swap_cost": x, "travel_cost": y,
//  "start": [...], "goal": [...]}; an optional "name" (text) is accepted and written when set.
Instance instanceFromJson(const Json& j);
Json instanceToJson(const Instance& instance);
Instance readInstanceFile(const std::string& path);

// Plans are read without an instance; the validator relates them to one. "type" and
// "operations" are required; "planner", "status", "cost" and "stats" are optional but checked
// when present. Cells and objects must be positive integers; "pick"/"place" may be null.
Plan planFromJson(const Json& j);
Json planToJson(const Plan& plan);
Json costToJson(const PlanCost& cost);
Plan readPlanFile(const std::string& path);

// What `rearrange lattice validate` prints: {"valid", "reason", "operations", "cost"} (cost
// null when invalid), and for an invalid plan "violation" and "operation_index".
Json validationToJson(const ValidationResult& result);

// Pretty JSON text with a trailing newline, as every file of ours is written.
std::string toText(const Json& j);

}  // namespace rearrange::lattice
