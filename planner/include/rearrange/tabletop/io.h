#pragma once
// JSON formats of instances and plans (docs/formats.md). Reading is strict and throws
// InputError naming the field; writing produces the same format, numbers with full precision
// so that a round trip is exact.
#include <string>

#include "rearrange/common/json_reader.h"
#include "rearrange/tabletop/instance.h"
#include "rearrange/tabletop/plan.h"
#include "rearrange/tabletop/validator.h"

namespace rearrange::tabletop {

Instance instanceFromJson(const Json& j);
Json instanceToJson(const Instance& instance);
Instance readInstanceFile(const std::string& path);

// Plans are read without an instance; the validator relates them to one. "type" and "actions"
// are required; "planner", "status", "cost" and "stats" are optional but checked when present.
Plan planFromJson(const Json& j);
Json planToJson(const Plan& plan);
Json costToJson(const PlanCost& cost);
Plan readPlanFile(const std::string& path);

// What `rearrange validate` prints: {"valid", "reason", "actions", "cost"} (cost null when
// invalid), and for an invalid plan "violation" and "action_index".
Json validationToJson(const ValidationResult& result);

// Pretty JSON text with a trailing newline, as every file of ours is written.
std::string toText(const Json& j);

}  // namespace rearrange::tabletop
