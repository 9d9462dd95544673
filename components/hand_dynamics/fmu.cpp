// hand_dynamics as an FMU: its variables (docs/interfaces.md) bound to the scene's data; a
// communication step is the scene's advance (scene.h).
#include <string>

#include "component.h"
#include "scene.h"
#include "vector_names.h"
#include "world_interface.h"

namespace lifeline::hand_dynamics {
namespace {

class HandDynamicsComponent final : public sdk::Component {
 public:
  sdk::Identity identity() const override {
    return {"hand_dynamics",
            "Two gloved hands (ABA, contacts by MLCP and PGS) and the hand controller they operate",
            {0.0, 10.0, 0.001, 1e-6}};
  }

  void declare(sdk::Ports& p) override {
    using sdk::Feedthrough;
    namespace wi = world_interface;
    for (int h = 0; h < 2; ++h) {
      const Side side = h == 0 ? Side::left : Side::right;
      const JointVector rest = neutral_pose(side);
      for (int i = 0; i < kDof; ++i) {
        wi::declare_hand_input(p, side, wi::HandBlock::qd, i, data_.q_desired[h][i], rest[i]);
        wi::declare_hand_input(p, side, wi::HandBlock::qd_dot, i, data_.qd_desired[h][i], 0.0);
        wi::declare_hand_output(p, side, wi::HandBlock::q, i, data_.hands[h].q[i]);
        wi::declare_hand_output(p, side, wi::HandBlock::q_dot, i, data_.hands[h].qd[i]);
      }
    }
    wi::declare_panel_readings(p, sdk::Causality::output, world::reading_refs(readings_));
    p.output("contacts", data_.contacts, "active contact points in the last step",
             Feedthrough::none);
    p.output("solver.iterations", data_.iterations, "PGS sweeps in the last step",
             Feedthrough::none);
    p.output("solver.residual", data_.residual, "", "largest complementarity violation",
             Feedthrough::none);
    p.output("penetration", data_.max_penetration, "m", "deepest contact at the last step",
             Feedthrough::none);

    p.parameter("dt", model_.settings.dt, 1e-3, "s",
                "scene step; a communication step holds a whole number");
    p.parameter("friction", model_.settings.friction, 0.7, "", "Coulomb mu, glove on the panel");
    p.parameter("solver.max_sweeps", max_sweeps_, 200, "PGS sweeps at most");
    p.parameter("solver.tolerance", model_.settings.solver.tolerance, 1e-9, "",
                "PGS stops below this residual");

    for (int i = 0; i < kPanelCoordinates; ++i) {
      const std::string name =
          "panel." + std::string(world::reading_name(model_.panel.elements[i].reading));
      p.local(name + ".position", data_.panel_q[i], panel_rest(model_.panel)[i],
              "element coordinate (m or rad)");
      p.local(name + ".velocity", data_.panel_qd[i], 0.0, "element rate");
    }
  }

  void initialize() override {
    if (!(model_.settings.dt > 0) || max_sweeps_ < 1)
      throw sdk::ModelError("dt must be > 0 and solver.max_sweeps >= 1");
    model_.settings.solver.max_sweeps = max_sweeps_;
    reset(model_, data_);
    update_outputs();
  }

  void step(double, double h) override {
    if (!advance(model_, data_, h))
      throw sdk::ModelError("the communication step must be a whole number of dt");
  }

  void update_outputs() override { readings_ = panel_readings(model_.panel, data_.panel_q); }

  // The warm start is not part of the saved state: dropped at a save, so that the run that
  // goes on and a run restored from the save solve the same problems from the same start.
  void state_saved() override { data_.last_rows = 0; }
  void restored() override { data_.last_rows = 0; }

 private:
  SceneModel model_;
  SceneData data_;
  PanelReadings readings_;
  int max_sweeps_ = 200;
};

}  // namespace
}  // namespace lifeline::hand_dynamics

LIFELINE_COMPONENT(lifeline::hand_dynamics::HandDynamicsComponent)
