// An OpenGL 4.5 core context through EGL. Everything is drawn into framebuffer objects; by
// default there is no window and no default framebuffer, and the display is chosen as
// docs/rendering.md says: a hardware EGL device first (a device without
// EGL_MESA_device_software, e.g. an NVIDIA GPU on a machine with no X server), then Mesa's
// surfaceless platform (llvmpipe on a CPU-only machine).
//
// With a window (WindowSpec), for a person in the loop watching the run live, the context is
// made on EGL's X11 platform instead, with an X window and its EGL surface: present() copies
// a finished frame from its framebuffer object into the window. X11 rather than Wayland: it
// also runs under Xvfb, where the tests check that the window shows exactly the frame read
// back. Construction throws RenderError saying what could not be had.
#pragma once

#include <stdexcept>
#include <string>

#include "platform.h"

namespace lifeline::stereo_render {

struct RenderError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// "auto", "device" or "surfaceless"; throws RenderError for anything else.
Platform parse_platform(const std::string& name);

// A window on an X display showing the frames.
struct WindowSpec {
  int width = 0, height = 0;  // px, the window's inside
  std::string display;        // X display name; empty: $DISPLAY
  std::string title = "Lifeline";
};

class GlContext {
 public:
  // No window when `window` is null; a window needs `platform` automatic.
  explicit GlContext(Platform platform = Platform::automatic, const WindowSpec* window = nullptr);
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

  bool has_window() const { return surface_ != nullptr; }
  bool window_open() const { return surface_ != nullptr && !closed_; }
  // The X window's id (0 without one), for tools that look at it.
  unsigned long window_id() const { return x_window_; }
  // Copies the colour of `framebuffer` (width x height from its corner) into the window and
  // shows it, then handles the window's pending events. Does nothing without a window or once
  // it has been closed; returns whether it is still open.
  bool present(unsigned framebuffer, int width, int height);

 private:
  void create(Platform platform, const WindowSpec* window);
  void open_window(const WindowSpec& window);
  void release();

  void* display_ = nullptr;    // EGLDisplay
  void* context_ = nullptr;    // EGLContext
  void* config_ = nullptr;     // EGLConfig (with a window)
  void* surface_ = nullptr;    // EGLSurface of the window
  void* x_display_ = nullptr;  // Display*
  unsigned long x_window_ = 0, x_colormap_ = 0, wm_delete_ = 0;
  bool closed_ = false;
  bool x_lost_ = false;  // the X server went away (Xlib's I/O error)
  std::string platform_name_, renderer_, version_;
  bool software_ = false;
};

// Throws RenderError naming `what` and the GL error code if glGetError reports one.
void check_gl(const char* what);

}  // namespace lifeline::stereo_render
