// panel_logic as an FMU: the variables of docs/interfaces.md bound to the controller's data.
#include <stdexcept>

#include "component.h"
#include "panel_logic.h"
#include "vector_names.h"
#include "world_interface.h"

namespace lifeline::panel_logic {
namespace {

using sdk::kWxyz;
using sdk::kXyz;
using sdk::wxyz_part;

class PanelLogicComponent final : public sdk::Component {
 public:
  sdk::Identity identity() const override {
    return {"panel_logic",
            "The jetpack's hand controller: Table 1, attitude hold (13), automatic return (14)",
            {0.0, 60.0, 0.01, 1e-6}};
  }

  void declare(sdk::Ports& p) override {
    using sdk::Feedthrough;
    const Parameters d;
    world_interface::declare_panel_readings(p, sdk::Causality::input, world::reading_refs(in_));
    for (int i = 0; i < 3; ++i)
      p.input(std::string("r.") + kXyz[i], in_.r[i], 0.0, "m", "sensed position in WCS");
    for (int i = 0; i < 3; ++i)
      p.input(std::string("v.") + kXyz[i], in_.v[i], 0.0, "m/s", "sensed velocity in WCS");
    for (int i = 0; i < 4; ++i)
      p.input(std::string("q.") + kWxyz[i], wxyz_part(in_.q, i), i == 0 ? 1.0 : 0.0, "",
              "sensed attitude LCS -> WCS");
    for (int i = 0; i < 3; ++i)
      p.input(std::string("omega.") + kXyz[i], in_.omega[i], 0.0, "rad/s",
              "sensed body rates in LCS");

    p.parameter("thrust", params_.thrust, d.thrust, "N", "F = 4f per axis");
    for (int i = 0; i < 3; ++i)
      p.parameter(std::string("torque_max.") + kXyz[i], params_.torque_max[i], d.torque_max[i],
                  "N.m", "thruster torque T about the axis");
    p.parameter("aah.deadband", params_.aah_deadband, d.aah_deadband, "rad/s",
                "dead zone epsilon of (13)");
    for (int i = 0; i < 3; ++i)
      p.parameter(std::string("rtrn.target.") + kXyz[i], params_.rtrn_target[i], 0.0, "m",
                  "return target r_d in WCS");
    p.parameter("rtrn.speed", params_.rtrn_speed, d.rtrn_speed, "m/s", "v_r of (14)");
    p.parameter("rtrn.radius", params_.rtrn_radius, d.rtrn_radius, "m", "l of (14)");
    p.parameter("rtrn.tolerance", params_.rtrn_tolerance, d.rtrn_tolerance, "m/s", "chi of (14)");
    p.parameter("joy.threshold", params_.joy_threshold, d.joy_threshold, "",
                "deflection that counts as + or -");

    for (int i = 0; i < 3; ++i)
      p.output(std::string("force.") + kXyz[i], out_.force[i], "N", "thrust command in LCS",
               Feedthrough::inputs);
    for (int i = 0; i < 3; ++i)
      p.output(std::string("torque.") + kXyz[i], out_.torque[i], "N.m", "torque command in LCS",
               Feedthrough::inputs);
    p.output("powered", out_.powered, "PWR is on", Feedthrough::inputs);
    p.output("mode", mode_, "0 = ROT, 1 = TRAN", Feedthrough::inputs);
    p.output("aah_active", out_.aah_active, "attitude hold acting", Feedthrough::inputs);
    p.output("rtrn_active", out_.rtrn_active, "automatic return engaged", Feedthrough::inputs);
    p.output("thrusters_on", out_.thrusters_on, "thrusters firing", Feedthrough::inputs);

    p.local("aah.engaged", state_.aah_engaged, false, "attitude hold latched");
    p.local("rtrn.engaged", state_.rtrn_engaged, false, "return latched");
    p.local("aah_button.was_down", state_.aah_button_was_down, false, "for press edges");
    p.local("rtrn_button.was_down", state_.rtrn_button_was_down, false, "for press edges");
  }

  void initialize() override {
    try {
      validate(params_);
    } catch (const std::invalid_argument& e) {
      throw sdk::ModelError(e.what());
    }
    state_ = State{};
  }

  void step(double, double) override { commit(params_, state_, in_); }

  void update_outputs() override {
    out_ = commands(params_, state_, in_);
    mode_ = static_cast<int>(out_.mode);
  }

 private:
  Parameters params_;
  Inputs in_;
  State state_;
  Commands out_;
  int mode_ = 0;
};

}  // namespace
}  // namespace lifeline::panel_logic

LIFELINE_COMPONENT(lifeline::panel_logic::PanelLogicComponent)
