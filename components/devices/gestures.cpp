// The scripted operator's gestures: inverse kinematics on the hand model and the key poses of
// each gesture (gestures.h).
#include "gestures.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "world/hand.h"
#include "world/kinematics.h"

namespace lifeline::devices {

using world::JointVector;
using world::Mat3;
using world::Vec3;

namespace {

constexpr int kThumb = 0;
constexpr int kIndex = 1;
constexpr int kMaxGoals = 8;

world::Side side_of(Hand hand) {
  return hand == Hand::left ? world::Side::left : world::Side::right;
}

const world::HandModel& hand_model(Hand hand) {
  static const world::HandModel left = world::make_hand(world::Side::left);
  static const world::HandModel right = world::make_hand(world::Side::right);
  return hand == Hand::left ? left : right;
}

double fingertip_radius(int finger) {
  return world::eva_glove_hand().fingers[finger].phalanges[world::kPhalangesPerFinger - 1].radius;
}

// ---- Hand shapes (the posture term) ----------------------------------------------------------

// Pointing: the wrist turned so the fingers point down at the panel (psi = -90 deg), the index
// straight, the thumb and the other fingers curled into a fist, so that only the index
// fingertip reaches the element (the pose of tests/hand_dynamics/scene_test.cpp). The curls sit
// inside every finger's limits.
JointVector pointing_posture() {
  JointVector q = JointVector::Zero();
  q[5] = -std::numbers::pi / 2;
  const double thumb[3] = {0.70, 0.85, 1.10};
  for (int k = 0; k < 3; ++k) q[world::finger_body(kThumb, k)] = thumb[k];
  for (int f : {2, 3, 4}) {
    q[world::finger_body(f, 0)] = 1.3;
    q[world::finger_body(f, 1)] = 1.5;
    q[world::finger_body(f, 2)] = 1.1;
  }
  return q;
}

// Pinching the grip between the index and the thumb, the fingers pointing down and the palm
// turned toward the grip (theta = +-90 deg), the other fingers curled out of the way.
JointVector pinch_posture(Hand hand) {
  JointVector q = pointing_posture();
  q[3] = hand == Hand::left ? -std::numbers::pi / 2 : std::numbers::pi / 2;
  const double index[3] = {0.5, 0.5, 0.3};
  const double thumb[3] = {0.4, 0.3, 0.2};
  for (int k = 0; k < 3; ++k) {
    q[world::finger_body(kIndex, k)] = index[k];
    q[world::finger_body(kThumb, k)] = thumb[k];
  }
  return q;
}

// ---- The panel's geometry --------------------------------------------------------------------

const world::PanelParameters& panel() {
  return world::safer_hand_controller();
}

// The panel's highest point (smallest z: CCS z points to the feet) at rest, of every shape.
double panel_top() {
  const world::PanelPose pose = world::panel_pose(panel(), world::panel_rest(panel()));
  double top = 1e9;
  for (int s = 0; s < world::kPanelShapes; ++s) {
    if (pose.is_box[s]) {
      const world::Box& b = pose.box[s];
      top = std::min(top, b.center.z() - b.rotation.row(2).cwiseAbs().dot(b.half));
    } else {
      const world::Capsule& c = pose.capsule[s];
      top = std::min(top, std::min(c.a.z(), c.b.z()) - c.radius);
    }
  }
  return top;
}

// The fingertip's centre this far above the panel's highest point is clear of all of it.
constexpr double kClearance = 0.03;  // m

double safe_height(int finger) {
  return panel_top() - fingertip_radius(finger) - kClearance;
}

// The grip's frame at coordinates q (only kJoyX .. kJoyRot matter).
struct GripFrame {
  Mat3 rotation;
  Vec3 origin;
};
GripFrame grip_frame(const world::PanelVector& q) {
  const world::PanelPose pose = world::panel_pose(panel(), q);
  return {pose.grip_rotation, pose.grip_origin};
}

world::PanelVector rest_with_grip(const world::PanelVector& grip) {
  world::PanelVector q = world::panel_rest(panel());
  for (int i = world::kJoyX; i <= world::kJoyRot; ++i) q[i] = grip[i];
  return q;
}

int joystick_coordinate(Reading axis) {
  switch (axis) {
    case Reading::joy_x:
      return world::kJoyX;
    case Reading::joy_y:
      return world::kJoyY;
    case Reading::joy_z:
      return world::kJoyZ;
    default:
      return world::kJoyRot;
  }
}

// ---- Planning ----------------------------------------------------------------------------

[[noreturn]] void fail(const std::string& message) {
  throw GestureError(message);
}

// Appends minimum-jerk segments of the whole hand, one after another.
class Chain {
 public:
  Chain(const Gesture& g, HandState& state, std::vector<HandMove>& moves)
      : g_(g), state_(state), moves_(moves), t_(g.time) {}

