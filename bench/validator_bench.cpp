// Validator and generator throughput (Google Benchmark). The foundation's goal: validating a
// 200-object, 400-action plan takes well under 10 ms.
#include <benchmark/benchmark.h>

#include "rearrange/tabletop/generator.h"
#include "rearrange/tabletop/validator.h"

namespace rearrange::tabletop {
namespace {

// 200 disks in a 20 x 10 grid in the lower half of the table; every object visits its slot in
// the upper half and comes back: 400 valid actions.
struct GridScene {
  Instance instance;
  std::vector<Action> plan;
};

GridScene gridScene() {
  InstanceDef def;
  def.table = {1.0, 1.0};
  for (int i = 0; i < 200; ++i) {
    const Vec2 p(0.025 + 0.05 * (i % 20), 0.025 + 0.045 * (i / 20));
    def.disks.push_back(Disk{i, 0.02, p, p});
  }
  const Instance inst = Instance::create(def);
  std::vector<Action> plan;
  for (int pass = 0; pass < 2; ++pass)
    for (const Disk& d : inst.disks()) {
      const Vec2 up = d.start + Vec2(0.0, 0.5);
      plan.push_back(pass == 0 ? Action{d.id, d.start, up} : Action{d.id, up, d.start});
    }
  return {inst, plan};
}

void BM_Validate200Objects400Actions(benchmark::State& state) {
  const GridScene scene = gridScene();
  for (auto _ : state) {
    const ValidationResult v = validatePlan(scene.instance, scene.plan);
    if (!v.valid) state.SkipWithError(v.reason.c_str());
    benchmark::DoNotOptimize(v.cost.total);
  }
  state.counters["actions"] = static_cast<double>(scene.plan.size());
}
BENCHMARK(BM_Validate200Objects400Actions)->Unit(benchmark::kMillisecond);

void BM_GenerateInstance(benchmark::State& state) {
  GeneratorDef def;
  def.objects = static_cast<int>(state.range(0));
  def.density = static_cast<double>(state.range(1)) / 10.0;
  std::uint64_t seed = 1;
  for (auto _ : state) {
    Rng rng(seed++);
    benchmark::DoNotOptimize(generateInstance(def, rng).size());
  }
}
BENCHMARK(BM_GenerateInstance)->Args({50, 2})->Args({50, 5})->Args({100, 4})->Args({100, 5})->Args({200, 6})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace rearrange::tabletop

BENCHMARK_MAIN();
