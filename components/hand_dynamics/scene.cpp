#include "scene.h"

#include <algorithm>
#include <cmath>

#include "articulated_body.h"
#include "crba.h"
#include "delassus.h"
#include "semi_implicit_euler.h"
#include "substeps.h"

namespace lifeline::hand_dynamics {
namespace {

constexpr int kContactRow = 0, kLimitRow = 1, kStopRow = 2;

// An orthonormal tangent pair for a unit normal (the same for the same normal, so friction
// impulses warm-start along the same directions).
void tangents(const Vec3& n, Vec3& t1, Vec3& t2) {
  const Vec3 helper = std::abs(n.x()) < 0.8 ? Vec3::UnitX() : Vec3::UnitY();
  t1 = n.cross(helper).normalized();
  t2 = n.cross(t1);
}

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

struct Rows {
  const SceneModel& model;
  SceneData& data;
  int n = 0;

  bool full(int more) const { return n + more > kMaxConstraintRows; }

  int add(const RowKey& key, int hand, double bias) {
    const int r = n++;
    data.row_key[r] = key;
    data.row_hand[r] = hand;
    data.hand_jacobian.row(r).setZero();
    data.panel_jacobian.row(r).setZero();
    data.bias[r] = bias;
    data.problem.bounds[r] = RowBounds{};
    return r;
  }
};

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

void step(const SceneModel& model, SceneData& data) {
  const SceneSettings& s = model.settings;
  const double dt = s.dt;

  // 1. The hands' free velocities (3) under implicit PD (7).
  std::array<JointVector, 2> free_velocity;
  for (int h = 0; h < 2; ++h) {
    HandData& d = data.hands[h];
    const HandGains& g = model.gains[h];
    d.implicit_diagonal = dt * g.damping + dt * dt * g.stiffness;
    const JointVector tau = -g.stiffness.cwiseProduct(d.q - data.q_desired[h]) -
                            g.damping.cwiseProduct(d.qd - data.qd_desired[h]) -
                            dt * g.stiffness.cwiseProduct(d.qd);
    forward_dynamics(model.hands[h], d, tau);  // (2), and the articulated inertias
    free_velocity[h] = d.qd + dt * d.qdd;      // (3)
  }

  // 2. The panel's, implicit in its springs and dampers.
  PanelVector panel_mass, panel_free;
  {
    const PanelVector f = panel_forces(model.panel, data.panel_q, data.panel_qd);
    const PanelVector k = panel_stiffness(model.panel, data.panel_q);
    for (int i = 0; i < kPanelCoordinates; ++i) {
      const ElementParameters& e = model.panel.elements[i];
      panel_mass[i] = e.inertia + dt * e.damping + dt * dt * k[i];
      panel_free[i] = data.panel_qd[i] + dt * (f[i] - dt * k[i] * data.panel_qd[i]) / panel_mass[i];
    }
  }

  // 3, 4. Contacts, limits and stops as rows.
  Rows rows{model, data};
  const PanelPose pose = panel_pose(model.panel, data.panel_q);
  std::array<Sphere, kPanelShapes> shape_bounds;
  for (int sh = 0; sh < kPanelShapes; ++sh)
    shape_bounds[sh] =
        pose.is_box[sh] ? bounding_sphere(pose.box[sh]) : bounding_sphere(pose.capsule[sh]);
  data.contacts = 0;
  data.max_penetration = 0.0;
  for (int h = 0; h < 2; ++h) {
    const HandModel& hm = model.hands[h];
    const HandData& hd = data.hands[h];
    for (int c = 0; c < kHandCapsules; ++c) {
      const Capsule capsule = hand_capsule(model, data, h, c);
      const Sphere bounds = bounding_sphere(capsule);
      for (int sh = 0; sh < kPanelShapes; ++sh) {
        if (!may_touch(bounds, shape_bounds[sh], s.margin)) continue;
        ContactPoint points[kMaxPairContacts];
        const int found = pose.is_box[sh] ? collide(capsule, pose.box[sh], s.margin, points)
                                          : collide(capsule, pose.capsule[sh], s.margin, points);
        for (int k = 0; k < found && !rows.full(3); ++k) {
          const ContactPoint& p = points[k];
          ++data.contacts;
          data.max_penetration = std::max(data.max_penetration, p.depth);
          Vec3 t1, t2;
          tangents(p.normal, t1, t2);
          const double normal_bias = (p.depth > 0.0 ? -s.erp * p.depth : -p.depth) / dt;
          const Eigen::Matrix<double, 3, kPanelCoordinates> moves =
              panel_point_jacobian(model.panel, pose, static_cast<PanelShape>(sh), p.point);
          const Vec3 directions[3] = {p.normal, t1, t2};
          const int normal = rows.n;
          for (int r = 0; r < 3; ++r) {
            const int row =
                rows.add({kContactRow, h, c, sh, 2 * k + 100 * r}, h, r == 0 ? normal_bias : 0.0);
            data.hand_jacobian.row(row) =
                point_jacobian_row(hm, hd, model.capsules[c].body, p.point, directions[r])
                    .transpose();
            // The obstacle's point moves with the panel: relative velocity hand - obstacle.
            data.panel_jacobian.row(row) = -(directions[r].transpose() * moves);
            if (r > 0) {
              // Box friction inscribed in the cone: |lambda_t| <= mu / sqrt 2 lambda_n.
              data.problem.bounds[row].friction_normal = normal;
              data.problem.bounds[row].friction_coefficient = s.friction / std::sqrt(2.0);
            }
          }
        }
      }
    }
    // The hand's joint limits near or about to be passed.
    for (int j = 0; j < kDof && !rows.full(1); ++j) {
      const Body& b = hm.body(j);
      const double q = hd.q[j], ahead = q + dt * free_velocity[h][j];
      if (hm.has_lower_limit(j) && std::min(q, ahead) < b.lower_limit + s.limit_margin) {
        const int row = rows.add({kLimitRow, h, j, 0, 0}, h,
                                 limit_bias(q - b.lower_limit, s.limit_correction, dt));
        data.hand_jacobian(row, j) = 1.0;
      } else if (hm.has_upper_limit(j) && std::max(q, ahead) > b.upper_limit - s.limit_margin) {
        const int row = rows.add({kLimitRow, h, j, 1, 0}, h,
                                 limit_bias(b.upper_limit - q, s.limit_correction, dt));
        data.hand_jacobian(row, j) = -1.0;
      }
    }
  }
  // The elements' stops.
  for (int i = 0; i < kPanelCoordinates && !rows.full(2); ++i) {
    const ElementParameters& e = model.panel.elements[i];
    const double q = data.panel_q[i], ahead = q + dt * panel_free[i];
    const double margin = 0.05 * (e.upper - e.lower);
    if (std::min(q, ahead) < e.lower + margin) {
      const int row =
          rows.add({kStopRow, -1, i, 0, 0}, -1, limit_bias(q - e.lower, s.limit_correction, dt));
      data.panel_jacobian(row, i) = 1.0;
    }
    if (std::max(q, ahead) > e.upper - margin) {
      const int row =
          rows.add({kStopRow, -1, i, 1, 0}, -1, limit_bias(e.upper - q, s.limit_correction, dt));
      data.panel_jacobian(row, i) = -1.0;
    }
  }
  const int n = rows.n;
  data.rows = n;

  // The responses: (M + D)^-1 J^T per hand row by test forces, the panel's diagonal.
  for (int r = 0; r < n; ++r)
    if (data.row_hand[r] >= 0)
      data.hand_response.col(r) =
          inverse_mass_times(model.hands[data.row_hand[r]], data.hands[data.row_hand[r]],
                             data.hand_jacobian.row(r).transpose());

  // (4): A and b.
  MixedLcp& lcp = data.problem;
  lcp.A.resize(n, n);
  lcp.b.resize(n);
  for (int i = 0; i < n; ++i) {
    const int hi = data.row_hand[i];
    double b = data.bias[i] + data.panel_jacobian.row(i).dot(panel_free.transpose());
    if (hi >= 0) b += data.hand_jacobian.row(i).dot(free_velocity[hi].transpose());
    lcp.b[i] = b;
    for (int j = i; j < n; ++j) {
      double a = 0.0;
      if (hi >= 0 && data.row_hand[j] == hi)
        a += data.hand_jacobian.row(i).dot(data.hand_response.col(j).transpose());
      for (int k = 0; k < kPanelCoordinates; ++k)
        a += data.panel_jacobian(i, k) * data.panel_jacobian(j, k) / panel_mass[k];
      lcp.A(i, j) = lcp.A(j, i) = a;
    }
  }

  // 5. Warm start from the same rows of the last step, then PGS.
  data.impulse.setZero(n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < data.last_rows; ++j)
      if (data.last_key[j] == data.row_key[i]) {
        data.impulse[i] = data.last_impulse[j];
        break;
      }
  if (n > 0) {
    const PgsResult result = projected_gauss_seidel(lcp, data.impulse, s.solver);
    data.iterations = result.sweeps;
    data.residual = result.residual;
  } else {
    data.iterations = 0;
    data.residual = 0.0;
  }
  for (int i = 0; i < n; ++i) {
    data.last_key[i] = data.row_key[i];
    data.last_impulse[i] = data.impulse[i];
  }
  data.last_rows = n;

  // 6. (5) and (6).
  for (int h = 0; h < 2; ++h) data.hands[h].qd = free_velocity[h];
  data.panel_qd = panel_free;
  for (int r = 0; r < n; ++r) {
    const double lambda = data.impulse[r];
    if (lambda == 0.0) continue;
    if (data.row_hand[r] >= 0)
      data.hands[data.row_hand[r]].qd += lambda * data.hand_response.col(r);
    for (int k = 0; k < kPanelCoordinates; ++k)
      data.panel_qd[k] += lambda * data.panel_jacobian(r, k) / panel_mass[k];
  }
  for (int h = 0; h < 2; ++h) {
    data.hands[h].q += dt * data.hands[h].qd;
    forward_kinematics(model.hands[h], data.hands[h]);
  }
  data.panel_q += dt * data.panel_qd;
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
