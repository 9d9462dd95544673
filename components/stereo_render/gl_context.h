// A headless OpenGL 4.5 core context through EGL, with no window and no default framebuffer:
// everything is drawn into framebuffer objects. The display is chosen as REFERENCE.md 6.1
// says: a hardware EGL device first (a device without EGL_MESA_device_software, e.g. an
// NVIDIA GPU on a machine with no X server), then Mesa's surfaceless platform (llvmpipe on a
// CPU-only machine). Construction throws RenderError saying what could not be had.
#pragma once

#include <stdexcept>
#include <string>

namespace lifeline::stereo_render {

struct RenderError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

enum class Platform {
  automatic,    // a GPU device if there is one, else surfaceless
  device,       // a hardware EGL device only
  surfaceless,  // Mesa's surfaceless platform only (software rendering on a CPU machine)
};

// "auto", "device" or "surfaceless"; throws RenderError for anything else.
Platform parse_platform(const std::string& name);

class GlContext {
 public:
  explicit GlContext(Platform platform = Platform::automatic);
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  // Makes this context current on the calling thread (cheap when it already is).
  void make_current();

  // What was found: "EGL device (NVIDIA ...)" or "Mesa surfaceless"; GL_RENDERER, GL_VERSION.
  const std::string& platform_name() const { return platform_name_; }
  const std::string& renderer() const { return renderer_; }
  const std::string& version() const { return version_; }
  // True when the GL implementation renders on the CPU (llvmpipe, softpipe, swrast).
  bool software() const { return software_; }

 private:
  void* display_ = nullptr;  // EGLDisplay
  void* context_ = nullptr;  // EGLContext
  std::string platform_name_, renderer_, version_;
  bool software_ = false;
};

// Throws RenderError naming `what` and the GL error code if glGetError reports one.
void check_gl(const char* what);

}  // namespace lifeline::stereo_render