  void to(const JointVector& q, double seconds) {
    for (int k = 0; k < kHandCoordinates; ++k) {
      HandMove m;
      m.time = t_;
      m.hand = g_.hand;
      m.coordinate = k;
      m.from = state_.q[k];
      m.to = q[k];
      m.duration = seconds;
      m.line = g_.line;
      m.profile = HandProfile::minimum_jerk;
      moves_.push_back(m);
    }
    state_.q = q;
    t_ += seconds;
  }
  void hold(double seconds) { to(state_.q, seconds); }
  double time() const { return t_; }

 private:
  const Gesture& g_;
  HandState& state_;
  std::vector<HandMove>& moves_;
  double t_;
};

// The hand pointing with `finger`'s tip at `tip` along `direction`, solved from `start`.
JointVector point_finger(Hand hand, int finger, const Vec3& tip, const Vec3& direction,
                         const JointVector& posture, const JointVector& start, const char* what) {
  const auto goals = fingertip_goals(finger, tip, direction);
  const IkResult r = solve_ik(hand_model(hand), goals, posture, start);
  if (!r.converged) {
    fail(std::string("cannot reach ") + what + " (" + std::to_string(1e3 * r.error) + " mm off)");
  }
  return r.q;
}

// The safe path to a goal pose: the index fingertip up to the safe height where it is, the hand
// turning into the goal's shape on the way; over to the goal pose lifted to that height (the
// base chain's first three coordinates are r_h in CCS, so a lift is a change of q[3]); and down
// to the goal, the hand's shape unchanged for the last two.
void reach_pose(Chain& chain, Hand hand, const HandState& s, const JointVector& goal) {
  const world::HandModel& model = hand_model(hand);
  const double up = safe_height(kIndex);
  const Vec3 now = fingertip(model, s.q, kIndex);
  const Vec3 tip = fingertip(model, goal, kIndex);
  const double lift = std::max(0.0, tip.z() - up);
  const Vec3 risen(now.x(), now.y(), std::min(now.z(), up));
  JointVector q1 = goal;
  q1.head<3>() += risen - tip;
  JointVector q2 = goal;
  q2[2] -= lift;
  chain.to(q1, 0.3);
  chain.to(q2, 0.3);
  chain.to(goal, kReachSeconds - 0.6);
}

void reach_pointing(Chain& chain, Hand hand, HandState& s, const Vec3& tip, const Vec3& direction,
                    const JointVector& posture, const char* what) {
  reach_pose(chain, hand, s, point_finger(hand, kIndex, tip, direction, posture, posture, what));
}

// A button's cap: the centre of its outer face and the outward normal, at rest.
struct Target {
  Vec3 point;
  Vec3 normal;
  double travel;  // m
  double yield;   // m, how far the cap's support gives way at full force (the grip's tilt)
};

Target button(Reading element) {
  const world::PanelParameters& p = panel();
  if (element == Reading::rtrn_button) {
    return {p.rtrn_rest - Vec3(0, 0, p.rtrn_half.z()), -Vec3::UnitZ(),
            p.elements[world::kRtrn].upper, 0.0};
  }
  // The AAH cap sits on the grip, which turns about -y (joy.z) under the press: at the cap's
  // distance from the pivot the turn's stiffness is k / d^2, and the cap's full force (preload
  // plus spring over its travel) tilts it by force / that.
  const GripFrame g = grip_frame(world::panel_rest(p));
  const world::ElementParameters& cap = p.elements[world::kAah];
  const double force = cap.preload + cap.stiffness * cap.upper;
  const double arm = p.aah_rest.x();
  const double tilt = force / (p.elements[world::kJoyZ].stiffness / (arm * arm));
  const Vec3 face = p.aah_rest - Vec3(0, 0, p.aah_half.z());
  return {g.origin + g.rotation * face, -(g.rotation * Vec3::UnitZ()), cap.upper, tilt};
}

constexpr double kApproach = 0.01;      // m, the fingertip's gap in front of an element it reaches
constexpr double kPressMargin = 0.006;  // m, pressed beyond the travel (and the yield)

// The lever's point the finger pushes, at 80 % of its height with the lever at `angle`.
Vec3 lever_point(Reading element, double angle) {
  world::PanelVector q = world::panel_rest(panel());
  const int c = element == Reading::pwr_switch ? world::kPwr : world::kMode;
  q[c] = angle;
  const world::PanelPose pose = world::panel_pose(panel(), q);
  const world::Capsule& lever =
      pose.capsule[c == world::kPwr ? world::kPwrLever : world::kModeLever];
  return lever.a + 0.8 * (lever.b - lever.a);
}

struct Flip {
  Vec3 start;  // behind the lever
  Vec3 end;    // through it
  Vec3 push;   // unit
};

// Flipping on pushes the lever's tip toward +x (world/panel.h), off toward -x: the fingertip starts
// clear behind the lever's point at the end it is at and ends 2 cm past that point (the lever
// goes over its detent well before), as tests/hand_dynamics/scene_test.cpp flips PWR.
Flip flip_path(Reading element, bool on) {
  const world::ElementParameters& e = panel().elements[element == Reading::pwr_switch ? 0 : 1];
  const Vec3 push(on ? 1.0 : -1.0, 0, 0);
  const Vec3 at = lever_point(element, on ? e.lower : e.upper);
  const double r = fingertip_radius(kIndex);
  return {at - push * (0.03 + r), at + push * 0.02, push};
}

// The commanded deflection goes this far past the wanted one: the grip's spring holds the hand
// back by the PD's compliance, and at full deflection the stop takes the excess.
constexpr double kDeflectOvershoot = 1.25;

// A one-finger push on the grip, the index pointing down, its tip at the grip's axis height so
// that the contact's normal passes through the axis: for joy.x behind the grip's rear end (+)
// or in front of its front end (-), pushing along x; for joy.y on the grip's side at
// kPushStation of its length (below the AAH cap, which sits on top), pushing across (+ toward
// +y). The tip starts kApproach clear of the grip and goes kDeflectOvershoot times the travel
// past touching it, plus kPushReserve for joy.x (the spring and the stop hold it back by the
// PD's compliance).
constexpr double kPushStation = 0.8;  // joy.y: where along the grip, a fraction of its length
// joy.x: the finger, pointing down, pushes across its joints, which give about 6 mm per
// newton: the grip's 3 N at full travel needs the tip this much further on (the stop takes
// the excess).
constexpr double kPushReserve = 0.020;  // m

struct Push {
  Vec3 start;  // clear of the grip
  Vec3 end;    // the grip pushed
};

Push push_path(Reading axis, double sign) {
  const world::PanelParameters& p = panel();
  const GripFrame g = grip_frame(world::panel_rest(p));
  const double touch = p.grip_radius + fingertip_radius(kIndex);
  const int c = joystick_coordinate(axis);
  const double travel = kDeflectOvershoot * p.elements[c].upper;
  if (axis == Reading::joy_x) {
    // The grip's capsule: from 1 cm in front of the pivot to its length (panel_pose).
    const world::PanelPose pose = world::panel_pose(p, world::panel_rest(p));
    const world::Capsule& grip = pose.capsule[world::kGrip];
    const Vec3 push = sign * (g.rotation * Vec3::UnitX());
    const Vec3 end_point = sign > 0 ? grip.a : grip.b;
    const Vec3 touching = end_point - push * touch;
    return {touching - push * kApproach, touching + push * (travel + kPushReserve)};
  }
  const double station = kPushStation * p.grip_length;
  const Vec3 push = sign * (g.rotation * Vec3::UnitY());
  const Vec3 touching = g.origin + g.rotation * Vec3(station, 0, 0) - push * touch;
  // The grip turns by the travel: the point at the station moves by station * angle.
  return {touching - push * kApproach, touching + push * travel * station};
}

// The pinch on the grip: the index and thumb tips either side of it (across y), behind the AAH
// cap so that the fingers do not touch it, each aimed kSqueeze inside the grip's surface so
// that the fingers' own stiffness holds it.
constexpr double kSqueeze = 0.004;   // m
constexpr double kPinchOpen = 0.02;  // m, each tip's gap from the grip before closing

std::array<PointGoal, 2> pinch_goals(Hand hand, const world::PanelVector& grip, double open) {
  const world::PanelParameters& p = panel();
  const GripFrame g = grip_frame(rest_with_grip(grip));
  const double station = p.aah_rest.x() - p.aah_half.x() - fingertip_radius(kIndex) - 0.004;
  // The thumb on the hand's outer side (+y for the right hand), the index on the inner.
  const double outer = hand == Hand::left ? -1.0 : 1.0;
  const Vec3 axis_point = g.origin + g.rotation * Vec3(station, 0, 0);
  const Vec3 across = g.rotation * Vec3(0, outer, 0);
  const auto at = [&](int finger, double sign) {
    const double d = p.grip_radius + fingertip_radius(finger) - kSqueeze + open;
    return PointGoal{fingertip_body(finger), fingertip_in_body(finger),
                     axis_point + sign * d * across, 1.0};
  };
  return {at(kIndex, -1.0), at(kThumb, 1.0)};
}

JointVector pinch(Hand hand, const world::PanelVector& grip, double open,
                  const JointVector& start) {
  const auto goals = pinch_goals(hand, grip, open);
  const IkResult r = solve_ik(hand_model(hand), goals, pinch_posture(hand), start);
  if (!r.converged) fail("cannot grasp the joystick (" + std::to_string(1e3 * r.error) + " mm)");
  return r.q;
}

// The grasp from above: the palm flat over the grip's rear part (its normal down onto the grip's
// top, kPalmAbove over the axis), the fingers forward along the grip; the index, middle and ring
// straight over the grip and the AAH cap, the thumb and the little finger bent down either side
// of the grip, already beside it as the hand comes down and closing across (y) onto it.
//
// The squeeze is a force, not a depth: the tips are first placed on the grip's surface (IK),
// then each finger's joints are offset by K^-1 J^T F, the joint displacement at which the
// hand's own PD stiffness K (world's tracking_stiffness) pushes the tip with F = kGripForce
// (gestures.h) toward the grip's axis. The two forces are then equal and opposite whatever the
// fingers' stiffness, so closing the hand does not shove the grip sideways, and the friction they
// give, 2 mu kGripForce, carries the grip along every axis.
constexpr int kLittle = 4;
constexpr double kPalmAbove = 0.0445;  // m, the palm's mid-plane over the grip's axis
constexpr double kWristBehind = 0.09;  // m, the wrist behind the grip's frame origin
constexpr double kGraspOpen = 0.015;   // m, each tip's gap from the grip before closing
// Both tips at the same station along the grip, so that their equal forces make no turn.
constexpr double kTipStation = 0.033;  // m, grip x of the thumb's and the little finger's tips

JointVector grasp_posture() {
  JointVector q = JointVector::Zero();
  for (int f : {kIndex, 2, 3}) q[world::finger_body(f, 0)] = 0.0;
  const double little[3] = {0.6, 0.2, 0.1};
  const double thumb[3] = {0.4, 0.3, 0.3};
  for (int k = 0; k < 3; ++k) {
    q[world::finger_body(kLittle, k)] = little[k];
    q[world::finger_body(kThumb, k)] = thumb[k];
  }
  return q;
}

// Offsets `finger`'s joints of q so that its PD stiffness pushes the tip with `force` (CCS).
void press_with(const world::HandModel& model, int finger, const Vec3& force, JointVector& q) {
  const JointVector stiffness = world::tracking_stiffness();
  world::HandKinematics d;
  d.q = q;
  world::forward_kinematics(model, d);
  const int body = fingertip_body(finger);
  const Vec3 at = world::body_point(d, body, fingertip_in_body(finger));
  JointVector torque = JointVector::Zero();
  for (int a = 0; a < 3; ++a)
    torque += force[a] * world::point_jacobian_row(model, d, body, at, Vec3::Unit(a));
  for (int k = 0; k < world::kPhalangesPerFinger; ++k) {
    const int j = world::finger_body(finger, k);
    q[j] += torque[j] / stiffness[j];
  }
}

// The touching pose q with the squeeze added: the thumb and the little finger each pushing
// kGripForce toward the grip's axis at `grip`.
JointVector squeezed(Hand hand, const world::PanelVector& grip, JointVector q) {
  const GripFrame g = grip_frame(rest_with_grip(grip));
  const double thumb_side = hand == Hand::left ? 1.0 : -1.0;
  const Vec3 inward = g.rotation * Vec3(0, -thumb_side, 0);  // from the thumb's side
  press_with(hand_model(hand), kThumb, kGripForce * inward, q);
  press_with(hand_model(hand), kLittle, -kGripForce * inward, q);
  return q;
}

// The hand around the grip at `grip`, the tips `open` clear of its surface (0: on it).
JointVector grasp_pose(Hand hand, const world::PanelVector& grip, double open,
                       const JointVector& start) {
  const world::PanelParameters& p = panel();
  const GripFrame g = grip_frame(rest_with_grip(grip));
  const double thumb_side = hand == Hand::left ? 1.0 : -1.0;
  const auto in_ccs = [&](const Vec3& v) -> Vec3 { return g.origin + g.rotation * v; };
  const Vec3 wrist(-kWristBehind, 0.0, -kPalmAbove);
  // The wrist's position; the palm's turn (near flat, the posture's) is the fingers' choice.
  std::array<PointGoal, 3> goals;
  goals[0] = {world::kPalm, Vec3::Zero(), in_ccs(wrist), 1.0};
  const auto tip = [&](int finger, double side) {
    const double d = p.grip_radius + fingertip_radius(finger) + open;
    return PointGoal{fingertip_body(finger), fingertip_in_body(finger),
                     in_ccs(Vec3(kTipStation, side * d, 0.0)), 1.0};
  };
  goals[1] = tip(kThumb, thumb_side);
  goals[2] = tip(kLittle, -thumb_side);
  const IkResult r = solve_ik(hand_model(hand), goals, grasp_posture(), start);
  if (!r.converged) fail("cannot grasp the joystick (" + std::to_string(1e3 * r.error) + " mm)");
  return r.q;
}

// The holding hand carried rigidly with the grip from its rest to `grip`: points of the palm
// and the two touching tips (`grasp`, without the squeeze), moved by the grip's motion, solved
// from the hand's pose; then squeezing again across the moved grip.
JointVector carried(Hand hand, const JointVector& grasp, const world::PanelVector& grip,
                    const JointVector& start) {
  const world::HandModel& model = hand_model(hand);
  world::HandKinematics d;
  d.q = grasp;
  world::forward_kinematics(model, d);
  const GripFrame from = grip_frame(world::panel_rest(panel()));
  const GripFrame to = grip_frame(rest_with_grip(grip));
  const auto moved = [&](const Vec3& x) -> Vec3 {
    return to.origin + to.rotation * from.rotation.transpose() * (x - from.origin);
  };
  std::array<PointGoal, 5> goals;
  const Vec3 palm[3] = {Vec3::Zero(), Vec3(0.08, 0, 0), Vec3(0, 0.05, 0)};
  for (int i = 0; i < 3; ++i)
    goals[i] = {world::kPalm, palm[i], moved(world::body_point(d, world::kPalm, palm[i])), 1.0};
  for (int i = 0; i < 2; ++i) {
    const int f = i == 0 ? kLittle : kThumb;
    goals[3 + i] = {fingertip_body(f), fingertip_in_body(f),
                    moved(world::body_point(d, fingertip_body(f), fingertip_in_body(f))), 1.0};
  }
  const IkResult r = solve_ik(model, goals, grasp, start);
  if (!r.converged) fail("cannot follow the grip (" + std::to_string(1e3 * r.error) + " mm)");
  return squeezed(hand, grip, r.q);
}

}  // namespace

// ---- Inverse kinematics ------------------------------------------------------------------

int fingertip_body(int finger) {
  return world::finger_body(finger, world::kPhalangesPerFinger - 1);
}

Vec3 fingertip_in_body(int finger) {
  return Vec3(
      world::eva_glove_hand().fingers[finger].phalanges[world::kPhalangesPerFinger - 1].length, 0,
      0);
}

Vec3 fingertip(const world::HandModel& model, const JointVector& q, int finger) {
  world::HandKinematics d;
  d.q = q;
  world::forward_kinematics(model, d);
  return world::body_point(d, fingertip_body(finger), fingertip_in_body(finger));
}

Vec3 fingertip_direction(const world::HandModel& model, const JointVector& q, int finger) {
  world::HandKinematics d;
  d.q = q;
  world::forward_kinematics(model, d);
  return world::body_rotation(d, fingertip_body(finger)).col(0);
}

std::array<PointGoal, 2> fingertip_goals(int finger, const Vec3& tip, const Vec3& direction) {
  const Vec3 along = fingertip_in_body(finger);
  return {PointGoal{fingertip_body(finger), along, tip, 1.0},
          PointGoal{fingertip_body(finger), Vec3::Zero(), tip - along.x() * direction.normalized(),
                    1.0}};
}

IkResult solve_ik(const world::HandModel& model, std::span<const PointGoal> goals,
                  const JointVector& posture, const JointVector& start, const IkSettings& s) {
  using RowMatrix =
      Eigen::Matrix<double, Eigen::Dynamic, world::kDof, Eigen::RowMajor, 3 * kMaxGoals>;
  using TaskVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3 * kMaxGoals>;
  using TaskMatrix =
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3 * kMaxGoals, 3 * kMaxGoals>;
  const int n_goals = std::min(static_cast<int>(goals.size()), kMaxGoals);
  const int rows = 3 * n_goals;
  IkResult result;
  world::HandKinematics d;
  d.q = start;
  RowMatrix j(rows, world::kDof);
  TaskVector e(rows);
  const auto clamp_to_limits = [&](JointVector& q) {
    for (int i = 0; i < world::kDof; ++i)
      q[i] = std::clamp(q[i], model.body(i).lower_limit, model.body(i).upper_limit);
  };
  clamp_to_limits(d.q);
  for (int it = 0;; ++it) {
    world::forward_kinematics(model, d);
    double worst = 0;
    for (int g = 0; g < n_goals; ++g) {
      const PointGoal& goal = goals[static_cast<std::size_t>(g)];
      const Vec3 at = world::body_point(d, goal.body, goal.point_in_body);
      const Vec3 error = goal.target - at;
      worst = std::max(worst, error.norm());
      for (int a = 0; a < 3; ++a) {
        j.row(3 * g + a) =
            goal.weight *
            world::point_jacobian_row(model, d, goal.body, at, Vec3::Unit(a)).transpose();
        e[3 * g + a] = goal.weight * error[a];
      }
    }
    result.error = worst;
    result.iterations = it;
    const bool polishing = it >= s.max_iterations - s.polish_iterations;
    if ((worst < s.tolerance && polishing) || it >= s.max_iterations) break;
    // Damped least squares for the goals, J+ = J^T (J J^T + lambda^2 I)^-1.
    TaskMatrix a = j * j.transpose();
    a.diagonal().array() += s.damping * s.damping;
    const Eigen::LDLT<TaskMatrix> solve(a);
    JointVector step = j.transpose() * solve.solve(e);
    if (!polishing) {
      // The posture in the null space of the goals: (I - J+ J) k (posture - q), on the wrist
      // and the fingers only (the hand's position is the goals' business).
      JointVector toward = s.posture_gain * (posture - d.q);
      toward.head<3>().setZero();
      step += toward - j.transpose() * solve.solve(j * toward);
    }
    const double largest = step.cwiseAbs().maxCoeff();
    if (largest > s.max_step) step *= s.max_step / largest;
    d.q += step;
    clamp_to_limits(d.q);
  }
  result.q = d.q;
  result.converged = result.error < s.tolerance * 10;
  return result;
}

// ---- Gestures ----------------------------------------------------------------------------

HandState rest_state(Hand hand) {
  HandState s;
  s.q = world::neutral_pose(side_of(hand));
  return s;
}

double gesture_duration(const Gesture& g) {
  switch (g.kind) {
    case GestureKind::reach:
      return kReachSeconds;
    case GestureKind::press:
      return kReachSeconds + 2 * kPushSeconds + g.duration;
    case GestureKind::flip:
      return kReachSeconds + kFlipSeconds + kWithdrawSeconds;
    case GestureKind::grasp:
      return kReachSeconds + kCloseSeconds + kSqueezeSeconds;
    case GestureKind::deflect:
      return g.duration;
    case GestureKind::release:
      return kReleaseSeconds;
    case GestureKind::push:
      return kReachSeconds + 2 * kPushSeconds + g.duration + kWithdrawSeconds;
  }
  return 0;
}

double plan_gesture(const Gesture& g, HandState& s, std::vector<HandMove>& moves) {
  const world::HandModel& model = hand_model(g.hand);
  Chain chain(g, s, moves);
  const bool needs_free_hand = g.kind == GestureKind::reach || g.kind == GestureKind::press ||
                               g.kind == GestureKind::flip || g.kind == GestureKind::grasp ||
                               g.kind == GestureKind::push;
  if (needs_free_hand && s.holding) fail("the hand holds the joystick: release it first");
  const JointVector pointing = pointing_posture();
  const Vec3 down = Vec3::UnitZ();
  switch (g.kind) {
    case GestureKind::reach: {
      if (g.joystick) {
        reach_pose(chain, g.hand, s, pinch(g.hand, s.grip, kPinchOpen, pinch_posture(g.hand)));
        break;
      }
      Vec3 tip;
      Vec3 direction = down;
      if (g.element == Reading::pwr_switch || g.element == Reading::mode_switch) {
        const bool off = true;
        tip = flip_path(g.element, off).start;
      } else {
        const Target b = button(g.element);
        tip = b.point + b.normal * (fingertip_radius(kIndex) + kApproach);
        direction = -b.normal;
      }
      reach_pointing(chain, g.hand, s, tip, direction, pointing, "the element");
      break;
    }
    case GestureKind::press: {
      const Target b = button(g.element);
      const double r = fingertip_radius(kIndex);
      const Vec3 before = b.point + b.normal * (r + kApproach);
      const Vec3 in = b.point + b.normal * r - b.normal * (b.travel + b.yield + kPressMargin);
      reach_pointing(chain, g.hand, s, before, -b.normal, pointing, "the button");
      chain.to(point_finger(g.hand, kIndex, in, -b.normal, pointing, s.q, "the button"),
               kPushSeconds);
      chain.hold(g.duration);
      chain.to(point_finger(g.hand, kIndex, before, -b.normal, pointing, s.q, "the button"),
               kPushSeconds);
      break;
    }
    case GestureKind::flip: {
      const Flip f = flip_path(g.element, g.value > 0.5);
      reach_pointing(chain, g.hand, s, f.start, down, pointing, "the lever");
      chain.to(point_finger(g.hand, kIndex, f.end, down, pointing, s.q, "the lever"), kFlipSeconds);
      chain.to(
          point_finger(g.hand, kIndex, f.end - Vec3(0, 0, 0.04), down, pointing, s.q, "the lever"),
          kWithdrawSeconds);
      break;
    }
    case GestureKind::grasp: {
      // Over the open pinch from above, down around the grip, closed.
      const JointVector open = grasp_pose(g.hand, s.grip, kGraspOpen, grasp_posture());
      reach_pose(chain, g.hand, s, open);
      // The tips come to rest on the grip, then the squeeze rises, equal on both sides, so
      // that neither finger strikes the grip first.
      const JointVector touching = grasp_pose(g.hand, s.grip, 0.0, open);
      chain.to(touching, kCloseSeconds);
      chain.to(squeezed(g.hand, s.grip, touching), kSqueezeSeconds);
      s.holding = true;
      s.grasp = touching;
      s.grip.setZero();
      break;
    }
    case GestureKind::deflect: {
      if (!s.holding) fail("deflect needs the joystick held: grasp joystick first");
      const int c = joystick_coordinate(g.element);
      s.grip[c] = kDeflectOvershoot * g.value * panel().elements[c].upper;
      chain.to(carried(g.hand, s.grasp, s.grip, s.q), g.duration);
      break;
    }
    case GestureKind::push: {
      const Push p = push_path(g.element, g.value > 0 ? 1.0 : -1.0);
      reach_pointing(chain, g.hand, s, p.start, down, pointing, "the grip");
      chain.to(point_finger(g.hand, kIndex, p.end, down, pointing, s.q, "the grip"), kPushSeconds);
      chain.hold(g.duration);
      chain.to(point_finger(g.hand, kIndex, p.start, down, pointing, s.q, "the grip"),
               kPushSeconds);
      chain.to(
          point_finger(g.hand, kIndex, p.start - Vec3(0, 0, 0.04), down, pointing, s.q, "the grip"),
          kWithdrawSeconds);
      break;
    }
    case GestureKind::release: {
      if (s.holding) {
        // Open the pinch where the grip is now, and let the grip spring back.
        const JointVector touching = grasp_pose(g.hand, s.grip, 0.0, s.q);
        chain.to(touching, kEaseSeconds);
        chain.to(grasp_pose(g.hand, s.grip, kGraspOpen, touching), 0.3 - kEaseSeconds);
        s.holding = false;
        s.grip.setZero();
      } else {
        chain.hold(0.3);
      }
      const Vec3 now = fingertip(model, s.q, kIndex);
      const Vec3 up(now.x(), now.y(), std::min(now.z(), safe_height(kIndex)));
      chain.to(point_finger(g.hand, kIndex, up, fingertip_direction(model, s.q, kIndex), s.q, s.q,
                            "the way up"),
               0.3);
      chain.to(rest_state(g.hand).q, kReleaseSeconds - 0.6);
      break;
    }
  }
  return chain.time();
}

}  // namespace lifeline::devices
