#pragma once
// `rearrange stands INSTANCE PLAN` and `rearrange plan ... --optimize-stands`: the stand
// optimiser (rearrange/tabletop/stands.h) applied to a plan.
#include <string>

#include "cli.h"
#include "rearrange/tabletop/instance.h"
#include "rearrange/tabletop/plan.h"

namespace rearrange::cli {

// Throws InputError naming `instance_path` and robot.type unless the robot is mobile.
void requireStands(const tabletop::Instance& inst, const std::string& instance_path);

// The plan with the stands that minimise the base's travel and its cost recomputed; says on
// stderr what the travel was and is. Throws InputError when some location is beyond reach of
// every boundary point.
tabletop::Plan fitStandsReportingTravel(const tabletop::Instance& inst, tabletop::Plan plan);

void declareStandsCommand(Commands& cli);

}  // namespace rearrange::cli
