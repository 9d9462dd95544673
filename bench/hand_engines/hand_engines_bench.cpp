// The project's hand against MuJoCo 2.2.2 and Bullet 3.24, all three generated from one
// parameter table: a gate (kinematics and dynamics agree to 1e-9), then the timed cases.
// What it measures and how: docs/hands.md, "The engines benchmark".
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "crba.h"
#include "hand_engine.h"
#include "scene.h"
#include "semi_implicit_euler.h"

namespace he = lifeline::hand_engines;
namespace hd = lifeline::hand_dynamics;
using hd::JointVector;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kAgreement = 1e-9;  // relative, on FK and on q̈
constexpr double kDt = 1e-3;         // s

// ---------------------------------------------------------------------------------------------
// The gate.

JointVector random_configuration(const hd::HandModel& model, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  JointVector q;
  for (int i = 0; i < hd::kDof; ++i) {
    const hd::Body& b = model.body(i);
    if (b.joint == hd::JointType::prismatic) {
      q[i] = 0.6 * (2.0 * u(rng) - 1.0);
    } else if (!model.has_lower_limit(i)) {
      q[i] = kPi * (2.0 * u(rng) - 1.0);
    } else {
      q[i] = b.lower_limit + u(rng) * (b.upper_limit - b.lower_limit);
    }
  }
  return q;
}

// A brisk hand motion, 0.3 m/s and 2 rad/s, and torques giving accelerations of order 10 on
// every coordinate (light distal phalanges included).
JointVector random_rates(const hd::HandModel& model, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  JointVector qd;
  for (int i = 0; i < hd::kDof; ++i) {
    qd[i] = (model.body(i).joint == hd::JointType::prismatic ? 0.3 : 2.0) * u(rng);
  }
  return qd;
}
JointVector random_torques(const hd::HandModel& model, const JointVector& q, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const hd::JointMatrix m = hd::mass_matrix(model, q);
  JointVector tau;
  for (int i = 0; i < hd::kDof; ++i) tau[i] = 10.0 * m(i, i) * u(rng);
  return tau;
}

struct Disagreement {
  double value = 0.0;
  std::string where;
  void update(double v, const std::string& w) {
    if (!(v <= value)) {  // NaN counts as the worst
      value = v;
      where = w;
    }
  }
};

struct Agreement {
  Disagreement kinematics;  // rotations and unit axes: absolute; points: / the pose's size
  Disagreement dynamics;    // |q̈ - q̈_ours| / |q̈_ours|
  int frames = 0, samples = 0;
};

// engine against ours, both on engine.reference().
void check(he::HandEngine& engine, const char* side, int samples, std::mt19937& rng, Agreement& a) {
  const hd::HandModel& model = engine.reference();
  const auto ours = he::make_our_hand(model, {});
  for (int s = 0; s < samples; ++s) {
    JointVector q = random_configuration(model, rng);
    // Two at the z-x-y gimbal lock (phi = +-90 deg), where M relies on the wrist armature.
    if (s < 2) q[4] = s == 0 ? kPi / 2 : -kPi / 2;
    ours->kinematics(q);
    engine.kinematics(q);
    double size = 0.0;
    for (int i = 0; i < hd::kDof; ++i) {
      he::Frame f;
      ours->body_frame(i, f);
      size = std::max(size, f.origin.norm());
    }
    const std::string at = std::string(side) + " sample " + std::to_string(s) + ", ";
    for (int i = 0; i < hd::kDof; ++i) {
      const std::string body = at + model.body(i).name;
      he::Frame mine, theirs;
      ours->body_frame(i, mine);
      if (engine.body_frame(i, theirs)) {
        ++a.frames;
        a.kinematics.update((theirs.rotation - mine.rotation).cwiseAbs().maxCoeff(),
                            body + " frame rotation");
        a.kinematics.update((theirs.origin - mine.origin).norm() / size, body + " frame origin");
      }
      hd::Vec3 anchor, axis, their_anchor, their_axis;
      ours->joint_axis(i, anchor, axis);
      engine.joint_axis(i, their_anchor, their_axis);
      a.kinematics.update((their_axis - axis).cwiseAbs().maxCoeff(), body + " joint axis");
      a.kinematics.update((their_anchor - anchor).norm() / size, body + " joint anchor");
      if (model.body(i).mass > 0.0) {
        a.kinematics.update((engine.centre_of_mass(i) - ours->centre_of_mass(i)).norm() / size,
                            body + " centre of mass");
      }
    }
    const JointVector qd = random_rates(model, rng);
    const JointVector tau = random_torques(model, q, rng);
    const JointVector expected = ours->accelerations(q, qd, tau);
    const JointVector got = engine.accelerations(q, qd, tau);
    int worst = 0;
    (got - expected).cwiseAbs().maxCoeff(&worst);
    a.dynamics.update((got - expected).norm() / expected.norm(),
                      at + "largest at " + model.body(worst).name);
    ++a.samples;
  }
}

