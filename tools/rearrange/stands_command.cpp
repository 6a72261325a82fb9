// rearrange stands: the stands of a plan's actions, chosen to minimise the base's travel.
#include "stands_command.h"

#include <iostream>
#include <memory>

#include "commands.h"
#include "rearrange/common/input_error.h"
#include "rearrange/common/json_reader.h"
#include "rearrange/tabletop/cost.h"
#include "rearrange/tabletop/io.h"
#include "rearrange/tabletop/stands.h"

namespace rearrange::cli {
namespace tt = rearrange::tabletop;

void requireStands(const tt::Instance& inst, const std::string& instance_path) {
  if (inst.robot().type != tt::RobotType::kMobile)
    throw InputError(instance_path +
                     ": robot.type: stands are where a mobile base stops; the robot is stationary");
}

tt::Plan fitStandsReportingTravel(const tt::Instance& inst, tt::Plan plan) {
  const double travel = tt::planCost(inst, plan.actions).travel;
  plan = tt::withOptimalStands(inst, std::move(plan));
  std::cerr << "stands: travel " << Json(travel).dump() << " -> " << Json(plan.cost.travel).dump()
            << "\n";
  return plan;
}

namespace {

struct StandsArgs {
  std::string instance, plan, out;
};

int stands(const StandsArgs& a) {
  const tt::Instance inst = tt::readInstanceFile(a.instance);
  const tt::Plan plan = tt::readPlanFile(a.plan);
  requireStands(inst, a.instance);
  tt::Plan optimised;
  try {
    optimised = fitStandsReportingTravel(inst, plan);
  } catch (const InputError& e) {
    // the files are well formed; the plan asks for what the arm cannot reach
    std::cerr << "stands: " << a.plan << ": " << e.what() << "; nothing written\n";
    return 1;
  }
  emit(tt::toText(tt::planToJson(optimised)), a.out);
  return 0;
}

}  // namespace

void declareStandsCommand(Commands& cli) {
  auto a = std::make_shared<StandsArgs>();
  CLI::App& c = cli.add(
      cli.root(), "stands", "where a mobile base stands for each pick and place of a plan",
      "  The same actions, each with pick_stand and place_stand: the boundary points within\n"
      "  robot.reach of the locations that minimise the base's travel along the perimeter (an\n"
      "  exact dynamic programme). Without robot.reach one stand, the base's start, serves every\n"
      "  action. The cost never rises. The actions are not otherwise checked (validate does).\n"
      "  Exit 0 written, 1 a location is beyond reach of the whole boundary (nothing written),\n"
      "  2 bad input (a stationary robot has no stands).",
      [a] { return stands(*a); });
  positional(c, "INSTANCE", a->instance, "the instance file (a mobile robot)");
  positional(c, "PLAN", a->plan, "the plan file");
  option(c, "-o", a->out, "PLAN2", "write the plan with its stands here (default: stdout)");
  c.group(kTabletopGroup);
}

}  // namespace rearrange::cli
