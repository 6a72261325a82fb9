#pragma once
// A tabletop rearrangement instance: a table, a robot cost model, and labelled disks with start
// and goal poses. Instances are immutable values; Instance::create() checks every invariant
// (finite numbers, unique ids, positive radii, valid start and goal arrangements) and throws
// InputError naming the offending field.
#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "rearrange/tabletop/geometry.h"

namespace rearrange::tabletop {

enum class RobotType { kStationary, kMobile };

const char* robotTypeName(RobotType type);
// Throws InputError("FIELD: must be stationary or mobile, got X").
RobotType parseRobotType(const std::string& text, const std::string& field);

struct Robot {
  // (a constructor rather than an aggregate, so that {type, start} needs no reach)
  Robot() = default;
  Robot(RobotType robot_type, const Vec2& start_at, std::optional<double> reach_radius = std::nullopt)
      : type(robot_type), start(start_at), reach(reach_radius) {}

  RobotType type = RobotType::kStationary;
  // Stationary: the end effector's start point. Mobile: the base's start point; travel is
  // measured from its projection onto the table boundary.
  Vec2 start{0.5, 0.0};
  // Mobile only, optional: the radius around a standing point on the boundary within which the
  // arm picks and places [instance units]. Absent, the arm reaches wherever the base stands.
  std::optional<double> reach;
};

struct Disk {
  int id = 0;         // unique, non-negative
  double radius = 0;  // [m], positive
  Vec2 start{0, 0};   // centre in the start arrangement
  Vec2 goal{0, 0};    // centre in the goal arrangement
};

// An arrangement: centre of object index i (index into Instance::disks(), not the id).
using Arrangement = std::vector<Vec2>;

// The definition a caller fills in; create() validates it.
struct InstanceDef {
  std::string name;
  Table table;
  Robot robot;
  double manipulation_cost = 1.0;  // MC, cost of one pick-and-place in travel units
  std::vector<Disk> disks;
};

class Instance {
 public:
  // Validates the definition; field paths in errors follow the JSON format
  // ("objects[3].radius", "table.size").
  static Instance create(InstanceDef def);

  const std::string& name() const { return def_.name; }
  const Table& table() const { return def_.table; }
  const Robot& robot() const { return def_.robot; }
  double manipulationCost() const { return def_.manipulation_cost; }
  const std::vector<Disk>& disks() const { return def_.disks; }
  std::size_t size() const { return def_.disks.size(); }
  const Disk& disk(std::size_t index) const { return def_.disks[index]; }
  double radius(std::size_t index) const { return def_.disks[index].radius; }
  // Index of the disk with this id, or -1.
  int indexOf(int id) const;

  Arrangement startArrangement() const;
  Arrangement goalArrangement() const;
  const InstanceDef& definition() const { return def_; }

 private:
  explicit Instance(InstanceDef def);
  InstanceDef def_;
  std::unordered_map<int, int> index_of_id_;
};

// Index pair (i, j), i < j, of the first overlapping pair, or (-1, -1). O(n log n) on average.
std::pair<int, int> findOverlap(const std::vector<double>& radii, const Arrangement& arrangement);

}  // namespace rearrange::tabletop
