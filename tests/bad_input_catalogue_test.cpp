// The bad-input catalogue (issue 9): malformed inputs run through the real command-line program,
// for every subcommand they apply to. Each row names the exit code (2: bad input) and a fragment
// of the message that names the field, and every failure must leave the scratch directory exactly
// as it was: no output file, no temporary file, nothing half-written.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "rearrange/common/json_reader.h"
#include "support/cli_runner.h"

namespace rearrange {
namespace {

namespace fs = std::filesystem;
using testing::CliResult;
using testing::readText;
using testing::runCli;
using testing::ScratchDir;

const std::string kScenes = REARRANGE_SCENES;

struct Row {
  std::string args;      // "{d}" stands for the scratch directory, "{f}" for the row's file
  std::string fragment;  // must appear in stderr
  int exit_code = 2;
};

// A malformed file and the fragment its message must contain.
struct BadFile {
  std::string text;
  std::string fragment;
};

std::string replaceAll(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size()))
    s.replace(p, from.size(), to);
  return s;
}

// Every file under the directory with its content.
std::map<std::string, std::string> snapshot(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    files[e.path().string()] = e.is_regular_file() ? readText(e.path().string()) : "(directory)";
  return files;
}

// File names and sizes, for messages (the contents can be megabytes).
std::string listing(const std::map<std::string, std::string>& files) {
  std::string out;
  for (const auto& [name, content] : files) out += name + " (" + std::to_string(content.size()) + " bytes) ";
  return out;
}

// A scratch directory holding valid inputs of every kind under fixed names: inst.json and
// plan.json (swap4), lat.json and latplan.json (Fig. 3, 1 x 8), trlb-start.json and
// trlb-goal.json (two disks in the TRLB suite's format).
class Catalogue {
 public:
  Catalogue() {
    dir_.write("inst.json", readText(kScenes + "/swap4.json"));
    dir_.write("plan.json", readText(kScenes + "/swap4.plan.json"));
    dir_.write("lat.json", readText(kScenes + "/lattice/fig3-1x8.json"));
    dir_.write("latplan.json", readText(kScenes + "/lattice/fig3-1x8.plan.json"));
    dir_.write("trlb-start.json", trlb("[[200, 200], [600, 600]]"));
    dir_.write("trlb-goal.json", trlb("[[600, 600], [200, 200]]"));
  }

  static std::string trlb(const std::string& points, const std::string& radius = "100",
                          const std::string& shape = "\"disc\"", const std::string& count = "2") {
    return R"({"Object_Radius": )" + radius + R"(, "Object_Shape": )" + shape +
           R"(, "Workspace_Density": 0.1, "Workspace_Height": 1000, "Workspace_Width": 1000,
               "number_of_objects": )" + count + R"(, "point_list": )" + points + "}";
  }

  // Runs each row once; `file` (when given) is written to bad.json first and is {f}.
  void check(const std::vector<Row>& rows, const BadFile* file = nullptr) {
    if (file) dir_.write("bad.json", file->text);
    const auto before = snapshot(dir_.path());
    for (const Row& row : rows) {
      const std::string args =
          replaceAll(replaceAll(row.args, "{f}", dir_.file("bad.json")), "{d}", dir_.path());
      SCOPED_TRACE(args);
      const CliResult r = runCli(args);
      EXPECT_EQ(r.exit_code, row.exit_code) << "stderr: " << r.err;
      EXPECT_NE(r.err.find(row.fragment), std::string::npos)
          << "expected '" << row.fragment << "' in stderr: " << r.err;
      EXPECT_EQ(r.out, "") << "nothing on stdout after a failure";
      const auto after = snapshot(dir_.path());
      EXPECT_TRUE(after == before) << "the directory changed, it now holds: " << listing(after);
    }
  }

  // Each bad file through each command, expecting the file's fragment from every one.
  void checkFiles(const std::vector<BadFile>& files, const std::vector<std::string>& commands) {
    for (const BadFile& f : files) {
      std::vector<Row> rows;
      for (const std::string& c : commands) rows.push_back({c, f.fragment});
      check(rows, &f);
    }
  }

 private:
  ScratchDir dir_;
};

