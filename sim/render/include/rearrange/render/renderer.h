#pragma once
// The GL 3.3 core renderer: meshes uploaded once (vertex and index buffers kept for the
// renderer's life), then frames of draw items (mesh, model matrix, colour) from a camera. A
// frame uploads one buffer of per-item data; consecutive items of one mesh are one instanced
// draw; items outside the view are left out, and the back faces of closed meshes are culled. Two modes: Phong-shaded (evidence images) and unlit flat
// colour (ID renders for verification: no lighting, dithering, blending or multisampling, so
// every pixel of an item has exactly its colour).
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "rearrange/render/camera.h"
#include "rearrange/render/gl_context.h"
#include "rearrange/render/image.h"
#include "rearrange/render/mesh.h"

namespace rearrange::render {

using MeshId = int;

struct DrawItem {
  MeshId mesh = 0;
  Eigen::Matrix4f model = Eigen::Matrix4f::Identity();
  Rgb colour;
  bool unlit = false;  // flat colour even in shaded frames (outlines, arrows)
};

enum class Shading { kPhong, kFlatId };

struct RenderOptions {
  Shading shading = Shading::kPhong;
  Rgb background{255, 255, 255};
  int supersample = 1;  // shaded frames: render k times larger and average k x k blocks
};

class Renderer {
 public:
  explicit Renderer(std::unique_ptr<GlContext> context = createOffscreenContext());
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  MeshId upload(const Mesh& mesh);
  Image render(const std::vector<DrawItem>& items, const Camera& camera, const RenderOptions& options);
  // Which GL runs it (gl_context.h): the back end's name and the GL renderer's.
  std::string description() const;
  GlBackend backend() const;

 private:
  struct Gpu;
  std::unique_ptr<GlContext> context_;
  std::unique_ptr<Gpu> gpu_;
};

}  // namespace rearrange::render
