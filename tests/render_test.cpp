// The renderer: pixel checks on synthetic scenes (no golden images), image-based location of
// disks, PNG/GIF encodings, determinism, and the render command.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <optional>
#include <random>
#include <set>

#include "rearrange/common/input_error.h"
#include "rearrange/lattice/instance.h"
#include "rearrange/render/animation.h"
#include "rearrange/render/annotate.h"
#include "rearrange/render/canvas.h"
#include "rearrange/render/evidence.h"
#include "rearrange/render/text.h"
#include "rearrange/render/timelapse.h"
#include "rearrange/render/lattice_view.h"
#include "rearrange/render/tabletop_view.h"
#include "rearrange/tabletop/generator.h"
#include "support/cli_runner.h"
#include "support/gif_reader.h"

namespace rearrange::render {
namespace {

namespace tt = rearrange::tabletop;

// One renderer for the whole suite: creating GL contexts is the slow part.
TabletopRenderer& sharedRenderer() {
  static TabletopRenderer r;
  return r;
}

TabletopFrame oneDisk(const Eigen::Vector2d& centre, double radius) {
  TabletopFrame f;
  f.table = tt::Table{1.0, 1.0};
  DiskPose d;
  d.index = 0;
  d.radius = radius;
  d.pose.translation() = Eigen::Vector3d(centre.x(), centre.y(), 0.02);
  f.disks.push_back(d);
  return f;
}

TEST(RenderTest, ADiskLandsOnTheExpectedPixelsWithinOnePixel) {
  const Eigen::Vector2d c(0.3137, 0.6021);
  const double r = 0.05;
  Image img;
  sharedRenderer().locate(oneDisk(c, r), 1, 1.0, &img);
  ASSERT_EQ(img.width, 1000);
  ASSERT_EQ(img.height, 1000);
  const Rgb id{1, 0, 0};
  // 1 px per mm: table point (x, y) is at column x * 1000, row (1 - y) * 1000
  const auto pixel = [&](double x, double y) {
    return img.at(static_cast<int>(std::floor(x * 1000)), static_cast<int>(std::floor((1.0 - y) * 1000)));
  };
  EXPECT_EQ(pixel(c.x(), c.y()), id);
  for (int k = 0; k < 16; ++k) {
    const double a = 2 * 3.14159265358979 * k / 16;
    const Eigen::Vector2d dir(std::cos(a), std::sin(a));
    const Eigen::Vector2d inside = c + (r - 0.0015) * dir, outside = c + (r + 0.0015) * dir;
    EXPECT_EQ(pixel(inside.x(), inside.y()), id) << "angle " << a;
    EXPECT_EQ(pixel(outside.x(), outside.y()), (Rgb{0, 0, 0})) << "angle " << a;
  }
}

TEST(RenderTest, ImageCentroidsAreWithinHalfAMillimetre) {
  tt::GeneratorDef def;
  def.objects = 20;
  def.density = 0.35;
  double worst = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    Rng rng(seed);
    const tt::Instance inst = tt::generateInstance(def, rng);
    TabletopFrame f;
    f.table = inst.table();
    f.disks = restingDisks(inst, inst.startArrangement());
    const auto located = sharedRenderer().locate(f, inst.size(), 1.0);
    for (std::size_t i = 0; i < inst.size(); ++i) {
      ASSERT_TRUE(located[i].seen);
      worst = std::max(worst, (located[i].centre - inst.disk(i).start).norm());
    }
  }
  EXPECT_LT(worst * 1000, 0.5) << "worst centroid error " << worst * 1000 << " mm";
}

TEST(RenderTest, HiddenRobotAndOverlaysDoNotDisturbTheIdRender) {
  TabletopFrame f = oneDisk({0.5, 0.5}, 0.04);
  f.outlines.push_back({{0.5, 0.5}, 0.04, Rgb{255, 0, 0}, false});
  f.arrows.push_back({{0.5, 0.5}, {0.9, 0.9}, Rgb{0, 255, 0}, false});
  const MeshId box = sharedRenderer().renderer().upload(boxMesh(Eigen::Vector3f(0.3, 0.3, 0.3)));
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m(0, 3) = 0.5f;
  m(1, 3) = 0.5f;
  m(2, 3) = 0.3f;
  f.robot.push_back({box, m, Rgb{10, 10, 10}, false});
  const auto located = sharedRenderer().locate(f, 1, 1.0);
  ASSERT_TRUE(located[0].seen);
  EXPECT_LT((located[0].centre - Eigen::Vector2d(0.5, 0.5)).norm(), 0.0002);
}

TEST(RenderTest, EvidenceImagesAreNotBlankAndAreDeterministic) {
  tt::GeneratorDef def;
  def.objects = 12;
  def.density = 0.3;
  Rng rng(4);
  const tt::Instance inst = tt::generateInstance(def, rng);
  TabletopFrame f;
  f.table = inst.table();
  f.disks = restingDisks(inst, inst.startArrangement());
  f.outlines = goalOutlines(inst);
  for (int view = 0; view < 2; ++view) {
    const Image a = view == 0 ? sharedRenderer().topDown(f, 320) : sharedRenderer().perspective(f, 320, 240);
    const Image b = view == 0 ? sharedRenderer().topDown(f, 320) : sharedRenderer().perspective(f, 320, 240);
    EXPECT_EQ(a.rgb, b.rgb);
    std::set<std::uint32_t> colours;
    for (int y = 0; y < a.height; y += 3)
      for (int x = 0; x < a.width; x += 3) {
        const Rgb c = a.at(x, y);
        colours.insert(c.r | (c.g << 8) | (c.b << 16));
      }
    EXPECT_GT(colours.size(), 20u) << "view " << view;
  }
}

TEST(RenderTest, OrbitViewDefaultsKeepTheThreeQuarterViewAndMoveTheCamera) {
  const tt::Table table{1.0, 1.0};
  const Camera standard = TabletopRenderer::perspectiveCamera(table, 320, 240);
  // from above the far right corner, so the robot at the y = 0 side faces the camera
  EXPECT_NEAR(standard.eye.x(), 2.5, 0.01);
  EXPECT_NEAR(standard.eye.y(), 2.9, 0.01);
  EXPECT_NEAR(standard.eye.z(), 1.9, 0.01);
  OrbitView side;
  side.azimuth_deg = -90;
  side.elevation_deg = 10;
  const Camera moved = TabletopRenderer::perspectiveCamera(table, 320, 240, side);
  EXPECT_NEAR(moved.eye.x(), 0.5, 1e-4);
  EXPECT_LT(moved.eye.y(), -3.0);
  TabletopFrame f = oneDisk({0.5, 0.5}, 0.1);
  EXPECT_NE(sharedRenderer().perspective(f, 160, 120, 1).rgb, sharedRenderer().perspective(f, 160, 120, 1, side).rgb);
}

// Where a world point lands in a camera's image (column, row).
Eigen::Vector2d pixelOf(const Camera& cam, const Eigen::Vector3d& p) {
  const Eigen::Vector4f clip = cam.projection * cam.view * Eigen::Vector4f(p.x(), p.y(), p.z(), 1);
  return {(clip.x() / clip.w() + 1) / 2 * cam.width, (1 - clip.y() / clip.w()) / 2 * cam.height};
}

TEST(RenderTest, ThePerspectiveViewStandsTheTableOnLegsOverAFloorWithItsShadow) {
  const tt::Table table{1.0, 1.0};  // as `rearrange render` draws an instance: the floor 0.6 below
  TabletopFrame f;
  f.table = table;
  const Image img = sharedRenderer().perspective(f, 320, 240, 1);
  const Camera cam = TabletopRenderer::perspectiveCamera(table, 320, 240);
  const double floor = -TabletopRenderer::kFloorDepth;
  const auto at = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector2d px = pixelOf(cam, p);
    EXPECT_TRUE(px.x() >= 0 && px.y() >= 0 && px.x() < img.width && px.y() < img.height) << p.transpose() << " at " << px.transpose();
    return img.at(std::clamp(static_cast<int>(px.x()), 0, img.width - 1), std::clamp(static_cast<int>(px.y()), 0, img.height - 1));
  };
  const auto grey = [](Rgb c) { return std::abs(c.r - c.b) < 16 && std::abs(c.r - c.g) < 16; };
  // the floor beside the table: grey, not the background
  const Rgb open_floor = at({1.4, 0.5, floor});
  EXPECT_NE(open_floor, (Rgb{236, 240, 245}));
  EXPECT_TRUE(grey(open_floor)) << int{open_floor.r} << " " << int{open_floor.g} << " " << int{open_floor.b};
  // the shadow under the table's edge is darker floor
  const Rgb shadow = at({0.97, 0.5, floor});
  EXPECT_TRUE(grey(shadow));
  EXPECT_LT(shadow.r + 20, open_floor.r);
  // the near leg, half-way down: brown wood
  const Rgb leg = at({1 - 0.06, 1 - 0.06, floor / 2});
  EXPECT_GT(leg.r, leg.b + 20) << int{leg.r} << " " << int{leg.g} << " " << int{leg.b};
}

