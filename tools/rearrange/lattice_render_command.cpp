// lattice render: a picture of a lattice instance, or a plan diagram, without physics
// (sim/render/lattice_view.h).
#include <iostream>
#include <memory>
#include <optional>

#include "cli.h"
#include "commands.h"
#include "evidence_options.h"
#include "rearrange/lattice/io.h"
#include "rearrange/render/image.h"
#include "rearrange/render/lattice_view.h"

namespace rearrange::cli {
namespace lat = rearrange::lattice;

namespace {

struct LatticeRenderArgs {
  std::string instance, plan;
  PictureArgs picture;
  render::OrbitView camera = render::latticeDefaultView();
};

int latticeRender(const LatticeRenderArgs& a) {
  const lat::Instance inst = lat::readInstanceFile(a.instance);
  std::optional<lat::Plan> plan;
  if (!a.plan.empty()) plan = lat::readPlanFile(a.plan);
  render::LatticePictureDef def;
  def.top = a.picture.view == "top";
  def.width = static_cast<int>(a.picture.width);
  def.height = static_cast<int>(a.picture.height);
  def.plain = a.picture.plain;
  def.camera = a.camera;
  def.gl = render::parseGlBackend(a.picture.gl);
  def.title = inst.name().empty() ? a.instance : inst.name();
  const render::LatticePicture picture = render::renderLattice(inst, plan ? &*plan : nullptr, def);
  if (!picture.plan_valid) std::cerr << "lattice render: warning: the plan is invalid: " << picture.plan_reason << "\n";
  render::writePng(a.picture.out, picture.image);
  return 0;
}

}  // namespace

void declareLatticeRenderCommand(Commands& cli, CLI::App& lattice) {
  auto a = std::make_shared<LatticeRenderArgs>();
  CLI::App& c = cli.add(
      lattice, "render", "a picture of a lattice instance, or a plan diagram, without physics",
      "  Draws the tray of `lattice simulate` with every object in its start cell and, as a ring\n"
      "  in its colour, the object each cell must hold; with PLAN, the plan diagram: an arrow per\n"
      "  move from the cell an object is picked from to the cell it is put into (pale and thin\n"
      "  when that is not its goal cell). A title, a legend (moves per object), cell and object\n"
      "  numbers are added unless --plain (then the image has exactly the size asked for). The top\n"
      "  view takes its height from the tray's aspect; at most 4096 x 4096 pixels in all, 40000\n"
      "  cells and at least 4 pixels per cell.",
      [a] { return latticeRender(*a); });
  positional(c, "INSTANCE", a->instance, "the lattice instance file");
  positional(c, "PLAN", a->plan, "a lattice plan file", true);
  addPictureOptions(c, a->picture);
  addCameraOptions(c, a->camera);
}

}  // namespace rearrange::cli