// A tabletop instance with these objects on a table of this size.
std::string tabletop(const std::string& objects, const std::string& table = "[1, 1]",
                     const std::string& robot = R"({"type": "stationary", "start": [0.5, 0]})") {
  return R"({"type": "tabletop", "table": {"size": )" + table + R"(}, "robot": )" + robot +
         R"(, "manipulation_cost": 0.001, "objects": [)" + objects + "]}";
}

std::string disk(const std::string& id, const std::string& radius, const std::string& start,
                 const std::string& goal) {
  return R"({"id": )" + id + R"(, "radius": )" + radius + R"(, "start": )" + start + R"(, "goal": )" + goal + "}";
}

const std::string kDiskA = disk("0", "0.1", "[0.2, 0.2]", "[0.8, 0.8]");

// The ways a tabletop instance file can be bad.
std::vector<BadFile> badTabletopInstances() {
  return {
      {"", "bad.json: not valid JSON"},
      {R"({"type": "tabletop", "table": {"size": [1, 1]}, "robot": )", "bad.json: not valid JSON"},
      {"[1, 2, 3]", "(document): must be an object"},
      {std::string(1000000, '[') + std::string(1000000, ']'), "not valid JSON (nested deeper than 100 levels)"},
      {readText(kScenes + "/lattice/fig3-1x8.json"), "type: must be \"tabletop\""},
      {tabletop(disk("0", "\"big\"", "[0.5, 0.5]", "[0.5, 0.5]")), "objects[0].radius: must be a number"},
      {tabletop(disk("\"zero\"", "0.1", "[0.5, 0.5]", "[0.5, 0.5]")), "objects[0].id: must be an integer"},
      {tabletop(disk("0", "0.1", "[0.5]", "[0.5, 0.5]")), "objects[0].start: must have 2 elements"},
      {tabletop(kDiskA, "\"1x1\""), "table.size: must be an array"},
      {tabletop(disk("0", "NaN", "[0.5, 0.5]", "[0.5, 0.5]")), "bad.json: not valid JSON"},
      {tabletop(disk("0", "0.1", "[Infinity, 0.5]", "[0.5, 0.5]")), "bad.json: not valid JSON"},
      {tabletop(disk("0", "0.1", "[0.5, 0.5]", "[1e999, 0.5]")), "bad.json: not valid JSON"},
      {tabletop(disk("0", "1e300", "[0.5, 0.5]", "[0.5, 0.5]")), "objects[0].radius: the disk does not fit"},
      {tabletop(kDiskA, "[1e9, 1]"), "table.size: each side must be at most 1000 m"},
      {tabletop(kDiskA, "[0, 1]"), "table.size[0]: must be positive"},
      {tabletop(disk("0", "-0.1", "[0.5, 0.5]", "[0.5, 0.5]")), "objects[0].radius: must be positive, got -0.1"},
      {tabletop(disk("0", "0", "[0.5, 0.5]", "[0.5, 0.5]")), "objects[0].radius: must be positive"},
      {tabletop(disk("-3", "0.1", "[0.5, 0.5]", "[0.5, 0.5]")), "objects[0].id: must be non-negative"},
      {tabletop(disk("99999999999", "0.1", "[0.5, 0.5]", "[0.5, 0.5]")), "objects[0].id: is too large"},
      {tabletop(kDiskA + ", " + disk("0", "0.1", "[0.5, 0.5]", "[0.5, 0.5]")), "objects[1].id: duplicate id 0"},
      {tabletop(kDiskA + ", " + disk("1", "0.1", "[0.25, 0.25]", "[0.5, 0.5]")),
       "objects[0] and objects[1] overlap in the start arrangement"},
      {tabletop(kDiskA + ", " + disk("1", "0.1", "[0.5, 0.5]", "[0.75, 0.8]")),
       "objects[0] and objects[1] overlap in the goal arrangement"},
      {tabletop(disk("0", "0.1", "[0.5, 0.5]", "[0.95, 0.5]")), "objects[0].goal: disk of radius 0.1"},
      {tabletop(disk("0", "0.1", "[0.5, 0.5]", "[0.5, -3]")), "is not fully on the table"},
      {tabletop(disk("0", "0.1", "[-0.5, 0.5]", "[0.5, 0.5]")), "objects[0].start: disk of radius 0.1"},
      {tabletop(kDiskA, "[1, 1]", R"({"type": "car", "start": [0.5, 0]})"), "robot.type: must be stationary or mobile"},
      {tabletop(kDiskA, "[1, 1]", R"({"type": "mobile"})"), "robot.start: is missing"},
      {R"({"type": "tabletop", "table": {"size": [1, 1]}, "robot": {"type": "stationary", "start": [0.5, 0]},
          "objects": []})",
       "manipulation_cost: is missing"},
      {tabletop(R"({"id": 0, "radius": 0.1, "start": [0.5, 0.5], "goal": [0.5, 0.5], "colour": "red"})"),
       "objects[0].colour: unknown field"},
      // issue 19: numbers beyond the range in which costs stay finite, and repeated keys
      {replaceAll(tabletop(kDiskA), "\"manipulation_cost\": 0.001", "\"manipulation_cost\": 1e308"),
       "manipulation_cost: must be at most 1000000, got 1e+308"},
      {tabletop(kDiskA, "[1, 1]", R"({"type": "stationary", "start": [1e308, 0]})"),
       "robot.start[0]: must be within +-1000000 m, got 1e+308"},
      {tabletop(kDiskA, "[1, 1]", R"({"type": "mobile", "start": [0.5, 0], "start": [0.2, 0]})"),
       "key \"start\" appears twice in one object"},
      // issue 16: the arm's reach
      {tabletop(kDiskA, "[1, 1]", R"({"type": "mobile", "start": [0.5, 0], "reach": -0.5})"),
       "robot.reach: must be positive, got -0.5"},
      {tabletop(kDiskA, "[1, 1]", R"({"type": "mobile", "start": [0.5, 0], "reach": "arm"})"),
       "robot.reach: must be a number"},
      {tabletop(kDiskA, "[1, 1]", R"({"type": "stationary", "start": [0.5, 0], "reach": 0.5})"),
       "robot.reach: only a mobile robot has a reach"},
  };
}

