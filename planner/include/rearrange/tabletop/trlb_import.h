#pragma once
// Importer for the public TRLB disk suite (Gao et al., ICRA 2022): two arrangement files
// (fields Object_Radius, Object_Shape, Workspace_Density, Workspace_Height, Workspace_Width,
// number_of_objects, point_list) make one instance, object i being row i of both point lists.
// Coordinates are divided by `units_per_metre` (1000 by default: the 1000 x 1000 workspace
// becomes a 1 m table). TRLB counts touching disks as colliding; we allow touching, so every
// valid TRLB arrangement is valid here.
#include <string>

#include "rearrange/common/json_reader.h"
#include "rearrange/tabletop/instance.h"

namespace rearrange::tabletop {

struct TrlbImportDef {
  double units_per_metre = 1000.0;
  RobotType robot = RobotType::kStationary;
  // Manipulation cost in TRLB units (the papers use 1), divided by units_per_metre too.
  double manipulation_cost_units = 1.0;
};

Instance importTrlbPair(const std::string& start_path, const std::string& goal_path,
                        const TrlbImportDef& def);
// The same from parsed files; the names prefix error messages as the paths do above.
Instance importTrlbJson(const Json& start, const Json& goal, const TrlbImportDef& def,
                        const std::string& start_name = "start", const std::string& goal_name = "goal");

}  // namespace rearrange::tabletop
