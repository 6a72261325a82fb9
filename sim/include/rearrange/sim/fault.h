#pragma once
// Faults provoked on purpose, to test recovery: an object pushed away between two actions (or
// before the first look: a start pose that is off), or the held object dropped once lifted.
// From C++ (SimConfig::faults), the command line (--faults FILE) and Python (faults=[...]),
// in the JSON of docs/formats.md ("Provoked faults"):
//   [{"kind": "push", "action": 3, "object": 5, "offset_mm": [10, 0]},
//    {"kind": "drop", "action": 2}]
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rearrange/common/json_reader.h"

namespace rearrange::sim {

// kPush: before action `action` starts (after the robot's last look; -1: before the first
// look), object `object` (id) is pushed by offset_mm. kDrop: during action `action`, the cup
// lets its object go once it is lifted. Actions are numbered in the order executed.
struct Fault {
  enum Kind { kPush, kDrop };
  Kind kind = kPush;
  int action = 0;
  int object = 0;                      // kPush
  Eigen::Vector2d offset_mm{0, 0};     // kPush, instance millimetres
};

// Throws InputError naming the field (e.g. "faults.json[1].offset_mm: ...").
std::vector<Fault> faultsFromJson(const Json& j, const std::string& path);
std::vector<Fault> readFaultsFile(const std::string& path);
Json faultsToJson(const std::vector<Fault>& faults);

}  // namespace rearrange::sim