// The ways a tabletop plan file can be bad.
std::vector<BadFile> badTabletopPlans() {
  const auto plan = [](const std::string& actions) {
    return R"({"type": "tabletop-plan", "actions": [)" + actions + "]}";
  };
  return {
      {"", "bad.json: not valid JSON"},
      {R"({"type": "tabletop-plan", "actions": [{"object": 1, "pick": [0.7, )", "bad.json: not valid JSON"},
      {plan(R"({"object": "one", "pick": [0.7, 0.5], "place": [0.8, 0.2]})"), "actions[0].object: must be an integer"},
      {plan(R"({"object": -1, "pick": [0.7, 0.5], "place": [0.8, 0.2]})"), "actions[0].object: must be non-negative"},
      {plan(R"({"object": 1, "pick": [NaN, 0.5], "place": [0.8, 0.2]})"), "bad.json: not valid JSON"},
      {plan(R"({"object": 1, "pick": [0.7, 0.5], "place": [1e999, 0.2]})"), "bad.json: not valid JSON"},
      {plan(R"({"object": 1, "pick": [0.7, 0.5, 0], "place": [0.8, 0.2]})"), "actions[0].pick: must have 2 elements"},
      {plan(R"({"object": 1, "pick": [0.7, 0.5]})"), "actions[0].place: is missing"},
      {plan(R"({"object": 1, "pick": [0.7, 0.5], "place": [0.8, 0.2], "pick_stand": [1]})"),
       "actions[0].pick_stand: must have 2 elements"},
      {plan(R"({"object": 1, "pick": [0.7, 0.5], "place": [0.8, 0.2], "place_stand": "left"})"),
       "actions[0].place_stand: must be an array"},
      {R"({"type": "tabletop-plan"})", "actions: is missing"},
      {R"({"type": "tabletop-plan", "status": "done", "actions": []})", "status: must be solved"},
      {R"({"type": "tabletop-plan", "actions": [], "cost": {"travel": "far"}})", "cost.travel: must be a number"},
      {readText(kScenes + "/swap4.json"), "type: must be \"tabletop-plan\""},
  };
}