TEST(RenderTest, ObjectColoursAreDistinct) {
  std::set<std::uint32_t> seen;
  for (std::size_t i = 0; i < 64; ++i) {
    const Rgb c = objectColour(i);
    seen.insert(c.r | (c.g << 8) | (c.b << 16));
  }
  EXPECT_EQ(seen.size(), 64u);
  // the first 40 (issue 17) are told apart at a glance: every pair, and each from the table, the
  // tray walls and the background, differ by more than 20 CIE76 units (2.3 is just noticeable)
  static_assert(kDistinctColours >= 40);
  for (std::size_t i = 0; i < 40; ++i) {
    for (std::size_t j = 0; j < i; ++j)
      EXPECT_GT(colourDifference(objectColour(i), objectColour(j)), 20.0) << i << " and " << j;
    for (const Rgb scenery : {Rgb{222, 206, 178}, Rgb{150, 120, 90}, Rgb{236, 240, 245}})
      EXPECT_GT(colourDifference(objectColour(i), scenery), 20.0) << i;
  }
  EXPECT_NEAR(colourDifference(Rgb{255, 255, 255}, Rgb{0, 0, 0}), 100.0, 0.1);  // L* from 0 to 100
}

TEST(ImageFilesTest, PngAndGifRoundTrip) {
  testing::ScratchDir dir;
  Image img(40, 30, Rgb{20, 40, 60});
  img.set(3, 4, Rgb{255, 0, 0});
  writePng(dir.file("a.png"), img);
  const Image back = readPng(dir.file("a.png"));
  EXPECT_EQ(back.width, 40);
  EXPECT_EQ(back.height, 30);
  EXPECT_EQ(back.rgb, img.rgb);
  {
    GifStreamWriter gif(dir.file("a.gif"), 10);
    gif.add(img);
    img.set(5, 5, Rgb{0, 255, 0});
    gif.add(img);
    EXPECT_TRUE(gif.finish());
  }
  const GifInfo info = readGifInfo(dir.file("a.gif"));
  EXPECT_EQ(info.width, 40);
  EXPECT_EQ(info.frames, 2);
  EXPECT_EQ(dir.count(), 2u);
  EXPECT_THROW(readPng(dir.file("a.gif")), rearrange::InputError);
}

