// The two GL back ends (gl_context.h): both start here (llvmpipe under EGL's surfaceless
// platform and under OSMesa), and the same scene gives the same ID render pixels and the same
// located objects from either, and shaded frames within a small tolerance; the renderer's
// instanced draws keep the order of the items; --gl on the command line.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "rearrange/common/input_error.h"
#include "rearrange/render/animation.h"
#include "rearrange/render/canvas.h"
#include "rearrange/render/encode_queue.h"
#include "rearrange/render/evidence.h"
#include "rearrange/render/evidence_files.h"
#include "rearrange/render/robot_view.h"
#include "rearrange/render/tabletop_view.h"
#include "rearrange/robots/presets.h"
#include "rearrange/tabletop/io.h"
#include "support/cli_runner.h"

namespace rearrange::render {
namespace {

namespace tt = rearrange::tabletop;
using rearrange::testing::runCli;
using rearrange::testing::ScratchDir;

// The default scene at the simulator's scale with the KR5 arm at its mount, drawn by one back end.
struct Scene {
  tt::Instance instance = tt::readInstanceFile(REARRANGE_SCENES "/default.json");
  TabletopRenderer renderer;
  robots::RobotModel arm = robots::kr5Arm();
  RobotDrawer drawer{renderer.renderer(), arm};
  TabletopFrame frame;
  explicit Scene(GlBackend gl) : renderer(createOffscreenContext(gl)) {
    constexpr double s = 0.4;
    frame.table = tt::Table{instance.table().width * s, instance.table().height * s};
    tt::Arrangement start = instance.startArrangement();
    for (auto& p : start) p *= s;
    frame.disks = restingDisks(instance, start, 0.04 * s);
    for (DiskPose& d : frame.disks) d.radius *= s;
    for (std::size_t i = 0; i < instance.size(); ++i)
      frame.outlines.push_back({instance.disk(i).goal * s, instance.radius(i) * s, objectColour(i), false});
    // the arm reaching over the table, so it hides part of some disks in the ID renders
    Eigen::VectorXd q = robots::kr5Home(M_PI / 2);
    q[1] += 0.5;
    q[2] -= 0.3;
    frame.robot = drawer.items(arm.linkPoses(robots::stationaryBasePose(frame.table.width), q));
  }
};

// Why EGL does not start on this machine (libEGL without Mesa's EGL vendor); empty when it does.
std::string eglProblem() {
  try {
    createEglContext();
    return "";
  } catch (const GlUnavailable& e) {
    return e.what();
  }
}
#define SKIP_WITHOUT_EGL() \
  if (const std::string why = eglProblem(); !why.empty()) GTEST_SKIP() << why

struct Pair {
  std::unique_ptr<Scene> egl = std::make_unique<Scene>(GlBackend::kEgl);
  std::unique_ptr<Scene> osmesa = std::make_unique<Scene>(GlBackend::kOsMesa);
};

TEST(GlBackendTest, EachBackEndStartsAndSaysWhichItIs) {
  SKIP_WITHOUT_EGL();
  const Pair p;
  EXPECT_EQ(p.egl->renderer.renderer().backend(), GlBackend::kEgl);
  EXPECT_EQ(p.osmesa->renderer.renderer().backend(), GlBackend::kOsMesa);
  EXPECT_NE(p.egl->renderer.renderer().description().find("EGL"), std::string::npos);
  EXPECT_NE(p.osmesa->renderer.renderer().description().find("OSMesa"), std::string::npos);
  // auto takes EGL where it starts
  EXPECT_EQ(createOffscreenContext(GlBackend::kAuto)->backend(), GlBackend::kEgl);
}

TEST(GlBackendTest, NamesParseAndABadOneNamesTheFlag) {
  EXPECT_EQ(parseGlBackend("egl"), GlBackend::kEgl);
  EXPECT_EQ(parseGlBackend("osmesa"), GlBackend::kOsMesa);
  EXPECT_EQ(parseGlBackend("auto"), GlBackend::kAuto);
  try {
    parseGlBackend("vulkan");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--gl"), std::string::npos) << e.what();
  }
}

// Same rasteriser (llvmpipe) behind both: the ID renders agree pixel for pixel, robot and all,
// interleaved in one process (each frame makes its own context current).
TEST(GlBackendTest, IdRendersAreTheSamePixelsFromEitherBackEnd) {
  SKIP_WITHOUT_EGL();
  const Pair p;
  for (int round = 0; round < 2; ++round) {
    Image a, b;
    p.egl->renderer.locate(p.egl->frame, p.egl->instance.size(), 1.0, &a);
    p.osmesa->renderer.locate(p.osmesa->frame, p.osmesa->instance.size(), 1.0, &b);
    ASSERT_EQ(a.width, b.width);
    ASSERT_EQ(a.height, b.height);
    EXPECT_TRUE(a.rgb == b.rgb) << "round " << round;
  }
  const auto seen_egl = p.egl->renderer.observe(p.egl->frame, p.egl->instance.size(), 1.0, 90);
  const auto seen_osmesa = p.osmesa->renderer.observe(p.osmesa->frame, p.osmesa->instance.size(), 1.0, 90);
  ASSERT_EQ(seen_egl.size(), seen_osmesa.size());
  for (std::size_t i = 0; i < seen_egl.size(); ++i) {
    EXPECT_EQ(seen_egl[i].seen, seen_osmesa[i].seen) << i;
    EXPECT_EQ(seen_egl[i].pixels, seen_osmesa[i].pixels) << i;
    EXPECT_EQ(seen_egl[i].centre, seen_osmesa[i].centre) << i;
  }
}

// Shaded frames: the same geometry and shader through two paths (a framebuffer object read back,
// OSMesa's client buffer), and a GPU driver behind EGL elsewhere rounds differently: the frames
// must agree to within 2 levels on 99.9% of channels, 1 level on average. On llvmpipe here the
// 320 x 240 frames are identical and a handful of channels differ at 1600 x 1180.
TEST(GlBackendTest, ShadedFramesAreCloseFromEitherBackEnd) {
  SKIP_WITHOUT_EGL();
  const Pair p;
  for (const int supersample : {1, 2}) {
  const Image a = p.egl->renderer.perspective(p.egl->frame, 320, 240, supersample);
  const Image b = p.osmesa->renderer.perspective(p.osmesa->frame, 320, 240, supersample);
  ASSERT_EQ(a.rgb.size(), b.rgb.size());
  std::size_t far = 0;
  double sum = 0;
  for (std::size_t i = 0; i < a.rgb.size(); ++i) {
    const int d = std::abs(int{a.rgb[i]} - int{b.rgb[i]});
    sum += d;
    if (d > 2) ++far;
  }
  EXPECT_LE(far, a.rgb.size() / 1000);
  EXPECT_LE(sum / a.rgb.size(), 1.0);
  // and the frame is drawn, not blank: the arm's and the table's colours are there
  std::size_t background = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) background += a.at(x, y) == Rgb{236, 240, 245};
  EXPECT_LT(background, static_cast<std::size_t>(a.width * a.height * 0.9));
  }
  TabletopFrame plan = p.egl->frame;
  plan.robot.clear();
  const Image a = p.egl->renderer.topDown(plan, 800);
  const Image b = p.osmesa->renderer.topDown(plan, 800);
  // (here 3 channels of 1.9 million differ, at the 1600-pixel-wide supersampled size)
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.rgb.size(); ++i) differ += std::abs(int{a.rgb[i]} - int{b.rgb[i]}) > 2;
  EXPECT_LE(differ, a.rgb.size() / 1000);
}

