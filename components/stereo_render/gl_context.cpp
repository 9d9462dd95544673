#include "gl_context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdio>
#include <cstring>
#include <vector>

#include "gl.h"

namespace lifeline::stereo_render {
namespace {

std::string egl_error(const char* call) {
  char text[96];
  std::snprintf(text, sizeof text, "%s failed (EGL error 0x%04X)", call, eglGetError());
  return text;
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

}  // namespace

Platform parse_platform(const std::string& name) {
  if (name == "auto" || name.empty()) return Platform::automatic;
  if (name == "device") return Platform::device;
  if (name == "surfaceless") return Platform::surfaceless;
  throw RenderError("unknown EGL platform '" + name + "' (auto, device or surfaceless)");
}

GlContext::GlContext(Platform platform) {
  EGLDisplay display = EGL_NO_DISPLAY;
  std::string why = "no hardware EGL device";
  if (platform != Platform::surfaceless) display = hardware_device_display(platform_name_);
  if (display == EGL_NO_DISPLAY && platform != Platform::device)
    display = surfaceless_display(platform_name_, why);
  if (display == EGL_NO_DISPLAY) throw RenderError("no EGL display: " + why);
  display_ = display;

  const char* extensions = eglQueryString(display, EGL_EXTENSIONS);
  if (!has_extension(extensions, "EGL_KHR_surfaceless_context")) {
    throw RenderError(platform_name_ + " lacks EGL_KHR_surfaceless_context");
  }
  if (!eglBindAPI(EGL_OPENGL_API)) {
    const std::string e = egl_error("eglBindAPI(EGL_OPENGL_API)");
    throw RenderError(e);
  }
  // No config is needed for an FBO-only context; some drivers still want one.
  EGLConfig config = EGL_NO_CONFIG_KHR;
  if (!has_extension(extensions, "EGL_KHR_no_config_context")) {
    const EGLint wanted[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLint found = 0;
    if (!eglChooseConfig(display, wanted, &config, 1, &found) || found == 0) {
      throw RenderError(platform_name_ + " has no OpenGL-renderable config");
    }
  }
  // 4.5 exactly: asking Mesa for 4.6 fails with EGL_BAD_MATCH (REFERENCE.md 6.1).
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
  make_current();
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

GlContext::~GlContext() {
  if (display_) {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (context_) eglDestroyContext(display_, context_);
    // Not eglTerminate: the display is shared by every context of the process on the same
    // platform, and terminating it would pull the others' resources away.
  }
}

void GlContext::make_current() {
  if (eglGetCurrentContext() == context_) return;
  if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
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