// Noise (seeded, our own bytes from the generator) compresses badly: a few frames fill a budget.
Image noiseFrame(int w, int h, std::mt19937_64& rng) {
  Image img(w, h);
  for (std::uint8_t& v : img.rgb) v = static_cast<std::uint8_t>(rng() >> 56);
  return img;
}

TEST(TimelapseGifTest, KeepsEvenlySpacedFramesFitsItsLengthAndShrinksToItsSize) {
  testing::ScratchDir dir;
  TimelapseDef def;
  def.fps = 10;
  def.max_seconds = 2;
  def.max_frames = 16;
  def.max_bytes = 60'000;
  TextPainter text;
  const auto write = [&](const std::string& name) {
    std::mt19937_64 rng(7);
    TimelapseGif gif(dir.file(name), def);
    for (int k = 0; k < 61; ++k) gif.add(noiseFrame(96, 64, rng), k / def.fps, "step " + std::to_string(k / 10 + 1));
    EXPECT_TRUE(gif.finish(text));
    return gif.result();
  };
  const TimelapseResult r = write("a.gif");
  const testing::ReadGif back = testing::readGifBack(dir.file("a.gif"));
  // 61 frames of 6 s: every fourth kept (0, 4, ..., 60), shown 2 s in all
  EXPECT_EQ(back.frames, 16);
  EXPECT_EQ(r.frames, back.frames);
  EXPECT_LE(back.duration_cs, 200);
  EXPECT_GE(back.duration_cs, 190);
  EXPECT_EQ(back.duration_cs, r.duration_cs);
  EXPECT_NEAR(r.speedup, 6.4 / 1.95, 1e-9);
  // scaled down to fit the bytes, keeping the aspect
  EXPECT_LE(back.bytes, def.max_bytes);
  EXPECT_LT(back.width, 96);
  EXPECT_NEAR(back.height, back.width * 64.0 / 96, 1.0);
  EXPECT_EQ(back.width, r.width);
  // the same frames give the same bytes
  write("b.gif");
  EXPECT_EQ(testing::readText(dir.file("a.gif")), testing::readText(dir.file("b.gif")));

  // a speedup of its own: the length follows the simulated time, whatever max_seconds says
  def.speedup = 0.5;
  def.max_bytes = 3'000'000;
  write("slow.gif");
  const testing::ReadGif slow = testing::readGifBack(dir.file("slow.gif"));
  EXPECT_EQ(slow.width, 96);
  EXPECT_NEAR(slow.duration_cs, 6.4 / 0.5 * 100, 1);

  TimelapseGif empty(dir.file("c.gif"), def);
  EXPECT_FALSE(empty.finish(text));
  EXPECT_FALSE(std::filesystem::exists(dir.file("c.gif")));
  def.speedup = -1;
  EXPECT_THROW(TimelapseGif(dir.file("d.gif"), def), std::invalid_argument);
}

