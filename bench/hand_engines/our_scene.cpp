// The project's scene (scene.h) behind HandEngine for the contact cases: both hands and the
// whole panel in one MLCP, stepped by hand_dynamics::step(SceneModel, SceneData). The right hand
// is the engine's hand; the left stays at its own target away from the panel, and the step's
// times include it (its implicit-PD ABA and its capsules' collision tests), as they include the
// panel's elements the other engines leave out (toggles, the AAH button).
#include <array>
#include <memory>
#include <stdexcept>
#include <string>

#include "hand_engine.h"

namespace lifeline::hand_engines {
namespace {

constexpr int kLeft = 0, kRight = 1;

// The panel shapes an element moves (world/panel.h's chain: the AAH cap rides on the grip).
bool moves(hd::PanelCoordinate i, int shape) {
  switch (i) {
    case hd::kRtrn:
      return shape == hd::kRtrnCap;
    case hd::kJoyX:
    case hd::kJoyY:
    case hd::kJoyZ:
    case hd::kJoyRot:
      return shape == hd::kGrip || shape == hd::kAahCap;
    case hd::kAah:
      return shape == hd::kAahCap;
    default:
      return false;
  }
}

class OurScene final : public HandEngine {
 public:
  OurScene(const EngineOptions& options, const hd::HandModel& hand, const hd::JointVector& left)
      : model_(std::make_unique<hd::SceneModel>(*options.scene)),
        data_(std::make_unique<hd::SceneData>()),
        gate_(make_our_hand(hand, {})) {
    model_->hands[kRight] = hand;
    model_->settings.dt = options.dt;
    data_->q_desired[kLeft] = left;
    data_->qd_desired[kLeft].setZero();
    data_->q_desired[kRight].setZero();
    data_->qd_desired[kRight].setZero();
    for (int s = 0; s < hd::kPanelShapes; ++s) {
      shared_[s] = s == hd::kHousing;
      for (hd::PanelCoordinate i : options.elements) shared_[s] = shared_[s] || moves(i, s);
    }
    hd::reset(*model_, *data_);
  }

  std::string name() const override { return "ours"; }
  const hd::HandModel& reference() const override { return model_->hands[kRight]; }

  void set_state(const hd::JointVector& q, const hd::JointVector& qd) override {
    data_->q_desired[kRight] = q;
    hd::reset(*model_, *data_);  // both hands at their targets at rest, the panel at rest
    data_->hands[kRight].qd = qd;
  }
  void get_state(hd::JointVector& q, hd::JointVector& qd) const override {
    q = data_->hands[kRight].q;
    qd = data_->hands[kRight].qd;
  }
  void step(const hd::JointVector& /*tau*/) override {
    throw std::logic_error("ours (scene): the scene steps toward a target, not under a torque");
  }
  void step_toward(const hd::JointVector& q_desired, const hd::JointVector& qd_desired) override {
    data_->q_desired[kRight] = q_desired;
    data_->qd_desired[kRight] = qd_desired;
    hd::step(*model_, *data_);
  }
  StepStats last_step() const override {
    const hd::SceneData& d = *data_;
    StepStats stats{d.contacts, d.rows, d.iterations};
    stats.penetration = d.max_penetration;
    stats.residual = d.residual;
    // A contact's normal row is the one its friction rows name (projected_gauss_seidel.h).
    double impulse = 0.0;
    bool foreign = false;
    const hd::ConstraintRows& rows = d.constraints;
    for (int r = 0; r + 1 < d.rows; ++r) {
      if (rows.problem.bounds[r + 1].friction_normal != r) continue;
      impulse += rows.impulse[r];
      const hd::RowKey& key = rows.key[r];
      foreign = foreign || (rows.impulse[r] > 0.0 && (key.hand != kRight || !shared_[key.b]));
    }
    foreign_steps_ += foreign;
    stats.normal_force = impulse / model_->settings.dt;
    return stats;
  }
  // The comparison holds only while ours touches what the other engines have.
  std::string warnings() const override {
    if (foreign_steps_ == 0) return {};
    return std::to_string(foreign_steps_) +
           " steps with the left hand or a shape the other engines lack in contact";
  }
  hd::PanelVector panel_q() const override { return data_->panel_q; }

  // The gate's queries, on the same hand model.
  void kinematics(const hd::JointVector& q) override { gate_->kinematics(q); }
  bool body_frame(int body, Frame& frame) const override { return gate_->body_frame(body, frame); }
  void joint_axis(int joint, hd::Vec3& anchor, hd::Vec3& axis) const override {
    gate_->joint_axis(joint, anchor, axis);
  }
  hd::Vec3 centre_of_mass(int body) const override { return gate_->centre_of_mass(body); }
  hd::JointVector accelerations(const hd::JointVector& q, const hd::JointVector& qd,
                                const hd::JointVector& tau) override {
    return gate_->accelerations(q, qd, tau);
  }

 private:
  std::unique_ptr<hd::SceneModel> model_;
  std::unique_ptr<hd::SceneData> data_;  // about 300 kB
  std::unique_ptr<HandEngine> gate_;
  std::array<bool, hd::kPanelShapes> shared_{};  // shapes the other engines build too
  mutable long foreign_steps_ = 0;               // counted by last_step, outside the timing
};

}  // namespace

std::unique_ptr<HandEngine> make_our_scene(const EngineOptions& options, const hd::HandModel& hand,
                                           const hd::JointVector& left_hand) {
  if (!options.scene) throw std::invalid_argument("make_our_scene: no scene");
  return std::make_unique<OurScene>(options, hand, left_hand);
}

}  // namespace lifeline::hand_engines
