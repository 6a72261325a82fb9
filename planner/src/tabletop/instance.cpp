#include "rearrange/tabletop/instance.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <unordered_map>

#include "rearrange/common/input_error.h"

namespace rearrange::tabletop {
namespace {

// Limits that separate absurd input from merely large input.
constexpr double kMaxTableSide = 1000.0;   // [m]
constexpr std::size_t kMaxObjects = 100000;
// The robot's start and MC: with these, every cost the other limits allow stays far from
// overflow (a plan of 10^9 actions costs at most about 10^15).
constexpr double kMaxCoordinate = 1e6;         // [m], |robot.start[i]|
constexpr double kMaxManipulationCost = 1e6;   // [m]

std::string num(double x) {
  std::ostringstream ss;
  ss.precision(10);
  ss << x;
  return ss.str();
}

std::string pointText(const Vec2& p) { return "[" + num(p.x()) + ", " + num(p.y()) + "]"; }

void requireFinite(double x, const std::string& field) {
  if (!std::isfinite(x)) throw InputError(field + ": must be finite, got " + num(x));
}

}  // namespace

const char* robotTypeName(RobotType type) {
  return type == RobotType::kStationary ? "stationary" : "mobile";
}

RobotType parseRobotType(const std::string& text, const std::string& field) {
  if (text == "stationary") return RobotType::kStationary;
  if (text == "mobile") return RobotType::kMobile;
  throw InputError(field + ": must be stationary or mobile, got \"" + text + "\"");
}

std::pair<int, int> findOverlap(const std::vector<double>& radii, const Arrangement& arr) {
  const std::size_t n = arr.size();
  if (n < 2) return {-1, -1};
  // uniform grid with cells at least as wide as the largest diameter: colliding disks are in
  // neighbouring cells; at most 2^20 cells across the arrangement, so that tiny radii (1e-300)
  // cannot overflow the cell indices
  double lo_x = arr[0].x(), lo_y = arr[0].y(), hi_x = lo_x, hi_y = lo_y;
  for (const Vec2& p : arr) {
    lo_x = std::min(lo_x, p.x());
    lo_y = std::min(lo_y, p.y());
    hi_x = std::max(hi_x, p.x());
    hi_y = std::max(hi_y, p.y());
  }
  const double cell = std::max(2.0 * *std::max_element(radii.begin(), radii.end()),
                               std::max(hi_x - lo_x, hi_y - lo_y) / (1 << 20));
  if (!(cell > 0)) return {-1, -1};
  // cell coordinates packed into one key (two's-complement wrap-around keeps them distinct)
  const auto key = [](long cx, long cy) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(cx)) << 32) | static_cast<std::uint32_t>(cy);
  };
  std::unordered_map<std::uint64_t, std::vector<int>> grid;
  grid.reserve(n * 2);
  std::pair<int, int> first{-1, -1};
  for (std::size_t i = 0; i < n; ++i) {
    const long cx = static_cast<long>(std::floor((arr[i].x() - lo_x) / cell));
    const long cy = static_cast<long>(std::floor((arr[i].y() - lo_y) / cell));
    for (long dx = -1; dx <= 1; ++dx)
      for (long dy = -1; dy <= 1; ++dy) {
        auto it = grid.find(key(cx + dx, cy + dy));
        if (it == grid.end()) continue;
        for (int j : it->second)
          if (disksCollide(arr[i], radii[i], arr[j], radii[j])) {
            const std::pair<int, int> pair{j, static_cast<int>(i)};
            if (first.first < 0 || pair < first) first = pair;
          }
      }
    grid[key(cx, cy)].push_back(static_cast<int>(i));
  }
  return first;
}

Instance::Instance(InstanceDef def) : def_(std::move(def)) {
  for (std::size_t i = 0; i < def_.disks.size(); ++i) index_of_id_[def_.disks[i].id] = static_cast<int>(i);
}

