// The stereo renderer: everything that needs OpenGL. Construction does all the set-up (EGL
// context, shaders, every mesh uploaded once, framebuffers, the station's shadow map, the
// read-back buffer); render() then draws one side-by-side stereo frame of a ViewState and
// reads it back, with no allocation and no GL object created.
//
// A frame: the near shadow map (the cosmonaut, the hands, the panel and the station around
// them, from the sun), then per eye the Earth, the station at a level of detail chosen by
// projected size, the suit and jetpack, the panel at its readings, the two skinned gloves,
// markers, and additive thruster plumes.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <vector>

#include "gl_context.h"
#include "mesh.h"
#include "view_state.h"

namespace lifeline::stereo_render {

class StereoRenderer {
 public:
  explicit StereoRenderer(const RenderSettings& settings);
  ~StereoRenderer();
  StereoRenderer(const StereoRenderer&) = delete;
  StereoRenderer& operator=(const StereoRenderer&) = delete;

  // A small unlit sphere at a fixed place in WCS (a target beacon; the tests' reference
  // points). Set-up time only: call before the first render().
  void add_marker(const Vec3d& position, double radius, const Vec3f& color);

  // Draws and reads back one frame: RGBA8, 2 width x height, the left eye in the left half,
  // rows bottom to top (OpenGL's order). The reference stays valid until the next render().
  const std::vector<std::uint8_t>& render(const ViewState& state);

  int frame_width() const { return 2 * settings_.width; }
  int frame_height() const { return settings_.height; }
  const RenderSettings& settings() const { return settings_; }
  const GlContext& context() const;
  Detail detail() const { return detail_; }  // as resolved (never automatic)
  // Triangles drawn in the last frame, both eyes (for the benchmark).
  std::size_t triangles_drawn() const { return triangles_drawn_; }

  // The eye poses of a state (what render() uses), for tests and for overlays.
  EyePose eye(const ViewState& state, Eye which) const;

 private:
  struct Gpu;  // the GL objects set-up makes (renderer.cpp)
  RenderSettings settings_;
  Detail detail_ = Detail::light;
  std::unique_ptr<Gpu> gpu_;
  std::vector<std::uint8_t> pixels_;
  std::size_t triangles_drawn_ = 0;
  int shadow_size_ = 0;  // as resolved
};

}  // namespace lifeline::stereo_render
