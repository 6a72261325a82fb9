#pragma once
// URDF -> RobotModel through urdfdom, the standard ROS parser. Only serial chains: the chain from
// `root_link` to `tip_link` is kept; fixed joints on it (and fixed children hanging off it) are
// merged into their parent link; links above the root (e.g. a "world" link) are dropped, so the
// caller places the root with a base pose. Mesh file names are resolved to absolute paths:
// relative to the URDF's folder, "package://NAME/rest" as the URDF's folder + "rest".
#include <string>

#include "rearrange/robots/model.h"

namespace rearrange::robots {

// Throws std::runtime_error naming the file and the problem (unreadable file, missing link,
// a joint type other than revolute, continuous, prismatic or fixed on the chain).
RobotModel loadUrdf(const std::string& path, const std::string& root_link,
                    const std::string& tip_link);

}  // namespace rearrange::robots
