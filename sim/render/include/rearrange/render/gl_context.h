#pragma once
// An off-screen OpenGL 3.3 core context, from one of two back ends chosen at run time:
//   egl     EGL on Mesa's surfaceless platform (EGL_PLATFORM_SURFACELESS_MESA): llvmpipe on the
//           CPU here, a GPU's driver where one exists; frames go to a framebuffer object and are
//           read back.
//   osmesa  OSMesa (Mesa's llvmpipe drawing straight into client memory; it left Mesa in 25.1).
//   auto    EGL when a context starts, else OSMesa.
// The renderer calls GL only through the context's procAddress (renderer.cpp), never through
// linked gl* symbols: with two back ends in one binary those would bind to one of them only.
#include <cstdint>
#include <memory>
#include <string>

#include "rearrange/common/input_error.h"

namespace rearrange::render {

enum class GlBackend { kAuto, kEgl, kOsMesa };

// "auto", "egl", "osmesa"; anything else is an InputError naming --gl.
GlBackend parseGlBackend(const std::string& name);
const char* glBackendName(GlBackend backend);

// A back end that cannot start (no EGL display or context, no GL 3.3 core): an InputError, so the
// command-line program exits 2 with the message, which names --gl.
struct GlUnavailable : InputError {
  using InputError::InputError;
};

class GlContext {
 public:
  virtual ~GlContext() = default;
  // Makes the context current with a colour buffer of this size (RGBA).
  virtual void makeCurrent(int width, int height) = 0;
  // The finished frame, RGBA, top row first (EGL reads the framebuffer back here).
  virtual const std::uint8_t* rgba() = 0;
  virtual std::string description() const = 0;
  // egl or osmesa: the back end that runs, never auto.
  virtual GlBackend backend() const = 0;
  // A GL entry point of this context (core functions included); null when there is none.
  virtual void* procAddress(const char* name) const = 0;
};

namespace detail {
// The context this thread made current last, whichever back end it is (null: none yet): EGL
// cannot see OSMesa making its context current in Mesa's shared dispatch, so each back end notes
// it here and EGL rebinds when another came in between.
const GlContext*& lastCurrentContext();
}  // namespace detail

// The back end asked for; auto: EGL, and OSMesa when EGL does not start. Throws GlUnavailable when
// the forced back end (or, for auto, both) cannot start.
std::unique_ptr<GlContext> createOffscreenContext(GlBackend backend = GlBackend::kAuto);
std::unique_ptr<GlContext> createOsMesaContext();
std::unique_ptr<GlContext> createEglContext();

}  // namespace rearrange::render