// Consecutive items of one mesh are one instanced draw: it must draw them in order, so that of
// two unlit items at one height the later one wins, as with separate draws.
TEST(GlBackendTest, InstancedItemsAreDrawnInOrder) {
  SKIP_WITHOUT_EGL();
  for (const GlBackend gl : {GlBackend::kEgl, GlBackend::kOsMesa}) {
    Renderer r(createOffscreenContext(gl));
    const MeshId box = r.upload(boxMesh(Eigen::Vector3f(1, 1, 1)));
    const Camera cam = Camera::topDown(0, 0, 1, 1, 32, 32);
    std::vector<DrawItem> items;
    for (const Rgb c : {Rgb{200, 0, 0}, Rgb{0, 200, 0}, Rgb{0, 0, 200}}) {
      Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
      m.topLeftCorner<3, 3>() *= 0.5f;
      m.block<3, 1>(0, 3) = Eigen::Vector3f(0.5f, 0.5f, 0);
      items.push_back({box, m, c, true});
    }
    RenderOptions o;
    o.shading = Shading::kFlatId;
    o.background = Rgb{0, 0, 0};
    EXPECT_EQ(r.render(items, cam, o).at(16, 16), (Rgb{0, 0, 200})) << glBackendName(gl);
    // an item far outside the view is culled and changes nothing
    Eigen::Matrix4f away = Eigen::Matrix4f::Identity();
    away.block<3, 1>(0, 3) = Eigen::Vector3f(50, 50, 0);
    items.push_back({box, away, Rgb{9, 9, 9}, true});
    const Image img = r.render(items, cam, o);
    EXPECT_EQ(img.at(16, 16), (Rgb{0, 0, 200}));
    EXPECT_EQ(img.at(1, 1), (Rgb{0, 0, 0}));
  }
}

TEST(GlBackendTest, CommandLineChoosesTheBackEndAndRefusesABadOne) {
  SKIP_WITHOUT_EGL();
  ScratchDir dir;
  const std::string scene = REARRANGE_SCENES "/swap4.json";
  for (const char* gl : {"egl", "osmesa"}) {
    const std::string out = dir.file(std::string(gl) + ".png");
    EXPECT_EQ(runCli("render " + scene + " --width 64 --plain -o " + out + " --gl " + gl).exit_code, 0) << gl;
    EXPECT_TRUE(std::filesystem::exists(out));
  }
  const std::string bad = dir.file("bad.png");
  const auto r = runCli("render " + scene + " -o " + bad + " --gl vulkan");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--gl"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(bad));
}

