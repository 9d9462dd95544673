// body_reference as an FMU: the variables of docs/interfaces.md (body_interface.h), the same as
// body_dynamics's, so that a scenario swaps one for the other without touching a connection;
// integrated by CVODE (body_reference.h) instead of a fixed step. It adds the tolerances and
// CVODE's work counters. There is no "integrator" (CVODE Adams is the only one) and no
// "max_step": error control chooses the steps, and each macro-step ends exactly on the
// communication point anyway.
#include <climits>
#include <memory>
#include <stdexcept>

#include "body_dynamics.h"
#include "body_interface.h"
#include "body_reference.h"
#include "component.h"

namespace lifeline::body_dynamics {
namespace {

// CVODE's counters are long; the FMI Integer is 32 bits. Saturate (2^31 steps is weeks of
// simulated time at 10 ms macro-steps) rather than wrap.
int saturating_add(int total, long more) {
  const long long sum = static_cast<long long>(total) + more;
  return sum > INT_MAX ? INT_MAX : static_cast<int>(sum);
}

class BodyReferenceComponent final : public sdk::Component {
 public:
  sdk::Identity identity() const override {
    return {"body_reference",
            "Reference rigid body: the equations (8) and (9) of body_dynamics integrated by "
            "SUNDIALS CVODE (Adams, fixed-point iteration), re-initialised where the "
            "thrust changes",
            {0.0, 60.0, 0.01, 1e-10}};
  }

  void declare(sdk::Ports& p) override {
    declare_body_interface(p, body_, [this](sdk::Ports& q) {
      const ReferenceParameters d;
      q.parameter("rtol", rtol_, d.rtol, "", "relative tolerance of CVODE's local error test");
      q.parameter("atol", atol_, d.atol, "",
                  "absolute tolerance of CVODE, the same for every state component "
                  "(m, m/s, 1, rad/s)");
      q.parameter("max_num_steps", max_num_steps_, static_cast<int>(d.max_num_steps),
                  "CVODE steps allowed within one macro-step");
      q.range(1, INT_MAX);
      q.parameter("restart_every_step", restart_every_step_, d.restart_every_step,
                  "re-initialise CVODE at every communication point, not only where the thrust "
                  "changes (less accurate; for comparison)");
    });
    p.output("cvode.steps", steps_, "CVODE steps taken since initialisation",
             sdk::Feedthrough::none);
    p.output("cvode.rhs_evals", rhs_evals_,
             "evaluations of the right-hand side of (8), (9) since initialisation",
             sdk::Feedthrough::none);
  }

  void initialize() override {
    try {
      const ReferenceParameters p = parameters();
      body_.state = initial_state(p.body);  // validates the body's parameters
      configure(p);
    } catch (const std::invalid_argument& e) {
      throw sdk::ModelError(e.what());
    }
    steps_ = rhs_evals_ = 0;
  }

  void step(double t, double h) override {
    if (!reference_) throw sdk::ModelError("body_reference: step before initialisation");
    const CvodeCounters c = reference_->step(body_.state, body_.inputs, t, h);
    steps_ = saturating_add(steps_, c.steps);
    rhs_evals_ = saturating_add(rhs_evals_, c.rhs_evals);
  }

  void update_outputs() override { update_body_outputs(body_); }

  // The restored variables are the whole state: the body's State and the counters. CVODE keeps
  // nothing between macro-steps (each step re-initialises it from the State), so only the
  // parameters are handed to it again; the memory is created here if this instance was never
  // initialised (a state restored into a fresh instance).
  // A run from here must match a run from this state restored: restart CVODE at the next step.
  void state_saved() override {
    if (reference_) reference_->restart();
  }

  void restored() override {
    try {
      configure(parameters());
    } catch (const std::invalid_argument& e) {
      throw sdk::ModelError(e.what());
    }
  }

 private:
  ReferenceParameters parameters() const {
    ReferenceParameters p;
    p.body = body_.params;
    p.rtol = rtol_;
    p.atol = atol_;
    p.max_num_steps = max_num_steps_;
    p.restart_every_step = restart_every_step_;
    return p;
  }

  // The SUNDIALS objects are allocated once, on the first initialisation; later ones (exit
  // from initialisation mode, Reset) only hand over the parameters.
  void configure(const ReferenceParameters& p) {
    if (reference_) {
      reference_->configure(p);
    } else {
      reference_ = std::make_unique<Reference>(p);
    }
  }

  BodyData body_;
  double rtol_ = 0;
  double atol_ = 0;
  int max_num_steps_ = 0;
  bool restart_every_step_ = false;
  int steps_ = 0;
  int rhs_evals_ = 0;
  std::unique_ptr<Reference> reference_;
};

}  // namespace
}  // namespace lifeline::body_dynamics

LIFELINE_COMPONENT(lifeline::body_dynamics::BodyReferenceComponent)
