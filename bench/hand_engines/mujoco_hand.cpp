// The hand in MuJoCo 2.2.2: an MJCF string generated from the same HandModel as ours, loaded
// from an in-memory VFS. What keeps it the same model: docs/hands.md, "The hand in MuJoCo".
#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "hand_engine.h"

namespace lifeline::hand_engines {
namespace {

std::string num(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

std::string vec(const hd::Vec3& v) {
  return num(v.x()) + " " + num(v.y()) + " " + num(v.z());
}

bool massless(const hd::Body& b) {
  return b.mass == 0.0 && b.inertia_about_com.isZero(0.0);
}

bool identity(const hd::SpatialTransform& x) {
  return x.rotation == hd::Mat3::Identity() && x.origin.isZero(0.0);
}

// Children of body i (kTorso for the roots), in index order: MuJoCo numbers dofs depth-first,
// which is the ICD order for our tree.
std::vector<int> children(const hd::HandModel& model, int i) {
  std::vector<int> c;
  for (int j = 0; j < hd::kDof; ++j) {
    if (model.parent(j) == i) c.push_back(j);
  }
  return c;
}

// Body i folds into its parent's MuJoCo body when the parent is massless, has only this child
// and i sits at the parent's frame: then the joints compose exactly as MuJoCo's joints in one
// body do.
bool folds_into_parent(const hd::HandModel& model, int i) {
  const int parent = model.parent(i);
  return parent != hd::kTorso && massless(model.body(parent)) &&
         children(model, parent).size() == 1 && identity(model.body(i).placement);
}

// armature_added: the implicit PD's dt kd + dt^2 kp in the contact cases, else 0.
std::string joint_xml(const hd::HandModel& model, int i, bool with_limits, double armature_added) {
  const hd::Body& b = model.body(i);
  std::string xml = std::string("<joint name=\"") + b.name + "\" type=\"" +
                    (b.joint == hd::JointType::prismatic ? "slide" : "hinge") +
                    "\" pos=\"0 0 0\" axis=\"" + vec(b.axis) + "\" armature=\"" +
                    num(b.armature + armature_added) + "\" damping=\"0\"";
  const bool lower = model.has_lower_limit(i), upper = model.has_upper_limit(i);
  if (lower != upper) {
    throw std::invalid_argument(std::string("MuJoCo: joint ") + b.name +
                                " has a one-sided limit, which MJCF cannot express");
  }
  if (with_limits && lower) {
    xml += " limited=\"true\" range=\"" + num(b.lower_limit) + " " + num(b.upper_limit) + "\"";
  } else {
    xml += " limited=\"false\"";
  }
  return xml + "/>";
}

std::string inertial_xml(const hd::Body& b) {
  const hd::Mat3& I = b.inertia_about_com;
  std::string xml = "<inertial pos=\"" + vec(b.com) + "\" mass=\"" + num(b.mass) + "\" ";
  // diaginertia when diagonal: fullinertia goes through MuJoCo's eigen-decomposition.
  if (I.isDiagonal(0.0)) {
    xml += "diaginertia=\"" + vec(I.diagonal()) + "\"";
  } else {
    xml += "fullinertia=\"" + num(I(0, 0)) + " " + num(I(1, 1)) + " " + num(I(2, 2)) + " " +
           num(I(0, 1)) + " " + num(I(0, 2)) + " " + num(I(1, 2)) + "\"";
  }
  return xml + "/>";
}

// Hand geoms collide with the panel only: contype 1, conaffinity 0, so two hand geoms never
// pair ((1 & 0) | (1 & 0) = 0); the panel's geoms get conaffinity 1.
std::string geom_xml(const Collider& c) {
  if (c.shape == Collider::Shape::box) {
    return "<geom type=\"box\" pos=\"" + vec(c.centre) + "\" size=\"" + vec(c.half_extents) +
           "\" contype=\"1\" conaffinity=\"0\"/>";
  }
  const hd::Vec3 half(c.half_length, 0.0, 0.0);
  return "<geom type=\"capsule\" fromto=\"" + vec(c.centre - half) + " " + vec(c.centre + half) +
         "\" size=\"" + num(c.radius) + "\" contype=\"1\" conaffinity=\"0\"/>";
}

struct HandXml {
  const hd::HandModel& model;
  std::vector<Collider> colliders;
  bool with_limits;
  hd::JointVector armature_added;
};

void body_xml(const HandXml& hand, int head, std::string& xml) {
  const hd::HandModel& model = hand.model;
  std::vector<int> chain{head};
  for (;;) {
    const std::vector<int> next = children(model, chain.back());
    if (next.size() != 1 || !folds_into_parent(model, next.front())) break;
    chain.push_back(next.front());
  }
  const hd::Body& tail = model.body(chain.back());
  const hd::SpatialTransform& x = model.body(head).placement;
  // placement.rotation maps parent to body coordinates; MJCF's quat is the body's orientation
  // in the parent, its transpose.
  const Eigen::Quaterniond quat(hd::Mat3(x.rotation.transpose()));
  xml += std::string("<body name=\"") + tail.name + "\" pos=\"" + vec(x.origin) + "\" quat=\"" +
         num(quat.w()) + " " + vec(quat.vec()) + "\">\n";
  for (int j : chain) xml += joint_xml(model, j, hand.with_limits, hand.armature_added[j]) + "\n";
  if (!massless(tail)) xml += inertial_xml(tail) + "\n";
  for (const Collider& c : hand.colliders) {
    if (c.body == chain.back()) xml += geom_xml(c) + "\n";
  }
  for (int child : children(model, chain.back())) body_xml(hand, child, xml);
  xml += "</body>\n";
}

// The scene's implicit PD on the right hand: dt kd + dt^2 kp, what scene.cpp adds to d_i.
hd::JointVector implicit_pd_diagonal(const EngineOptions& options) {
  const hd::HandGains& g = options.scene->gains[1];
  return options.dt * g.damping + options.dt * options.dt * g.stiffness;
}

struct Softness {
  std::array<mjtNum, 2> solref;
  std::array<mjtNum, 5> solimp;
};

// The contacts' and limits' softness in the contact cases. MuJoCo's defaults, or its stiffest
// recommended time constant (2 dt, critically damped) with the impedance raised to 0.99: our
// rows are hard (Baumgarte erp 0.2, a time constant of 5 dt), and with the defaults the 5 g
// RTRN cap, pressed, sinks millimetres past its stop and the fingertip millimetres into it (a
// constraint's stiffness scales with the mass it acts on).
Softness softness(const EngineOptions& options) {
  Softness s;
  mj_defaultSolRefImp(s.solref.data(), s.solimp.data());
  if (!options.mujoco_default_softness) {
    s.solref = {2.0 * options.dt, 1.0};
    s.solimp[0] = s.solimp[1] = 0.99;
  }
  return s;
}

std::string softness_xml(const char* ref, const char* imp, const Softness& s) {
  return std::string(" ") + ref + "=\"" + num(s.solref[0]) + " " + num(s.solref[1]) + "\" " + imp +
         "=\"" + num(s.solimp[0]) + " " + num(s.solimp[1]) + " " + num(s.solimp[2]) + "\"";
}

// The panel's shapes as MuJoCo names them (the housing a world geom, the others in their
// element's body).
std::string shape_name(int s) {
  return "panel_shape" + std::to_string(s);
}

std::string panel_geom_xml(int s, const hd::PanelPose& rest, const Frame& body) {
  // In the body's frame, from the shape's pose at rest in CCS.
  const hd::Mat3 to_body = body.rotation.transpose();
  std::string xml = "<geom name=\"" + shape_name(s) + "\" contype=\"0\" conaffinity=\"1\" ";
  if (rest.is_box[s]) {
    const hd::Box& b = rest.box[s];
    const Eigen::Quaterniond quat(hd::Mat3(to_body * b.rotation));
    xml += "type=\"box\" pos=\"" + vec(to_body * (b.center - body.origin)) + "\" quat=\"" +
           num(quat.w()) + " " + vec(quat.vec()) + "\" size=\"" + vec(b.half) + "\"";
  } else {
    const hd::Capsule& c = rest.capsule[s];
    xml += "type=\"capsule\" fromto=\"" + vec(to_body * (c.a - body.origin)) + " " +
           vec(to_body * (c.b - body.origin)) + "\" size=\"" + num(c.radius) + "\"";
  }
  return xml + "/>\n";
}

// An element's joint: its inertia as armature, spring, preload (as springref), damper, stops.
std::string element_joint_xml(const hd::PanelParameters& p, hd::PanelCoordinate i, bool slide,
                              const hd::Vec3& axis) {
  const hd::ElementParameters& e = p.elements[i];
  if (e.detent) throw std::invalid_argument(std::string("MuJoCo: no detent for ") + e.name);
  return std::string("<joint name=\"") + e.name + "\" type=\"" + (slide ? "slide" : "hinge") +
         "\" pos=\"0 0 0\" axis=\"" + vec(axis) + "\" armature=\"" + num(e.inertia) +
         "\" stiffness=\"" + num(e.stiffness) + "\" springref=\"" + num(-e.preload / e.stiffness) +
         "\" damping=\"" + num(e.damping) + "\" limited=\"true\" range=\"" + num(e.lower) + " " +
         num(e.upper) + "\"/>\n";
}

bool has(const std::vector<hd::PanelCoordinate>& elements, hd::PanelCoordinate i) {
  return std::find(elements.begin(), elements.end(), i) != elements.end();
}

// The housing and the listed elements, all from the pose panel.cpp gives them at rest and the
// directions its point Jacobian gives their coordinates (nothing restated): the RTRN cap one
// slide; the joystick one body with its four joints in world/panel.h's chain order (MuJoCo composes
// a body's joints in the moving frame, as panel_pose composes the turns), carrying the grip
// and the AAH cap fixed on it (the AAH button itself is left out: no finger reaches it).
std::string panel_mjcf(const hd::PanelParameters& p, const std::vector<hd::PanelCoordinate>& els) {
  const hd::PanelPose rest = hd::panel_pose(p, hd::panel_rest(p));
  const std::string tiny =
      "<inertial pos=\"0 0 0\" mass=\"1e-9\" diaginertia=\"1e-12 1e-12 1e-12\"/>\n";
  std::string xml = panel_geom_xml(hd::kHousing, rest, Frame{});
  if (has(els, hd::kRtrn)) {
    const Frame body{hd::Mat3::Identity(), rest.box[hd::kRtrnCap].center};
    const auto j = hd::panel_point_jacobian(p, rest, hd::kRtrnCap, body.origin);
    xml += "<body name=\"rtrn\" pos=\"" + vec(body.origin) + "\">\n" +
           element_joint_xml(p, hd::kRtrn, true, j.col(hd::kRtrn)) + tiny +
           panel_geom_xml(hd::kRtrnCap, rest, body) + "</body>\n";
  }
  if (has(els, hd::kJoyX)) {
    if (!has(els, hd::kJoyY) || !has(els, hd::kJoyZ) || !has(els, hd::kJoyRot)) {
      throw std::invalid_argument("MuJoCo: the joystick needs all four of its coordinates");
    }
    const Frame body{rest.grip_rotation, rest.grip_origin};
    const Eigen::Quaterniond quat(body.rotation);
    const auto j = hd::panel_point_jacobian(p, rest, hd::kGrip, body.origin);
    xml += "<body name=\"joystick\" pos=\"" + vec(body.origin) + "\" quat=\"" + num(quat.w()) +
           " " + vec(quat.vec()) + "\">\n" +
           element_joint_xml(p, hd::kJoyX, true, body.rotation.transpose() * j.col(hd::kJoyX));
    for (int k = 0; k < 3; ++k) {
      xml += element_joint_xml(p, static_cast<hd::PanelCoordinate>(hd::kJoyY + k), false,
                               body.rotation.transpose() * rest.turn_axes[k]);
    }
    xml += tiny + panel_geom_xml(hd::kGrip, rest, body) + panel_geom_xml(hd::kAahCap, rest, body) +
           "</body>\n";
  }
  return xml;
}

std::string hand_mjcf(const hd::HandParameters& p, const hd::HandModel& model,
                      const EngineOptions& options) {
  HandXml hand{model, {}, options.joint_limits, hd::JointVector::Zero()};
  if (options.colliders) {
    hand.colliders = options.scene ? scene_colliders(*options.scene) : hand_colliders(p, model);
  }
  std::string xml =
      "<mujoco model=\"lifeline_hand\">\n"
      "<compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
      "<option timestep=\"" +
      num(options.dt) + "\" gravity=\"0 0 0\" integrator=\"Euler\"";
  if (options.scene) {
    const hd::SceneSettings& s = options.scene->settings;
    hand.armature_added = implicit_pd_diagonal(options);
    xml += " cone=\"pyramidal\" solver=\"" + options.mujoco_solver + "\" iterations=\"" +
           std::to_string(s.solver.max_sweeps) + "\" tolerance=\"" + num(s.solver.tolerance) +
           "\" jacobian=\"dense\" noslip_iterations=\"" +
           std::to_string(options.mujoco_noslip_iterations) +
           "\"/>\n<default>\n<geom condim=\"3\" friction=\"" + num(s.friction) + " 0 0\"" +
           softness_xml("solref", "solimp", softness(options)) + "/>\n<joint" +
           softness_xml("solreflimit", "solimplimit", softness(options)) + "/>\n</default>\n";
  } else {
    xml += "/>\n";
  }
  xml += "<worldbody>\n";
  for (int root : children(model, hd::kTorso)) body_xml(hand, root, xml);
  if (options.scene) xml += panel_mjcf(options.scene->panel, options.elements);
  return xml + "</worldbody>\n</mujoco>\n";
}

class MujocoHand final : public HandEngine {
 public:
  MujocoHand(const hd::HandParameters& p, const hd::HandModel& model, const EngineOptions& options)
      : reference_(model), options_(options) {
    const std::string xml = hand_mjcf(p, model, options);
    // mjVFS holds 2000 file names of 1000 bytes: too big for the stack.
    auto vfs = std::make_unique<mjVFS>();
    mj_defaultVFS(vfs.get());
    const char* file = "lifeline_hand.xml";
    if (mj_makeEmptyFileVFS(vfs.get(), file, static_cast<int>(xml.size())) != 0) {
      throw std::runtime_error("MuJoCo: mj_makeEmptyFileVFS failed");
    }
    std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), file)], xml.data(), xml.size());
    char error[1000] = "";
    m_ = mj_loadXML(file, vfs.get(), error, sizeof error);
    mj_deleteVFS(vfs.get());
    if (!m_) throw std::runtime_error(std::string("MuJoCo: mj_loadXML: ") + error + "\n" + xml);
    d_ = mj_makeData(m_);
    if (!d_) throw std::runtime_error("MuJoCo: mj_makeData failed");
    m_->opt.disableflags =
        (options.colliders ? 0 : mjDSBL_CONTACT) | (options.joint_limits ? 0 : mjDSBL_LIMIT);
    for (int i = 0; i < hd::kDof; ++i) {
      const int j = mj_name2id(m_, mjOBJ_JOINT, model.body(i).name);
      if (j < 0) throw std::runtime_error(std::string("MuJoCo: no joint ") + model.body(i).name);
      joint_[i] = j;
      qpos_[i] = m_->jnt_qposadr[j];
      dof_[i] = m_->jnt_dofadr[j];
      // The MuJoCo body that carries joint i is body i's frame only when i is its last joint.
      const int b = m_->jnt_bodyid[j];
      body_[i] = (m_->body_jntadr[b] + m_->body_jntnum[b] - 1 == j) ? b : -1;
      // The limits went through the text too: they must come back bit for bit.
      const hd::Body& body = model.body(i);
      if (m_->jnt_limited[j] && (m_->jnt_range[2 * j] != body.lower_limit ||
                                 m_->jnt_range[2 * j + 1] != body.upper_limit)) {
        throw std::runtime_error(std::string("MuJoCo: range of ") + body.name + " changed");
      }
    }
    int panel_dof = 0;
    panel_qpos_.fill(-1);
    shape_geom_.fill(-1);
    if (options.scene) {
      pd_stiffness_ = options.scene->gains[1].stiffness;
      pd_damping_ = options.scene->gains[1].damping;
      for (int i = 0; i < hd::kPanelCoordinates; ++i) {
        const int j = mj_name2id(m_, mjOBJ_JOINT, options.scene->panel.elements[i].name);
        if (j >= 0) panel_qpos_[i] = m_->jnt_qposadr[j];
        panel_dof += j >= 0;
      }
      for (int s = 0; s < hd::kPanelShapes; ++s) {
        shape_geom_[s] = mj_name2id(m_, mjOBJ_GEOM, shape_name(s).c_str());
      }
    }
    if (m_->nq != hd::kDof + panel_dof || m_->nv != hd::kDof + panel_dof) {
      throw std::runtime_error("MuJoCo: nq, nv = " + std::to_string(m_->nq) + ", " +
                               std::to_string(m_->nv) + ", expected " +
                               std::to_string(hd::kDof + panel_dof));
    }
  }
  ~MujocoHand() override {
    mj_deleteData(d_);
    mj_deleteModel(m_);
  }
  MujocoHand(const MujocoHand&) = delete;
  MujocoHand& operator=(const MujocoHand&) = delete;

  std::string name() const override {
    if (!options_.scene) return "MuJoCo";
    return "MuJoCo " + options_.mujoco_solver + (options_.mujoco_default_softness ? " dflt" : "") +
           (options_.mujoco_noslip_iterations > 0 ? " noslip" : "");
  }
  const hd::HandModel& reference() const override { return reference_; }

  void set_state(const hd::JointVector& q, const hd::JointVector& qd) override {
    // The panel at rest (qpos0) and no warm start left from an earlier run.
    if (options_.scene) mj_resetData(m_, d_);
    for (int i = 0; i < hd::kDof; ++i) {
      d_->qpos[qpos_[i]] = q[i];
      d_->qvel[dof_[i]] = qd[i];
    }
  }
  void get_state(hd::JointVector& q, hd::JointVector& qd) const override {
    for (int i = 0; i < hd::kDof; ++i) {
      q[i] = d_->qpos[qpos_[i]];
      qd[i] = d_->qvel[dof_[i]];
    }
  }
  void step(const hd::JointVector& tau) override {
    for (int i = 0; i < hd::kDof; ++i) d_->qfrc_applied[dof_[i]] = tau[i];
    mj_step(m_, d_);
  }
  StepStats last_step() const override {
    StepStats stats{d_->ncon, d_->nefc, d_->solver_iter};
    if (!options_.scene) return stats;
    for (int i = 0; i < d_->ncon; ++i) {
      stats.penetration = std::max(stats.penetration, -d_->contact[i].dist);
      mjtNum force[6];
      mj_contactForce(m_, d_, i, force);
      stats.normal_force += force[0];
    }
    stats.residual = options_.dt * soft_residual();
    return stats;
  }
  std::string warnings() const override {
    static constexpr const char* kNames[mjNWARNING] = {"inertia",   "contactfull", "cnstrfull",
                                                       "vgeomfull", "badqpos",     "badqvel",
                                                       "badqacc",   "badctrl"};
    std::string w;
    for (int i = 0; i < mjNWARNING; ++i) {
      if (d_->warning[i].number > 0) {
        w += std::string(w.empty() ? "" : ", ") + kNames[i] + " x" +
             std::to_string(d_->warning[i].number);
      }
    }
    return w;
  }

  void kinematics(const hd::JointVector& q) override {
    for (int i = 0; i < hd::kDof; ++i) d_->qpos[qpos_[i]] = q[i];
    mj_kinematics(m_, d_);
  }
  bool body_frame(int body, Frame& frame) const override {
    const int b = body_[body];
    if (b < 0) return false;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) frame.rotation(r, c) = d_->xmat[9 * b + 3 * r + c];
    }
    frame.origin = hd::Vec3(d_->xpos[3 * b], d_->xpos[3 * b + 1], d_->xpos[3 * b + 2]);
    return true;
  }
  void joint_axis(int joint, hd::Vec3& anchor, hd::Vec3& axis) const override {
    const int j = joint_[joint];
    anchor = hd::Vec3(d_->xanchor[3 * j], d_->xanchor[3 * j + 1], d_->xanchor[3 * j + 2]);
    axis = hd::Vec3(d_->xaxis[3 * j], d_->xaxis[3 * j + 1], d_->xaxis[3 * j + 2]);
  }
  hd::Vec3 centre_of_mass(int body) const override {
    const int b = body_[body];
    if (b < 0) throw std::logic_error("MuJoCo: no body for a massless link");
    return hd::Vec3(d_->xipos[3 * b], d_->xipos[3 * b + 1], d_->xipos[3 * b + 2]);
  }
  void step_toward(const hd::JointVector& q_desired, const hd::JointVector& qd_desired) override {
    if (!options_.scene) HandEngine::step_toward(q_desired, qd_desired);
    // scene.cpp's step 1: with dt kd + dt^2 kp in the armature, this is its implicit PD.
    const double dt = options_.dt;
    for (int i = 0; i < hd::kDof; ++i) {
      const mjtNum q = d_->qpos[qpos_[i]], qd = d_->qvel[dof_[i]];
      d_->qfrc_applied[dof_[i]] = -pd_stiffness_[i] * (q - q_desired[i]) -
                                  pd_damping_[i] * (qd - qd_desired[i]) -
                                  dt * pd_stiffness_[i] * qd;
    }
    mj_step(m_, d_);
  }
  hd::PanelVector panel_q() const override {
    if (!options_.scene) return HandEngine::panel_q();
    hd::PanelVector q = hd::panel_rest(options_.scene->panel);
    for (int i = 0; i < hd::kPanelCoordinates; ++i) {
      if (panel_qpos_[i] >= 0) q[i] = d_->qpos[panel_qpos_[i]];
    }
    return q;
  }
  bool panel_shape_frame(const hd::PanelVector& q, hd::PanelShape s, Frame& frame) override {
    if (shape_geom_[s] < 0) return false;
    for (int i = 0; i < hd::kPanelCoordinates; ++i) {
      if (panel_qpos_[i] >= 0) d_->qpos[panel_qpos_[i]] = q[i];
    }
    mj_kinematics(m_, d_);
    const int g = shape_geom_[s];
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) frame.rotation(r, c) = d_->geom_xmat[9 * g + 3 * r + c];
    }
    // A capsule's axis is its geom's z, which fromto points from its second point to its
    // first; the interface wants first to second in column 0.
    if (m_->geom_type[g] == mjGEOM_CAPSULE) frame.rotation.col(0) = -frame.rotation.col(2);
    frame.origin =
        hd::Vec3(d_->geom_xpos[3 * g], d_->geom_xpos[3 * g + 1], d_->geom_xpos[3 * g + 2]);
    return true;
  }

  hd::JointVector accelerations(const hd::JointVector& q, const hd::JointVector& qd,
                                const hd::JointVector& tau) override {
    const int flags = m_->opt.disableflags;
    m_->opt.disableflags |= mjDSBL_CONTACT | mjDSBL_LIMIT;
    set_state(q, qd);
    for (int i = 0; i < hd::kDof; ++i) d_->qfrc_applied[dof_[i]] = tau[i];
    mj_forward(m_, d_);
    m_->opt.disableflags = flags;
    hd::JointVector qdd;
    for (int i = 0; i < hd::kDof; ++i) qdd[i] = d_->qacc[dof_[i]];
    return qdd;
  }

 private:
  // The natural residual of the problem MuJoCo solves (its regularised, soft LCP; pyramidal
  // rows one-sided): with the acceleration the forces give, qacc_f = qacc_smooth + M^-1 J^T f,
  // w = J qacc_f - aref + R f, and each row's c |f - clamp(f - w / c)|, c = A_ii + R_ii, the
  // largest (m/s^2). Formed from the forces so that it measures Newton (whose forces follow
  // from its qacc, making the residual of its own qacc zero by construction) as it does PGS.
  // Zero at MuJoCo's exact solution; how far that is from a hard contact, the penetration says.
  double soft_residual() const {
    const int nv = m_->nv;
    std::vector<mjtNum> force(static_cast<std::size_t>(nv)), qacc(static_cast<std::size_t>(nv));
    mj_mulJacTVec(m_, d_, force.data(), d_->efc_force);
    mj_solveM(m_, d_, qacc.data(), force.data(), 1);  // M's factor from mj_forward
    for (int k = 0; k < nv; ++k) qacc[k] += d_->qacc_smooth[k];
    double worst = 0.0;
    for (int r = 0; r < d_->nefc; ++r) {
      mjtNum w = -d_->efc_aref[r] + d_->efc_R[r] * d_->efc_force[r];
      for (int k = 0; k < nv; ++k) w += d_->efc_J[r * nv + k] * qacc[k];
      const double c = d_->efc_diagApprox[r] + d_->efc_R[r], f = d_->efc_force[r];
      double lower = 0.0, upper = std::numeric_limits<double>::infinity();
      switch (d_->efc_type[r]) {
        case mjCNSTR_EQUALITY:
          lower = -upper;
          break;
        case mjCNSTR_FRICTION_DOF:
        case mjCNSTR_FRICTION_TENDON:
          upper = d_->efc_frictionloss[r];
          lower = -upper;
          break;
        case mjCNSTR_CONTACT_ELLIPTIC:
          return kUnknown;
        default:  // limits, frictionless and pyramidal contacts
          break;
      }
      worst = std::max(worst, c * std::abs(f - std::clamp(f - w / c, lower, upper)));
    }
    return worst;
  }

  hd::HandModel reference_;
  EngineOptions options_;
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  std::array<int, hd::kDof> joint_{}, qpos_{}, dof_{}, body_{};
  hd::JointVector pd_stiffness_ = hd::JointVector::Zero(), pd_damping_ = hd::JointVector::Zero();
  std::array<int, hd::kPanelCoordinates> panel_qpos_{};
  std::array<int, hd::kPanelShapes> shape_geom_{};
};

}  // namespace

std::unique_ptr<HandEngine> make_mujoco_hand(const hd::HandParameters& p,
                                             const hd::HandModel& model,
                                             const EngineOptions& options) {
  return std::make_unique<MujocoHand>(p, model, options);
}

std::string mujoco_constraint_notes(const EngineOptions& options) {
  const Softness s = softness(options);
  char text[200];
  std::snprintf(text, sizeof text, "solref %g %g, solimp %g %g %g", s.solref[0], s.solref[1],
                s.solimp[0], s.solimp[1], s.solimp[2]);
  return text;
}

std::string mujoco_version() {
  if (mj_version() != mjVERSION_HEADER) {
    throw std::runtime_error("MuJoCo: library " + std::to_string(mj_version()) + " but headers " +
                             std::to_string(mjVERSION_HEADER));
  }
  return std::string("MuJoCo ") + mj_versionString() +
         (sizeof(mjtNum) == sizeof(double) ? " (double)" : " (float!)");
}

}  // namespace lifeline::hand_engines
