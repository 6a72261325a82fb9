// Wall time of `simulate --render` with and without the interactive replay (replay.html): the
// same episode with the evidence defaults of the command (640 x 480 frames, 10 fps), alternately
// with and without the replay, for both robots. Prints the median of each, the overhead of
// recording and writing the replay (wall and process CPU time), and the page's size; then the replay's own cost measured
// alone (recording every frame of the episode and building the page), which a loaded machine
// does not drown in noise. A plain program; not a test.
//   build/bin/replay_bench [REPETITIONS=3]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <time.h>
#include <unistd.h>

#include "rearrange/render/evidence.h"
#include "rearrange/render/replay.h"
#include "rearrange/render/simulation_report.h"
#include "rearrange/tabletop/io.h"

namespace {

using namespace rearrange;

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// CPU time of the whole process (every thread: the frame encoder runs beside the simulation),
// which other processes on a shared machine disturb far less than the wall clock.
double processCpuSeconds() {
  timespec t{};
  ::clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : (v[v.size() / 2 - 1] + v[v.size() / 2]) / 2;
}

}  // namespace

int main(int argc, char** argv) {
  const int reps = argc > 1 ? std::max(1, std::atoi(argv[1])) : 3;
  const std::string scenes = REARRANGE_SCENES;
  const std::filesystem::path tmp = std::filesystem::temp_directory_path() / ("replay_bench_" + std::to_string(::getpid()));
  std::filesystem::create_directories(tmp);
  std::printf("simulate --render (640 x 480, 10 fps), swap4 plan, median of %d runs each\n", reps);
  std::printf("%-11s %12s %12s %9s %12s %12s %9s %13s %8s\n", "robot", "no replay s", "replay s", "overhead",
              "no rep. CPU", "replay CPU", "overhead", "replay.html", "frames");
  for (const char* robot : {"stationary", "mobile"}) {
    std::string text = readText(scenes + "/swap4.json");
    if (std::string(robot) == "mobile") text.replace(text.find("\"stationary\""), 12, "\"mobile\"");
    const std::string inst_path = (tmp / "inst.json").string();
    std::ofstream(inst_path) << text;
    const tabletop::Instance inst = tabletop::readInstanceFile(inst_path);
    const tabletop::Plan plan = tabletop::readPlanFile(scenes + "/swap4.plan.json");
    std::vector<double> with, without, with_cpu, without_cpu;
    std::uintmax_t bytes = 0;
    int frames = 0;
    for (int r = 0; r < reps; ++r)
      for (const bool replay : {false, true}) {
        render::EvidenceDef def;
        def.directory = (tmp / (replay ? "with" : "without")).string();
        def.replay = replay;
        std::filesystem::remove_all(def.directory);
        const auto t0 = std::chrono::steady_clock::now();
        const double cpu0 = processCpuSeconds();
        const render::TabletopSimulation s = render::simulateTabletop(inst, plan, sim::SimConfig{}, def);
        const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        (replay ? with : without).push_back(dt);
        (replay ? with_cpu : without_cpu).push_back(processCpuSeconds() - cpu0);
        if (replay) {
          bytes = std::filesystem::file_size(def.directory + "/replay.html");
          frames = static_cast<int>(s.report.sim_time_s * def.fps);
        }
      }
    const double a = median(without), b = median(with), ca = median(without_cpu), cb = median(with_cpu);
    std::printf("%-11s %12.3f %12.3f %8.1f%% %12.3f %12.3f %8.1f%% %10.0f KB %8d\n", robot, a, b, 100 * (b - a) / a, ca,
                cb, 100 * (cb - ca) / ca, bytes / 1024.0, frames);

    // the replay alone: the episode's snapshots at 10 fps recorded, the page built
    sim::SimConfig cfg;
    cfg.observer_period_s = 0.1;
    std::vector<render::EvidenceSnapshot> snaps;
    std::optional<robots::RobotModel> model;
    cfg.observer = [&](sim::SimEvent, int action, const sim::World& world) {
      if (!model) model = world.robot();
      render::EvidenceSnapshot s;
      s.time = world.time();
      s.action = action;
      for (std::size_t i = 0; i < world.diskCount(); ++i) s.disks.push_back(world.diskPose(i));
      s.links = world.robot().linkPoses(world.robotBase(), world.jointPositions());
      snaps.push_back(std::move(s));
    };
    sim::simulatePlan(inst, plan, cfg);
    std::vector<double> alone;
    for (int r = 0; r < reps; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      render::ReplayScene scene;
      scene.table_width = inst.table().width;
      scene.table_height = inst.table().height;
      for (std::size_t i = 0; i < inst.size(); ++i) scene.objects.push_back({std::to_string(i), inst.radius(i), 0.04, {}});
      render::ReplayRecorder rec(scene, *model, 10);
      rec.setActionLabels(render::actionLabels(inst, plan.actions));
      for (const auto& s : snaps) rec.frame(s);
      const std::string page = rec.html(render::ReplayResult{});
      alone.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      if (page.empty()) return 1;
    }
    std::printf("%-11s replay alone: %zu frames recorded and the page built in %.1f ms = %.2f%% of the run without it\n",
                robot, snaps.size(), 1000 * median(alone), 100 * median(alone) / a);
  }
  std::filesystem::remove_all(tmp);
  return 0;
}
