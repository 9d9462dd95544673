// The project's hand behind HandEngine, and the colliders both other engines share.
#include <memory>
#include <stdexcept>

#include "articulated_body.h"
#include "hand_engine.h"

namespace lifeline::hand_engines {
namespace {

class OurHand final : public HandEngine {
 public:
  OurHand(const hd::HandModel& model, const EngineOptions& options)
      : model_(model), rows_(std::make_unique<hd::ConstraintRows>()) {
    settings_.dt = options.dt;
    settings_.joint_limits = options.joint_limits;
  }

  std::string name() const override { return "ours"; }
  const hd::HandModel& reference() const override { return model_; }

  void set_state(const hd::JointVector& q, const hd::JointVector& qd) override {
    data_.q = q;
    data_.qd = qd;
  }
  void get_state(hd::JointVector& q, hd::JointVector& qd) const override {
    q = data_.q;
    qd = data_.qd;
  }
  void step(const hd::JointVector& tau) override {
    rows_->clear();
    report_ = hd::step(model_, data_, tau, *rows_, settings_);
  }
  StepStats last_step() const override {
    StepStats stats;
    for (int i = 0; i < rows_->count; ++i) {
      if (rows_->key[i].kind == hd::ConstraintKind::contact_normal) ++stats.contacts;
    }
    stats.rows = report_.constraint_rows;
    stats.solver_iterations = report_.solver.sweeps;
    return stats;
  }

  void kinematics(const hd::JointVector& q) override {
    data_.q = q;
    hd::forward_kinematics(model_, data_);
  }
  bool body_frame(int body, Frame& frame) const override {
    frame.rotation = hd::body_rotation(data_, body);
    frame.origin = hd::body_origin(data_, body);
    return true;
  }
  void joint_axis(int joint, hd::Vec3& anchor, hd::Vec3& axis) const override {
    const hd::Body& b = model_.body(joint);
    axis = hd::body_rotation(data_, joint) * b.axis;
    anchor = hd::body_origin(data_, joint);
    if (b.joint == hd::JointType::prismatic) anchor -= data_.q[joint] * axis;
  }
  hd::Vec3 centre_of_mass(int body) const override {
    return hd::body_point(data_, body, model_.body(body).com);
  }
  hd::JointVector accelerations(const hd::JointVector& q, const hd::JointVector& qd,
                                const hd::JointVector& tau) override {
    set_state(q, qd);
    hd::forward_dynamics(model_, data_, tau);
    return data_.qdd;
  }

 private:
  hd::HandModel model_;
  hd::HandData data_;
  std::unique_ptr<hd::ConstraintRows> rows_;  // about 170 kB
  hd::StepSettings settings_;
  hd::StepReport report_;
};

}  // namespace

std::unique_ptr<HandEngine> make_our_hand(const hd::HandModel& model,
                                          const EngineOptions& options) {
  return std::make_unique<OurHand>(model, options);
}

std::vector<Collider> hand_colliders(const hd::HandParameters& p, const hd::HandModel& model) {
  std::vector<Collider> colliders;
  // build_hand puts the palm's centre of mass at the box's centre and each phalanx's at
  // mid-length (mirrored for the left hand), so the body's com is the shape's centre.
  Collider palm;
  palm.body = hd::kPalm;
  palm.shape = Collider::Shape::box;
  palm.centre = model.body(hd::kPalm).com;
  palm.half_extents = 0.5 * hd::Vec3(p.palm_length, p.palm_width, p.palm_thickness);
  colliders.push_back(palm);
  for (int f = 0; f < hd::kFingerCount; ++f) {
    for (int k = 0; k < hd::kPhalangesPerFinger; ++k) {
      const hd::PhalanxParameters& ph = p.fingers[f].phalanges[k];
      Collider c;
      c.body = hd::finger_body(f, k);
      c.centre = model.body(c.body).com;
      c.radius = ph.radius;
      c.half_length = 0.5 * ph.length;
      if ((c.centre - hd::Vec3(c.half_length, 0.0, 0.0)).norm() > 1e-15) {
        throw std::invalid_argument(std::string("collider of ") + ph.name +
                                    ": centre of mass not at mid-length");
      }
      colliders.push_back(c);
    }
  }
  return colliders;
}

std::vector<Collider> scene_colliders(const hd::SceneModel& scene) {
  std::vector<Collider> colliders;
  for (const hd::HandCapsule& hc : scene.capsules) {
    const hd::Vec3 along = hc.b - hc.a;
    // Both engines lay a capsule along its frame's x.
    if (along.y() != 0.0 || along.z() != 0.0 || !(along.x() > 0.0)) {
      throw std::invalid_argument("scene capsule not along its body's +x");
    }
    Collider c;
    c.body = hc.body;
    c.centre = 0.5 * (hc.a + hc.b);
    c.radius = hc.radius;
    c.half_length = 0.5 * along.x();
    colliders.push_back(c);
  }
  return colliders;
}

}  // namespace lifeline::hand_engines