// A producer that renders only the frames the schedule keeps (skip() for the others, the last
// one's image given at the end) writes the GIF of one that renders every frame, byte for byte,
// whatever the frame count; skipping a kept frame is a programming error.
TEST(TimelapseGifTest, SkippingTheFramesTheScheduleDropsGivesTheSameGif) {
  testing::ScratchDir dir;
  TimelapseDef def;
  def.max_frames = 8;
  TextPainter text;
  for (const int count : {1, 2, 9, 17, 40, 41}) {
    std::vector<Image> frames;
    std::mt19937_64 rng(static_cast<std::uint64_t>(count));
    for (int k = 0; k < count; ++k) frames.push_back(noiseFrame(24, 16, rng));
    TimelapseGif every(dir.file("every.gif"), def), kept(dir.file("kept.gif"), def);
    TimelapseSchedule schedule(def.max_frames);
    int rendered = 0;
    std::optional<int> dropped;
    for (int k = 0; k < count; ++k) {
      const double t = k / def.fps;
      every.add(frames[static_cast<std::size_t>(k)], t, "f" + std::to_string(k));
      if (schedule.next()) {
        kept.add(frames[static_cast<std::size_t>(k)], t, "f" + std::to_string(k));
        ++rendered;
        dropped.reset();
      } else {
        kept.skip(t, "f" + std::to_string(k));
        dropped = k;
      }
    }
    if (dropped) kept.addTail(frames[static_cast<std::size_t>(*dropped)]), ++rendered;
    ASSERT_TRUE(every.finish(text));
    ASSERT_TRUE(kept.finish(text));
    EXPECT_EQ(testing::readText(dir.file("every.gif")), testing::readText(dir.file("kept.gif"))) << count;
    if (count == 41) {
      EXPECT_LT(rendered, count / 2);  // 41 frames due, 9 shown: 18 rendered
    }
  }
  TimelapseGif gif(dir.file("x.gif"), def);
  EXPECT_THROW(gif.skip(0, ""), std::logic_error);  // the first frame is always kept
  std::mt19937_64 rng(1);
  gif.add(noiseFrame(24, 16, rng), 0, "");
  EXPECT_THROW(gif.skip(0.1, ""), std::logic_error);  // so is the second (stride 1)
}

