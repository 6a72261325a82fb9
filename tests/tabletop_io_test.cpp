// Strict reading of instances and plans: round trips, and one case per class of malformed
// input, each naming the field.
#include <gtest/gtest.h>

#include "rearrange/tabletop/io.h"
#include "support/tabletop_scenes.h"

namespace rearrange::tabletop {
namespace {

const char* kValid = R"({
  "type": "tabletop", "name": "n", "table": {"size": [1.0, 1.0]},
  "robot": {"type": "stationary", "start": [0.5, 0.0]}, "manipulation_cost": 1.0,
  "objects": [{"id": 0, "radius": 0.05, "start": [0.2, 0.3], "goal": [0.7, 0.6]},
              {"id": 5, "radius": 0.07, "start": [0.5, 0.5], "goal": [0.3, 0.7]}]})";

std::string errorOf(const std::string& text) {
  try {
    instanceFromJson(parseJson(text, "instance"));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Replace the first occurrence of `from` in the valid instance.
std::string variant(const std::string& from, const std::string& to) {
  std::string s = kValid;
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return s.replace(pos, from.size(), to);
}

TEST(InstanceIoTest, ReadsTheDocumentedFormat) {
  const Instance inst = instanceFromJson(parseJson(kValid, "x"));
  EXPECT_EQ(inst.size(), 2u);
  EXPECT_EQ(inst.disk(1).id, 5);
  EXPECT_EQ(inst.indexOf(5), 1);
  EXPECT_EQ(inst.indexOf(3), -1);
  EXPECT_DOUBLE_EQ(inst.radius(1), 0.07);
  EXPECT_EQ(inst.robot().type, RobotType::kStationary);
}

TEST(InstanceIoTest, RoundTripIsExact) {
  const Instance a = testing::swapScene(RobotType::kMobile);
  const std::string text = toText(instanceToJson(a));
  const Instance b = instanceFromJson(parseJson(text, "x"));
  EXPECT_EQ(text, toText(instanceToJson(b)));
  EXPECT_EQ(b.robot().type, RobotType::kMobile);
}

struct BadCase {
  const char* what;
  std::string text;
  const char* expected;  // substring of the message
};

TEST(InstanceIoTest, MalformedInputNamesTheField) {
  const std::vector<BadCase> cases = {
      {"empty", "", "not valid JSON"},
      {"truncated", std::string(kValid).substr(0, 80), "not valid JSON"},
      {"not an object", "[1, 2]", "must be an object"},
      {"wrong type tag", variant("\"tabletop\"", "\"lattice\""), "type: must be \"tabletop\""},
      {"missing table", variant("\"table\": {\"size\": [1.0, 1.0]},", ""), "table: is missing"},
      {"unknown field", variant("\"name\": \"n\"", "\"nme\": \"n\""), "nme: unknown field"},
      {"unknown nested field", variant("\"id\": 0,", "\"id\": 0, \"mass\": 1,"), "objects[0].mass: unknown field"},
      {"string for number", variant("\"radius\": 0.05", "\"radius\": \"0.05\""), "objects[0].radius: must be a number"},
      {"negative radius", variant("\"radius\": 0.05", "\"radius\": -0.1"), "objects[0].radius: must be positive, got -0.1"},
      {"infinite value", variant("\"radius\": 0.05", "\"radius\": 1e999"), "number overflow parsing '1e999'"},
      {"NaN token", variant("\"radius\": 0.05", "\"radius\": NaN"), "not valid JSON"},
      {"point of 3", variant("\"start\": [0.2, 0.3]", "\"start\": [0.2, 0.3, 0]"), "objects[0].start: must have 2 elements"},
      {"fractional id", variant("\"id\": 0", "\"id\": 0.5"), "objects[0].id: must be an integer"},
      {"negative id", variant("\"id\": 0", "\"id\": -3"), "objects[0].id: must be non-negative"},
      {"duplicate id", variant("\"id\": 5", "\"id\": 0"), "objects[1].id: duplicate id 0"},
      {"robot type", variant("\"stationary\"", "\"flying\""), "robot.type: must be stationary or mobile"},
      {"zero table", variant("[1.0, 1.0]", "[0.0, 1.0]"), "table.size[0]: must be positive"},
      {"absurd table", variant("[1.0, 1.0]", "[1e7, 1.0]"), "table.size: each side must be at most"},
      {"negative MC", variant("\"manipulation_cost\": 1.0", "\"manipulation_cost\": -1"), "manipulation_cost: must be non-negative"},
      {"off-table start", variant("[0.2, 0.3]", "[0.02, 0.3]"), "objects[0].start: disk of radius 0.05"},
      {"off-table goal", variant("[0.7, 0.6]", "[0.7, 1.6]"), "objects[0].goal:"},
      {"overlapping starts", variant("[0.2, 0.3]", "[0.5, 0.42]"), "objects[0] and objects[1] overlap in the start arrangement"},
      {"overlapping goals", variant("[0.7, 0.6]", "[0.3, 0.65]"), "objects[0] and objects[1] overlap in the goal arrangement"},
      {"null field", variant("\"manipulation_cost\": 1.0", "\"manipulation_cost\": null"), "manipulation_cost: must not be null"},
      {"reach not a number", variant("\"start\": [0.5, 0.0]}", "\"start\": [0.5, 0.0], \"reach\": \"far\"}"),
       "robot.reach: must be a number"},
      {"reach of a stationary arm", variant("\"start\": [0.5, 0.0]}", "\"start\": [0.5, 0.0], \"reach\": 0.5}"),
       "robot.reach: only a mobile robot has a reach"},
      {"zero reach",
       variant("\"stationary\", \"start\": [0.5, 0.0]}", "\"mobile\", \"start\": [0.5, 0.0], \"reach\": 0}"),
       "robot.reach: must be positive, got 0"},
      {"absurd reach",
       variant("\"stationary\", \"start\": [0.5, 0.0]}", "\"mobile\", \"start\": [0.5, 0.0], \"reach\": 1e9}"),
       "robot.reach: must be at most"},
      {"objects not array",
       R"({"type": "tabletop", "table": {"size": [1, 1]}, "robot": {"type": "mobile", "start": [0, 0]},
           "manipulation_cost": 1, "objects": 3})",
       "objects: must be an array"},
  };
  for (const BadCase& c : cases) {
    const std::string msg = errorOf(c.text);
    EXPECT_NE(msg.find(c.expected), std::string::npos) << c.what << ": got \"" << msg << "\"";
  }
}

