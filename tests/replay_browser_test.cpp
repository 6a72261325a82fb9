// The interactive replay (replay.html) in a real browser: Debian's headless Chromium loads the
// page an episode wrote, the test reads the page's own status from the DOM, seeks to several
// times and compares where the page's top view shows every object (its ID mode: each object
// unlit in its own colour) with where the renderer's ID render of the same moment finds it.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <set>

#include "rearrange/common/json_reader.h"
#include "rearrange/render/image.h"
#include "rearrange/render/replay.h"
#include "rearrange/render/simulation_report.h"
#include "rearrange/render/tabletop_view.h"
#include "rearrange/tabletop/io.h"
#include "support/cli_runner.h"
#include "support/evidence_folder.h"

namespace rearrange::testing {
namespace {

const std::string kScenes = REARRANGE_SCENES;

std::string chromium() {
  for (const char* p : {"/usr/bin/chromium", "/usr/bin/chromium-browser"})
    if (std::filesystem::exists(p)) return p;
  return "";
}

// Headless Chromium on a URL: --dump-dom into the returned text, or a screenshot into png and
// the console (stderr) returned.
std::string browse(const ScratchDir& dir, const std::string& url, const std::string& png = "") {
  const std::string out = dir.file("browser.out");
  const std::string cmd = chromium() +
                          " --headless --disable-gpu --no-sandbox --enable-unsafe-swiftshader --use-angle=swiftshader"
                          " --hide-scrollbars --force-device-scale-factor=1 --force-color-profile=srgb"
                          " --window-size=640,480 --virtual-time-budget=4000 --no-first-run --disable-extensions"
                          " --enable-logging=stderr --v=0 --user-data-dir=" + dir.file("profile") +
                          (png.empty() ? " --dump-dom" : " --screenshot=" + png) + " '" + url + "' > " + out +
                          " 2> " + dir.file("browser.err");
  const int rc = std::system(cmd.c_str());
  EXPECT_EQ(rc, 0) << cmd << "\n" << readText(dir.file("browser.err"));
  return png.empty() ? readText(out) : readText(dir.file("browser.err"));
}

// The status the page publishes in its DOM (#replay-status)...
Json pageStatus(const std::string& dom) {
  const std::regex re("<script type=\"application/json\" id=\"replay-status\">([^<]*)</script>");
  std::smatch m;
  if (!std::regex_search(dom, m, re)) return Json();
  return Json::parse(m[1].str());
}

// ... and logs to the console at every seek (the last one).
Json consoleStatus(const std::string& console) {
  const std::regex re("\"replay-status (\\{[^\n]*\\})\", source");
  Json last;
  for (auto it = std::sregex_iterator(console.begin(), console.end(), re); it != std::sregex_iterator(); ++it)
    last = Json::parse((*it)[1].str());
  return last;
}

struct Moment {
  double time;
  std::vector<Eigen::Isometry3d> disks;
};

TEST(ReplayBrowserTest, PageStatusAndObjectsWhereTheRendererSeesThemAtSeveralTimes) {
  if (chromium().empty()) GTEST_SKIP() << "chromium is not installed (tools/install-deps installs it)";
  ScratchDir dir;
  const tabletop::Instance inst = tabletop::readInstanceFile(kScenes + "/swap4.json");
  const tabletop::Plan plan = tabletop::readPlanFile(kScenes + "/swap4.plan.json");
  render::EvidenceDef def;
  def.directory = dir.file("evidence");
  def.fps = 2;
  def.width = 160;
  def.height = 120;
  sim::SimConfig cfg;
  std::vector<Moment> moments;
  cfg.observer = [&](sim::SimEvent event, int, const sim::World& world) {
    if (event != sim::SimEvent::kStep && event != sim::SimEvent::kEnd) return;
    Moment m{world.time(), {}};
    for (std::size_t i = 0; i < world.diskCount(); ++i) m.disks.push_back(world.diskPose(i));
    moments.push_back(m);
  };
  const render::TabletopSimulation sim = render::simulateTabletop(inst, plan, cfg, def);
  ASSERT_TRUE(sim.image_check && sim.image_check->success);
  const std::string page = def.directory + "/replay.html";
  ASSERT_TRUE(std::filesystem::exists(page));
  const std::string url = "file://" + page;

  // the page's own status
  const Json status = pageStatus(browse(dir, url + "#t=0&bare"));
  ASSERT_TRUE(status.is_object()) << "no status in the page's DOM";
  ASSERT_TRUE(status.value("ready", false)) << status.dump();
  EXPECT_EQ(status["objects"].get<int>(), 4);
  EXPECT_GT(status["frames"].get<int>(), 10);
  EXPECT_NEAR(status["duration"].get<double>(), moments.back().time, 1e-3);
  EXPECT_EQ(status["action"].get<std::string>(), "start");

  render::TabletopRenderer renderer;
  const tabletop::Table table{inst.table().width * cfg.world_scale, inst.table().height * cfg.world_scale};
  const double duration = status["duration"].get<double>();
  bool saw_action = false;
  for (const double fraction : {0.35, 1.0}) {
    const double t = duration * fraction;
    const std::string at = url + "#t=" + std::to_string(t);
    const std::string png = dir.file("shot.png");
    const Json s = consoleStatus(browse(dir, at + "&mode=id", png));
    ASSERT_TRUE(s.value("ready", false)) << s.dump();
    const double frame_time = s["frame_time"].get<double>();
    saw_action = saw_action || s["action"].get<std::string>().rfind("action ", 0) == 0;
    if (fraction == 1.0) {
      EXPECT_TRUE(s["finished"].get<bool>());
    }
    // the renderer's ID render of the same moment
    const Moment* m = nullptr;
    for (const Moment& c : moments)
      if (std::abs(c.time - frame_time) < 1e-3) m = &c;
    ASSERT_NE(m, nullptr) << "no recorded moment at the page's frame time " << frame_time;
    render::TabletopFrame frame;
    frame.table = table;
    for (std::size_t i = 0; i < m->disks.size(); ++i)
      frame.disks.push_back({i, inst.radius(i) * cfg.world_scale, 0.04, m->disks[i]});
    const auto located = renderer.locate(frame, frame.disks.size(), 1.0);

    const render::Image shot = render::readPng(png);
    const Json b = s["top_bounds"];
    // the canvas fills the window's inner size from its top-left corner
    const int cw = s["canvas"][0].get<int>(), ch = s["canvas"][1].get<int>();
    ASSERT_EQ(cw, shot.width);
    ASSERT_LE(ch, shot.height);
    const double x0 = b[0].get<double>(), y0 = b[1].get<double>(), x1 = b[2].get<double>(), y1 = b[3].get<double>();
    const double px_per_m = cw / (x1 - x0);
    EXPECT_NEAR(ch / (y1 - y0), px_per_m, 0.01 * px_per_m) << "square pixels";
    double worst = 0;
    for (std::size_t i = 0; i < located.size(); ++i) {
      const render::Rgb id = render::replayIdColour(i);
      double sx = 0, sy = 0;
      std::size_t n = 0;
      for (int y = 0; y < ch; ++y)
        for (int x = 0; x < cw; ++x)
          if (shot.at(x, y) == id) sx += x + 0.5, sy += y + 0.5, ++n;
      ASSERT_TRUE(located[i].seen);
      ASSERT_GT(n, 20u) << "object " << i << " not in the page's ID view at t = " << t;
      const Eigen::Vector2d page_xy(x0 + sx / n / px_per_m, y1 - sy / n / px_per_m);
      const double off_px = (page_xy - located[i].centre).norm() * px_per_m;
      worst = std::max(worst, off_px);
      EXPECT_LT(off_px, 2.0) << "object " << i << " at t = " << t << ": the page shows it " << off_px
                             << " px from where the renderer sees it";
      // the disk's area in the page is the disk's area (the page draws it the right size)
      const double r_px = inst.radius(i) * cfg.world_scale * px_per_m;
      EXPECT_NEAR(static_cast<double>(n), 3.14159265 * r_px * r_px, 0.15 * 3.14159265 * r_px * r_px);
    }
    std::printf("t = %.2f s (frame at %.2f s): objects within %.2f px of the renderer's\n", t, frame_time, worst);
  }

  // the shaded page mid-way: an action under way, and not blank
  const std::string png = dir.file("shaded.png");
  const Json mid = consoleStatus(browse(dir, url + "#t=" + std::to_string(duration / 2) + "&bare", png));
  EXPECT_EQ(mid.value("mode", ""), "shaded");
  saw_action = saw_action || mid.value("action", "").rfind("action ", 0) == 0;
  EXPECT_TRUE(saw_action) << "no action label at the mid times: " << mid.dump();
  const render::Image shaded = render::readPng(png);
  std::set<std::uint32_t> colours;
  for (int y = 0; y < shaded.height; y += 2)
    for (int x = 0; x < shaded.width; x += 2) {
      const render::Rgb c = shaded.at(x, y);
      colours.insert(c.r | (c.g << 8) | (c.b << 16));
    }
  EXPECT_GT(colours.size(), 50u);
}

}  // namespace
}  // namespace rearrange::testing