TEST(RobotPathTest, TheTopViewDrawsThePathSoFarAndIsFramedToHoldIt) {
  const Camera cam = Camera::topDown(0, 0, 1, 1, 100, 100);
  Image img(100, 100, Rgb{200, 200, 200});
  drawPath(img, cam, {{0.1, 0.5}, {0.9, 0.5}, {0.9, 0.1}}, Rgb{0, 0, 0}, 3, 1.0);
  for (const auto& [x, y] : std::vector<std::pair<int, int>>{{10, 50}, {50, 50}, {89, 50}, {90, 70}, {90, 89}})
    EXPECT_EQ(img.at(x, y), Rgb{}) << x << ", " << y;
  for (const auto& [x, y] : std::vector<std::pair<int, int>>{{50, 45}, {50, 20}, {5, 5}, {50, 95}, {95, 30}})
    EXPECT_EQ(img.at(x, y), (Rgb{200, 200, 200})) << x << ", " << y;
  // blended, each pixel once however many segments cover it
  Image half(100, 100, Rgb{200, 200, 200});
  drawPath(half, cam, {{0.5, 0.5}, {0.5, 0.5001}, {0.5, 0.5}}, Rgb{0, 0, 0}, 3, 0.5);
  EXPECT_EQ(half.at(50, 50), (Rgb{100, 100, 100}));
  // snapshots closer than 1 mm add no point
  std::vector<Eigen::Vector2d> path;
  EvidenceSnapshot s;
  for (double x : {0.0, 0.0005, 0.002, 0.0025}) {
    s.path_point = Eigen::Vector3d(x, 0, 0.3);
    extendPath(path, s);
  }
  EXPECT_EQ(path.size(), 2u);
  // a mobile base 0.3 m off a 1 x 0.5 m table: the view reaches 0.04 table sides beyond it
  const tabletop::Table table{1.0, 0.5};
  EXPECT_DOUBLE_EQ(pathMargin(table, {{0.5, 0.25}}), 0.04);
  EXPECT_NEAR(pathMargin(table, {{0.5, 0.25}, {1.3, 0.25}, {0.5, -0.1}}), 0.34, 1e-12);
}

TEST(StepNamesTest, EveryNewActionIsTheNextStepNamedByItsLabel) {
  StepNames names("action");
  names.setLabels({"action 0: pick 3 -> goal (0.10, 0.20)", "action 1: pick 5 -> buffer (0.40, 0.60)"});
  EXPECT_EQ(names.name(-1), "start");
  EXPECT_EQ(names.name(0), "step 1 - action 0: pick 3 -> goal (0.10, 0.20)");
  EXPECT_EQ(names.name(0), "step 1 - action 0: pick 3 -> goal (0.10, 0.20)");
  EXPECT_EQ(names.name(-1), "after step 1");
  EXPECT_EQ(names.name(1), "step 2 - action 1: pick 5 -> buffer (0.40, 0.60)");
  // a re-grasp of action 0 after action 1 is a step of its own; indices beyond the labels too
  EXPECT_EQ(names.name(0), "step 3 - action 0: pick 3 -> goal (0.10, 0.20)");
  EXPECT_EQ(names.name(7), "step 4 - action 7");
  EXPECT_EQ(names.steps(), 4);
}

