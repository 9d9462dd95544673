// The reference integrator of the rigid body: the same right-hand side as body_dynamics
// (Newton (8), Euler (9), the attitude kinematics, Clohessy-Wiltshire) by SUNDIALS CVODE
// (Adams, fixed-point) with error control. Why Adams, and when it restarts at a communication
// point: docs/verification.md, "How the CVODE reference integrates". No SUNDIALS type here.
#pragma once

#include <memory>

#include "body_dynamics.h"

namespace lifeline::body_dynamics {

struct ReferenceParameters {
  Parameters body;                  // the fast body's parameters; integrator and max_step unused
  double rtol = 1e-10;              // relative tolerance of CVODE's local error test
  double atol = 1e-12;              // absolute tolerance, the same for all 13 state components
  long max_num_steps = 1'000'000;   // CVODE steps allowed within one macro-step
  bool restart_every_step = false;  // re-initialise at every communication point (see above)
};

// Throws std::invalid_argument naming the offending parameter (the body's ones as validate()
// of body_dynamics.h, then "rtol", "atol", "max_num_steps").
void validate(const ReferenceParameters& p);

// CVODE's counters (CVodeGetNumSteps, CVodeGetNumRhsEvals).
struct CvodeCounters {
  long steps = 0;
  long rhs_evals = 0;
};

// Owns the SUNDIALS context, the state vector, the fixed-point solver and the CVODE memory,
// all allocated by the constructor and freed by the destructor; step() allocates nothing.
// Movable, not copyable: CVODE memory cannot be duplicated, and it never needs to be: the
// integrator keeps no state between macro-steps (see above), so copying a State is copying
// the simulation.
class Reference {
 public:
  explicit Reference(const ReferenceParameters& p);  // validates p
  ~Reference();
  Reference(Reference&&) noexcept;
  Reference& operator=(Reference&&) noexcept;
  Reference(const Reference&) = delete;
  Reference& operator=(const Reference&) = delete;

  // New parameters for the following steps (validated; tolerances and limits are set in the
  // existing CVODE memory, nothing is allocated).
  void configure(const ReferenceParameters& p);
  const ReferenceParameters& parameters() const;

  // Advances s from t to t + h (h > 0) with the inputs held; returns what the step cost.
  // t is only reported in error messages (see above). A non-positive or non-finite h does
  // nothing, as body_dynamics::step. On a CVODE failure (flag < 0) throws std::runtime_error
  // with CVodeGetReturnFlagName and CVODE's own message, and leaves s unchanged.
  CvodeCounters step(State& s, const Inputs& u, double t, double h);

  // Re-initialise CVODE at the next step (after the state was saved, see above).
  void restart();

  // Sums over all steps since construction.
  const CvodeCounters& totals() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lifeline::body_dynamics