std::string latticeText(const std::string& shape, const std::string& start, const std::string& goal,
                        const std::string& buffers = "1", const std::string& travel_cost = "1") {
  return R"({"type": "lattice", "shape": )" + shape + R"(, "buffers": )" + buffers +
         R"(, "pick_swap_cost": 1, "travel_cost": )" + travel_cost + R"(, "start": )" + start +
         R"(, "goal": )" + goal + "}";
}

// The ways a lattice instance file can be bad.
std::vector<BadFile> badLatticeInstances() {
  return {
      {"", "bad.json: not valid JSON"},
      {R"({"type": "lattice", "shape": [1, )", "bad.json: not valid JSON"},
      {latticeText("[1, 3]", "[1, 1, 2]", "[1, 2, 3]"), "start: not a permutation of 1..3 (object 1 appears twice)"},
      {latticeText("[1, 3]", "[1, 2, 4]", "[1, 2, 3]"), "start: not a permutation of 1..3 (start[2] is 4)"},
      {latticeText("[1, 3]", "[1, 2]", "[1, 2, 3]"), "start: must have 3 elements"},
      {latticeText("[1, 3]", "[3, 2, 1]", "[1, 2, 2]"), "goal: not a permutation of 1..3"},
      {latticeText("[1, 3]", "[3, 2, \"one\"]", "[1, 2, 3]"), "start[2]: must be an integer"},
      {latticeText("[1000000000, 1000]", "[1]", "[1]"), "shape: at most 1000000 cells"},
      {latticeText("[1e300, 1]", "[1]", "[1]"), "shape[0]: must be an integer"},
      {latticeText("[0, 3]", "[1, 2, 3]", "[1, 2, 3]"), "shape[0]: must be a positive integer"},
      {latticeText("[1, 3]", "[1, 2, 3]", "[1, 2, 3]", "0"), "buffers: must be a positive integer"},
      {latticeText("[1, 3]", "[1, 2, 3]", "[1, 2, 3]", "1000000"), "buffers: at most 1024"},
      {latticeText("[1, 3]", "[1, 2, 3]", "[1, 2, 3]", "1", "-1"), "travel_cost: must be non-negative"},
      {latticeText("[1, 3]", "[1, 2, 3]", "[1, 2, 3]", "1", "NaN"), "bad.json: not valid JSON"},
      {latticeText("[1, 3]", "[1, 2, 3]", "[1, 2, 3]", "1", "\"cheap\""), "travel_cost: must be a number"},
      {latticeText("[1, 3]", "[1, 2, 3]", "[1, 2, 3]", "1", "1e308"), "travel_cost: must be at most 1000000"},
      {replaceAll(latticeText("[1, 3]", "[1, 2, 3]", "[1, 2, 3]"), "\"pick_swap_cost\": 1", "\"pick_swap_cost\": 1e308"),
       "pick_swap_cost: must be at most 1000000"},
      {latticeText("[1, 3]", "[1, 2, 3]", "[1, 2, 3]", "9223372036854775807"),
       "buffers: is too large (at most 2147483647)"},
      {readText(kScenes + "/swap4.json"), "type: must be \"lattice\""},
  };
}

// The ways a lattice plan file can be bad.
std::vector<BadFile> badLatticePlans() {
  const auto plan = [](const std::string& ops) { return R"({"type": "lattice-plan", "operations": [)" + ops + "]}"; };
  return {
      {"", "bad.json: not valid JSON"},
      {plan(R"({"cell": 0, "pick": 2, "place": null})"), "operations[0].cell: must be a positive integer"},
      {plan(R"({"cell": 1.5, "pick": 2, "place": null})"), "operations[0].cell: must be an integer"},
      {plan(R"({"cell": 1, "place": null})"), "operations[0].pick: is missing"},
      {plan(R"({"cell": 1, "pick": -2, "place": null})"), "operations[0].pick: must be a positive integer or null"},
      {R"({"type": "lattice-plan", "operations": {}})", "operations: must be an array"},
      {readText(kScenes + "/swap4.plan.json"), "type: must be \"lattice-plan\""},
  };
}