TEST(ImageFilesTest, FitIntoCentresSmallerImagesAndShrinksLargerOnes) {
  const Rgb red{200, 0, 0}, blue{0, 0, 100}, white{255, 255, 255};
  const Image padded = fitInto(Image(10, 6, red), 20, 10);
  ASSERT_EQ(padded.width, 20);
  ASSERT_EQ(padded.height, 10);
  EXPECT_EQ(padded.at(5, 2), red);  // the image spans x 5..14, y 2..7
  EXPECT_EQ(padded.at(14, 7), red);
  EXPECT_EQ(padded.at(4, 2), white);
  EXPECT_EQ(padded.at(15, 7), white);
  Image wide(40, 10, blue);
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 20; ++x) wide.set(x, y, red);
  const Image shrunk = fitInto(wide, 20, 20);  // half size: 20 x 5, rows 7..11
  ASSERT_EQ(shrunk.width, 20);
  EXPECT_EQ(shrunk.at(2, 9), red);
  EXPECT_EQ(shrunk.at(17, 9), blue);
  EXPECT_EQ(shrunk.at(10, 6), white);
  EXPECT_EQ(shrunk.at(10, 12), white);
}

TEST(RenderCliTest, DrawsInstancesAndPlanDiagrams) {
  testing::ScratchDir dir;
  const std::string scenes = REARRANGE_SCENES;
  auto r = testing::runCli("render " + scenes + "/swap4.json " + scenes + "/swap4.plan.json -o " + dir.file("p.png") +
                           " --width 300");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Image img = readPng(dir.file("p.png"));
  EXPECT_GT(img.width, 300);  // view plus legend
  r = testing::runCli("render " + scenes + "/default.json -o " + dir.file("q.png") + " --view perspective --width 200 --height 150 --plain");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(readPng(dir.file("q.png")).height, 150);
  r = testing::runCli("render " + scenes + "/default.json -o " + dir.file("x.png") + " --view perspective --elevation 95");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--elevation"), std::string::npos) << r.err;
  r = testing::runCli("render " + scenes + "/default.json -o " + dir.file("x.png") + " --view sideways");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--view"), std::string::npos);
  r = testing::runCli("render " + scenes + "/default.json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.png")));
}

// A 1 x 3 lattice whose objects 1 and 2 start in each other's cells, and the plan that swaps
// them with one buffer.
lattice::Instance swapLattice() {
  lattice::InstanceDef d;
  d.cols = 3;
  d.start = {2, 1, 3};
  d.goal = {1, 2, 3};
  return lattice::Instance::create(d);
}

lattice::Plan swapPlan() {
  lattice::Plan p;
  p.operations = {{1, 2, lattice::kNoObject}, {2, 1, 2}, {1, lattice::kNoObject, 1}};
  return p;
}

// The index of the object colour closest in hue (direction in RGB) to a shaded pixel.
std::size_t closestObjectColour(Rgb c, std::size_t objects) {
  const Eigen::Vector3d v = Eigen::Vector3d(c.r, c.g, c.b).normalized();
  std::size_t best = 0;
  double best_cos = -1;
  for (std::size_t i = 0; i < objects; ++i) {
    const Rgb o = objectColour(i);
    const double cos = v.dot(Eigen::Vector3d(o.r, o.g, o.b).normalized());
    if (cos > best_cos) best_cos = cos, best = i;
  }
  return best;
}

