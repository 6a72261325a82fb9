// EGL back end of GlContext: a GL 3.3 core context on Mesa's surfaceless platform (no display,
// no window system; llvmpipe here, the GPU's Mesa driver where there is one), or, where that
// platform is missing (a vendor driver such as NVIDIA's), on the first EGL device
// (EGL_EXT_platform_device). Frames are drawn into a framebuffer object and read back.
// Only libEGL is linked; every GL entry point comes from eglGetProcAddress.
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include <cstring>
#include <string>
#include <vector>

#include "rearrange/common/input_error.h"
#include "rearrange/render/gl_context.h"

namespace rearrange::render {
namespace {

bool hasExtension(const char* list, const char* name) {
  if (!list) return false;
  const std::size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

template <typename F>
F load(const char* name) {
  return reinterpret_cast<F>(eglGetProcAddress(name));
}

class EglContext final : public GlContext {
 public:
  EglContext() {
    const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!hasExtension(client, "EGL_EXT_platform_base"))
      throw GlUnavailable("EGL: no EGL_EXT_platform_base (libEGL without platform displays)");
    const auto get_display = load<PFNEGLGETPLATFORMDISPLAYEXTPROC>("eglGetPlatformDisplayEXT");
    if (hasExtension(client, "EGL_MESA_platform_surfaceless")) {
      display_ = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
      platform_ = "surfaceless";
      if (display_ != EGL_NO_DISPLAY && !eglInitialize(display_, nullptr, nullptr)) display_ = EGL_NO_DISPLAY;
    }
    if (display_ == EGL_NO_DISPLAY && hasExtension(client, "EGL_EXT_platform_device")) {
      const auto query_devices = load<PFNEGLQUERYDEVICESEXTPROC>("eglQueryDevicesEXT");
      EGLDeviceEXT device = nullptr;
      EGLint count = 0;
      if (query_devices && query_devices(1, &device, &count) && count > 0) {
        display_ = get_display(EGL_PLATFORM_DEVICE_EXT, device, nullptr);
        platform_ = "device";
        if (display_ != EGL_NO_DISPLAY && !eglInitialize(display_, nullptr, nullptr)) display_ = EGL_NO_DISPLAY;
      }
    }
    if (display_ == EGL_NO_DISPLAY)
      throw GlUnavailable("EGL: neither the surfaceless platform nor an EGL device gives a display");
    if (!hasExtension(eglQueryString(display_, EGL_EXTENSIONS), "EGL_KHR_surfaceless_context")) {
      release();
      throw GlUnavailable("EGL: the display has no EGL_KHR_surfaceless_context");
    }
    // any surface type (the default asks for windows, which a surfaceless display has none of)
    const EGLint config_attribs[] = {EGL_SURFACE_TYPE, 0, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint configs = 0;
    if (!eglBindAPI(EGL_OPENGL_API) || !eglChooseConfig(display_, config_attribs, &config, 1, &configs) || configs < 1) {
      release();
      throw GlUnavailable("EGL: no desktop OpenGL config");
    }
    const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                                      EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, context_attribs);
    if (context_ == EGL_NO_CONTEXT) {
      release();
      throw GlUnavailable("EGL: cannot create a GL 3.3 core context");
    }
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) {
      release();
      throw GlUnavailable("EGL: cannot make the context current");
    }
    const bool loaded = (gen_framebuffers_ = load<PFNGLGENFRAMEBUFFERSPROC>("glGenFramebuffers")) &&
                        (bind_framebuffer_ = load<PFNGLBINDFRAMEBUFFERPROC>("glBindFramebuffer")) &&
                        (delete_framebuffers_ = load<PFNGLDELETEFRAMEBUFFERSPROC>("glDeleteFramebuffers")) &&
                        (gen_renderbuffers_ = load<PFNGLGENRENDERBUFFERSPROC>("glGenRenderbuffers")) &&
                        (bind_renderbuffer_ = load<PFNGLBINDRENDERBUFFERPROC>("glBindRenderbuffer")) &&
                        (delete_renderbuffers_ = load<PFNGLDELETERENDERBUFFERSPROC>("glDeleteRenderbuffers")) &&
                        (storage_ = load<PFNGLRENDERBUFFERSTORAGEPROC>("glRenderbufferStorage")) &&
                        (attach_ = load<PFNGLFRAMEBUFFERRENDERBUFFERPROC>("glFramebufferRenderbuffer")) &&
                        (status_ = load<PFNGLCHECKFRAMEBUFFERSTATUSPROC>("glCheckFramebufferStatus")) &&
                        (read_pixels_ = load<decltype(&::glReadPixels)>("glReadPixels")) &&
                        (pixel_store_ = load<decltype(&::glPixelStorei)>("glPixelStorei")) &&
                        (get_string_ = load<decltype(&::glGetString)>("glGetString"));
    if (!loaded) {
      release();
      throw GlUnavailable("EGL: the context lacks framebuffer objects");
    }
    const auto* renderer = reinterpret_cast<const char*>(get_string_(GL_RENDERER));
    description_ = "EGL (" + platform_ + "), " + (renderer ? renderer : "unknown renderer") + ", GL 3.3 core";
    gen_framebuffers_(1, &fbo_);
    gen_renderbuffers_(2, rbo_);
  }

  ~EglContext() override {
    if (bind()) {
      delete_renderbuffers_(2, rbo_);
      delete_framebuffers_(1, &fbo_);
    }
    release();
  }