TEST(BadInputCatalogue, TabletopInstanceInEveryCommand) {
  Catalogue c;
  c.checkFiles(badTabletopInstances(), {
                                           "validate {f} {d}/plan.json",
                                           "info {f} --summary",
                                           "plan {f} --planner trlb --iterations 1 -o {d}/out.json",
                                           "render {f} {d}/plan.json -o {d}/out.png",
                                           "simulate {f} {d}/plan.json -o {d}/report.json",
                                           "stands {f} {d}/plan.json -o {d}/out.json",
                                       });
}

TEST(BadInputCatalogue, TabletopPlanInEveryCommand) {
  Catalogue c;
  c.checkFiles(badTabletopPlans(), {
                                       "validate {d}/inst.json {f}",
                                       "info {d}/inst.json {f}",
                                       "render {d}/inst.json {f} -o {d}/out.png",
                                       "simulate {d}/inst.json {f} -o {d}/report.json --render {d}/evidence",
                                       "stands {d}/inst.json {f} -o {d}/out.json",
                                   });
}

TEST(BadInputCatalogue, Stands) {
  Catalogue c;
  // swap4 is stationary: it has no stands (bad input); with a mobile robot whose reach is 0.1,
  // swap4's first pick is out of reach of the whole boundary (an outcome: exit 1)
  c.check({
      {"stands {d}/inst.json {d}/plan.json -o {d}/out.json", "inst.json: robot.type: stands are where a mobile base stops"},
      {"plan {d}/inst.json --planner trlb --optimize-stands -o {d}/out.json", "robot.type: stands are"},
      {"stands {d}/inst.json {d}/plan.json -o {d}/plan.json", "is also an input"},
  });
  const BadFile short_arm{replaceAll(readText(kScenes + "/swap4.json"), R"("type": "stationary", "start": [0.5, 0.0])",
                                     R"("type": "mobile", "start": [0.5, 0.0], "reach": 0.1)"),
                          ""};
  c.check({{"stands {f} {d}/plan.json -o {d}/out.json", "action 0: pick [0.7, 0.5] is farther than robot.reach 0.1", 1},
           {"plan {f} --planner trlb --optimize-stands -o {d}/out.json", "farther than robot.reach 0.1", 1}},
          &short_arm);
}

TEST(BadInputCatalogue, LatticeInstanceInEveryCommand) {
  Catalogue c;
  c.checkFiles(badLatticeInstances(), {
                                          "lattice validate {f} {d}/latplan.json",
                                          "lattice plan {f} --planner single --iterations 1 -o {d}/out.json",
                                          "lattice analyze {f}",
                                      });
}

TEST(BadInputCatalogue, LatticePlanInValidate) {
  Catalogue c;
  c.checkFiles(badLatticePlans(), {"lattice validate {d}/lat.json {f}"});
}

TEST(BadInputCatalogue, TrlbImport) {
  Catalogue c;
  const std::string two = "[[200, 200], [600, 600]]";
  c.checkFiles(
      {
          {"", "bad.json: not valid JSON"},
          {R"({"Object_Radius": 100, "Object_Shape": )", "bad.json: not valid JSON"},
          {Catalogue::trlb(two, "100", "\"square\""), "Object_Shape: must be \"disc\""},
          {Catalogue::trlb(two, "-5"), "Object_Radius: must be positive"},
          {Catalogue::trlb(two, "NaN"), "bad.json: not valid JSON"},
          {Catalogue::trlb(two, "1e300"), "objects[0].radius: the disk does not fit"},
          {Catalogue::trlb(two, "100", "\"disc\"", "3"), "number_of_objects: must equal the length of point_list (2)"},
          {Catalogue::trlb(two, "100", "\"disc\"", "1e9"), "number_of_objects: must equal the length"},
          {Catalogue::trlb("[[200, 200], [250, 250]]"), "objects[0] and objects[1] overlap in the start arrangement"},
          {Catalogue::trlb("[[200, 200], [2000, 600]]"), "objects[1].start: disk of radius 0.1"},
          {Catalogue::trlb("[[200, 200], [600]]"), "point_list[1]: must have 2 elements"},
      },
      {"import-trlb {f} {f} -o {d}/out.json"});
  c.check({
      {"import-trlb {d}/trlb-start.json {d}/missing.json -o {d}/out.json", "missing.json: cannot read"},
      {"import-trlb {d}/trlb-start.json {d}/trlb-goal.json --scale 0 -o {d}/out.json", "--scale: must be a positive"},
      {"import-trlb {d}/trlb-start.json {d}/trlb-goal.json --scale nan -o {d}/out.json", "--scale: must be a finite"},
      {"import-trlb {d}/trlb-start.json {d}/trlb-goal.json --robot car -o {d}/out.json", "--robot: must be"},
      {"import-trlb {d}/trlb-start.json {d}/trlb-goal.json -o {d}/inst.json/out.json", "cannot write"},
  });
}

