// The live window against the frames it shows: under a private Xvfb server, what the X server
// holds in the window is read back with XGetImage and compared, pixel by pixel, with the
// frame the renderer read back from its framebuffer; and the ways a window can fail to open
// are errors that say why. Skipped where Xvfb is not installed.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>

#include "renderer.h"
#include "thrown.h"
#include "xvfb.h"

// Last: Xlib defines None, Success, Bool and Status as macros, which Eigen and GoogleTest use.
// clang-format off
#include <X11/Xlib.h>
#include <X11/Xutil.h>
// clang-format on

namespace lifeline::stereo_render {
namespace {

constexpr int kWidth = 160, kHeight = 120;

using lifeline::testing::Xvfb;
using lifeline::testing::xvfb_installed;

RenderSettings windowed(const std::string& display) {
  RenderSettings s;
  s.width = kWidth;
  s.height = kHeight;
  s.shadow_size = 256;
  s.station = s.earth = s.cosmonaut = s.hands = s.panel = false;
  s.window = true;
  s.window_display = display;
  return s;
}

// The window's pixels as the X server holds them, compared with a frame read back (RGBA,
// bottom row first): the number of pixels that differ.
int differing_pixels(Display* x, Window w, const std::vector<std::uint8_t>& frame, int width,
                     int height) {
  XImage* image = XGetImage(x, w, 0, 0, static_cast<unsigned>(width), static_cast<unsigned>(height),
                            AllPlanes, ZPixmap);
  if (!image) return width * height;
  int differ = 0;
  for (int row = 0; row < height; ++row)
    for (int col = 0; col < width; ++col) {
      const unsigned long p = XGetPixel(image, col, row);
      const std::uint8_t* f =
          &frame[(static_cast<std::size_t>(height - 1 - row) * width + col) * 4];
      const unsigned r = (p & image->red_mask) >> 16, g = (p & image->green_mask) >> 8,
                     b = p & image->blue_mask;
      if (r != f[0] || g != f[1] || b != f[2]) ++differ;
    }
  XDestroyImage(image);
  return differ;
}

TEST(Window, ShowsExactlyTheFrameReadBack) {
  if (!xvfb_installed()) GTEST_SKIP() << "Xvfb is not installed";
  const Xvfb server;
  ASSERT_FALSE(server.display().empty()) << "Xvfb did not start";
  StereoRenderer renderer(windowed(server.display()));
  ASSERT_TRUE(renderer.context().has_window());
  renderer.add_marker(Vec3d(3.0, 0.0, 0.0), 0.5, Vec3f(1.0f, 0.0f, 1.0f));  // ahead of the eyes
  ViewState view;
  const std::vector<std::uint8_t> frame = renderer.render(view);
  int lit = 0;
  for (std::size_t i = 0; i < frame.size(); i += 4)
    lit += frame[i] + frame[i + 1] + frame[i + 2] > 24;
  ASSERT_GT(lit, 200) << "a frame with something in it";

  Display* x = XOpenDisplay(server.display().c_str());
  ASSERT_NE(x, nullptr);
  const Window w = renderer.context().window_id();
  XWindowAttributes a{};
  ASSERT_TRUE(XGetWindowAttributes(x, w, &a));
  EXPECT_EQ(a.width, 2 * kWidth);
  EXPECT_EQ(a.height, kHeight);
  EXPECT_EQ(a.map_state, IsViewable);
  int differ = differing_pixels(x, w, frame, 2 * kWidth, kHeight);
  for (int tries = 0; differ != 0 && tries < 20; ++tries) {  // the server may be a moment late
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    differ = differing_pixels(x, w, frame, 2 * kWidth, kHeight);
  }
  EXPECT_EQ(differ, 0) << "of " << 2 * kWidth * kHeight << " pixels";

  // A second frame of another view replaces the first.
  view.yaw = 0.2;
  const std::vector<std::uint8_t> second = renderer.render(view);
  EXPECT_NE(second, frame);
  differ = differing_pixels(x, w, second, 2 * kWidth, kHeight);
  for (int tries = 0; differ != 0 && tries < 20; ++tries) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    differ = differing_pixels(x, w, second, 2 * kWidth, kHeight);
  }
  EXPECT_EQ(differ, 0);
  XCloseDisplay(x);
}

// Closing the window (the window manager's WM_DELETE_WINDOW) ends the view, not the run: the
// window goes away and frames are still drawn and read back.
TEST(Window, ClosingItStopsTheViewNotTheRendering) {
  if (!xvfb_installed()) GTEST_SKIP() << "Xvfb is not installed";
  const Xvfb server;
  ASSERT_FALSE(server.display().empty());
  StereoRenderer renderer(windowed(server.display()));
  ViewState view;
  renderer.render(view);
  Display* x = XOpenDisplay(server.display().c_str());
  ASSERT_NE(x, nullptr);
  const Window w = renderer.context().window_id();
  XEvent close{};
  close.xclient.type = ClientMessage;
  close.xclient.window = w;
  close.xclient.message_type = XInternAtom(x, "WM_PROTOCOLS", False);
  close.xclient.format = 32;
  close.xclient.data.l[0] = static_cast<long>(XInternAtom(x, "WM_DELETE_WINDOW", False));
  XSendEvent(x, w, False, NoEventMask, &close);
  XSync(x, False);
  EXPECT_TRUE(renderer.context().window_open());
  // The next frame handles the event, once the server has passed it on (a loaded machine may
  // take a moment).
  for (int k = 0; k < 100 && renderer.context().window_open(); ++k) {
    renderer.render(view);
    if (renderer.context().window_open())
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_FALSE(renderer.context().window_open());
  XWindowAttributes a{};
  ASSERT_TRUE(XGetWindowAttributes(x, w, &a));
  EXPECT_EQ(a.map_state, IsUnmapped);
  const std::vector<std::uint8_t>& after = renderer.render(view);
  EXPECT_EQ(after.size(), static_cast<std::size_t>(2 * kWidth * kHeight * 4));
  XCloseDisplay(x);
}

// The X server going away in the middle of a run (a crash, a logout) loses the window, not
// the run: Xlib's exit on a broken connection is replaced, and frames go on being read back.
TEST(Window, LosingTheXServerLosesOnlyTheWindow) {
  if (!xvfb_installed()) GTEST_SKIP() << "Xvfb is not installed";
  Xvfb server;
  ASSERT_FALSE(server.display().empty());
  StereoRenderer renderer(windowed(server.display()));
  renderer.add_marker(Vec3d(3.0, 0.0, 0.0), 0.5, Vec3f(1.0f, 0.0f, 1.0f));
  ViewState view;
  const std::vector<std::uint8_t> before = renderer.render(view);
  ASSERT_TRUE(renderer.context().window_open());
  server.stop();
  for (int k = 0; k < 3; ++k) EXPECT_EQ(renderer.render(view), before);
  EXPECT_FALSE(renderer.context().window_open());
}

std::string error_of(const RenderSettings& s) {
  return lifeline::testing::message_of<RenderError>([&] { StereoRenderer r(s); }, "opened");
}

TEST(Window, FailuresSayWhy) {
  const char* saved = std::getenv("DISPLAY");
  const std::string before = saved ? saved : "";
  unsetenv("DISPLAY");
  EXPECT_EQ(error_of(windowed("")),
            "window: no X display to open it on (DISPLAY is not set and window.display is empty)");
  if (saved) setenv("DISPLAY", before.c_str(), 1);
  EXPECT_EQ(error_of(windowed(":7391")),
            "window: cannot open X display ':7391' (is an X server up?)");
  RenderSettings device = windowed(":0");
  device.platform = Platform::device;
  EXPECT_EQ(error_of(device), "window: shown through EGL's X11 platform, so platform must be auto");
}

}  // namespace
}  // namespace lifeline::stereo_render