  void makeCurrent(int width, int height) override {
    if (!bind()) throw std::runtime_error("EGL: cannot make the context current");
    bind_framebuffer_(GL_FRAMEBUFFER, fbo_);
    if (width == width_ && height == height_) return;
    bind_renderbuffer_(GL_RENDERBUFFER, rbo_[0]);
    storage_(GL_RENDERBUFFER, GL_RGBA8, width, height);
    bind_renderbuffer_(GL_RENDERBUFFER, rbo_[1]);
    storage_(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
    attach_(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rbo_[0]);
    attach_(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, rbo_[1]);
    if (status_(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw std::runtime_error("EGL: the " + std::to_string(width) + " x " + std::to_string(height) +
                               " framebuffer is incomplete");
    width_ = width;
    height_ = height;
    const std::size_t bytes = static_cast<std::size_t>(width) * height * 4;
    gl_rows_.assign(bytes, 0);
    buffer_.assign(bytes, 0);
  }

  const std::uint8_t* rgba() override {
    pixel_store_(GL_PACK_ALIGNMENT, 1);
    read_pixels_(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, gl_rows_.data());
    // GL's rows are bottom first; images are stored top first
    const std::size_t row = static_cast<std::size_t>(width_) * 4;
    for (int y = 0; y < height_; ++y)
      std::memcpy(buffer_.data() + row * y, gl_rows_.data() + row * (height_ - 1 - y), row);
    return buffer_.data();
  }

  std::string description() const override { return description_; }
  GlBackend backend() const override { return GlBackend::kEgl; }
  void* procAddress(const char* name) const override { return reinterpret_cast<void*>(eglGetProcAddress(name)); }

 private:
  // Makes the context current unless it is already, as this thread's last (gl_context.h).
  bool bind() {
    const bool current = eglGetCurrentContext() == context_;
    if (current && detail::lastCurrentContext() == this) return true;
    // Another context (OSMesa's) may have been made current in Mesa's GL dispatch since this one
    // was, unknown to EGL, which takes making the current context current again as nothing to
    // do: then release it first, so that binding it sets the dispatch again.
    if (current) eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) return false;
    detail::lastCurrentContext() = this;
    return true;
  }

  void release() {
    if (detail::lastCurrentContext() == this) detail::lastCurrentContext() = nullptr;
    if (display_ == EGL_NO_DISPLAY) return;
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
    context_ = EGL_NO_CONTEXT;
    // the display is not terminated: EGL displays are per process and shared by every context
    // made on it (terminating one would end the others')
  }

  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
  std::string platform_, description_;
  GLuint fbo_ = 0, rbo_[2] = {0, 0};
  int width_ = 0, height_ = 0;
  std::vector<std::uint8_t> gl_rows_, buffer_;
  PFNGLGENFRAMEBUFFERSPROC gen_framebuffers_ = nullptr;
  PFNGLBINDFRAMEBUFFERPROC bind_framebuffer_ = nullptr;
  PFNGLDELETEFRAMEBUFFERSPROC delete_framebuffers_ = nullptr;
  PFNGLGENRENDERBUFFERSPROC gen_renderbuffers_ = nullptr;
  PFNGLBINDRENDERBUFFERPROC bind_renderbuffer_ = nullptr;
  PFNGLDELETERENDERBUFFERSPROC delete_renderbuffers_ = nullptr;
  PFNGLRENDERBUFFERSTORAGEPROC storage_ = nullptr;
  PFNGLFRAMEBUFFERRENDERBUFFERPROC attach_ = nullptr;
  PFNGLCHECKFRAMEBUFFERSTATUSPROC status_ = nullptr;
  decltype(&::glReadPixels) read_pixels_ = nullptr;
  decltype(&::glPixelStorei) pixel_store_ = nullptr;
  decltype(&::glGetString) get_string_ = nullptr;
};

}  // namespace

std::unique_ptr<GlContext> createEglContext() { return std::make_unique<EglContext>(); }

const GlContext*& detail::lastCurrentContext() {
  thread_local const GlContext* last = nullptr;
  return last;
}

GlBackend parseGlBackend(const std::string& name) {
  if (name == "auto") return GlBackend::kAuto;
  if (name == "egl") return GlBackend::kEgl;
  if (name == "osmesa") return GlBackend::kOsMesa;
  throw InputError("--gl: must be egl, osmesa or auto, got '" + name + "'");
}

const char* glBackendName(GlBackend b) {
  switch (b) {
    case GlBackend::kEgl: return "egl";
    case GlBackend::kOsMesa: return "osmesa";
    case GlBackend::kAuto: break;
  }
  return "auto";
}

std::unique_ptr<GlContext> createOffscreenContext(GlBackend backend) {
  try {
    switch (backend) {
      case GlBackend::kEgl: return createEglContext();
      case GlBackend::kOsMesa: return createOsMesaContext();
      case GlBackend::kAuto: break;
    }
  } catch (const GlUnavailable& e) {
    throw GlUnavailable(std::string("--gl ") + glBackendName(backend) + ": cannot start: " + e.what());
  }
  try {
    return createEglContext();
  } catch (const GlUnavailable& egl) {
    try {
      return createOsMesaContext();
    } catch (const GlUnavailable& osmesa) {
      throw GlUnavailable(std::string("--gl auto: no GL back end starts: ") + egl.what() + "; " + osmesa.what());
    }
  }
}

}  // namespace rearrange::render