TEST(BadInputCatalogue, GenerateFlags) {
  Catalogue c;
  c.check({
      {"generate --objects 1000000000 --density 0.3 -o {d}/out.json", "--objects: must be between 1 and 100000"},
      {"generate --objects 99999999999999999999 --density 0.3 -o {d}/out.json", "--objects: must be an integer"},
      {"generate --objects 0 --density 0.3 -o {d}/out.json", "--objects: must be between 1"},
      {"generate --objects 10 --density nan -o {d}/out.json", "--density: must be a finite number"},
      {"generate --objects 10 --density inf -o {d}/out.json", "--density: must be a finite number"},
      {"generate --objects 10 --density -0.3 -o {d}/out.json", "--density: must be in (0, 0.7]"},
      {"generate --objects 10 --density 0.3 --table 1e9,1 -o {d}/out.json", "--table: sides must be positive"},
      {"generate --objects 10 --density 0.3 --table -1,1 -o {d}/out.json", "--table: sides must be positive"},
      {"generate --objects 10 --density 0.3 --table nan,1 -o {d}/out.json", "--table: must be two numbers"},
      {"generate --objects 10 --density 0.3 --manipulation-cost -1 -o {d}/out.json", "--manipulation-cost"},
      {"generate --objects 10 --density 0.3 --seed -1 -o {d}/out.json", "--seed: must be a non-negative integer"},
      {"generate --objects 10 --density 0.3 --reach 0.5 -o {d}/out.json", "--reach: only a mobile robot has a reach"},
      {"generate --objects 10 --density 0.3 --robot mobile --reach 0 -o {d}/out.json", "--reach: must be in (0, "},
      {"generate --objects 10 --density 0.3 --robot mobile --reach nan -o {d}/out.json", "--reach: must be a finite"},
      {"generate --objects 10 --density 0.3 -o {d}/inst.json/out.json", "cannot write"},
      {"generate --objects 10 --density 0.3 -o /nonexistent-dir/out.json", "cannot write"},
  });
}

