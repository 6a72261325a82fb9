// Rendered evidence of executed plans: every file is written and decodes, and the verdict read
// from pixels agrees with the physics engine's.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "rearrange/common/json_reader.h"
#include "rearrange/render/image.h"
#include "support/cli_runner.h"
#include "support/evidence_folder.h"
#include "support/gif_reader.h"

namespace rearrange::testing {
namespace {

const std::string kScenes = REARRANGE_SCENES;

class EvidenceTest : public ::testing::TestWithParam<const char*> {};

TEST_P(EvidenceTest, SimulateWritesDecodableEvidenceAndTheImageVerdictAgreesWithPhysics) {
  ScratchDir dir;
  std::string instance = kScenes + "/swap4.json";
  if (std::string(GetParam()) == "mobile") {
    std::string text = readText(instance);
    text.replace(text.find("\"stationary\""), 12, "\"mobile\"");
    instance = dir.write("swap4-mobile.json", text);
  }
  const CliResult r = runCli("simulate " + instance + " " + kScenes + "/swap4.plan.json -o " + dir.file("report.json") +
                             " --render " + dir.file("evidence") + " --fps 2 --width 160 --height 120");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json report = readJsonFile(dir.file("report.json"));
  ASSERT_TRUE(report.contains("image_check"));
  const Json& ic = report["image_check"];
  EXPECT_EQ(ic["success"].get<bool>(), report["success"].get<bool>());
  EXPECT_TRUE(ic["success"].get<bool>());
  EXPECT_LT(ic["max_goal_error_mm"].get<double>(), 5.0);
  EXPECT_LT(ic["max_disagreement_mm"].get<double>(), 1.0);
  EXPECT_TRUE(ic["flagged"].empty());
  EXPECT_GE(ic["px_per_mm"].get<double>(), 1.0);
  ASSERT_EQ(ic["objects"].size(), 4u);
  for (const Json& o : ic["objects"]) EXPECT_TRUE(o["seen"].get<bool>());

  const std::string ev = dir.file("evidence");
  for (const char* name : {"start.png", "goal.png", "final.png", "place_000.png", "place_004.png"})
    EXPECT_TRUE(std::filesystem::exists(ev + "/" + name)) << name;
  // every still image at one size (so they tile) and none blank
  expectEvidenceFramesOfOneSizeNotBlank(ev, 8);
  EXPECT_FALSE(std::filesystem::exists(ev + "/place_005.png"));
  const render::GifInfo gif = render::readGifInfo(ev + "/animation.gif");
  EXPECT_EQ(gif.width, 160 + 2 + 120);  // the three-quarter view, a rule, the square table from above
  EXPECT_EQ(gif.height, 120);
  EXPECT_GT(gif.frames, 10);
  const bool mp4 = render::ffmpegAvailable();
  // + summary.png, replay.html, index.html
  EXPECT_EQ(report["evidence"].size(), mp4 ? 13u : 12u);
  for (const Json& f : report["evidence"]) EXPECT_TRUE(std::filesystem::is_regular_file(f.get<std::string>())) << f;
  // the index: both verdicts, a row per object with its goal error from physics, the summary,
  // every step frame and the replay, and only files that exist
  const std::string index = expectIndexLinksExist(ev, 12);
  EXPECT_NE(index.find("physics: SUCCESS"), std::string::npos);
  EXPECT_NE(index.find("pixels: SUCCESS"), std::string::npos);
  for (const char* name : {"summary.png", "place_000.png", "place_004.png", "href=\"replay.html\"", "animation.gif"})
    EXPECT_NE(index.find(name), std::string::npos) << name;
  for (const Json& o : report["objects"]) {
    char row[64];
    std::snprintf(row, sizeof row, "<tr><td>%d</td><td>%.2f</td>", o["id"].get<int>(), o["goal_error_mm"].get<double>());
    EXPECT_NE(index.find(row), std::string::npos) << row;
  }
  const std::string replay = readText(ev + "/replay.html");
  EXPECT_NE(replay.find("action 0: pick "), std::string::npos);
  EXPECT_NE(replay.find("REVISION=\"111\""), std::string::npos) << "three.js embedded";
  if (mp4) {
    EXPECT_GT(std::filesystem::file_size(ev + "/animation.mp4"), 1000u);
  }
}

TEST(EvidenceViewTest, TopViewFramesAndCameraFlagsAreHonouredAndCheckedBeforeSimulating) {
  ScratchDir dir;
  const std::string base = "simulate " + kScenes + "/swap4.json " + kScenes + "/swap4.plan.json -o " +
                           dir.file("report.json") + " --render " + dir.file("evidence") + " --fps 1 --width 160";
  CliResult r = runCli(base + " --view top --no-replay");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // without the replay the index does not link it, and links only files that exist
  EXPECT_FALSE(std::filesystem::exists(dir.file("evidence") + "/replay.html"));
  EXPECT_EQ(expectIndexLinksExist(dir.file("evidence"), 8).find("replay.html"), std::string::npos);
  const render::GifInfo gif = render::readGifInfo(dir.file("evidence") + "/animation.gif");
  EXPECT_EQ(gif.width, 160);
  EXPECT_NE(gif.height, 480);  // from the table's aspect, not the three-quarter height
  for (const char* bad : {" --view sideways", " --azimuth 400", " --fov 0", " --distance -1"}) {
    std::filesystem::remove_all(dir.file("evidence"));
    std::filesystem::remove(dir.file("report.json"));
    r = runCli(base + bad);
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_NE(r.err.find(std::string(bad).substr(1, std::string(bad).find(' ', 1) - 1)), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir.file("report.json"))) << bad;
  }
}

// The first five actions of a strap plan of the default scene: about 25 s simulated.
const char* const kDefaultScenePrefix = R"({"type": "tabletop-plan", "planner": "strap", "status": "solved", "actions": [
{"object": 7, "pick": [0.4108767384501511, 0.10302094599454359], "place": [0.24574970827771442, 0.10048401978729449]},
{"object": 10, "pick": [0.4595340505770665, 0.6887407680442463], "place": [0.5772597049549365, 0.5479595354591332]},
{"object": 0, "pick": [0.625716446381555, 0.3513595285214988], "place": [0.9099536299372237, 0.5275636095041041]},
{"object": 5, "pick": [0.759782365036805, 0.6285085339293757], "place": [0.4043898123313917, 0.6562057897978224]},
{"object": 11, "pick": [0.634404993892185, 0.8101023466079792], "place": [0.7165386417204026, 0.6993786972854632]}]})";

