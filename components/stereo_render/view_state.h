// What one frame shows: the simulated state the renderer draws (stereo_render's inputs in
// docs/interfaces.md), and how it is drawn (the parameters). Plain data.
#pragma once

#include <Eigen/Geometry>

#include <string>

#include "platform.h"
#include "stereo_camera.h"
#include "world/hand_model.h"
#include "world/panel.h"

namespace lifeline::stereo_render {

struct ViewState {
  Vec3d r = Vec3d(1.0, 0.0, 0.0);                         // body position, WCS
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();  // LCS -> WCS
  world::JointVector left = world::JointVector::Zero();   // q[1..21]
  world::JointVector right = world::JointVector::Zero();
  world::PanelReadings panel;
  Vec3d force = Vec3d::Zero();  // thrust command, LCS (plumes)
  Vec3d torque = Vec3d::Zero();
  double yaw = 0.0, pitch = 0.0, roll = 0.0;  // camera, relative to the torso
};

// Which station level of detail the renderer may use at most.
enum class Detail {
  automatic = 0,  // full on a GPU, light on a software renderer
  light = 1,      // the CPU's budget: the finest level is never used
  full = 2,       // the seed's million polygons
};

struct RenderSettings {
  int width = 1080, height = 1200;  // px, per eye
  double ipd = 0.063;               // m
  FieldOfView fov;
  double near = 0.05;  // m: closer than the fingertips get to the eyes
  Platform platform = Platform::automatic;
  Detail detail = Detail::automatic;
  int shadow_size = 0;                      // px, each shadow map; 0: 2048 on a GPU, 1024 on a CPU
  Vec3d sun = Vec3d(0.55, 0.35, -0.76);     // WCS, toward the sun (normalised on use)
  double thrust = 14.24, torque_max = 2.0;  // N, N m: full plume length (panel_logic's F, T)
  // A live window on an X display showing every frame (see gl_context.h), as well as the output.
  bool window = false;
  std::string window_display;  // empty: $DISPLAY
  // What is drawn (tests switch parts off to look at one thing alone).
  bool station = true, earth = true, cosmonaut = true, hands = true, panel = true;
};

}  // namespace lifeline::stereo_render
