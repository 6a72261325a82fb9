// OSMesa back end of GlContext. Binaries that use it must not link libGL: gl* calls would bind
// to glvnd with no current context and every frame would come out black (the renderer takes
// its entry points from OSMesaGetProcAddress, gl_context.h).
#include <GL/osmesa.h>

#include <vector>

#include "rearrange/render/gl_context.h"

namespace rearrange::render {
namespace {

class OsMesaContext final : public GlContext {
 public:
  OsMesaContext() {
    const int attribs[] = {OSMESA_FORMAT,     OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 0,
                           OSMESA_ACCUM_BITS, 0,           OSMESA_PROFILE,    OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION,   3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
    ctx_ = OSMesaCreateContextAttribs(attribs, nullptr);
    if (!ctx_) throw GlUnavailable("OSMesa: cannot create a GL 3.3 core context");
  }
  ~OsMesaContext() override {
    OSMesaDestroyContext(ctx_);
    if (detail::lastCurrentContext() == this) detail::lastCurrentContext() = nullptr;
  }

  void makeCurrent(int width, int height) override {
    if (width != width_ || height != height_) {
      buffer_.assign(static_cast<std::size_t>(width) * height * 4, 0);
      width_ = width;
      height_ = height;
    }
    if (!OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, width, height))
      throw std::runtime_error("OSMesa: cannot make the context current");
    detail::lastCurrentContext() = this;
    // rows top first, as images are stored
    OSMesaPixelStore(OSMESA_Y_UP, 0);
  }
  const std::uint8_t* rgba() override { return buffer_.data(); }
  std::string description() const override { return "OSMesa (llvmpipe), GL 3.3 core"; }
  GlBackend backend() const override { return GlBackend::kOsMesa; }
  void* procAddress(const char* name) const override {
    return reinterpret_cast<void*>(OSMesaGetProcAddress(name));
  }

 private:
  OSMesaContext ctx_ = nullptr;
  std::vector<std::uint8_t> buffer_;
  int width_ = 0, height_ = 0;
};

}  // namespace

std::unique_ptr<GlContext> createOsMesaContext() { return std::make_unique<OsMesaContext>(); }

}  // namespace rearrange::render
