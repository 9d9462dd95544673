// The one interface through which hand_engines_bench drives the project's hand, MuJoCo 2.2.2 and
// Bullet 3.24: state in the project's coordinates (ICD order q[1..21]), one step, and the
// queries of the agreement gate (frames, joint axes, centres of mass, unconstrained q̈); for the
// contact cases also a step under the scene's implicit PD and the panel's state. The engines'
// own headers stay in their own translation units.
#pragma once

#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "hand_data.h"
#include "scene.h"
#include "semi_implicit_euler.h"

namespace lifeline::hand_engines {

namespace hd = lifeline::hand_dynamics;

// A body frame in CCS: rotation body -> CCS coordinates and the frame's origin.
struct Frame {
  hd::Mat3 rotation = hd::Mat3::Identity();
  hd::Vec3 origin = hd::Vec3::Zero();
};

// What a case asks of every engine.
struct EngineOptions {
  double dt = 1e-3;           // s
  bool colliders = false;     // MuJoCo geoms, Bullet link colliders (ours has none to add)
  bool joint_limits = false;  // MuJoCo limits, Bullet limit constraints, our limit rows
  // The contact cases. With a scene the engine is that scene's right hand: its colliders are
  // the scene's capsules (scene_colliders), step_toward drives it by the scene's implicit PD
  // with gains[1], and the panel's housing and the elements listed (with their shapes) are
  // built from scene->panel, with scene->settings' friction. Ours is hand_dynamics::step on
  // the whole scene (make_our_scene); the others need colliders and joint_limits on.
  const hd::SceneModel* scene = nullptr;
  std::vector<hd::PanelCoordinate> elements;
  // MuJoCo's constraint solver in the contact cases: "PGS" or "Newton" (pyramidal cone both).
  std::string mujoco_solver = "PGS";
  // Contacts' and limits' solref/solimp: MuJoCo's defaults (0.02 1, 0.9 0.95 0.001) instead of
  // the stiffest it recommends (timeconst 2 dt; mujoco_hand.cpp, softness).
  bool mujoco_default_softness = false;
  // MuJoCo's noslip post-pass (iterations; 0: off), which removes the creep its soft friction
  // allows under a steady tangential load.
  int mujoco_noslip_iterations = 0;
};

// What the last step solved: contacts found and constraint rows (MuJoCo: ncon, nefc; Bullet:
// manifold points, and the solver's rows; ours: contact normals, StepReport::constraint_rows).
struct StepStats {
  int contacts = 0;
  int rows = 0;
  int solver_iterations = 0;  // MuJoCo's solver_iter, PGS sweeps (ours, Bullet's iterations)
  // The contact cases; NaN where an engine cannot say.
  double penetration = 0.0;   // m, the deepest contact point's depth (0 when none penetrates)
  double residual = 0.0;      // m/s, the complementarity residual of the last solve
  double normal_force = 0.0;  // N, the contacts' normal forces summed
};

inline constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();

class HandEngine {
 public:
  virtual ~HandEngine() = default;
  virtual std::string name() const = 0;
  // The model this engine reproduces: the project's, or (Bullet) the project's with what the
  // engine cannot express removed. The gate and the trajectory check compare against it.
  virtual const hd::HandModel& reference() const = 0;

  virtual void set_state(const hd::JointVector& q, const hd::JointVector& qd) = 0;
  virtual void get_state(hd::JointVector& q, hd::JointVector& qd) const = 0;
  // One step of dt under generalized forces tau (N, N m) held over the step. The timed call.
  virtual void step(const hd::JointVector& tau) = 0;
  // Read after step, outside the timing.
  virtual StepStats last_step() const = 0;
  // Problems the engine reported during the run (MuJoCo's mjData.warning), empty if none.
  virtual std::string warnings() const { return {}; }