// Forty objects from above, each labelled with its id as the evidence's goal view does: under
// its label every disk is still told by its own colour (the closest of all forty palette
// entries), and the label reads on it (dark glyphs on a light halo, at the disk's centre).
TEST(RenderTest, FortyLabelledObjectsKeepTheirOwnColours) {
  tt::GeneratorDef def;
  def.objects = 40;
  def.density = 0.3;
  Rng rng(40);
  const tt::Instance inst = tt::generateInstance(def, rng);
  TabletopFrame f;
  f.table = inst.table();
  f.disks = restingDisks(inst, inst.startArrangement());
  constexpr int kWidth = 800;  // EvidenceDef::top_width
  Image top = sharedRenderer().topDown(f, kWidth);
  const Camera cam = TabletopRenderer::topDownCamera(f.table, kWidth, 0.04);
  const double px_per_m = cam.width / (cam.x1 - cam.x0);
  TextPainter text;
  const int size = std::max(9, static_cast<int>(px_per_m * f.disks.front().radius * 0.7));
  for (std::size_t i = 0; i < inst.size(); ++i)
    labelAt(text, top, cam, inst.disk(i).start, std::to_string(inst.disk(i).id), size);
  // each disk's colour at a point between its label and its rim (the same point on every disk),
  // undone by the shading of the flat tops (one factor for all: one light, one normal)
  std::vector<Rgb> seen;
  std::vector<double> shading;
  for (std::size_t i = 0; i < inst.size(); ++i) {
    const Eigen::Vector2d c = cam.tableToPixel(inst.disk(i).start.x(), inst.disk(i).start.y());
    const int r = static_cast<int>(px_per_m * inst.radius(i));
    seen.push_back(top.at(static_cast<int>(c.x()), static_cast<int>(c.y()) + r * 3 / 4));
    const Rgb want = objectColour(i);
    shading.push_back((seen.back().r + seen.back().g + seen.back().b + 1.0) / (want.r + want.g + want.b + 1.0));
  }
  std::nth_element(shading.begin(), shading.begin() + shading.size() / 2, shading.end());
  const double k = shading[shading.size() / 2];
  const auto unshade = [k](std::uint8_t v) { return static_cast<std::uint8_t>(std::min(255.0, std::round(v / k))); };
  for (std::size_t i = 0; i < inst.size(); ++i) {
    const Rgb lit{unshade(seen[i].r), unshade(seen[i].g), unshade(seen[i].b)};
    std::size_t closest = 0;
    for (std::size_t j = 1; j < inst.size(); ++j)
      if (colourDifference(lit, objectColour(j)) < colourDifference(lit, objectColour(closest))) closest = j;
    EXPECT_EQ(closest, i) << "object " << inst.disk(i).id;
    const Eigen::Vector2d centre = cam.tableToPixel(inst.disk(i).start.x(), inst.disk(i).start.y());
    const int r = static_cast<int>(px_per_m * inst.radius(i));
    // the label: glyph pixels and halo pixels within half a radius of the centre
    int dark = 0, light = 0;
    for (int dy = -r / 2; dy <= r / 2; ++dy)
      for (int dx = -r / 2; dx <= r / 2; ++dx) {
        const Rgb c = top.at(static_cast<int>(centre.x()) + dx, static_cast<int>(centre.y()) + dy);
        const int sum = c.r + c.g + c.b;
        dark += sum < 3 * 60;
        light += sum > 3 * 235;
      }
    EXPECT_GE(dark, 4) << "object " << inst.disk(i).id;
    EXPECT_GE(light, 4) << "object " << inst.disk(i).id;
  }
}

