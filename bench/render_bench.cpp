// Renderer throughput (Google Benchmark): evidence frames per resolution and view on the default
// scene, and the ID render + centroid pass used for verification (1 px per mm), each from both GL
// back ends (the last argument: 0 EGL, 1 OSMesa; the label says which GL ran). The headline
// figure is BM_PerspectiveFrameWithRobot/640/480/*: a 640 x 480 three-quarter frame with the KR5.
// A back end that does not start on this machine is skipped with its error.
#include <benchmark/benchmark.h>

#include <cmath>

#include "rearrange/render/robot_view.h"
#include "rearrange/render/tabletop_view.h"
#include "rearrange/robots/presets.h"
#include "rearrange/tabletop/io.h"

namespace rearrange::render {
namespace {

namespace tt = rearrange::tabletop;

// The default scene as the simulator sees it: the world is the instance scaled by 0.4, with
// the KR5 arm (all its STL link meshes) at its mount in the home posture.
constexpr double kWorldScale = 0.4;

struct Fixture {
  tt::Instance instance = tt::readInstanceFile(REARRANGE_SCENES "/default.json");
  TabletopFrame frame;
  TabletopRenderer renderer;
  robots::RobotModel arm = robots::kr5Arm();
  RobotDrawer drawer{renderer.renderer(), arm};
  std::vector<DrawItem> robot;
  explicit Fixture(GlBackend gl) : renderer(createOffscreenContext(gl)) {
    frame.table = tt::Table{instance.table().width * kWorldScale, instance.table().height * kWorldScale};
    tt::Arrangement start = instance.startArrangement();
    for (auto& p : start) p *= kWorldScale;
    frame.disks = restingDisks(instance, start, 0.04 * kWorldScale);
    for (std::size_t i = 0; i < frame.disks.size(); ++i) frame.disks[i].radius *= kWorldScale;
    for (std::size_t i = 0; i < instance.size(); ++i)
      frame.outlines.push_back({instance.disk(i).goal * kWorldScale, instance.radius(i) * kWorldScale, objectColour(i), false});
    const auto base = robots::stationaryBasePose(frame.table.width);
    robot = drawer.items(arm.linkPoses(base, robots::kr5Home(M_PI / 2)));
  }
};

// One fixture per back end, made on first use; null (and the error kept) where it does not start.
Fixture* fixture(benchmark::State& state, int backend_arg) {
  static std::unique_ptr<Fixture> made[2];
  static std::string error[2];
  const int b = static_cast<int>(state.range(backend_arg));
  if (!made[b] && error[b].empty()) {
    try {
      made[b] = std::make_unique<Fixture>(b == 0 ? GlBackend::kEgl : GlBackend::kOsMesa);
    } catch (const GlUnavailable& e) {
      error[b] = e.what();
    }
  }
  if (!made[b]) {
    state.SkipWithError(error[b].c_str());
    return nullptr;
  }
  state.SetLabel(made[b]->renderer.renderer().description());
  return made[b].get();
}

void BM_PerspectiveFrameWithRobot(benchmark::State& state) {
  Fixture* fp = fixture(state, 2);
  if (!fp) return;
  Fixture& f = *fp;
  TabletopFrame frame = f.frame;
  frame.robot = f.robot;
  const int w = static_cast<int>(state.range(0)), h = static_cast<int>(state.range(1));
  for (auto _ : state) benchmark::DoNotOptimize(f.renderer.perspective(frame, w, h, 1).rgb.data());
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PerspectiveFrameWithRobot)
    ->Args({320, 240, 0})->Args({320, 240, 1})->Args({640, 480, 0})->Args({640, 480, 1})->Args({1280, 960, 0})
    ->Args({1280, 960, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_TopDownFrame(benchmark::State& state) {
  Fixture* fp = fixture(state, 2);
  if (!fp) return;
  Fixture& f = *fp;
  const int w = static_cast<int>(state.range(0)), ss = static_cast<int>(state.range(1));
  for (auto _ : state) benchmark::DoNotOptimize(f.renderer.topDown(f.frame, w, 0.04, ss).rgb.data());
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_TopDownFrame)
    ->Args({640, 1, 0})->Args({640, 1, 1})->Args({640, 2, 0})->Args({640, 2, 1})->Args({1024, 2, 0})->Args({1024, 2, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_IdRenderAndCentroids(benchmark::State& state) {
  Fixture* fp = fixture(state, 1);
  if (!fp) return;
  Fixture& f = *fp;
  // pixels per instance millimetre, as in simulate's image check
  const double px_per_mm = static_cast<double>(state.range(0)) / 10.0 / kWorldScale;
  double worst_mm = 0;
  for (auto _ : state) {
    const auto located = f.renderer.locate(f.frame, f.instance.size(), px_per_mm);
    for (std::size_t i = 0; i < located.size(); ++i)
      worst_mm = std::max(worst_mm, (located[i].centre / kWorldScale - f.instance.disk(i).start).norm() * 1000);
  }
  state.counters["worst_centroid_error_mm"] = worst_mm;
}
BENCHMARK(BM_IdRenderAndCentroids)->ArgsProduct({{10, 20}, {0, 1}})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace rearrange::render

BENCHMARK_MAIN();
