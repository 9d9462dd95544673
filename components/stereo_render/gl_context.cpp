#include "gl_context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <X11/Xlib.h>
#include <X11/Xutil.h>

#include <dlfcn.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "gl.h"

namespace lifeline::stereo_render {
namespace {

std::string egl_error(const std::string& call) {
  char code[16];
  std::snprintf(code, sizeof code, "0x%04X", eglGetError());
  return call + " failed (EGL error " + code + ")";
}

bool has_extension(const char* list, const char* name) {
  if (!list) return false;
  const std::size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

template <class F>
F egl_function(const char* name) {
  return reinterpret_cast<F>(eglGetProcAddress(name));
}

// The first hardware EGL device, or EGL_NO_DISPLAY.
EGLDisplay hardware_device_display(std::string& name) {
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!has_extension(client, "EGL_EXT_platform_device") ||
      !has_extension(client, "EGL_EXT_device_enumeration"))
    return EGL_NO_DISPLAY;
  auto query_devices = egl_function<PFNEGLQUERYDEVICESEXTPROC>("eglQueryDevicesEXT");
  auto query_string = egl_function<PFNEGLQUERYDEVICESTRINGEXTPROC>("eglQueryDeviceStringEXT");
  auto platform_display = egl_function<PFNEGLGETPLATFORMDISPLAYEXTPROC>("eglGetPlatformDisplayEXT");
  if (!query_devices || !query_string || !platform_display) return EGL_NO_DISPLAY;
  EGLDeviceEXT devices[16];
  EGLint count = 0;
  if (!query_devices(16, devices, &count)) return EGL_NO_DISPLAY;
  for (EGLint i = 0; i < count; ++i) {
    const char* extensions = query_string(devices[i], EGL_EXTENSIONS);
    if (has_extension(extensions, "EGL_MESA_device_software")) continue;
    EGLDisplay display = platform_display(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
    if (display == EGL_NO_DISPLAY) continue;
    EGLint major = 0, minor = 0;
    if (!eglInitialize(display, &major, &minor)) continue;
    const char* vendor = eglQueryString(display, EGL_VENDOR);
    name = std::string("EGL device (") + (vendor ? vendor : "unknown vendor") + ")";
    return display;
  }
  return EGL_NO_DISPLAY;
}

EGLDisplay surfaceless_display(std::string& name, std::string& why) {
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!has_extension(client, "EGL_MESA_platform_surfaceless")) {
    why = client ? "the EGL client lacks EGL_MESA_platform_surfaceless"
                 : "no EGL implementation answers (is Mesa's libegl-mesa0 installed?)";
    return EGL_NO_DISPLAY;
  }
  auto platform_display = egl_function<PFNEGLGETPLATFORMDISPLAYEXTPROC>("eglGetPlatformDisplayEXT");
  EGLDisplay display = platform_display ? platform_display(EGL_PLATFORM_SURFACELESS_MESA,
                                                           EGL_DEFAULT_DISPLAY, nullptr)
                                        : EGL_NO_DISPLAY;
  EGLint major = 0, minor = 0;
  if (display == EGL_NO_DISPLAY || !eglInitialize(display, &major, &minor)) {
    why = egl_error("eglInitialize on the surfaceless platform");
    return EGL_NO_DISPLAY;
  }
  name = "Mesa surfaceless";
  return display;
}

// When the connection to the X server breaks (the server went away), Xlib calls the I/O error
// handler, whose default prints and exits, and then the display's exit handler, whose default
// exits. Here neither exits: the window is marked lost and the run goes on headless.
int x_io_error(Display*) {
  return 0;
}
void x_connection_lost(Display*, void* lost) {
  if (lost) *static_cast<bool*>(lost) = true;  // null once the context is gone
}

// EGL's X11 platform on the named X display (empty: $DISPLAY).
EGLDisplay x11_display(const std::string& name, Display*& x, std::string& platform_name) {
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!has_extension(client, "EGL_EXT_platform_x11") &&
      !has_extension(client, "EGL_KHR_platform_x11"))
    throw RenderError("window: the EGL client has no X11 platform (EGL_EXT_platform_x11)");
  const char* env = std::getenv("DISPLAY");
  const std::string shown = !name.empty() ? name : env ? env : "";
  if (shown.empty())
    throw RenderError(
        "window: no X display to open it on (DISPLAY is not set and "
        "window.display is empty)");
  // Xlib and xcb stay loaded for the life of the process, even when the FMU that opened the
  // display is unloaded: the connection outlives it (GlContext::release).
  for (const char* library : {"libX11.so.6", "libxcb.so.1"})
    dlopen(library, RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
  x = XOpenDisplay(shown.c_str());
  if (!x) throw RenderError("window: cannot open X display '" + shown + "' (is an X server up?)");
  auto platform_display = egl_function<PFNEGLGETPLATFORMDISPLAYEXTPROC>("eglGetPlatformDisplayEXT");
  EGLDisplay display =
      platform_display ? platform_display(EGL_PLATFORM_X11_EXT, x, nullptr) : EGL_NO_DISPLAY;
  EGLint major = 0, minor = 0;
  if (display == EGL_NO_DISPLAY || !eglInitialize(display, &major, &minor)) {
    const std::string e = egl_error("eglInitialize on X display '" + shown + "'");
    XCloseDisplay(x);
    x = nullptr;
    throw RenderError("window: " + e);
  }
  platform_name = "EGL on X display " + shown;
  return display;
}

}  // namespace

Platform parse_platform(const std::string& name) {
  if (name == "auto" || name.empty()) return Platform::automatic;
  if (name == "device") return Platform::device;
  if (name == "surfaceless") return Platform::surfaceless;
  throw RenderError("unknown EGL platform '" + name + "' (auto, device or surfaceless)");
}

GlContext::GlContext(Platform platform, const WindowSpec* window) {
  try {
    create(platform, window);
  } catch (...) {
    release();  // what was made before the failure: the X display, the window
    throw;
  }
}

void GlContext::create(Platform platform, const WindowSpec* window) {
  EGLDisplay display = EGL_NO_DISPLAY;
  if (window) {
    if (platform != Platform::automatic)
      throw RenderError("window: shown through EGL's X11 platform, so platform must be auto");
    if (window->width < 1 || window->height < 1)
      throw RenderError("window: its size must be positive");
    Display* x = nullptr;
    display = x11_display(window->display, x, platform_name_);
    x_display_ = x;
    XSetIOErrorHandler(x_io_error);  // process-wide; this is the process's only X client
    XSetIOErrorExitHandler(x, x_connection_lost, &x_lost_);
  } else {
    std::string why = "no hardware EGL device";
    if (platform != Platform::surfaceless) display = hardware_device_display(platform_name_);
    if (display == EGL_NO_DISPLAY && platform != Platform::device)
      display = surfaceless_display(platform_name_, why);
    if (display == EGL_NO_DISPLAY) throw RenderError("no EGL display: " + why);
  }
  display_ = display;

  const char* extensions = eglQueryString(display, EGL_EXTENSIONS);
  if (!window && !has_extension(extensions, "EGL_KHR_surfaceless_context")) {
    throw RenderError(platform_name_ + " lacks EGL_KHR_surfaceless_context");
  }
  if (!eglBindAPI(EGL_OPENGL_API)) {
    const std::string e = egl_error("eglBindAPI(EGL_OPENGL_API)");
    throw RenderError(e);
  }
  // No config is needed for an FBO-only context; some drivers still want one. A window needs
  // one that can draw into it, 8 bits a channel like the frames read back.
  EGLConfig config = EGL_NO_CONFIG_KHR;
  if (window) {
    const EGLint wanted[] = {EGL_SURFACE_TYPE,
                             EGL_WINDOW_BIT,
                             EGL_RENDERABLE_TYPE,
                             EGL_OPENGL_BIT,
                             EGL_RED_SIZE,
                             8,
                             EGL_GREEN_SIZE,
                             8,
                             EGL_BLUE_SIZE,
                             8,
                             EGL_NONE};
    EGLint found = 0;
    if (!eglChooseConfig(display, wanted, &config, 1, &found) || found == 0)
      throw RenderError(platform_name_ + " has no 8-bit OpenGL window config");
    config_ = config;
  } else if (!has_extension(extensions, "EGL_KHR_no_config_context")) {
    const EGLint wanted[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLint found = 0;
    if (!eglChooseConfig(display, wanted, &config, 1, &found) || found == 0) {
      throw RenderError(platform_name_ + " has no OpenGL-renderable config");
    }
  }
  // 4.5 exactly: asking Mesa for 4.6 fails with EGL_BAD_MATCH (docs/sources.md §4).
  const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                               4,
                               EGL_CONTEXT_MINOR_VERSION,
                               5,
                               EGL_CONTEXT_OPENGL_PROFILE_MASK,
                               EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                               EGL_NONE};
  context_ = eglCreateContext(display, config, EGL_NO_CONTEXT, attributes);
  if (context_ == EGL_NO_CONTEXT) {
    const std::string e = egl_error("eglCreateContext (OpenGL 4.5 core)");
    throw RenderError(platform_name_ + ": no OpenGL 4.5 core context: " + e);
  }
  if (window) open_window(*window);
  make_current();
  // The render thread must not wait for the display's refresh: the simulation feeds it.
  if (surface_) eglSwapInterval(display_, 0);
  const auto text = [](GLenum what) {
    const auto* s = reinterpret_cast<const char*>(glGetString(what));
    return std::string(s ? s : "");
  };
  renderer_ = text(GL_RENDERER);
  version_ = text(GL_VERSION);
  software_ = renderer_.find("llvmpipe") != std::string::npos ||
              renderer_.find("softpipe") != std::string::npos ||
              renderer_.find("swrast") != std::string::npos;
}

void GlContext::open_window(const WindowSpec& window) {
  Display* x = static_cast<Display*>(x_display_);
  EGLint visual_id = 0;
  eglGetConfigAttrib(display_, config_, EGL_NATIVE_VISUAL_ID, &visual_id);
  XVisualInfo wanted{};
  wanted.visualid = static_cast<VisualID>(visual_id);
  int count = 0;
  XVisualInfo* visual = XGetVisualInfo(x, VisualIDMask, &wanted, &count);
  if (!visual || count == 0) throw RenderError("window: no X visual for the EGL config");
  const Window root = RootWindow(x, visual->screen);
  XSetWindowAttributes attributes{};
  x_colormap_ = XCreateColormap(x, root, visual->visual, AllocNone);
  attributes.colormap = x_colormap_;
  attributes.event_mask = StructureNotifyMask | ExposureMask;
  x_window_ = XCreateWindow(x, root, 0, 0, static_cast<unsigned>(window.width),
                            static_cast<unsigned>(window.height), 0, visual->depth, InputOutput,
                            visual->visual, CWColormap | CWEventMask, &attributes);
  XFree(visual);
  XStoreName(x, x_window_, window.title.c_str());
  // A fixed size: the frames are the size the run asked for.
  XSizeHints hints{};
  hints.flags = PMinSize | PMaxSize;
  hints.min_width = hints.max_width = window.width;
  hints.min_height = hints.max_height = window.height;
  XSetWMNormalHints(x, x_window_, &hints);
  Atom wm_delete = XInternAtom(x, "WM_DELETE_WINDOW", False);
  XSetWMProtocols(x, x_window_, &wm_delete, 1);
  wm_delete_ = wm_delete;
  XMapWindow(x, x_window_);
  XSync(x, False);
  auto create_surface =
      egl_function<PFNEGLCREATEPLATFORMWINDOWSURFACEEXTPROC>("eglCreatePlatformWindowSurfaceEXT");
  Window id = x_window_;
  surface_ = create_surface ? create_surface(display_, config_, &id, nullptr) : EGL_NO_SURFACE;
  if (surface_ == EGL_NO_SURFACE) {
    surface_ = nullptr;
    throw RenderError("window: " + egl_error("eglCreatePlatformWindowSurfaceEXT"));
  }
}

bool GlContext::present(unsigned framebuffer, int width, int height) {
  if (!surface_ || closed_) return false;
  // The window's events first: reading them also finds a server that has gone, before a swap
  // would wait on its dead connection.
  Display* x = static_cast<Display*>(x_display_);
  while (!x_lost_ && XPending(x) > 0) {
    XEvent event;
    XNextEvent(x, &event);
    if (event.type == ClientMessage &&
        static_cast<unsigned long>(event.xclient.data.l[0]) == wm_delete_)
      closed_ = true;  // the run goes on; the window is only a view of it
  }
  if (x_lost_) closed_ = true;
  if (closed_) {
    if (!x_lost_) {
      XUnmapWindow(x, x_window_);
      XSync(x, False);  // gone from the screen when present() returns
    }
    return false;
  }
  make_current();
  glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
  glBlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  if (!eglSwapBuffers(display_, surface_)) closed_ = true;  // the surface is gone with the server
  return !closed_;
}

GlContext::~GlContext() {
  release();
}

void GlContext::release() {
  if (display_) {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (surface_) eglDestroySurface(display_, surface_);
    if (context_) eglDestroyContext(display_, context_);
    // Not eglTerminate: the display is shared by every context of the process on the same
    // platform, and terminating it would pull the others' resources away. Mesa also unloads
    // its driver on the last terminate, orphaning the caches it never frees.
  }
  if (x_display_) {
    // The window goes; the X connection stays open for the rest of the process, because the
    // EGL display made on it does (Mesa terminates it at exit, through this connection).
    Display* x = static_cast<Display*>(x_display_);
    XSetIOErrorExitHandler(x, x_connection_lost, nullptr);
    if (!x_lost_) {
      if (x_window_) XDestroyWindow(x, x_window_);
      if (x_colormap_) XFreeColormap(x, x_colormap_);
      XFlush(x);
    }
  }
  display_ = context_ = surface_ = x_display_ = nullptr;
  x_window_ = x_colormap_ = 0;
}

void GlContext::make_current() {
  if (eglGetCurrentContext() == context_) return;
  if (!eglMakeCurrent(display_, surface_, surface_, context_))
    throw RenderError(egl_error("eglMakeCurrent"));
}

void check_gl(const char* what) {
  const GLenum e = glGetError();
  if (e == GL_NO_ERROR) return;
  char text[160];
  std::snprintf(text, sizeof text, "OpenGL error 0x%04X in %s", e, what);
  throw RenderError(text);
}

}  // namespace lifeline::stereo_render