TEST(BadInputCatalogue, PlanFlags) {
  Catalogue c;
  for (const std::string& cmd : {std::string("plan {d}/inst.json --planner trlb"),
                                 std::string("lattice plan {d}/lat.json --planner single")}) {
    const std::string prefix = cmd.substr(0, cmd.find(" --planner"));
    c.check({
        {prefix + " --planner no-such-planner -o {d}/out.json", "--planner: unknown planner 'no-such-planner'"},
        {prefix + " -o {d}/out.json", "--planner: is required"},
        {cmd + " --time-limit -1 -o {d}/out.json", "--time-limit: must be positive"},
        {cmd + " --time-limit 0 -o {d}/out.json", "--time-limit: must be positive"},
        {cmd + " --time-limit nan -o {d}/out.json", "--time-limit: must be a finite number"},
        {cmd + " --time-limit inf -o {d}/out.json", "--time-limit: must be a finite number"},
        {cmd + " --iterations 0 -o {d}/out.json", "--iterations: must be a positive integer"},
        {cmd + " --iterations -5 -o {d}/out.json", "--iterations: must be a positive integer"},
        {cmd + " --seed -1 -o {d}/out.json", "--seed: must be a non-negative integer"},
        {cmd + " --option no_such_option=1 -o {d}/out.json", "--option no_such_option: unknown option"},
        {cmd + " --option broken -o {d}/out.json", "--option: must be NAME=VALUE"},
        {cmd + " --option profile=papers -o {d}/out.json", "--option profile: must be paper or default, got 'papers'"},
        {cmd + " {d}/plan.json -o {d}/out.json", "usage"},
        {cmd + " --iterations 1 -o {d}/inst.json/out.json", "cannot write"},
        {cmd + " --time-limit 0x10 -o {d}/out.json", "--time-limit: must be a finite number in decimal notation"},
        {cmd + " --iterations 1 -o ''", "-o: must not be empty"},
        {cmd + " --iterations 1 -o " + cmd.substr(cmd.find("{d}"), cmd.find(".json") + 5 - cmd.find("{d}")),
         "is also an input"},
    });
  }
}

TEST(BadInputCatalogue, LatticeGenerateFlags) {
  Catalogue c;
  c.check({
      {"lattice generate -o {d}/out.json", "--shape: is required"},
      {"lattice generate --shape 0x4 -o {d}/out.json", "--shape: must be positive integers"},
      {"lattice generate --shape 1.5x4 -o {d}/out.json", "--shape: must be positive integers"},
      {"lattice generate --shape nanx4 -o {d}/out.json", "--shape: must be two numbers"},
      {"lattice generate --shape 100000x100000 -o {d}/out.json", "shape: at most 1000000 cells"},
      {"lattice generate --shape 1x8 --buffers 0 -o {d}/out.json", "--buffers: must be in 1..1024"},
      {"lattice generate --shape 1x8 --buffers 1000000000 -o {d}/out.json", "--buffers: must be in 1..1024"},
      {"lattice generate --shape 1x8 --pick-swap-cost -1 -o {d}/out.json", "--pick-swap-cost: must be non-negative"},
      {"lattice generate --shape 1x8 --travel-cost inf -o {d}/out.json", "--travel-cost: must be a finite number"},
      {"lattice generate --shape 1x8 -o {d}/inst.json/out.json", "cannot write"},
      {"lattice frobnicate", "unknown subcommand 'frobnicate'"},
  });
}

TEST(BadInputCatalogue, RenderFlags) {
  Catalogue c;
  c.check({
      {"render {d}/inst.json", "-o: is required"},
      {"render {d}/inst.json -o {d}/out.png --view side", "--view: must be top or perspective"},
      {"render {d}/inst.json -o {d}/out.png --width 100000", "--width: must be between 16 and 8192"},
      {"render {d}/inst.json -o {d}/out.png --width 1e9", "--width: must be an integer"},
      {"render {d}/inst.json -o {d}/out.png --height -5 --view perspective", "--height: must be between"},
      {"render {d}/inst.json -o {d}/inst.json/out.png", "cannot write"},
      {"render {d}/inst.json -o {d}/inst.json/out.png --plain", "cannot write"},
  });
}

