// stereo_render as an FMU: the variables of docs/interfaces.md bound to the renderer's view state
// and settings. Set-up (EGL, shaders, meshes, the output) happens once, in initialization; a step
// hands the frames that fall in it to the render thread (frame_pipeline.h) and goes on.
#include <chrono>
#include <cmath>
#include <memory>
#include <string>

#include "component.h"
#include "frame_pipeline.h"
#include "vector_names.h"
#include "world/hand.h"
#include "world_interface.h"

namespace lifeline::stereo_render {
namespace {

using sdk::kWxyz;
using sdk::kXyz;
using sdk::wxyz_part;

// f(a), with a RenderError turned into the ModelError the SDK reports as the FMU's failure.
template <class F, class A>
auto as_model_error(F&& f, const A& a) {
  try {
    return f(a);
  } catch (const RenderError& e) {
    throw sdk::ModelError(e.what());
  }
}

class StereoRenderComponent final : public sdk::Component {
 public:
  sdk::Identity identity() const override {
    return {"stereo_render",
            "The trainee's view: headless stereo rendering (EGL, OpenGL 4.5) of the station, "
            "the Earth, the suit and jetpack, the panel and the gloves",
            {0.0, 60.0, 0.01, 1e-6}};
  }

  void declare(sdk::Ports& p) override {
    using sdk::Feedthrough;
    for (int i = 0; i < 3; ++i)
      p.input(std::string("r.") + kXyz[i], state_.r[i], i == 0 ? 1.0 : 0.0, "m",
              "cosmonaut position in WCS");
    for (int i = 0; i < 4; ++i)
      p.input(std::string("q.") + kWxyz[i], wxyz_part(state_.q, i), i == 0 ? 1.0 : 0.0, "",
              "cosmonaut attitude, LCS -> WCS");
    namespace wi = world_interface;
    for (int h = 0; h < 2; ++h) {
      const auto side = h == 0 ? world::Side::left : world::Side::right;
      const world::JointVector rest = world::neutral_pose(side);
      world::JointVector& q = h == 0 ? state_.left : state_.right;
      for (int k = 0; k < world::kDof; ++k)
        wi::declare_hand_input(p, side, wi::HandBlock::q, k, q[k], rest[k]);
    }
    wi::declare_panel_readings(p, sdk::Causality::input, world::reading_refs(state_.panel));
    for (int i = 0; i < 3; ++i)
      p.input(std::string("force.") + kXyz[i], state_.force[i], 0.0, "N",
              "thrust command in LCS (plumes)");
    for (int i = 0; i < 3; ++i)
      p.input(std::string("torque.") + kXyz[i], state_.torque[i], 0.0, "N.m",
              "torque command in LCS (plumes)");
    p.input("camera.yaw", state_.yaw, 0.0, "rad", "eye yaw relative to the torso (+ right)");
    p.input("camera.pitch", state_.pitch, 0.0, "rad", "eye pitch relative to the torso (+ up)");
    p.input("camera.roll", state_.roll, 0.0, "rad", "eye roll relative to the torso");

    const RenderSettings d;
    p.parameter("width", settings_.width, 1080, "px per eye");
    p.range(1, 8192);
    p.parameter("height", settings_.height, 1200, "px per eye");
    p.range(1, 8192);
    p.parameter("ipd", settings_.ipd, d.ipd, "m", "interpupillary distance");
    p.range(0.0, 0.2);
    p.parameter("frame_rate", frame_rate_, 25.0, "Hz", "frames per simulated second; 0: none");
    p.range(0.0, 1000.0);
    p.parameter("output", output_, "",
                "where frames go: a .mp4/.mkv/.mov video, else a directory of PNGs; empty: none");
    p.parameter("fov.outward", settings_.fov.outward, d.fov.outward, "",
                "left eye: tangent of the half-angle to the left (the right eye mirrored)");
    p.parameter("fov.inward", settings_.fov.inward, d.fov.inward, "",
                "left eye: tangent of the half-angle toward the nose");
    p.parameter("fov.down", settings_.fov.down, d.fov.down, "", "tangent of the half-angle down");
    p.parameter("fov.up", settings_.fov.up, d.fov.up, "", "tangent of the half-angle up");
    p.parameter("platform", platform_, "auto",
                "EGL platform: auto (a GPU device, else surfaceless), device, surfaceless");
    p.parameter("detail", detail_, 0, "station detail: 0 auto, 1 light (CPU), 2 full (GPU)");
    p.range(0, 2);
    p.parameter("shadow_size", settings_.shadow_size, d.shadow_size,
                "px, each shadow map; 0: 2048 on a GPU, 1024 on a CPU");
    p.range(0, 8192);
    for (int i = 0; i < 3; ++i)
      p.parameter(std::string("sun.") + kXyz[i], settings_.sun[i], d.sun[i], "",
                  "direction toward the sun in WCS");
    p.parameter("thrust", settings_.thrust, d.thrust, "N", "thrust of a full plume (F)");
    p.parameter("torque_max", settings_.torque_max, d.torque_max, "N.m",
                "torque of a full rotation plume (T)");
    p.parameter("show.station", settings_.station, true, "draw the station");
    p.parameter("show.earth", settings_.earth, true, "draw the Earth");
    p.parameter("show.cosmonaut", settings_.cosmonaut, true, "draw the suit, jetpack, plumes");
    p.parameter("show.hands", settings_.hands, true, "draw the gloves");
    p.parameter("show.panel", settings_.panel, true, "draw the hand controller");
    p.parameter("window", settings_.window, false,
                "also show every frame live in a window on an X display (a person in the loop)");
    p.parameter("window.display", settings_.window_display, "",
                "the X display of the window; empty: $DISPLAY");

    p.output("frames", frames_, "frames rendered so far", Feedthrough::none);
    p.output("frame_time", frame_time_, "s", "wall time of the last frame (render, read-back)",
             Feedthrough::none);
  }