  // The gate. kinematics poses the model at q; then body_frame gives body i's frame (false for
  // a body the engine folds away, MuJoCo's massless base links), joint_axis joint i's axis and
  // anchor in CCS (the anchor before the joint's own displacement, MuJoCo's xanchor), and
  // centre_of_mass that of a body with mass.
  virtual void kinematics(const hd::JointVector& q) = 0;
  virtual bool body_frame(int body, Frame& frame) const = 0;
  virtual void joint_axis(int joint, hd::Vec3& anchor, hd::Vec3& axis) const = 0;
  virtual hd::Vec3 centre_of_mass(int body) const = 0;
  // q̈ = M^-1 (tau - h) with contacts and limits off and no gravity. May change the state.
  virtual hd::JointVector accelerations(const hd::JointVector& q, const hd::JointVector& qd,
                                        const hd::JointVector& tau) = 0;

  // The contact cases (EngineOptions::scene): one step of dt with the scene's implicit PD (7)
  // toward q_desired, qd_desired (scene.h, step 1), the panel's elements stepped with the hand.
  // The timed call there. panel_q: the elements' coordinates, panel_rest for those not built.
  virtual void step_toward(const hd::JointVector& /*q_desired*/,
                           const hd::JointVector& /*qd_desired*/) {
    throw std::logic_error(name() + ": made without a scene");
  }
  virtual hd::PanelVector panel_q() const { throw std::logic_error(name() + ": no panel"); }
  // The panel's kinematic gate: shape s at the panel's coordinates q, its centre and axes (a
  // capsule's axis in column 0, its other columns unspecified); false for a shape not built.
  // May change the state.
  virtual bool panel_shape_frame(const hd::PanelVector& /*q*/, hd::PanelShape /*s*/,
                                 Frame& /*frame*/) {
    return false;
  }
};

// A collision shape of one body from the parameter table, in the body's frame: a capsule along
// the body's x (phalanges) or a box (the palm). Both engines get the same list.
struct Collider {
  enum class Shape { capsule, box };
  int body = 0;
  Shape shape = Shape::capsule;
  hd::Vec3 centre = hd::Vec3::Zero();
  hd::Vec3 half_extents = hd::Vec3::Zero();  // box
  double radius = 0.0;                       // capsule
  double half_length = 0.0;                  // capsule: centre to each hemisphere's centre
};
std::vector<Collider> hand_colliders(const hd::HandParameters& p, const hd::HandModel& model);

// The colliders of the scene's hand (SceneModel::capsules, all along their body's x), for the
// contact cases; the shape's centre is not the body's com for the palm's two capsules.
std::vector<Collider> scene_colliders(const hd::SceneModel& scene);

// The project's own step (semi_implicit_euler.h) behind the same interface.
std::unique_ptr<HandEngine> make_our_hand(const hd::HandModel& model, const EngineOptions& options);
// The project's scene (scene.h: both hands and the whole panel, one MLCP) behind the same
// interface, the right hand driven, the left held away from the panel at left_hand. hand
// replaces the scene's right hand (Bullet's reference model, for the path check); its gains
// stay options.scene's.
std::unique_ptr<HandEngine> make_our_scene(const EngineOptions& options, const hd::HandModel& hand,
                                           const hd::JointVector& left_hand);
// Throw std::runtime_error when the engine is missing a feature or fails to load the model.
std::unique_ptr<HandEngine> make_mujoco_hand(const hd::HandParameters& p,
                                             const hd::HandModel& model,
                                             const EngineOptions& options);
std::unique_ptr<HandEngine> make_bullet_hand(const hd::HandParameters& p,
                                             const hd::HandModel& model,
                                             const EngineOptions& options);

// Versions and notes on what an engine changed of the model (printed with the gate), and
// MuJoCo's constraint softness in the contact cases.
std::string mujoco_version();
std::string mujoco_constraint_notes(const EngineOptions& options);
std::string bullet_version();
std::vector<std::string> bullet_model_notes(const hd::HandModel& model);

}  // namespace lifeline::hand_engines
