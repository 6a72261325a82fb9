// rearrange render: pictures of an instance or a plan diagram, without physics.
#include <algorithm>
#include <iostream>
#include <sstream>

#include "args.h"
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

int renderCommand(const ArgList& argv) {
  const std::string usage =
      "rearrange render INSTANCE [PLAN] -o FILE.png [--view top|perspective] [--width PX] [--height PX]\n"
      "  Draws the start arrangement with goal outlines in each object's colour; with PLAN, the plan\n"
      "  diagram: pick -> place arrows (moves to a buffer pale and thin, buffer poses dashed).\n"
      "  A title, a legend and object labels are added unless --plain (then the image has exactly\n"
      "  the size asked for). Defaults: --view top --width 800 (top: height from the table's\n"
      "  aspect; perspective: 600); at most 8192 per side and 4096 x 4096 pixels in all.\n" +
      std::string(kCameraUsage);
  std::vector<std::string> valued = {"-o", "--view", "--width", "--height"};
  valued.insert(valued.end(), kCameraFlags.begin(), kCameraFlags.end());
  Args a(argv, valued, {"--plain"});
  if (a.help()) {
    std::cout << usage << "\n";
    return 0;
  }
  a.requirePositional(1, 2, usage);
  const std::string out = a.text("-o", "");
  if (out.empty()) throw InputError("-o: is required (a .png file)");
  const std::string view = a.text("--view", "top");
  if (view != "top" && view != "perspective") throw InputError("--view: must be top or perspective, got '" + view + "'");
  const std::int64_t width = a.integer("--width", 800);
  const std::int64_t height = a.integer("--height", 600);
  const render::OrbitView camera = orbitView(a);
  if (width < 16 || width > render::kMaxImageSide)
    throw InputError("--width: must be between 16 and " + std::to_string(render::kMaxImageSide) +
                     " pixels (the limit per side)");
  if (height < 16 || height > render::kMaxImageSide)
    throw InputError("--height: must be between 16 and " + std::to_string(render::kMaxImageSide) +
                     " pixels (the limit per side)");

  const tt::Instance inst = tt::readInstanceFile(a.positional()[0]);
  // the top view's height follows the table's aspect
  if (view == "top")
    render::requireImageSize(width, render::TabletopRenderer::topDownCamera(inst.table(), static_cast<int>(width), 0.04).height,
                             "--width (the height follows the table)");
  else
    render::requireImageSize(width, height, "--width/--height");
  render::TabletopFrame frame;
  frame.table = inst.table();
  frame.disks = render::restingDisks(inst, inst.startArrangement());
  frame.outlines = render::goalOutlines(inst);
  std::string title = inst.name().empty() ? a.positional()[0] : inst.name();
  std::vector<int> moves(inst.size(), 0), buffered(inst.size(), 0);
  const bool with_plan = a.positional().size() == 2;
  if (with_plan) {
    const tt::Plan plan = tt::readPlanFile(a.positional()[1]);
    const tt::ValidationResult v = tt::validatePlan(inst, plan.actions);
    if (!v.valid) std::cerr << "rearrange render: warning: the plan is invalid: " << v.reason << "\n";
    render::addPlanDiagram(inst, plan.actions, frame);
    for (const tt::Action& act : plan.actions) {
      const int i = inst.indexOf(act.object);
      if (i < 0) continue;
      ++moves[i];
      if (!tt::samePose(act.place, inst.disk(i).goal)) ++buffered[i];
    }
    std::ostringstream t;
    t.precision(4);
    t << " | " << (plan.planner.empty() ? "plan" : plan.planner) << ": " << plan.actions.size() << " actions";
    if (v.valid) t << ", cost " << v.cost.total;
    else t << ", INVALID";
    title += t.str();
  }
  render::TabletopRenderer renderer;
  render::Image img;
  const bool plain = a.flag("--plain");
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

}  // namespace rearrange::cli
