// rearrange render: pictures of an instance or a plan diagram, without physics.
#include <algorithm>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "cli.h"
#include "evidence_options.h"
#include "commands.h"
#include "rearrange/common/input_error.h"
#include "rearrange/render/annotate.h"
#include "rearrange/render/image_limits.h"
#include "rearrange/render/tabletop_view.h"
#include "rearrange/tabletop/io.h"
#include "rearrange/tabletop/validator.h"

namespace rearrange::cli {
namespace tt = rearrange::tabletop;

namespace {

struct RenderArgs {
  std::string instance, plan;
  PictureArgs picture;
  render::OrbitView camera;
};

int renderPicture(const RenderArgs& a) {
  const std::string& out = a.picture.out;
  const std::string& view = a.picture.view;
  const std::int64_t width = a.picture.width, height = a.picture.height;
  const render::OrbitView& camera = a.camera;
  const tt::Instance inst = tt::readInstanceFile(a.instance);
  // the top view's height follows the table's aspect
  if (view == "top")
    render::requireImageSize(width, render::TabletopRenderer::topDownCamera(inst.table(), static_cast<int>(width), 0.04).height,
                             "--width (the height follows the table)");
  else
    render::requireImageSize(width, height, "--width/--height");
  std::string title = inst.name().empty() ? a.instance : inst.name();
  std::vector<int> moves(inst.size(), 0), buffered(inst.size(), 0);
  const bool with_plan = !a.plan.empty();
  std::optional<tt::Plan> plan;
  if (with_plan) {
    plan = tt::readPlanFile(a.plan);
    const tt::ValidationResult v = tt::validatePlan(inst, plan->actions);
    if (!v.valid) std::cerr << "rearrange render: warning: the plan is invalid: " << v.reason << "\n";
    for (const tt::Action& act : plan->actions) {
      const int i = inst.indexOf(act.object);
      if (i < 0) continue;
      ++moves[i];
      if (!tt::samePose(act.place, inst.disk(i).goal)) ++buffered[i];
    }
    std::ostringstream t;
    t.precision(4);
    t << " | " << (plan->planner.empty() ? "plan" : plan->planner) << ": " << plan->actions.size() << " actions";
    if (v.valid) t << ", cost " << v.cost.total;
    else t << ", INVALID";
    title += t.str();
  }
  const render::TabletopFrame frame = render::sceneFrame(inst, plan ? &plan->actions : nullptr);
  render::TabletopRenderer renderer(render::createOffscreenContext(render::parseGlBackend(a.picture.gl)));
  render::Image img;
  const bool plain = a.picture.plain;
  if (view == "top") {
    img = renderer.topDown(frame, static_cast<int>(width));
  } else {
    img = renderer.perspective(frame, static_cast<int>(width), static_cast<int>(height), 2, camera);
  }
  if (plain) {
    render::writePng(out, img);
    return 0;
  }
  render::TextPainter text;
  if (view == "top") {
    const render::Camera cam = render::TabletopRenderer::topDownCamera(inst.table(), static_cast<int>(width), 0.04);
    const int size = std::max(9, static_cast<int>(cam.width * inst.radius(0) / (cam.x1 - cam.x0) * 0.7));
    for (std::size_t i = 0; i < inst.size(); ++i)
      render::labelAt(text, img, cam, inst.disk(i).start, std::to_string(inst.disk(i).id), size);
  }
  std::vector<render::LegendEntry> legend;
  for (std::size_t i = 0; i < inst.size(); ++i) {
    std::string e = "object " + std::to_string(inst.disk(i).id);
    if (with_plan)
      e += ": " + std::to_string(moves[i]) + (moves[i] == 1 ? " move" : " moves") +
           (buffered[i] ? ", " + std::to_string(buffered[i]) + " to a buffer" : "");
    legend.push_back({render::objectColour(i), e});
  }
  render::writePng(out, render::withLegend(text, img, title, legend));
  return 0;
}

}  // namespace

void declareRenderCommand(Commands& cli) {
  auto a = std::make_shared<RenderArgs>();
  CLI::App& c = cli.add(
      cli.root(), "render", "a picture of an instance, or a plan diagram, without physics",
      "  Draws the start arrangement with goal outlines in each object's colour; with PLAN, the plan\n"
      "  diagram: pick -> place arrows (moves to a buffer pale and thin, buffer poses dashed).\n"
      "  A title, a legend and object labels are added unless --plain (then the image has exactly\n"
      "  the size asked for). The top view takes its height from the table's aspect; at most 4096 x\n"
      "  4096 pixels in all.",
      [a] { return renderPicture(*a); });
  positional(c, "INSTANCE", a->instance, "the instance file");
  positional(c, "PLAN", a->plan, "a plan file", true);
  addPictureOptions(c, a->picture);
  addCameraOptions(c, a->camera);
  c.group(kTabletopGroup);
}

}  // namespace rearrange::cli