  void initialize() override {
    settings_.platform = as_model_error(parse_platform, platform_);
    settings_.detail = static_cast<Detail>(detail_);
    // Set up once: initialize() runs again on leaving initialization mode and after Reset,
    // which keep the pipeline when the parameters are the same (a Reset restarts the output).
    const std::string key = settings_key() + "|" + output_;
    if (!pipeline_ || built_for_ != key || frames_ > 0) {
      pipeline_.reset();
      try {
        pipeline_ =
            std::make_unique<FramePipeline>(settings_, frame_rate_ > 0 ? output_ : "", frame_rate_);
      } catch (const RenderError& e) {
        throw sdk::ModelError(e.what());
      } catch (const std::exception& e) {
        throw sdk::ModelError(std::string("output: ") + e.what());
      }
      built_for_ = key;
    }
    frames_ = 0;
    frame_time_ = 0;
  }

  void step(double t, double h) override {
    if (frame_rate_ <= 0) return;
    // Frame k shows time k / frame_rate; this step hands over those in [t, t + h), drawn from
    // the inputs at t, held over the step like every other input.
    const double end = (t + h) * frame_rate_ - 1e-9;
    try {
      while (frames_ < end) {
        pipeline_->submit(state_);
        ++frames_;
      }
    } catch (const RenderError& e) {
      throw sdk::ModelError(e.what());
    }
    frame_time_ = pipeline_->last_frame_seconds();
  }

  void terminate() override {
    if (!pipeline_) return;
    try {
      pipeline_->close();
    } catch (const RenderError& e) {
      throw sdk::ModelError(e.what());
    }
  }

 private:
  // What the renderer was built from; a Reset with the same parameters keeps it.
  std::string settings_key() const {
    const RenderSettings& s = settings_;
    char text[512];
    std::snprintf(text, sizeof text,
                  "%d %d %.17g %.17g %.17g %.17g %.17g %d %d %d %.17g %.17g %.17g "
                  "%.17g %.17g %d%d%d%d%d %d",
                  s.width, s.height, s.ipd, s.fov.outward, s.fov.inward, s.fov.down, s.fov.up,
                  static_cast<int>(s.platform), static_cast<int>(s.detail), s.shadow_size,
                  s.sun.x(), s.sun.y(), s.sun.z(), s.thrust, s.torque_max, s.station, s.earth,
                  s.cosmonaut, s.hands, s.panel, s.window);
    return std::string(text) + "|" + s.window_display;
  }

  ViewState state_;
  RenderSettings settings_;
  std::string platform_ = "auto", output_;
  int detail_ = 0;
  double frame_rate_ = 25.0;
  int frames_ = 0;
  double frame_time_ = 0.0;
  std::unique_ptr<FramePipeline> pipeline_;
  std::string built_for_;
};

}  // namespace
}  // namespace lifeline::stereo_render

LIFELINE_COMPONENT(lifeline::stereo_render::StereoRenderComponent)