TEST(BadInputCatalogue, SimulateFlags) {
  Catalogue c;
  const std::string sim = "simulate {d}/inst.json {d}/plan.json";
  c.check({
      {sim + " -o {d}/report.json --tolerance -1", "--tolerance: must be positive"},
      {sim + " -o {d}/report.json --tolerance nan", "--tolerance: must be a finite number"},
      {sim + " -o {d}/report.json --world-scale 0", "--world-scale: must be in [0.001, 100]"},
      {sim + " -o {d}/report.json --world-scale 1e300", "--world-scale: must be in [0.001, 100]"},
      {sim + " -o {d}/report.json --disk-height -0.04", "--disk-height: must be in (0, 10]"},
      {sim + " -o {d}/report.json --render {d}/ev --fps 0", "--fps: must be in (0, 60]"},
      {sim + " -o {d}/report.json --render {d}/ev --speedup 0", "--speedup: must be in (0, 1e+06]"},
      {sim + " -o {d}/report.json --render {d}/ev --speedup inf",
       "--speedup: must be a finite number"},
      {sim + " -o {d}/report.json --render {d}/ev --id-resolution 100",
       "--id-resolution: must be in [1, 8]"},
      {sim + " -o {d}/report.json --render {d}/ev --width 4",
       "--width: must be between 16 and 8192"},
      {sim + " -o {d}/report.json --render {d}/inst.json/ev", "--render: cannot create directory"},
      {sim + " -o {d}/inst.json/report.json", "cannot write"},
      {sim + " -o {d}/report.json --robot-dynamics rigid",
       "--robot-dynamics: must be multibody or kinematic, got 'rigid'"},
      {"rollout {d}/inst.json {d}/plan.json -o {d}/report.json --robot-dynamics Kinematic",
       "--robot-dynamics: must be multibody or kinematic"},
      {"lattice simulate {d}/lat.json {d}/latplan.json -o {d}/report.json --robot-dynamics none",
       "--robot-dynamics: must be multibody or kinematic"},
  });
}

// Absurd but valid sizes finish quickly instead of exhausting memory: the generator's grid for
// disks of radius 1e-7 once asked for 10^13 cells.
TEST(BadInputCatalogue, AbsurdButValidSizesAreHandled) {
  ScratchDir dir;
  const CliResult g = runCli("generate --objects 3 --density 1e-12 -o " + dir.file("tiny.json"));
  EXPECT_EQ(g.exit_code, 0) << g.err;
  const std::string tiny = dir.write(
      "tiny-radii.json", tabletop(disk("0", "1e-300", "[0.5, 0.5]", "[0.5, 0.5]") + ", " +
                                  disk("1", "1e-300", "[0.25, 0.25]", "[0.75, 0.75]")));
  EXPECT_EQ(runCli("info " + tiny).exit_code, 0);
  EXPECT_EQ(runCli("info " + dir.file("tiny.json")).exit_code, 0);
}

// Goals out of the stationary arm's reach are a runtime outcome, not bad input (README, "Robot
// models and reachability"): simulate exits 1 and its report names the action and the failure.
TEST(BadInputCatalogue, GoalTheStationaryArmCannotReachIsAnUnreachableFailure) {
  ScratchDir dir;
  const std::string inst = dir.write(
      "far.json", tabletop(disk("0", "0.06", "[1.5, 0.3]", "[2.8, 2.8]"), "[3, 3]",
                           R"({"type": "stationary", "start": [1.5, 0]})"));
  const std::string plan = dir.write(
      "far.plan.json", R"({"type": "tabletop-plan", "actions": [{"object": 0, "pick": [1.5, 0.3], "place": [2.8, 2.8]}]})");
  const CliResult r = runCli("simulate " + inst + " " + plan + " -o " + dir.file("report.json"));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("FAILED"), std::string::npos) << r.err;
  const std::string report = readText(dir.file("report.json"));
  EXPECT_NE(report.find("\"kind\": \"unreachable\""), std::string::npos) << report;
  EXPECT_NE(report.find("object 0 place (2.8, 2.8)"), std::string::npos) << report;
  EXPECT_NE(report.find("\"success\": false"), std::string::npos) << report;
}

// The largest world scale accepted puts the table far beyond the arm: the report says so, with
// finite numbers only.
TEST(BadInputCatalogue, LargestWorldScaleIsAnUnreachableFailureWithoutNaNs) {
  ScratchDir dir;
  const CliResult r = runCli("simulate " + kScenes + "/swap4.json " + kScenes + "/swap4.plan.json --world-scale 100 -o " +
                             dir.file("report.json"));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const std::string report = readText(dir.file("report.json"));
  EXPECT_NE(report.find("\"kind\": \"unreachable\""), std::string::npos) << report;
  const Json j = parseJson(report, "report");
  for (const Json& o : j.at("objects"))
    for (const Json& x : o.at("final")) EXPECT_TRUE(x.is_number()) << o.dump();
  EXPECT_TRUE(j.at("ee_path_m").is_number());
}

}  // namespace
}  // namespace rearrange
