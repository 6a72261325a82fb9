#pragma once
// An off-screen OpenGL 3.3 core context. The one implementation today is OSMesa (Mesa's
// llvmpipe, no display needed); context creation lives behind this interface so an EGL
// surfaceless back end can replace it (OSMesa left Mesa in 25.1).
#include <cstdint>
#include <memory>
#include <string>

namespace rearrange::render {

class GlContext {
 public:
  virtual ~GlContext() = default;
  // Makes the context current with a colour buffer of this size (RGBA, top row first).
  virtual void makeCurrent(int width, int height) = 0;
  virtual const std::uint8_t* rgba() const = 0;
  virtual std::string description() const = 0;
};

// Throws std::runtime_error when no context can be created.
std::unique_ptr<GlContext> createOffscreenContext();

}  // namespace rearrange::render
