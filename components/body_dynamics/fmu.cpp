// body_dynamics as an FMU: the variables of docs/interfaces.md (body_interface.h) bound to the
// model's data, plus the choice of the fast integrator and its sub-step.
#include <stdexcept>
#include <string>

#include "body_dynamics.h"
#include "body_interface.h"
#include "component.h"

namespace lifeline::body_dynamics {
namespace {

class BodyDynamicsComponent final : public sdk::Component {
 public:
  sdk::Identity identity() const override {
    return {"body_dynamics",
            "Cosmonaut, suit and jetpack as one rigid body: Newton (8) in WCS, Euler (9) in LCS",
            {0.0, 60.0, 0.01, 1e-6}};
  }

  void declare(sdk::Ports& p) override {
    declare_body_interface(p, body_, [this](sdk::Ports& q) {
      const Parameters d;
      q.parameter("integrator", integrator_, "rk4", "semi_implicit_euler (the paper's) or rk4");
      q.parameter("max_step", body_.params.max_step, d.max_step, "s",
                  "longest internal step: a macro-step is cut into equal sub-steps");
    });
  }

  void initialize() override {
    try {
      body_.params.integrator = parse_integrator(integrator_);
      body_.state = initial_state(body_.params);  // validates
    } catch (const std::invalid_argument& e) {
      throw sdk::ModelError(e.what());
    }
  }

  void step(double, double h) override {
    body_dynamics::step(body_.params, body_.state, body_.inputs, h);
  }

  void update_outputs() override { update_body_outputs(body_); }

  // The integrator enum is derived from its name, which the state restored.
  void restored() override { body_.params.integrator = parse_integrator(integrator_); }

 private:
  BodyData body_;
  std::string integrator_;
};

}  // namespace
}  // namespace lifeline::body_dynamics

LIFELINE_COMPONENT(lifeline::body_dynamics::BodyDynamicsComponent)
