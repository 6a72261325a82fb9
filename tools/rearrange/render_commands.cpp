// rearrange render: pictures of an instance or a plan diagram, without physics.
#include <iostream>

#include "args.h"
#include "commands.h"
#include "rearrange/common/input_error.h"
#include "rearrange/render/tabletop_view.h"
#include "rearrange/tabletop/io.h"
#include "rearrange/tabletop/validator.h"

namespace rearrange::cli {
namespace tt = rearrange::tabletop;

int renderCommand(const ArgList& argv) {
  const char* usage =
      "rearrange render INSTANCE [PLAN] -o FILE.png [--view top|perspective] [--width PX] [--height PX]\n"
      "  Draws the start arrangement with goal outlines in each object's colour; with PLAN, the plan\n"
      "  diagram: pick -> place arrows (moves to a buffer pale and thin, buffer poses dashed).\n"
      "  Defaults: --view top --width 800 (top: height from the table's aspect; perspective: 600).";
  Args a(argv, {"-o", "--view", "--width", "--height"});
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
  if (width < 16 || width > 8192) throw InputError("--width: must be between 16 and 8192");
  if (height < 16 || height > 8192) throw InputError("--height: must be between 16 and 8192");

  const tt::Instance inst = tt::readInstanceFile(a.positional()[0]);
  render::TabletopFrame frame;
  frame.table = inst.table();
  frame.disks = render::restingDisks(inst, inst.startArrangement());
  frame.outlines = render::goalOutlines(inst);
  if (a.positional().size() == 2) {
    const tt::Plan plan = tt::readPlanFile(a.positional()[1]);
    const tt::ValidationResult v = tt::validatePlan(inst, plan.actions);
    if (!v.valid) std::cerr << "rearrange render: warning: the plan is invalid: " << v.reason << "\n";
    render::addPlanDiagram(inst, plan.actions, frame);
  }
  render::TabletopRenderer renderer;
  const render::Image img = view == "top" ? renderer.topDown(frame, static_cast<int>(width))
                                          : renderer.perspective(frame, static_cast<int>(width), static_cast<int>(height));
  render::writePng(out, img);
  return 0;
}

}  // namespace rearrange::cli