TEST(EvidenceGifTest, TheAnimationIsATimeLapseOfAtMost20sAnd3MBAndSpeedupScalesIt) {
  ScratchDir dir;
  const std::string plan = dir.write("plan.json", kDefaultScenePrefix);
  const auto run = [&](const std::string& name, const std::string& extra) {
    // the prefix leaves objects off their goals: exit 1 (failure), evidence written all the same
    const CliResult r = runCli("simulate " + kScenes + "/default.json " + plan + " -o " + dir.file(name + ".json") +
                               " --render " + dir.file(name) + " --fps 5 --width 160 --height 120 --no-replay" + extra);
    EXPECT_LE(r.exit_code, 1) << r.err;
    return readJsonFile(dir.file(name + ".json"))["sim_time_s"].get<double>();
  };
  const double simulated = run("default", "");
  ASSERT_GT(simulated, 21.0) << "the episode must be longer than the GIF may be";
  const ReadGif fit = readGifBack(dir.file("default") + "/animation.gif");
  EXPECT_LE(fit.duration_cs, 2000);
  EXPECT_GE(fit.duration_cs, 1900) << "the time-lapse fills its 20 s";
  EXPECT_LE(fit.bytes, 3'000'000u);
  EXPECT_EQ(fit.width, 160 + 2 + 120);  // the top view beside the three-quarter one
  EXPECT_GT(fit.frames, 20);
  // the step counter along the top: dark text on a light band
  int dark = 0;
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 80; ++x) dark += fit.first.at(x, y).r < 100;
  EXPECT_GT(dark, 10) << "no caption on the first frame";
  // start, goal, five step frames (each named by its step and action), final and summary: one
  // size, none blank
  expectEvidenceFramesOfOneSizeNotBlank(dir.file("default"), 9);

  // --speedup X: the GIF lasts the simulated time / X (within a frame interval of 0.2 s), the
  // same frames
  run("fast", " --speedup 2");
  const ReadGif fast = readGifBack(dir.file("fast") + "/animation.gif");
  EXPECT_NEAR(fast.duration_cs / 100.0, simulated / 2, 0.15);
  EXPECT_EQ(fast.frames, fit.frames);

  for (const char* bad : {"0", "-2", "abc", "1e9"}) {
    const CliResult r = runCli("simulate " + kScenes + "/default.json " + plan + " -o " + dir.file("bad.json") +
                               " --render " + dir.file("bad") + " --speedup " + bad);
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_NE(r.err.find("--speedup"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir.file("bad.json"))) << bad;
    EXPECT_FALSE(std::filesystem::exists(dir.file("bad"))) << bad;
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, EvidenceTest, ::testing::Values("stationary", "mobile"));

TEST(EvidenceCliTest, BadRenderOptionsExitTwo) {
  ScratchDir dir;
  const std::string args = "simulate " + kScenes + "/swap4.json " + kScenes + "/swap4.plan.json -o " + dir.file("r.json") +
                           " --render " + dir.file("ev");
  for (const char* bad : {" --fps 0", " --id-resolution 0.5", " --width 4"}) {
    const CliResult r = runCli(args + bad);
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_FALSE(std::filesystem::exists(dir.file("r.json"))) << bad;
  }
}

}  // namespace
}  // namespace rearrange::testing