// Without an EGL vendor library (glvnd pointed at none), a forced EGL exits 2 naming --gl egl
// and writes nothing; auto falls back to OSMesa.
TEST(GlBackendTest, ForcedEglThatCannotStartExitsTwoAndAutoFallsBack) {
  ScratchDir dir;
  const std::string scene = REARRANGE_SCENES "/swap4.json";
  ::setenv("__EGL_VENDOR_LIBRARY_FILENAMES", dir.file("no-vendor.json").c_str(), 1);
  const auto forced = runCli("render " + scene + " --width 64 -o " + dir.file("egl.png") + " --gl egl");
  const auto fallback = runCli("render " + scene + " --width 64 -o " + dir.file("auto.png"));
  ::unsetenv("__EGL_VENDOR_LIBRARY_FILENAMES");
  EXPECT_EQ(forced.exit_code, 2);
  EXPECT_NE(forced.err.find("--gl egl: cannot start"), std::string::npos) << forced.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("egl.png")));
  EXPECT_EQ(fallback.exit_code, 0) << fallback.err;
  EXPECT_TRUE(std::filesystem::exists(dir.file("auto.png")));
}

}  // namespace
}  // namespace rearrange::render

namespace rearrange::render {
namespace {

TEST(EncodeQueueTest, JobsRunInOrderAndAFailureReachesTheCaller) {
  EncodeQueue q(2);
  std::vector<int> ran;
  for (int i = 0; i < 50; ++i) q.add([&ran, i] { ran.push_back(i); });
  q.drain();
  ASSERT_EQ(ran.size(), 50u);
  for (int i = 0; i < 50; ++i) EXPECT_EQ(ran[static_cast<std::size_t>(i)], i);
  q.add([] { throw InputError("disk full"); });
  EXPECT_THROW(q.drain(), InputError);
  q.add([&ran] { ran.push_back(99); });  // the queue goes on after the failure was reported
  q.drain();
  EXPECT_EQ(ran.back(), 99);
}

// Encoding on the worker writes the bytes that encoding in place writes.
TEST(EncodeQueueTest, EvidenceFilesWriteTheSameBytesAsEncodingInPlace) {
  ScratchDir dir;
  EvidenceDef def;
  def.directory = dir.file("queued");
  def.width = 64;
  def.height = 48;
  def.top_width = 64;
  def.fps = 10;
  const tt::Table table{0.4, 0.4};
  std::vector<Image> frames;
  for (int k = 0; k < 6; ++k) {
    Image img(64, 48, Rgb{255, 255, 255});
    for (int y = 0; y < 48; ++y)
      for (int x = 0; x < 64; ++x)
        if ((x + 3 * k) % 11 < 4 || y == k * 7) img.set(x, y, Rgb{static_cast<std::uint8_t>(40 * k), 120, static_cast<std::uint8_t>(x * 4)});
    frames.push_back(img);
  }
  {
    EvidenceFiles files(def, table, 1.0);
    for (std::size_t k = 0; k < frames.size(); ++k) files.addFrame(frames[k], k / def.fps, "step " + std::to_string(k));
    files.png("still.png", frames[2]);
    files.writeAnimation();
  }
  std::filesystem::create_directories(dir.file("direct"));
  TimelapseDef timelapse;
  timelapse.fps = def.fps;
  TimelapseGif gif(dir.file("direct/animation.gif"), timelapse);
  for (std::size_t k = 0; k < frames.size(); ++k) gif.add(frames[k], k / def.fps, "step " + std::to_string(k));
  TextPainter text;
  ASSERT_TRUE(gif.finish(text));
  // the still is fitted into the folder's one canvas size, as EvidenceFiles does
  const Image still = readPng(dir.file("queued/still.png"));
  writePng(dir.file("direct/still.png"), fitInto(frames[2], still.width, still.height));
  EXPECT_EQ(rearrange::testing::readText(dir.file("queued/animation.gif")),
            rearrange::testing::readText(dir.file("direct/animation.gif")));
  EXPECT_EQ(rearrange::testing::readText(dir.file("queued/still.png")),
            rearrange::testing::readText(dir.file("direct/still.png")));
}

}  // namespace
}  // namespace rearrange::render

namespace rearrange::render {
namespace {

// The inverse of P * V is kept from the factory; a camera whose matrices change afterwards
// unprojects with the new ones.
TEST(CameraTest, UnprojectFollowsTheMatricesTheCameraHasNow) {
  Camera cam = Camera::topDown(0, 0, 1, 1, 100, 100);
  EXPECT_LT((cam.unproject(25, 75, 0).head<2>() - Eigen::Vector2d(0.25, 0.25)).norm(), 1e-6);
  const Camera other = Camera::perspective(Eigen::Vector3f(2, -1, 1.5f), Eigen::Vector3f(0.5f, 0.5f, 0), 40, 100, 100);
  cam.view = other.view;
  cam.projection = other.projection;
  cam.eye = other.eye;
  EXPECT_LT((cam.unproject(30, 60, 0.02) - other.unproject(30, 60, 0.02)).norm(), 1e-12);
  EXPECT_NEAR(other.unproject(30, 60, 0.02).z(), 0.02, 1e-9);
}

}  // namespace
}  // namespace rearrange::render
