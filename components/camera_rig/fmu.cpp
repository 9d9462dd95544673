// camera_rig as an FMU: the variables of docs/interfaces.md bound to the gimbal's data. The rings'
// angles and rates are outputs and the whole state, so a saved FMU state captures the rig.
#include <stdexcept>
#include <string>

#include "camera_rig.h"
#include "component.h"

namespace lifeline::camera_rig {
namespace {

class CameraRigComponent final : public sdk::Component {
 public:
  sdk::Identity identity() const override {
    return {"camera_rig",
            "The virtual camera's gimbal: yaw, pitch, roll rings on DC motors under PD control",
            {0.0, 60.0, 0.01, 1e-6}};
  }

  void declare(sdk::Ports& p) override {
    using sdk::Feedthrough;
    const Parameters d;
    for (int i = 0; i < kAxisCount; ++i)
      p.input(std::string("head.") + kAxisNames[i], in_.desired[i], 0.0, "rad",
              "desired angle theta_d relative to the torso (from the headset)");

    p.parameter("R", params_.R, d.R, "Ohm", "armature resistance");
    p.parameter("K_t", params_.K_t, d.K_t, "N.m/A", "torque constant at the axis, gear included");
    p.parameter("K_e", params_.K_e, d.K_e, "V.s/rad",
                "back-EMF constant at the axis, gear included");
    p.parameter("J", params_.J, d.J, "kg.m2", "inertia about each axis, rotor reflected");
    p.parameter("b", params_.b, d.b, "N.m.s/rad", "viscous friction at the axis");
    p.parameter("K_p", params_.K_p, d.K_p, "V/rad", "PD proportional gain");
    p.parameter("K_d", params_.K_d, d.K_d, "V.s/rad", "PD derivative gain (on the sensed rate)");
    p.parameter("U_max", params_.U_max, d.U_max, "V", "supply: motor voltages clipped to +-U_max");
    for (int i = 0; i < kAxisCount; ++i)
      p.parameter(std::string("limit.") + kAxisNames[i], params_.limit[i], d.limit[i], "rad",
                  "hard stops at +-limit");
    p.parameter("max_step", params_.max_step, d.max_step, "s",
                "longest internal step: a macro-step is cut into equal RK4 sub-steps");

    for (int i = 0; i < kAxisCount; ++i)
      p.output(std::string("camera.") + kAxisNames[i], state_.theta[i], "rad",
               "ring angle relative to the torso (orientation sensor)", Feedthrough::none);
    for (int i = 0; i < kAxisCount; ++i)
      p.output(std::string("camera.") + kAxisNames[i] + "_rate", state_.rate[i], "rad/s",
               "ring rate (orientation sensor)", Feedthrough::none);
    // The voltage the PD applies now: of the state and of the desired angle set at this
    // communication point, hence direct feedthrough.
    for (int i = 0; i < kAxisCount; ++i)
      p.output(std::string("U.") + kAxisNames[i], voltage_[i], "V", "motor armature voltage",
               Feedthrough::inputs);
  }

  void initialize() override {
    try {
      state_ = initial_state(params_);  // validates
    } catch (const std::invalid_argument& e) {
      throw sdk::ModelError(e.what());
    }
  }

  void step(double, double h) override { camera_rig::step(params_, state_, in_, h); }

  void update_outputs() override { voltage_ = voltages(params_, state_, in_); }

 private:
  Parameters params_;
  Inputs in_;
  State state_;
  PerAxis voltage_{};
};

}  // namespace
}  // namespace lifeline::camera_rig

LIFELINE_COMPONENT(lifeline::camera_rig::CameraRigComponent)