TEST(InstanceIoTest, ReachIsReadAndWrittenOnlyWhenGiven) {
  const std::string without = toText(instanceToJson(testing::swapScene(RobotType::kMobile)));
  EXPECT_EQ(without.find("reach"), std::string::npos);
  const Instance inst = instanceFromJson(parseJson(
      variant("\"stationary\", \"start\": [0.5, 0.0]}", "\"mobile\", \"start\": [0.5, 0.0], \"reach\": 0.45}"), "x"));
  ASSERT_TRUE(inst.robot().reach.has_value());
  EXPECT_EQ(*inst.robot().reach, 0.45);
  const std::string text = toText(instanceToJson(inst));
  EXPECT_NE(text.find("\"reach\": 0.45"), std::string::npos) << text;
  EXPECT_EQ(text, toText(instanceToJson(instanceFromJson(parseJson(text, "x")))));
}

TEST(PlanIoTest, StandsAreReadAndWrittenOnlyWhenGiven) {
  const Plan plan = planFromJson(parseJson(R"({"type": "tabletop-plan", "actions": [
      {"object": 1, "pick": [0.7, 0.5], "place": [0.8, 0.2], "pick_stand": [1.0, 0.5]},
      {"object": 0, "pick": [0.3, 0.5], "place": [0.7, 0.5], "place_stand": [0.7, 1.0]}]})", "p"));
  ASSERT_EQ(plan.actions.size(), 2u);
  EXPECT_EQ(plan.actions[0].pick_stand, Vec2(1.0, 0.5));
  EXPECT_FALSE(plan.actions[0].place_stand.has_value());
  EXPECT_FALSE(plan.actions[1].pick_stand.has_value());
  EXPECT_EQ(plan.actions[1].place_stand, Vec2(0.7, 1.0));
  const std::string text = toText(planToJson(plan));
  // written after the action's place, and only where given (one each here)
  ASSERT_NE(text.find("\"pick_stand\""), std::string::npos) << text;
  EXPECT_GT(text.find("\"pick_stand\""), text.find("\"place\""));
  EXPECT_EQ(text.find("\"pick_stand\"", text.find("\"pick_stand\"") + 1), std::string::npos);
  EXPECT_EQ(text.find("\"place_stand\"", text.find("\"place_stand\"") + 1), std::string::npos);
  EXPECT_EQ(text, toText(planToJson(planFromJson(parseJson(text, "p")))));
  Plan bare = plan;
  for (Action& a : bare.actions) a.pick_stand = a.place_stand = std::nullopt;
  EXPECT_EQ(toText(planToJson(bare)).find("stand"), std::string::npos);
}

