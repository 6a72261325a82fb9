// Renderer throughput (Google Benchmark): evidence frames per resolution and view on the default
// scene, and the ID render + centroid pass used for verification (1 px per mm).
#include <benchmark/benchmark.h>

#include "rearrange/render/tabletop_view.h"
#include "rearrange/tabletop/io.h"

namespace rearrange::render {
namespace {

namespace tt = rearrange::tabletop;

struct Fixture {
  tt::Instance instance = tt::readInstanceFile(REARRANGE_SCENES "/default.json");
  TabletopFrame frame;
  TabletopRenderer renderer;
  Fixture() {
    frame.table = instance.table();
    frame.disks = restingDisks(instance, instance.startArrangement());
    frame.outlines = goalOutlines(instance);
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void BM_PerspectiveFrame(benchmark::State& state) {
  Fixture& f = fixture();
  const int w = static_cast<int>(state.range(0)), h = static_cast<int>(state.range(1));
  for (auto _ : state) benchmark::DoNotOptimize(f.renderer.perspective(f.frame, w, h, 1).rgb.data());
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PerspectiveFrame)->Args({320, 240})->Args({640, 480})->Args({1280, 960})->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_TopDownFrame(benchmark::State& state) {
  Fixture& f = fixture();
  const int w = static_cast<int>(state.range(0)), ss = static_cast<int>(state.range(1));
  for (auto _ : state) benchmark::DoNotOptimize(f.renderer.topDown(f.frame, w, 0.04, ss).rgb.data());
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_TopDownFrame)->Args({640, 1})->Args({640, 2})->Args({1024, 2})->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_IdRenderAndCentroids(benchmark::State& state) {
  Fixture& f = fixture();
  const double px_per_mm = static_cast<double>(state.range(0)) / 10.0;
  double worst_mm = 0;
  for (auto _ : state) {
    const auto located = f.renderer.locate(f.frame, f.instance.size(), px_per_mm);
    for (std::size_t i = 0; i < located.size(); ++i)
      worst_mm = std::max(worst_mm, (located[i].centre - f.instance.disk(i).start).norm() * 1000);
  }
  state.counters["worst_centroid_error_mm"] = worst_mm;
}
BENCHMARK(BM_IdRenderAndCentroids)->Arg(10)->Arg(20)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace rearrange::render

BENCHMARK_MAIN();