TEST(LatticeRenderTest, ObjectsStandInTheirStartCellsAndArrowsShowTheMoves) {
  const lattice::Instance inst = swapLattice();
  LatticePictureDef def;
  def.width = 400;
  def.plain = true;
  const Image still = renderLattice(inst, nullptr, def).image;
  const LatticeScene scene = latticeScene(inst, sim::LatticeTray::sized(1, 3));
  const Camera cam = TabletopRenderer::topDownCamera(tt::Table{scene.cols * scene.cell, scene.rows * scene.cell}, 400, 0.04);
  ASSERT_EQ(still.width, 400);
  ASSERT_EQ(still.height, cam.height);
  const auto pixel = [&](const Image& img, const Eigen::Vector2d& p) {
    const Eigen::Vector2d px = cam.tableToPixel(p.x(), p.y());
    return img.at(static_cast<int>(px.x()), static_cast<int>(px.y()));
  };
  for (int c = 1; c <= 3; ++c)
    EXPECT_EQ(closestObjectColour(pixel(still, scene.cell_centres[c - 1]), 3), static_cast<std::size_t>(inst.startObject(c) - 1))
        << "cell " << c;
  // with the plan: object 2's arrow from cell 1 to cell 2 runs above the line between them (to
  // the left of +x), object 1's way back below it, each in the object's colour
  const lattice::Plan plan = swapPlan();
  const LatticePicture diagram = renderLattice(inst, &plan, def);
  EXPECT_TRUE(diagram.plan_valid) << diagram.plan_reason;
  const Eigen::Vector2d middle = (scene.cell_centres[0] + scene.cell_centres[1]) / 2;
  const Eigen::Vector2d lane(0, kArrowLane * scene.cell);
  for (const auto& [at, object] : {std::pair<Eigen::Vector2d, int>{middle + lane, 2}, std::pair<Eigen::Vector2d, int>{middle - lane, 1}}) {
    const Rgb got = pixel(diagram.image, at), want = objectColour(static_cast<std::size_t>(object - 1));
    EXPECT_EQ(got.r | (got.g << 8) | (got.b << 16), want.r | (want.g << 8) | (want.b << 16)) << "object " << object;
    EXPECT_NE(pixel(still, at).r | (pixel(still, at).g << 8), want.r | (want.g << 8)) << "object " << object;
  }
  // annotated: the legend and title make it larger; an invalid plan is said so
  def.plain = false;
  lattice::Plan broken = plan;
  broken.operations.pop_back();
  const LatticePicture annotated = renderLattice(inst, &broken, def);
  EXPECT_GT(annotated.image.width, 400);
  EXPECT_FALSE(annotated.plan_valid);
}

TEST(LatticeRenderTest, LatticesTooLargeToDrawAreRefusedNamingTheInstance) {
  LatticePictureDef def;
  lattice::InstanceDef d;
  d.cols = 1000;  // 0.7 pixels per cell at 800 pixels
  for (int c = 1; c <= d.cols; ++c) d.start.push_back(c);
  d.goal = d.start;
  try {
    renderLattice(lattice::Instance::create(d), nullptr, def);
    ADD_FAILURE() << "a 1 x 1000 lattice was drawn at 800 pixels";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("instance: a 1 x 1000 lattice leaves"), std::string::npos) << e.what();
  }
  d.rows = d.cols = 201;
  d.start.clear();
  for (int c = 1; c <= 201 * 201; ++c) d.start.push_back(c);
  d.goal = d.start;
  def.width = 8000;
  EXPECT_THROW(renderLattice(lattice::Instance::create(d), nullptr, def), InputError);
}

TEST(RenderCliTest, DrawsLatticeInstancesAndPlanDiagrams) {
  testing::ScratchDir dir;
  const std::string lat = std::string(REARRANGE_SCENES) + "/lattice/";
  auto r = testing::runCli("lattice render " + lat + "fig3-1x8.json " + lat + "fig3-1x8.plan.json -o " + dir.file("p.png") +
                           " --width 400");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_GT(readPng(dir.file("p.png")).width, 400);  // view plus legend
  r = testing::runCli("lattice render " + lat + "ref-4x4.json -o " + dir.file("q.png") +
                      " --view perspective --width 200 --height 150 --plain --azimuth 30");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Image q = readPng(dir.file("q.png"));
  EXPECT_EQ(q.width, 200);
  EXPECT_EQ(q.height, 150);
  r = testing::runCli("lattice render " + lat + "fig3-1x8.json " + lat + "fig3-1x8.plan.json -o " + dir.file("x.png") +
                      " --view sideways");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--view"), std::string::npos) << r.err;
  r = testing::runCli("lattice render " + lat + "fig3-1x8.json -o " + dir.file("x.png") +
                      " --view perspective --width 8192 --height 8192");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--width"), std::string::npos) << r.err;
  r = testing::runCli("lattice render " + std::string(REARRANGE_SCENES) + "/default.json -o " + dir.file("x.png"));
  EXPECT_EQ(r.exit_code, 2);  // a tabletop instance
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.png")));
}

}  // namespace
}  // namespace rearrange::render