TEST(PlanIoTest, RoundTripAndOptionalFields) {
  Plan plan;
  plan.planner = "trlb";
  plan.actions = testing::swapScenePlan();
  plan.cost = {1.5, 0.005, 1.505};
  plan.stats.seed = 7;
  plan.stats.trace = {{0.001, 1, 2.5}, {0.003, 7, 1.505}};
  plan.stats.counters["samples"] = 12;
  plan.stats.profile = "paper";
  const std::string text = toText(planToJson(plan));
  const Plan back = planFromJson(parseJson(text, "plan"));
  EXPECT_EQ(text, toText(planToJson(back)));
  EXPECT_EQ(back.stats.profile, "paper");
  EXPECT_EQ(back.actions.size(), 5u);
  // a hand-written plan needs only type and actions
  const Plan minimal = planFromJson(parseJson(
      R"({"type": "tabletop-plan", "actions": [{"object": 1, "pick": [0.7, 0.5], "place": [0.8, 0.2]}]})", "p"));
  EXPECT_EQ(minimal.actions.size(), 1u);
}

TEST(PlanIoTest, MalformedPlansNameTheField) {
  const auto err = [](const std::string& text) -> std::string {
    try {
      planFromJson(parseJson(text, "plan"));
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(err(R"({"type": "tabletop-plan"})").find("actions: is missing"), std::string::npos);
  EXPECT_NE(err(R"({"type": "tabletop-plan", "actions": [{"object": 1, "pick": [0, 0]}]})").find("actions[0].place: is missing"),
            std::string::npos);
  EXPECT_NE(err(R"({"type": "tabletop-plan", "actions": [], "status": "great"})").find("status: must be"),
            std::string::npos);
  EXPECT_NE(err(R"({"type": "tabletop-plan", "actions": [], "cost": {"total": 1}})").find("cost.travel: is missing"),
            std::string::npos);
  EXPECT_NE(err(R"({"type": "tabletop-plan", "actions": [], "extra": 1})").find("extra: unknown field"),
            std::string::npos);
  EXPECT_NE(err(R"({"type": "tabletop-plan", "actions": [{"object": 1, "pick": [0, 0], "place": [0, 0],
                                                           "pick_stand": [0]}]})")
                .find("actions[0].pick_stand: must have 2 elements"),
            std::string::npos);
  EXPECT_NE(err(R"({"type": "tabletop-plan", "actions": [{"object": 1, "pick": [0, 0], "place": [0, 0],
                                                           "place_stand": "left"}]})")
                .find("actions[0].place_stand: must be an array"),
            std::string::npos);
  EXPECT_NE(err(R"({"type": "tabletop-plan", "actions": [{"object": "a", "pick": [0, 0], "place": [0, 0]}]})")
                .find("actions[0].object: must be an integer"),
            std::string::npos);
}

}  // namespace
}  // namespace rearrange::tabletop
