// body_dynamics as an FMU: the variables of ICD.md bound to the model's data.
#include <stdexcept>

#include "body_dynamics.h"
#include "component.h"

namespace lifeline::body_dynamics {
namespace {

constexpr const char* kXyz[] = {"x", "y", "z"};
constexpr const char* kWxyz[] = {"w", "x", "y", "z"};

double& quat_part(Quat& q, int i) {
  return i == 0 ? q.w() : q.vec()[i - 1];
}

class BodyDynamicsComponent final : public sdk::Component {
 public:
  sdk::Identity identity() const override {
    return {"body_dynamics",
            "Cosmonaut, suit and jetpack as one rigid body: Newton (8) in WCS, Euler (9) in LCS",
            {0.0, 60.0, 0.01, 1e-6}};
  }

  void declare(sdk::Ports& p) override {
    using sdk::Feedthrough;
    const Parameters d;
    for (int i = 0; i < 3; ++i)
      p.input(std::string("force.") + kXyz[i], inputs_.force[i], 0.0, "N", "total thrust in LCS");
    for (int i = 0; i < 3; ++i)
      p.input(std::string("torque.") + kXyz[i], inputs_.torque[i], 0.0, "N.m",
              "total thruster torque in LCS");
    p.parameter("mass", params_.mass, d.mass, "kg", "total mass m of (8)");
    for (int i = 0; i < 3; ++i)
      p.parameter(std::string("inertia.") + kXyz[i], params_.inertia[i], d.inertia[i], "kg.m2",
                  "principal moment of inertia of (9)");
    for (int i = 0; i < 3; ++i)
      p.parameter(std::string("r0.") + kXyz[i], params_.r0[i], 0.0, "m", "initial position in WCS");
    for (int i = 0; i < 3; ++i)
      p.parameter(std::string("v0.") + kXyz[i], params_.v0[i], 0.0, "m/s",
                  "initial velocity in WCS");
    for (int i = 0; i < 4; ++i)
      p.parameter(std::string("q0.") + kWxyz[i], quat_part(params_.q0, i), i == 0 ? 1.0 : 0.0, "",
                  "initial attitude LCS -> WCS (normalised)");
    for (int i = 0; i < 3; ++i)
      p.parameter(std::string("omega0.") + kXyz[i], params_.omega0[i], 0.0, "rad/s",
                  "initial body rates in LCS");
    p.parameter("orbit.n", params_.orbit_n, 0.0, "rad/s",
                "mean motion: 0 = free space (the paper), 0.00113 = ISS (Clohessy-Wiltshire)");
    p.parameter("integrator", integrator_, "rk4", "semi_implicit_euler (the paper's) or rk4");
    p.parameter("max_step", params_.max_step, d.max_step, "s",
                "longest internal step: a macro-step is cut into equal sub-steps");

    for (int i = 0; i < 3; ++i)
      p.output(std::string("r.") + kXyz[i], state_.r[i], "m", "position in WCS", Feedthrough::none);
    for (int i = 0; i < 3; ++i)
      p.output(std::string("v.") + kXyz[i], state_.v[i], "m/s", "velocity in WCS",
               Feedthrough::none);
    for (int i = 0; i < 4; ++i)
      p.output(std::string("q.") + kWxyz[i], quat_part(state_.q, i), "",
               "attitude, unit quaternion LCS -> WCS", Feedthrough::none);
    for (int i = 0; i < 3; ++i)
      p.output(std::string("omega.") + kXyz[i], state_.omega[i], "rad/s", "angular velocity in LCS",
               Feedthrough::none);
    p.output("energy", energy_, "J", "kinetic energy, translational + rotational",
             Feedthrough::none);
    for (int i = 0; i < 3; ++i)
      p.output(std::string("h.") + kXyz[i], momentum_[i], "N.m.s", "angular momentum in WCS",
               Feedthrough::none);
  }

  void initialize() override {
    try {
      params_.integrator = parse_integrator(integrator_);
      state_ = initial_state(params_);  // validates
    } catch (const std::invalid_argument& e) {
      throw sdk::ModelError(e.what());
    }
  }

  void step(double, double h) override { body_dynamics::step(params_, state_, inputs_, h); }

  void update_outputs() override {
    energy_ = kinetic_energy(params_, state_);
    momentum_ = angular_momentum_wcs(params_, state_);
  }

  // The integrator enum is derived from its name, which the state restored.
  void restored() override { params_.integrator = parse_integrator(integrator_); }

 private:
  Parameters params_;
  std::string integrator_;
  State state_;
  Inputs inputs_;
  double energy_ = 0;
  Vec3 momentum_ = Vec3::Zero();
};

}  // namespace
}  // namespace lifeline::body_dynamics

LIFELINE_COMPONENT(lifeline::body_dynamics::BodyDynamicsComponent)
