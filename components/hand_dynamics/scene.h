// Two hands and the panel they operate, stepped together: the paper's section 3 pipeline with
// the panel's elements as bodies in the same mixed LCP (4). MuJoCo's split: SceneModel is fixed
// for a run, SceneData holds everything a step writes, preallocated. One step is one call per
// stage (free_motion, find_contacts, build_rows, assemble, solve, integrate): docs/hands.md.
#pragma once

#include <array>

#include "collision.h"
#include "delassus.h"
#include "hand_data.h"
#include "panel_elements.h"
#include "projected_gauss_seidel.h"
#include "world/panel.h"

namespace lifeline::hand_dynamics {

using world::panel_coordinates;
using world::panel_point_jacobian;
using world::panel_pose;
using world::panel_readings;
using world::panel_rest;
using world::PanelCoordinate;
using world::PanelPose;
using world::PanelReadings;
using world::PanelShape;
using world::safer_hand_controller;
using enum world::PanelCoordinate;
using enum world::PanelShape;

struct HandGains {
  JointVector stiffness = JointVector::Zero();  // N/m, N m/rad
  JointVector damping = JointVector::Zero();    // N s/m, N m s/rad
};

// world's tracking stiffness (strong enough to press the panel), each joint damped critically
// for its own inertia at q = 0.
HandGains default_gains(const HandModel& model);

struct SceneSettings {
  double dt = 1e-3;  // s, one step; the FMU takes as many as a communication step holds
  PgsSettings solver{200, 1e-9, 1.0};
  double margin = 0.002;          // m: contacts found this far before they touch
  double erp = 0.2;               // fraction of a penetration removed per step
  double friction = 0.7;          // Coulomb mu, glove on the panel's plastic
  double limit_margin = 0.02;     // rad or m: limit rows this close to a limit
  double limit_correction = 0.2;  // fraction of a limit violation removed per step
};

struct SceneModel {
  SceneModel();  // the project's hands (eva_glove_hand) and panel (safer_hand_controller)
  std::array<HandModel, 2> hands;  // left, right
  std::array<HandGains, 2> gains;
  std::array<HandCapsule, kHandCapsules> capsules;
  PanelParameters panel;
  SceneSettings settings;
};

// A contact find_contacts found: a hand's capsule against a panel shape, the pair's point.
struct FoundContact {
  int capsule = 0;
  int shape = 0;
  int point = 0;
  ContactPoint at;
};
// A hand's contacts beyond what the rows can hold (3 each) are never used.
inline constexpr int kMaxHandContacts = kMaxConstraintRows / 3;

struct SceneData {
  std::array<HandData, 2> hands;
  std::array<JointVector, 2> q_desired, qd_desired;  // inputs (devices): q_d and its rate
  PanelVector panel_q = PanelVector::Zero(), panel_qd = PanelVector::Zero();

  // What the last step did.
  int contacts = 0;              // contact points
  int rows = 0;                  // constraint rows solved
  int iterations = 0;            // PGS sweeps
  double residual = 0.0;         // largest complementarity violation after the solve
  double max_penetration = 0.0;  // m, deepest contact found at the start of the step

  // Workspace, preallocated, in the order the stages write it.
  Velocities velocities;  // free_motion's qd' of (3); integrate's of (5)
  PanelPose pose;         // the panel's shapes where find_contacts found them
  std::array<std::array<FoundContact, kMaxHandContacts>, 2> found;
  std::array<int, 2> found_count{};
  ConstraintRows constraints;
  // The last step's rows and impulses, for the warm start.
  std::array<RowKey, kMaxConstraintRows> last_key{};
  std::array<double, kMaxConstraintRows> last_impulse{};
  int last_rows = 0;
};

// Hands at q_desired (or zero), at rest; the panel at rest (toggles off).
void reset(const SceneModel& model, SceneData& data);

// One step of model.settings.dt. Allocates nothing.
void step(const SceneModel& model, SceneData& data);

// A communication step of h: h / dt steps (dt must divide h, sdk::whole_substeps), the targets
// moving on with their rates within it, q_d + tau qd_d, so that a hand keeps up with a glove
// between two samples. q_desired is left as the caller set it. False, and nothing done, when
// dt does not divide h. Allocates nothing.
bool advance(const SceneModel& model, SceneData& data, double h);

// The hands' capsule c of hand h in CCS (after a step or forward_kinematics).
Capsule hand_capsule(const SceneModel& model, const SceneData& data, int hand, int c);

}  // namespace lifeline::hand_dynamics
