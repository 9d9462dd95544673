#include "scene.h"

#include <algorithm>
#include <cmath>

#include "articulated_body.h"
#include "crba.h"
#include "substeps.h"

namespace lifeline::hand_dynamics {
namespace {

// Bounding spheres, so that the narrow phase runs only for pairs that may touch: most of the
// 34 capsules x 6 shapes are far apart in every step.
struct Sphere {
  Vec3 centre;
  double radius;
};
Sphere bounding_sphere(const Capsule& c) {
  return {0.5 * (c.a + c.b), 0.5 * (c.b - c.a).norm() + c.radius};
}
Sphere bounding_sphere(const Box& b) {
  return {b.center, b.half.norm()};
}
bool may_touch(const Sphere& x, const Sphere& y, double margin) {
  const double reach = x.radius + y.radius + margin;
  return (x.centre - y.centre).squaredNorm() <= reach * reach;
}

}  // namespace

HandGains default_gains(const HandModel& model) {
  HandGains g;
  const JointMatrix m = mass_matrix(model, JointVector::Zero());
  g.stiffness = world::tracking_stiffness();
  for (int i = 0; i < kDof; ++i) g.damping[i] = 2.0 * std::sqrt(g.stiffness[i] * m(i, i));
  return g;
}

SceneModel::SceneModel()
    : hands{make_hand(Side::left), make_hand(Side::right)},
      gains{default_gains(hands[0]), default_gains(hands[1])},
      capsules(hand_capsules(eva_glove_hand())),
      panel(safer_hand_controller()) {}

Capsule hand_capsule(const SceneModel& model, const SceneData& data, int hand, int c) {
  const HandCapsule& hc = model.capsules[c];
  const HandData& d = data.hands[hand];
  return {body_point(d, hc.body, hc.a), body_point(d, hc.body, hc.b), hc.radius};
}

void reset(const SceneModel& model, SceneData& data) {
  for (int h = 0; h < 2; ++h) {
    data.hands[h].q = data.q_desired[h];
    data.hands[h].qd.setZero();
    data.hands[h].implicit_diagonal.setZero();
    forward_kinematics(model.hands[h], data.hands[h]);
  }
  data.panel_q = panel_rest(model.panel);
  data.panel_qd.setZero();
  data.last_rows = 0;
  data.contacts = data.rows = data.iterations = 0;
  data.residual = data.max_penetration = 0.0;
}

namespace {

// (7), (3): the hands' velocities without the constraints under the implicit PD, and the
// panel's elements', implicit in their springs and dampers.
void free_motion(const SceneModel& model, SceneData& data) {
  const double dt = model.settings.dt;
  Velocities& v = data.velocities;
  for (int h = 0; h < 2; ++h) {
    HandData& d = data.hands[h];
    const HandGains& g = model.gains[h];
    d.implicit_diagonal = dt * g.damping + dt * dt * g.stiffness;
    const JointVector tau = -g.stiffness.cwiseProduct(d.q - data.q_desired[h]) -
                            g.damping.cwiseProduct(d.qd - data.qd_desired[h]) -
                            dt * g.stiffness.cwiseProduct(d.qd);
    forward_dynamics(model.hands[h], d, tau);  // (2), and the articulated inertias
    v.hands[h] = d.qd + dt * d.qdd;            // (3)
  }
  const PanelVector f = panel_forces(model.panel, data.panel_q, data.panel_qd);
  const PanelVector k = panel_stiffness(model.panel, data.panel_q);
  for (int i = 0; i < kPanelCoordinates; ++i) {
    const ElementParameters& e = model.panel.elements[i];
    v.panel_inertia[i] = e.inertia + dt * e.damping + dt * dt * k[i];
    v.panel[i] = data.panel_qd[i] + dt * (f[i] - dt * k[i] * data.panel_qd[i]) / v.panel_inertia[i];
  }
}

// Every capsule of each hand against every shape of the panel, in that order; a hand's first
// kMaxHandContacts contacts are kept.
void find_contacts(const SceneModel& model, SceneData& data) {
  const double margin = model.settings.margin;
  data.pose = panel_pose(model.panel, data.panel_q);
  const PanelPose& pose = data.pose;
  std::array<Sphere, kPanelShapes> shape_bounds;
  for (int sh = 0; sh < kPanelShapes; ++sh)
    shape_bounds[sh] =
        pose.is_box[sh] ? bounding_sphere(pose.box[sh]) : bounding_sphere(pose.capsule[sh]);
  for (int h = 0; h < 2; ++h) {
    int& n = data.found_count[h];
    n = 0;
    for (int c = 0; c < kHandCapsules && n < kMaxHandContacts; ++c) {
      const Capsule capsule = hand_capsule(model, data, h, c);
      const Sphere bounds = bounding_sphere(capsule);
      for (int sh = 0; sh < kPanelShapes && n < kMaxHandContacts; ++sh) {
        if (!may_touch(bounds, shape_bounds[sh], margin)) continue;
        ContactPoint points[kMaxPairContacts];
        const int found = pose.is_box[sh] ? collide(capsule, pose.box[sh], margin, points)
                                          : collide(capsule, pose.capsule[sh], margin, points);
        for (int k = 0; k < found && n < kMaxHandContacts; ++k)
          data.found[h][n++] = {c, sh, k, points[k]};
      }
    }
  }
}

// A found contact's rows: the hand's body against the panel shape, which moves with the panel.
void add_contact_rows(const SceneModel& model, SceneData& data, int h, const FoundContact& f) {
  const SceneSettings& s = model.settings;
  const ContactPoint& p = f.at;
  ++data.contacts;
  data.max_penetration = std::max(data.max_penetration, p.depth);
  const double normal_bias = (p.depth > 0.0 ? -s.erp * p.depth : -p.depth) / s.dt;
  const ObstacleJacobian moves =
      panel_point_jacobian(model.panel, data.pose, static_cast<PanelShape>(f.shape), p.point);
  add_contact(data.constraints,
              {ConstraintKind::contact_normal, h, f.capsule, f.shape, 3 * f.point}, model.hands[h],
              data.hands[h], {model.capsules[f.capsule].body, p.point, p.normal, normal_bias},
              s.friction, &moves);
}

// The elements' stops near or about to be passed, at 5 % of their travel.
void add_panel_stops(const SceneModel& model, SceneData& data) {
  const SceneSettings& s = model.settings;
  ConstraintRows& rows = data.constraints;
  for (int i = 0; i < kPanelCoordinates && !rows.full(2); ++i) {
    const ElementParameters& e = model.panel.elements[i];
    const double q = data.panel_q[i], ahead = q + s.dt * data.velocities.panel[i];
    const double margin = 0.05 * (e.upper - e.lower);
    if (std::min(q, ahead) < e.lower + margin) {
      const int row = rows.add({ConstraintKind::panel_lower_stop, -1, i, 0, 0},
                               limit_bias(q - e.lower, s.limit_correction, s.dt));
      rows.panel_jacobian(row, i) = 1.0;
    }
    if (std::max(q, ahead) > e.upper - margin) {
      const int row = rows.add({ConstraintKind::panel_upper_stop, -1, i, 0, 0},
                               limit_bias(e.upper - q, s.limit_correction, s.dt));
      rows.panel_jacobian(row, i) = -1.0;
    }
  }
}

// The rows of (4): each hand's contacts (while three more rows fit) and joint limits, then the
// elements' stops.
void build_rows(const SceneModel& model, SceneData& data) {
  const SceneSettings& s = model.settings;
  ConstraintRows& rows = data.constraints;
  rows.clear();
  data.contacts = 0;
  data.max_penetration = 0.0;
  for (int h = 0; h < 2; ++h) {
    for (int k = 0; k < data.found_count[h] && !rows.full(3); ++k)
      add_contact_rows(model, data, h, data.found[h][k]);
    add_joint_limits(rows, h, model.hands[h], data.hands[h], data.velocities.hands[h],
                     {s.limit_margin, s.limit_correction, s.dt});
  }
  add_panel_stops(model, data);
  data.rows = rows.count;
}

// PGS for (4), warm-started from the last step's impulses of the same rows, which it then
// remembers.
void solve(const SceneModel& model, SceneData& data) {
  ConstraintRows& rows = data.constraints;
  const int n = rows.count;
  rows.impulse.setZero(n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < data.last_rows; ++j)
      if (data.last_key[j] == rows.key[i]) {
        rows.impulse[i] = data.last_impulse[j];
        break;
      }
  if (n > 0) {
    const PgsResult result =
        projected_gauss_seidel(rows.problem, rows.impulse, model.settings.solver);
    data.iterations = result.sweeps;
    data.residual = result.residual;
  } else {
    data.iterations = 0;
    data.residual = 0.0;
  }
  for (int i = 0; i < n; ++i) {
    data.last_key[i] = rows.key[i];
    data.last_impulse[i] = rows.impulse[i];
  }
  data.last_rows = n;
}

// (5) and (6): the impulses' velocities, then the positions.
void integrate(const SceneModel& model, SceneData& data) {
  const double dt = model.settings.dt;
  apply_impulses(data.constraints, data.velocities);
  for (int h = 0; h < 2; ++h) {
    HandData& d = data.hands[h];
    d.qd = data.velocities.hands[h];
    d.q += dt * d.qd;
    forward_kinematics(model.hands[h], d);
  }
  data.panel_qd = data.velocities.panel;
  data.panel_q += dt * data.panel_qd;
}

}  // namespace

void step(const SceneModel& model, SceneData& data) {
  free_motion(model, data);
  find_contacts(model, data);
  build_rows(model, data);
  assemble_delassus(model.hands, data.hands, data.velocities, data.constraints);
  solve(model, data);
  integrate(model, data);
}

bool advance(const SceneModel& model, SceneData& data, double h) {
  const sdk::Substeps n = sdk::whole_substeps(h, model.settings.dt);
  if (n.count == 0) return false;
  const std::array<JointVector, 2> start = data.q_desired;
  sdk::for_each_substep(n, [&](std::int64_t k, double dt) {
    for (int hand = 0; hand < 2; ++hand)
      data.q_desired[hand] =
          start[hand] + (static_cast<double>(k + 1) * dt) * data.qd_desired[hand];
    step(model, data);
  });
  data.q_desired = start;
  return true;
}

}  // namespace lifeline::hand_dynamics