// What an engine's reference model changes of the table's: |Δq̈|/|q̈| between the two, median
// and worst over random states (0 when they are the same model).
std::pair<double, double> model_change(const hd::HandModel& table, const hd::HandModel& changed,
                                       int samples, std::mt19937& rng) {
  const auto a = he::make_our_hand(table, {});
  const auto b = he::make_our_hand(changed, {});
  std::vector<double> d;
  for (int s = 0; s < samples; ++s) {
    const JointVector q = random_configuration(table, rng);
    const JointVector qd = random_rates(table, rng);
    const JointVector tau = random_torques(table, q, rng);
    const JointVector expected = a->accelerations(q, qd, tau);
    d.push_back((b->accelerations(q, qd, tau) - expected).norm() / expected.norm());
  }
  std::sort(d.begin(), d.end());
  return {d[d.size() / 2], d.back()};
}

// Both hands, both engines. False (after printing) if any disagreement exceeds kAgreement.
bool gate(const hd::HandParameters& p, int samples) {
  std::printf("Agreement with ours, worst over %d random states per hand (left and right):\n",
              samples);
  std::printf("  %-8s %12s %12s   %s\n", "engine", "FK", "FD q̈",
              "(FK: rotations and axes absolute, points / pose size; FD: |Δq̈|/|q̈|)");
  bool ok = true;
  for (int e = 0; e < 2; ++e) {
    Agreement a;
    std::mt19937 rng(20240 + e);
    for (hd::Side side : {hd::Side::right, hd::Side::left}) {
      const hd::HandModel model = hd::build_hand(p, side);
      const he::EngineOptions options;
      const auto engine = e == 0 ? he::make_mujoco_hand(p, model, options)
                                 : he::make_bullet_hand(p, model, options);
      check(*engine, side == hd::Side::right ? "right" : "left", samples, rng, a);
    }
    const char* name = e == 0 ? "MuJoCo" : "Bullet";
    std::printf("  %-8s %12.3e %12.3e   (%d frames, %d FD samples)\n", name, a.kinematics.value,
                a.dynamics.value, a.frames, a.samples);
    if (e == 1) {
      const hd::HandModel table = hd::build_hand(p, hd::Side::right);
      const auto bullet = he::make_bullet_hand(p, table, {});
      const auto [median, worst] = model_change(table, bullet->reference(), samples, rng);
      std::printf("  (Bullet's model against the table's: |Δq̈|/|q̈| median %.1e, worst %.1e)\n",
                  median, worst);
    }
    for (const Disagreement* d : {&a.kinematics, &a.dynamics}) {
      if (!(d->value <= kAgreement)) {
        ok = false;
        std::printf("  FAIL %s: %.3e > %.0e at %s\n", name, d->value, kAgreement, d->where.c_str());
      }
    }
  }
  return ok;
}

// ---------------------------------------------------------------------------------------------
// Timing, shared by every case.

struct Target {
  JointVector q = JointVector::Zero();
  JointVector qd = JointVector::Zero();
};
using TargetFunction = Target (*)(const hd::HandModel&, double t);

