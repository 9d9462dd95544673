// Frame time of the trainee's stereo view: render both eyes and read the frame back, the
// per-frame work of stereo_render's step. A plain program so that it can run on whatever EGL
// platform is asked for; prints the median and the 10th/90th percentiles.
//
//   stereo_render_bench [--platform auto|device|surfaceless] [--detail light|full]
//                       [--size WxH]... [--frames N]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "cosmonaut.h"
#include "renderer.h"
#include "world/hand.h"

using namespace lifeline::stereo_render;
namespace world = lifeline::world;

namespace {

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::lround(p * (v.size() - 1)))];
}

// A frame of the drill: tumbling slowly near the handrail, hands at the panel, thrusters on.
ViewState drill_view(int k) {
  ViewState s;
  s.r = Vec3d(1.0 + 0.01 * k, 0.2, 0.0);
  s.q = Eigen::Quaterniond(Eigen::AngleAxisd(0.02 * k, Vec3d(0.6, 0.8, 0.0)));
  s.left = world::neutral_pose(world::Side::left);
  s.right = world::neutral_pose(world::Side::right);
  s.right[6 + 3] = 0.5 + 0.3 * std::sin(0.1 * k);  // the index finger moving
  s.panel.pwr_switch = 1.0;
  s.force = Vec3d(14.24, 0, 0);
  s.torque = Vec3d(0, 2.0, 0);
  s.pitch = -0.6;
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  std::string platform = "auto", detail = "auto";
  std::vector<std::pair<int, int>> sizes;
  int frames = 40;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool more = i + 1 < argc;
    if (a == "--platform" && more) {
      platform = argv[++i];
    } else if (a == "--detail" && more) {
      detail = argv[++i];
    } else if (a == "--frames" && more) {
      frames = std::max(3, std::atoi(argv[++i]));
    } else if (a == "--size" && more) {
      int w = 0, h = 0;
      if (std::sscanf(argv[++i], "%dx%d", &w, &h) != 2) {
        std::fprintf(stderr, "--size wants WxH per eye, e.g. 1080x1200\n");
        return 2;
      }
      sizes.emplace_back(w, h);
    } else {
      std::fprintf(stderr,
                   "usage: %s [--platform auto|device|surfaceless] [--detail auto|light|full] "
                   "[--size WxH]... [--frames N]\n",
                   argv[0]);
      return 2;
    }
  }
  if (sizes.empty()) sizes = {{1080, 1200}, {1344, 1600}};
  try {
    for (const auto& [w, h] : sizes) {
      RenderSettings s;
      s.width = w;
      s.height = h;
      s.platform = parse_platform(platform);
      s.detail = detail == "full"    ? Detail::full
                 : detail == "light" ? Detail::light
                                     : Detail::automatic;
      StereoRenderer renderer(s);
      for (int k = 0; k < 3; ++k) renderer.render(drill_view(k));  // shader compilation, caches
      std::vector<double> ms;
      for (int k = 0; k < frames; ++k) {
        const auto t0 = std::chrono::steady_clock::now();
        renderer.render(drill_view(k));
        ms.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count());
      }
      const double median = percentile(ms, 0.5);
      std::printf(
          "%-28s %-44s 2x%dx%d %-5s %8zu tris  median %7.2f ms (%6.1f fps)  p10 %7.2f  p90 %7.2f\n",
          renderer.context().platform_name().c_str(), renderer.context().renderer().c_str(), w, h,
          renderer.detail() == Detail::full ? "full" : "light", renderer.triangles_drawn(), median,
          1000.0 / median, percentile(ms, 0.1), percentile(ms, 0.9));
      std::fflush(stdout);
    }
  } catch (const RenderError& e) {
    std::fprintf(stderr, "stereo_render_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