Instance Instance::create(InstanceDef def) {
  const Table& t = def.table;
  requireFinite(t.width, "table.size[0]");
  requireFinite(t.height, "table.size[1]");
  if (t.width <= 0) throw InputError("table.size[0]: must be positive, got " + num(t.width));
  if (t.height <= 0) throw InputError("table.size[1]: must be positive, got " + num(t.height));
  if (t.width > kMaxTableSide || t.height > kMaxTableSide)
    throw InputError("table.size: each side must be at most " + num(kMaxTableSide) + " m, got [" +
                     num(t.width) + ", " + num(t.height) + "]");
  for (int i = 0; i < 2; ++i) {
    const std::string field = "robot.start[" + std::to_string(i) + "]";
    requireFinite(def.robot.start[i], field);
    if (std::abs(def.robot.start[i]) > kMaxCoordinate)
      throw InputError(field + ": must be within +-" + num(kMaxCoordinate) + " m, got " +
                       num(def.robot.start[i]));
  }
  if (const std::optional<double>& reach = def.robot.reach) {
    if (def.robot.type != RobotType::kMobile)
      throw InputError("robot.reach: only a mobile robot has a reach (the stationary arm reaches "
                       "the whole table)");
    requireFinite(*reach, "robot.reach");
    if (*reach <= 0) throw InputError("robot.reach: must be positive, got " + num(*reach));
    if (*reach > kMaxCoordinate)
      throw InputError("robot.reach: must be at most " + num(kMaxCoordinate) + " m, got " + num(*reach));
  }
  requireFinite(def.manipulation_cost, "manipulation_cost");
  if (def.manipulation_cost < 0)
    throw InputError("manipulation_cost: must be non-negative, got " + num(def.manipulation_cost));
  if (def.manipulation_cost > kMaxManipulationCost)
    throw InputError("manipulation_cost: must be at most " + num(kMaxManipulationCost) + ", got " +
                     num(def.manipulation_cost));
  if (def.disks.size() > kMaxObjects)
    throw InputError("objects: at most " + std::to_string(kMaxObjects) + " objects, got " +
                     std::to_string(def.disks.size()));

  std::unordered_map<int, std::size_t> seen;
  std::vector<double> radii;
  for (std::size_t i = 0; i < def.disks.size(); ++i) {
    const Disk& d = def.disks[i];
    const std::string f = "objects[" + std::to_string(i) + "]";
    if (d.id < 0) throw InputError(f + ".id: must be non-negative, got " + std::to_string(d.id));
    auto [it, fresh] = seen.emplace(d.id, i);
    if (!fresh)
      throw InputError(f + ".id: duplicate id " + std::to_string(d.id) + " (also objects[" +
                       std::to_string(it->second) + "])");
    requireFinite(d.radius, f + ".radius");
    if (d.radius <= 0) throw InputError(f + ".radius: must be positive, got " + num(d.radius));
    if (2 * d.radius > std::min(t.width, t.height))
      throw InputError(f + ".radius: the disk does not fit on the table, got " + num(d.radius));
    requireFinite(d.start.x(), f + ".start[0]");
    requireFinite(d.start.y(), f + ".start[1]");
    requireFinite(d.goal.x(), f + ".goal[0]");
    requireFinite(d.goal.y(), f + ".goal[1]");
    if (!diskOnTable(t, d.start, d.radius))
      throw InputError(f + ".start: disk of radius " + num(d.radius) + " at " + pointText(d.start) +
                       " is not fully on the table");
    if (!diskOnTable(t, d.goal, d.radius))
      throw InputError(f + ".goal: disk of radius " + num(d.radius) + " at " + pointText(d.goal) +
                       " is not fully on the table");
    radii.push_back(d.radius);
  }
  Instance inst(std::move(def));
  for (const bool start : {true, false}) {
    const auto [a, b] = findOverlap(radii, start ? inst.startArrangement() : inst.goalArrangement());
    if (a >= 0)
      throw InputError("objects[" + std::to_string(a) + "] and objects[" + std::to_string(b) +
                       "] overlap in the " + (start ? "start" : "goal") + " arrangement");
  }
  return inst;
}

int Instance::indexOf(int id) const {
  auto it = index_of_id_.find(id);
  return it == index_of_id_.end() ? -1 : it->second;
}

Arrangement Instance::startArrangement() const {
  Arrangement a;
  a.reserve(def_.disks.size());
  for (const auto& d : def_.disks) a.push_back(d.start);
  return a;
}

Arrangement Instance::goalArrangement() const {
  Arrangement a;
  a.reserve(def_.disks.size());
  for (const auto& d : def_.disks) a.push_back(d.goal);
  return a;
}

}  // namespace rearrange::tabletop