struct EngineTiming {
  std::string name;
  std::vector<double> step_us;       // every timed step, all rounds
  std::vector<double> round_median;  // µs
  double path_error = 0.0;           // max |q - q_ours| over the run (m, rad), every 10 steps
  double motion = 0.0;               // max |q - q(0)| over the run: the scale of the above
  he::StepStats most;                // the largest per step over the run
  std::string warnings;
};

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(p * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

struct Bench {
  const hd::HandParameters& params;
  hd::HandModel model;  // the right hand
  int warmup = 2000;
  int steps = 20000;
  int rounds = 3;
};

// Steps each engine warmup + rounds * steps times from target(0) at rest, timing the step calls
// of the rounds; the engines take turns each round so that drifts of the machine hit all alike.
// engines[0] must be ours.
std::vector<EngineTiming> time_engines(const Bench& b,
                                       std::vector<std::unique_ptr<he::HandEngine>>& engines,
                                       TargetFunction target, const he::EngineOptions& options) {
  const hd::PdGains gains = hd::explicit_gains();
  hd::HandData state;  // pd_torques reads q and qd only
  std::vector<long> n(engines.size(), 0);
  std::vector<EngineTiming> timings(engines.size());
  constexpr long kSampleEvery = 10;
  std::vector<std::vector<JointVector>> path(engines.size());  // q every kSampleEvery steps
  const auto advance = [&](std::size_t e, std::vector<double>* record) {
    engines[e]->get_state(state.q, state.qd);
    if (n[e] % kSampleEvery == 0) path[e].push_back(state.q);
    const Target t = target(b.model, static_cast<double>(n[e]++) * kDt);
    const JointVector tau = hd::pd_torques(gains, state, t.q, t.qd);
    const auto t0 = std::chrono::steady_clock::now();
    engines[e]->step(tau);
    const auto t1 = std::chrono::steady_clock::now();
    if (record) record->push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    const he::StepStats s = engines[e]->last_step();
    he::StepStats& most = timings[e].most;
    most.contacts = std::max(most.contacts, s.contacts);
    most.rows = std::max(most.rows, s.rows);
    most.solver_iterations = std::max(most.solver_iterations, s.solver_iterations);
  };

  const Target start = target(b.model, 0.0);
  for (std::size_t e = 0; e < engines.size(); ++e) {
    timings[e].name = engines[e]->name();
    timings[e].step_us.reserve(static_cast<std::size_t>(b.rounds) * b.steps);
    path[e].reserve(static_cast<std::size_t>((b.warmup + b.rounds * b.steps) / kSampleEvery + 1));
    engines[e]->set_state(start.q, JointVector::Zero());
    for (int k = 0; k < b.warmup; ++k) advance(e, nullptr);
  }
  std::vector<double> round;
  round.reserve(b.steps);
  for (int r = 0; r < b.rounds; ++r) {
    for (std::size_t e = 0; e < engines.size(); ++e) {
      round.clear();
      for (int k = 0; k < b.steps; ++k) advance(e, &round);
      timings[e].round_median.push_back(percentile(round, 0.5));
      timings[e].step_us.insert(timings[e].step_us.end(), round.begin(), round.end());
    }
  }

  // Each engine's path against ours stepped on the engine's reference model under the same
  // torque law: the same model and the same semi-implicit Euler should stay together.
  for (std::size_t e = 0; e < engines.size(); ++e) {
    const auto ours = he::make_our_hand(engines[e]->reference(), options);
    ours->set_state(start.q, JointVector::Zero());
    for (long k = 0; k < n[e]; ++k) {
      ours->get_state(state.q, state.qd);
      if (k % kSampleEvery == 0) {
        const JointVector& q = path[e][static_cast<std::size_t>(k / kSampleEvery)];
        timings[e].path_error =
            std::max(timings[e].path_error, (q - state.q).cwiseAbs().maxCoeff());
        timings[e].motion = std::max(timings[e].motion, (q - start.q).cwiseAbs().maxCoeff());
      }
      const Target t = target(b.model, static_cast<double>(k) * kDt);
      ours->step(hd::pd_torques(gains, state, t.q, t.qd));
    }
    timings[e].warnings = engines[e]->warnings();
  }
  return timings;
}

std::vector<std::unique_ptr<he::HandEngine>> all_engines(const Bench& b,
                                                         const he::EngineOptions& options) {
  std::vector<std::unique_ptr<he::HandEngine>> engines;
  engines.push_back(he::make_our_hand(b.model, options));
  engines.push_back(he::make_mujoco_hand(b.params, b.model, options));
  engines.push_back(he::make_bullet_hand(b.params, b.model, options));
  return engines;
}

// A smooth reach that exercises every coordinate: r_h +-5 cm, the wrist +-0.5 rad (phi stays
// clear of the gimbal lock), each finger joint over the middle 70 % of its range (clear of the
// limits by more than StepSettings::limit_margin). Incommensurate frequencies, 0.3 to 1.1 Hz.
Target free_motion_target(const hd::HandModel& model, double t) {
  Target target;
  for (int i = 0; i < hd::kDof; ++i) {
    const double w = 2.0 * kPi * (0.3 + 0.037 * i);
    const double phase = 0.7 * i;
    double centre = 0.0, amplitude = 0.5;
    if (model.body(i).joint == hd::JointType::prismatic) {
      amplitude = 0.05;
    } else if (model.has_lower_limit(i) && model.has_upper_limit(i)) {
      centre = 0.5 * (model.body(i).lower_limit + model.body(i).upper_limit);
      amplitude = 0.35 * (model.body(i).upper_limit - model.body(i).lower_limit);
    }
    target.q[i] = centre + amplitude * std::sin(w * t + phase);
    target.qd[i] = amplitude * w * std::cos(w * t + phase);
  }
  return target;
}

// ---------------------------------------------------------------------------------------------
// The cases: one function each, listed in kCases.

// One engine's times: per-step median and p99 over all rounds, the lowest and highest of the
// rounds' medians, and ours/theirs of median and p99 (empty for ours, which is ours_us).
struct Times {
  double median, p99, lowest_round, highest_round;
  char ratio[40] = "";
};
Times times(const std::vector<double>& step_us, const std::vector<double>& round_median,
            const std::vector<double>& ours_us, bool is_ours) {
  Times t{percentile(step_us, 0.5), percentile(step_us, 0.99),
          *std::min_element(round_median.begin(), round_median.end()),
          *std::max_element(round_median.begin(), round_median.end())};
  if (!is_ours) {
    std::snprintf(t.ratio, sizeof t.ratio, "%6.2f %6.2f", percentile(ours_us, 0.5) / t.median,
                  percentile(ours_us, 0.99) / t.p99);
  }
  return t;
}

void print_case(const char* name, const std::vector<EngineTiming>& timings) {
  for (std::size_t e = 0; e < timings.size(); ++e) {
    const EngineTiming& t = timings[e];
    const Times s = times(t.step_us, t.round_median, timings[0].step_us, e == 0);
    std::printf("%-31s %-7s %8.2f %8.2f  %-13s  %6.2f-%-6.2f  %8.1e / %-5.2f  %3d %3d %3d\n",
                e == 0 ? name : "", t.name.c_str(), s.median, s.p99, s.ratio, s.lowest_round,
                s.highest_round, t.path_error, t.motion, t.most.contacts, t.most.rows,
                t.most.solver_iterations);
    if (!t.warnings.empty())
      std::printf("    %s warnings: %s\n", t.name.c_str(), t.warnings.c_str());
  }
}

// No collision geometry anywhere and no limits: the articulated dynamics and the integrator.
bool free_motion(const Bench& b, const char* name) {
  he::EngineOptions options;
  options.dt = kDt;
  auto engines = all_engines(b, options);
  print_case(name, time_engines(b, engines, free_motion_target, options));
  return true;
}

// The same motion with the contact cases' machinery present and idle: colliders (no partner;
// the hand never collides with itself) and the 15 finger limits (never reached). What the
// contact cases pay before any contact: MuJoCo's collision pass, Bullet's broadphase (its
// limit constraints make rows only once a limit is reached), our limit rows near a limit.
bool free_motion_idle_constraints(const Bench& b, const char* name) {
  he::EngineOptions options;
  options.dt = kDt;
  options.colliders = true;
  options.joint_limits = true;
  auto engines = all_engines(b, options);
  print_case(name, time_engines(b, engines, free_motion_target, options));
  return true;
}

// ---------------------------------------------------------------------------------------------
// The contact cases: the right hand of the project's scene (scene.h) driven by its implicit PD
// (7) with default_gains onto one panel element, in all three engines. Ours steps the whole
// scene (both hands, all eight panel coordinates); MuJoCo and Bullet get the right hand, the
// housing and the element, built from the same SceneModel. Each case: the approach (untimed),
// then rounds of timed steps holding the target, the engines taking turns each round.

constexpr int kGateSamples = 200;
// rad: the pose's joint targets stay this far inside their limits, so that the approach has
// no limit rows (ours puts them within limit_margin, 0.02 rad) and checks the PD alone.
constexpr double kClearOfLimits = 0.05;
constexpr int kNoslipIterations = 20;  // MuJoCo's noslip variant

// A hand's target well clear of the panel (scene_test's place for the left hand), its fingers
// relaxed just inside their limits: no limit rows, so that the left hand costs ours only its
// step (scene_test's flat hand sits on nine of its fingers' lower limits).
JointVector hand_away(const hd::HandModel& model) {
  JointVector q = JointVector::Zero();
  q.head<3>() = hd::Vec3(0.15, model.side() == hd::Side::left ? -0.25 : 0.25, -0.05);
  for (int j = hd::kBaseDof; j < hd::kDof; ++j) {
    q[j] = std::clamp(0.0, model.body(j).lower_limit + kClearOfLimits,
                      model.body(j).upper_limit - kClearOfLimits);
  }
  return q;
}

const hd::PhalanxParameters& index_tip(const hd::HandParameters& p) {
  return p.fingers[1].phalanges[2];
}

// scene_test's pointing right hand (psi = -90 deg: the fingers point down, +z): the index
// nearly straight (a 0.1 rad bend at its middle and distal joints keeps them off their lower
// limits), the others curled into a fist within their ranges, and r_h so that the index
// fingertip (the distal capsule's end) is at tip.
JointVector pointing_at(const hd::HandParameters& p, const hd::HandModel& model,
                        const hd::Vec3& tip) {
  constexpr double kFist[hd::kPhalangesPerFinger] = {1.3, 1.5, 1.1};
  constexpr double kIndex[hd::kPhalangesPerFinger] = {0.0, 0.1, 0.1};
  hd::HandData d;
  d.q.setZero();
  d.q[5] = -kPi / 2;
  for (int f = 0; f < hd::kFingerCount; ++f) {
    for (int k = 0; k < hd::kPhalangesPerFinger; ++k) {
      const hd::Body& joint = model.body(hd::finger_body(f, k));
      d.q[hd::finger_body(f, k)] =
          std::clamp(f == 1 ? kIndex[k] : kFist[k], joint.lower_limit + kClearOfLimits,
                     joint.upper_limit - kClearOfLimits);
    }
  }
  hd::forward_kinematics(model, d);
  const hd::Vec3 end(index_tip(p).length, 0.0, 0.0);
  d.q.head<3>() += tip - hd::body_point(d, hd::finger_body(1, 2), end);
  return d.q;
}

// The fingertip's targets: at rest at start, moved linearly (in q, with the matching qd) to
// each of moves in turn, held for settle seconds, then held for the timed rounds.
struct Scenario {
  std::vector<hd::PanelCoordinate> elements;
  hd::Vec3 start;
  std::vector<std::pair<hd::Vec3, double>> moves;  // target, seconds
  double settle = 0.0;
};

std::vector<Target> approach_targets(const Bench& b, const Scenario& s) {
  std::vector<Target> targets;
  JointVector from = pointing_at(b.params, b.model, s.start);
  for (const auto& [tip, seconds] : s.moves) {
    const JointVector to = pointing_at(b.params, b.model, tip);
    const long n = std::lround(seconds / kDt);
    for (long k = 1; k <= n; ++k) {
      targets.push_back({from + (static_cast<double>(k) / n) * (to - from), (to - from) / seconds});
    }
    from = to;
  }
  for (long k = std::lround(s.settle / kDt); k > 0; --k)
    targets.push_back({from, JointVector::Zero()});
  return targets;
}

// scene_test's press: from 2 cm above the RTRN cap to 1 cm past its top (the fingertip's
// capsule surface), which drives the cap onto its inner stop.
Scenario press_scenario(const Bench& b, const hd::SceneModel& scene) {
  const hd::PanelParameters& p = scene.panel;
  const double r = index_tip(b.params).radius;
  const hd::Vec3 cap_top = p.rtrn_rest - hd::Vec3(0, 0, p.rtrn_half.z());
  return {{hd::kRtrn},
          cap_top - hd::Vec3(0, 0, r + 0.02),
          {{cap_top + hd::Vec3(0, 0, 0.01 - r), 0.5}},
          0.3};
}

// scene_test's push: down beside the grip's tip, 1.5 cm clear of it, then 3 cm across (+y).
Scenario joystick_scenario(const Bench& b, const hd::SceneModel& scene) {
  const hd::PanelParameters& p = scene.panel;
  const double r = index_tip(b.params).radius;
  const hd::Vec3 side = p.joy_pivot + hd::Vec3(0.06, -(p.grip_radius + r + 0.015), 0.0);
  return {{hd::kJoyX, hd::kJoyY, hd::kJoyZ, hd::kJoyRot},
          side - hd::Vec3(0, 0, 0.04),
          {{side, 0.3}, {side + hd::Vec3(0, 0.03, 0), 0.5}},
          0.2};
}

struct ContactRun {
  std::string name;
  std::vector<double> step_us, round_median;
  std::vector<he::StepStats> hold;  // every timed step
  double approach_error = 0.0;      // max |q - q_ours on its model| before the first contact
  int free_steps = 0;               // those steps
  hd::PanelVector panel = hd::PanelVector::Zero();  // at the end
  std::string warnings;
};

// The panel's kinematic gate: every shape an engine built against panel_pose at random
// coordinates within the stops: centres (m), a box's axes and a capsule's axis. The worst.
double panel_disagreement(const he::EngineOptions& options, he::HandEngine& engine,
                          std::mt19937& rng) {
  const hd::PanelParameters& p = options.scene->panel;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double worst = 0.0;
  for (int k = 0; k < kGateSamples; ++k) {
    hd::PanelVector q = hd::panel_rest(p);
    for (hd::PanelCoordinate i : options.elements) {
      q[i] = p.elements[i].lower + u(rng) * (p.elements[i].upper - p.elements[i].lower);
    }
    const hd::PanelPose pose = hd::panel_pose(p, q);
    for (int s = 0; s < hd::kPanelShapes; ++s) {
      he::Frame f;
      if (!engine.panel_shape_frame(q, static_cast<hd::PanelShape>(s), f)) continue;
      double d;
      if (pose.is_box[s]) {
        d = std::max((f.origin - pose.box[s].center).norm(),
                     (f.rotation - pose.box[s].rotation).cwiseAbs().maxCoeff());
      } else {
        const hd::Capsule& c = pose.capsule[s];
        d = std::max((f.origin - 0.5 * (c.a + c.b)).norm(),
                     (f.rotation.col(0) - (c.b - c.a).normalized()).cwiseAbs().maxCoeff());
      }
      if (!(d <= worst)) worst = d;  // NaN counts as the worst
    }
  }
  return worst;
}

// The approach for every engine, then the timed rounds of holding; each engine's approach
// against ours on the engine's own model (Bullet's lacks psi's armature) until the first
// contact of either: there they must still agree, the PD alone acting.
std::vector<ContactRun> run_contact(const Bench& b, const he::EngineOptions& options,
                                    std::vector<std::unique_ptr<he::HandEngine>>& engines,
                                    const Scenario& scenario) {
  const std::vector<Target> approach = approach_targets(b, scenario);
  const JointVector start = pointing_at(b.params, b.model, scenario.start);
  const Target hold = approach.back();
  std::vector<ContactRun> runs(engines.size());
  std::vector<std::vector<JointVector>> path(engines.size());
  std::vector<std::size_t> touched(engines.size());  // approach steps before the first contact
  JointVector q, qd;
  for (std::size_t e = 0; e < engines.size(); ++e) {
    runs[e].name = engines[e]->name();
    runs[e].step_us.reserve(static_cast<std::size_t>(b.rounds) * b.steps);
    runs[e].hold.reserve(static_cast<std::size_t>(b.rounds) * b.steps);
    engines[e]->set_state(start, JointVector::Zero());
    touched[e] = approach.size();
    for (const Target& t : approach) {
      engines[e]->step_toward(t.q, t.qd);
      if (engines[e]->last_step().contacts > 0) touched[e] = std::min(touched[e], path[e].size());
      engines[e]->get_state(q, qd);
      path[e].push_back(q);
    }
  }
  std::vector<double> round;
  round.reserve(b.steps);
  for (int r = 0; r < b.rounds; ++r) {
    for (std::size_t e = 0; e < engines.size(); ++e) {
      round.clear();
      for (int k = 0; k < b.steps; ++k) {
        const auto t0 = std::chrono::steady_clock::now();
        engines[e]->step_toward(hold.q, hold.qd);
        const auto t1 = std::chrono::steady_clock::now();
        round.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
        runs[e].hold.push_back(engines[e]->last_step());
      }
      runs[e].round_median.push_back(percentile(round, 0.5));
      runs[e].step_us.insert(runs[e].step_us.end(), round.begin(), round.end());
    }
  }
  for (std::size_t e = 0; e < engines.size(); ++e) {
    runs[e].panel = engines[e]->panel_q();
    runs[e].warnings = engines[e]->warnings();
    const auto ours =
        he::make_our_scene(options, engines[e]->reference(), hand_away(options.scene->hands[0]));
    ours->set_state(start, JointVector::Zero());
    for (std::size_t k = 0; k < touched[e]; ++k) {
      ours->step_toward(approach[k].q, approach[k].qd);
      if (ours->last_step().contacts > 0) break;
      ours->get_state(q, qd);
      runs[e].approach_error =
          std::max(runs[e].approach_error, (path[e][k] - q).cwiseAbs().maxCoeff());
      runs[e].free_steps = static_cast<int>(k) + 1;
    }
  }
  return runs;
}

// Median and largest of one statistic over the timed steps.
template <typename Get>
std::pair<double, double> spread(const std::vector<he::StepStats>& steps, Get get) {
  std::vector<double> v;
  v.reserve(steps.size());
  for (const he::StepStats& s : steps) v.push_back(get(s));
  return {percentile(v, 0.5), *std::max_element(v.begin(), v.end())};
}

std::string reading(const hd::PanelParameters& p, const Scenario& s, const hd::PanelVector& q) {
  const hd::PanelReadings r = hd::panel_readings(p, q);
  char text[160];
  if (s.elements.front() == hd::kRtrn) {
    std::snprintf(text, sizeof text, "RTRN in %.3f mm (stop %.0f mm), reading %.3f",
                  1e3 * q[hd::kRtrn], 1e3 * p.elements[hd::kRtrn].upper, r.rtrn_button);
  } else {
    std::snprintf(text, sizeof text, "joy.y %.4f rad (%.3f), x %.3f mm, z %.4f, rot %.4f",
                  q[hd::kJoyY], r.joy_y, 1e3 * q[hd::kJoyX], q[hd::kJoyZ], q[hd::kJoyRot]);
  }
  return text;
}

bool contact_case(const Bench& b, const char* name,
                  Scenario (*scenario_of)(const Bench&, const hd::SceneModel&)) {
  const hd::SceneModel scene;
  const Scenario scenario = scenario_of(b, scene);
  he::EngineOptions options;
  options.dt = kDt;
  options.colliders = true;
  options.joint_limits = true;
  options.scene = &scene;
  options.elements = scenario.elements;
  std::vector<std::unique_ptr<he::HandEngine>> engines;
  engines.push_back(he::make_our_scene(options, b.model, hand_away(scene.hands[0])));
  for (const char* solver : {"PGS", "Newton"}) {
    options.mujoco_solver = solver;
    engines.push_back(he::make_mujoco_hand(b.params, b.model, options));
  }
  options.mujoco_default_softness = true;
  engines.push_back(he::make_mujoco_hand(b.params, b.model, options));
  options.mujoco_default_softness = false;
  options.mujoco_solver = "PGS";
  options.mujoco_noslip_iterations = kNoslipIterations;
  engines.push_back(he::make_mujoco_hand(b.params, b.model, options));
  options.mujoco_noslip_iterations = 0;
  engines.push_back(he::make_bullet_hand(b.params, b.model, options));

  std::printf("\n%s\n", name);
  std::mt19937 rng(4711);
  bool ok = true;
  std::printf("  the element's shapes against panel_pose, worst over %d random states:\n   ",
              kGateSamples);
  for (std::size_t e = 1; e < engines.size(); ++e) {
    const double d = panel_disagreement(options, *engines[e], rng);
    std::printf(" %s %.1e%s", engines[e]->name().c_str(), d, e + 1 < engines.size() ? "," : "");
    ok = ok && d <= kAgreement;
  }
  std::printf("\n");
  if (!ok) {
    std::printf("  FAIL: the engines do not build the same element: no timings.\n");
    return false;
  }

  const std::vector<ContactRun> runs = run_contact(b, options, engines, scenario);
  // MuJoCo computes our implicit PD exactly: before the first contact it must follow ours.
  for (const ContactRun& r : runs) {
    if (r.name.rfind("MuJoCo", 0) == 0 && !(r.approach_error <= kAgreement)) {
      std::printf("  FAIL: %s's approach differs from ours by %.1e > %.0e\n", r.name.c_str(),
                  r.approach_error, kAgreement);
      ok = false;
    }
  }
  std::printf("  %-18s %8s %8s  %-13s  %-13s  %-15s  %-9s %4s  %-7s\n", "engine", "median", "p99",
              "ours/theirs", "round medians", "approach |Δq|", "contacts", "rows", "sweeps");
  for (std::size_t e = 0; e < runs.size(); ++e) {
    const ContactRun& r = runs[e];
    const Times t = times(r.step_us, r.round_median, runs[0].step_us, e == 0);
    const auto con = spread(r.hold, [](const he::StepStats& s) { return double(s.contacts); });
    const auto rows = spread(r.hold, [](const he::StepStats& s) { return double(s.rows); });
    const auto it =
        spread(r.hold, [](const he::StepStats& s) { return double(s.solver_iterations); });
    std::printf(
        "  %-18s %8.2f %8.2f  %-13s  %6.2f-%-6.2f  %7.1e (%4d)  %3.0f / %-3.0f %4.0f  %3.0f / "
        "%-3.0f\n",
        r.name.c_str(), t.median, t.p99, t.ratio, t.lowest_round, t.highest_round, r.approach_error,
        r.free_steps, con.first, con.second, rows.second, it.first, it.second);
  }
  std::printf("  %-18s %-15s  %-17s  %-16s  %s\n", "", "penetration mm", "residual m/s",
              "normal force N", "the element after the last step");
  for (const ContactRun& r : runs) {
    const auto pen = spread(r.hold, [](const he::StepStats& s) { return 1e3 * s.penetration; });
    const auto res = spread(r.hold, [](const he::StepStats& s) { return s.residual; });
    std::printf("  %-18s %6.3f / %-6.3f  %7.1e / %-7.1e  %6.2f -> %-6.2f  %s\n", r.name.c_str(),
                pen.first, pen.second, res.first, res.second, r.hold.front().normal_force,
                r.hold.back().normal_force, reading(scene.panel, scenario, r.panel).c_str());
    if (!r.warnings.empty())
      std::printf("    %s warnings: %s\n", r.name.c_str(), r.warnings.c_str());
  }
  return ok;
}

// What the contact cases' tables mean and how each engine is set up, with the cost of ours'
// scene when nothing touches (both hands away: two implicit-PD ABAs and every capsule tested
// against every panel shape, no rows).
void print_contact_header(const Bench& b) {
  const hd::SceneModel scene;
  const hd::SceneSettings& s = scene.settings;
  he::EngineOptions options;
  options.dt = kDt;
  options.scene = &scene;
  const JointVector right = hand_away(scene.hands[1]);
  const auto ours = he::make_our_scene(options, b.model, hand_away(scene.hands[0]));
  ours->set_state(right, JointVector::Zero());
  std::vector<double> us;
  for (int k = 0; k < 4000; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    ours->step_toward(right, JointVector::Zero());
    const auto t1 = std::chrono::steady_clock::now();
    if (k >= 1000) us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  he::EngineOptions defaults = options;
  defaults.mujoco_default_softness = true;
  std::printf(
      "\nContact cases: the right hand of scene.h's scene under its implicit PD (7) with "
      "default_gains, dt = %.0f ms,\ntoward scene_test's pointing pose (joint targets %.2f rad "
      "inside their limits) driven onto one panel element;\nall three engines built from one "
      "SceneModel (eva_glove_hand, safer_hand_controller, SceneSettings). The approach\nuntimed, "
      "then %d rounds x %d timed steps holding the target, the engines taking turns.\n"
      "approach |Δq|: max |q - q_ours| (ours on the engine's model) before the first contact of "
      "either (steps).\ncontacts, sweeps: median / max per step; rows: max; penetration (the "
      "deepest contact), residual: median / max\nper step; normal force: summed over the "
      "contacts, first -> last timed step.\n",
      kDt * 1e3, kClearOfLimits, b.rounds, b.steps);
  std::printf(
      "  ours: hand_dynamics::step on the whole scene: both hands (the left held away; with both "
      "away a step takes\n    %.2f µs) and all %d panel coordinates (the toggles and buttons at "
      "rest add their stops' rows); one MLCP\n    by PGS (<= %d sweeps to a residual of %.0e m/s, "
      "warm-started); hard rows, penetration removed at erp %.1f a\n    step, contacts from %.0f "
      "mm apart (speculative); box friction |lambda_t| <= mu/sqrt2 lambda_n on two tangents,\n    "
      "mu %.1f; PD, springs and dampers implicit; stop rows from 5 %% of the travel before a "
      "stop.\n",
      percentile(us, 0.5), hd::kPanelCoordinates, s.solver.max_sweeps, s.solver.tolerance, s.erp,
      1e3 * s.margin, s.friction);
  std::printf(
      "  MuJoCo: the right hand (the PD exactly: dt kd + dt^2 kp in the armature, the scene's "
      "torque in qfrc_applied),\n    the housing and the element; pyramidal cone (4 edges of "
      "slope mu: our square turned 45 deg), <= %d\n    iterations, tolerance %.0e on the cost's "
      "relative decrease; contacts once penetrating (margin 0); soft rows:\n    %s (dflt: "
      "MuJoCo's defaults, %s);\n    noslip: %d noslip iterations. The element's inertia as "
      "armature (the body 1e-9 kg), spring explicit\n    (stiffness, springref = -preload/k), "
      "damper implicit (Euler), stops as range; the AAH button left out (its\n    cap fixed on the "
      "grip). Residual: of MuJoCo's own regularised problem, zero at its solution however soft\n"
      "    that is (the penetration says).\n",
      s.solver.max_sweeps, s.solver.tolerance, he::mujoco_constraint_notes(options).c_str(),
      he::mujoco_constraint_notes(defaults).c_str(), kNoslipIterations);
  std::printf(
      "  Bullet: the btMultiBody hand (psi's armature missing), the element as fixed-base "
      "btMultiBody chains (the\n    twist couples with joy.y by sin(joy.z)); the PD and the "
      "springs as soft joint rows in Bullet's PGS (ours\n    exactly once converged); stops "
      "btMultiBodyJointLimitConstraint (rows once reached); contacts within %.0f mm;\n    box "
      "friction mu/sqrt2 on two fixed tangents; erp %.1f, split impulse off, articulated warm "
      "start; <= %d\n    iterations, stopping once no impulse changes by 1e-12 N s; residual as "
      "ours on its rows, by one more\n    sweep inside the timed step.\n",
      1e3 * s.margin, s.erp, s.solver.max_sweeps);
}

bool press_button(const Bench& b, const char* name) {
  return contact_case(b, name, press_scenario);
}
bool hold_joystick_deflected(const Bench& b, const char* name) {
  return contact_case(b, name, joystick_scenario);
}

struct Case {
  const char* name;
  bool (*run)(const Bench&, const char* name);  // prints its rows; false: its gate failed
  bool contact;                                 // the first one prints the contact header
};

constexpr Case kCases[] = {
    {"free motion", free_motion, false},
    {"free, colliders + limits idle", free_motion_idle_constraints, false},
    {"pressing a button", press_button, true},
    {"holding the joystick deflected", hold_joystick_deflected, true},
};

// ---------------------------------------------------------------------------------------------

int run(int argc, char** argv) {
  const hd::HandParameters& p = hd::eva_glove_hand();
  Bench b{p, hd::build_hand(p, hd::Side::right)};
  bool check_only = false;
  int positional = 0;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--check") == 0) {
      check_only = true;
    } else if (positional == 0) {
      b.steps = std::max(1, std::atoi(argv[i]));
      ++positional;
    } else {
      b.rounds = std::max(1, std::atoi(argv[i]));
    }
  }

  std::printf("%s; %s\n", he::mujoco_version().c_str(), he::bullet_version().c_str());
  for (const std::string& note : he::bullet_model_notes(b.model)) {
    std::printf("Bullet model: %s\n", note.c_str());
  }
  if (!gate(p, 200)) {
    std::printf("The engines do not simulate the same hand: no timings.\n");
    return 1;
  }
  std::printf("Gate passed (tolerance %.0e).\n", kAgreement);
  if (check_only) return 0;

  std::printf(
      "\nRight hand, dt = %.0f ms, PD (7) toward a moving target; %d warm-up steps, %d rounds x "
      "%d timed steps per engine.\nµs per step; ours/theirs of median and p99 (< 1: ours "
      "faster); path |Δq| = max |q - q_ours| over the run\n(ours on the engine's model) / max "
      "|q - q(0)|; most per step: contacts, constraint rows, solver iterations.\n",
      kDt * 1e3, b.warmup, b.rounds, b.steps);
  std::printf("%-31s %-7s %8s %8s  %-13s  %-13s  %-16s  %s\n", "case", "engine", "median", "p99",
              "ours/theirs", "round medians", "path |Δq| / q", "con row it");
  bool ok = true, headed = false;
  for (const Case& c : kCases) {
    if (c.contact && !headed) print_contact_header(b);
    headed = headed || c.contact;
    ok = c.run(b, c.name) && ok;
  }
  return ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hand_engines_bench: %s\n", e.what());
    return 2;
  }
}
