// The reference integrator of the rigid body: the same right-hand side as body_dynamics,
// derivative() of body_dynamics.h, i.e. Newton (8) in WCS, Euler (9) in LCS, the attitude
// kinematics and the Clohessy-Wiltshire terms with orbit_n > 0, integrated by SUNDIALS CVODE
// (6.4) with error control instead of a fixed step. Plain C++: no FMI here, and no SUNDIALS
// type in this header (the CVODE objects live behind a pointer to an implementation).
//
// Method: CV_ADAMS (variable-order Adams-Moulton, orders 1..12) with the fixed-point
// nonlinear solver, no Jacobian. The problem is not stiff: the largest eigenvalue of the
// Jacobian of (8), (9) is of the order of the body rates (|omega| <~ 1 rad/s; CW adds
// n = 1.1e-3 rad/s), so even a whole 10 ms macro-step has h |lambda| << 1 and the fixed-point
// iteration converges in one or two sweeps. A BDF method with a dense Newton solver buys
// stability that is never needed and pays with low order (<= 5) and Jacobian work: 3-4 times
// the steps at tight tolerances (REFERENCE 4.2).
//
// Inputs are a zero-order hold of the controller's commands: piecewise constant over a
// macro-step and discontinuous at communication points. Each macro-step integrates to exactly
// its end with a stop time (CVodeSetStopTime, CV_NORMAL), so no internal step straddles a
// communication point, and CVODE is re-initialised (CVodeReInit) at a communication point
// where the thrust changed, where the state handed in is not the one it produced (a restored
// FMU state), or after the state was saved, so that the run from a save point and the run
// from its restoration are bit for bit the same. Where nothing changed, CVODE keeps its order
// and step size across the communication point.
//
// Why not restart at every communication point: each restart begins again at order 1 with a
// small step, so a 10 ms macro-step takes ~5-8 low-order CVODE steps, each committing a local
// error up to the tolerance, and the global error grows with the number of macro-steps (the
// axisymmetric body at rtol 1e-10, 10 ms steps, 600 s: 6e-7 rad/s restarting every step
// against 5e-9 for an uninterrupted run). restart_every_step keeps that behaviour available
// for comparison.
// |q| is invariant under q' = 1/2 q (x) (0, omega) but only up to the tolerance numerically;
// it is renormalised after each macro-step (a projection onto the invariant, outside CVODE's
// steps, which are restarted anyway) so that the drift cannot accumulate over a long run.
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
