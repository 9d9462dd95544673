#include "body_reference.h"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

#include "number_text.h"
#include "parameter_checks.h"

namespace lifeline::body_dynamics {
namespace {

// y = (r, v, q, omega): 3 + 3 + 4 + 3 entries, q scalar first as in the ICD.
constexpr sunindextype kStateSize = 13;

using common::number_text;

// A state or its derivative, (r, v, q, omega), into y.
void pack(const Vec3& r, const Vec3& v, const Quat& q, const Vec3& omega, sunrealtype* y) {
  for (int i = 0; i < 3; ++i) {
    y[i] = r[i];
    y[3 + i] = v[i];
    y[10 + i] = omega[i];
  }
  y[6] = q.w();
  y[7] = q.x();
  y[8] = q.y();
  y[9] = q.z();
}

void pack(const State& s, sunrealtype* y) {
  pack(s.r, s.v, s.q, s.omega, y);
}

State unpack(const sunrealtype* y) {
  State s;
  s.r = Vec3(y[0], y[1], y[2]);
  s.v = Vec3(y[3], y[4], y[5]);
  s.q = Quat(y[6], y[7], y[8], y[9]);  // Eigen's constructor takes w first
  s.omega = Vec3(y[10], y[11], y[12]);
  return s;
}

void pack(const Derivative& d, sunrealtype* y) {
  pack(d.r_dot, d.v_dot, d.q_dot, d.omega_dot, y);
}

// RAII for the SUNDIALS objects; each deleter is the library's own destructor.
struct ContextFree {
  void operator()(SUNContext c) const { SUNContext_Free(&c); }
};
struct VectorFree {
  void operator()(N_Vector v) const { N_VDestroy(v); }
};
struct SolverFree {
  void operator()(SUNNonlinearSolver s) const { SUNNonlinSolFree(s); }
};
struct CvodeFree {
  void operator()(void* mem) const { CVodeFree(&mem); }
};

}  // namespace

struct Reference::Impl {
  ReferenceParameters p;
  Inputs u;        // held over the current macro-step; read by the right-hand side
  double t = 0.0;  // the macro-step's communication point, for error messages
  // Continuation between macro-steps: CVODE's own clock since its last restart, the state
  // this integrator handed out last (a different one coming in means a restored or edited
  // state), the counters already reported, and a restart requested from outside.
  double t_local = 0.0;
  std::array<sunrealtype, kStateSize> last{};
  bool has_last = false;
  bool restart_pending = true;
  CvodeCounters reported;
  CvodeCounters totals;
  // CVODE's last error message, kept by the handler below instead of printed to stderr (an FMU
  // has no console); a fixed buffer, so that reporting allocates nothing inside CVODE.
  std::array<char, 512> message{};

  // Declaration order is the reverse of destruction: the CVODE memory goes first, then the
  // solver it points to (not owned by CVODE: attached with CVodeSetNonlinearSolver), the
  // vector, and the context that all of them were created in last.
  std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextFree> context;
  std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorFree> y;
  std::unique_ptr<std::remove_pointer_t<SUNNonlinearSolver>, SolverFree> solver;
  std::unique_ptr<void, CvodeFree> cvode;

  // The one right-hand side: derivative() of body_dynamics.h, (8) and (9). Autonomous, the
  // thrust being held over the macro-step. A non-finite value is reported as recoverable
  // (CVODE retries with a smaller step, and fails with CV_REPTD_RHSFUNC_ERR if that never helps).
  static int rhs(sunrealtype, N_Vector y, N_Vector ydot, void* user_data) {
    const auto* self = static_cast<const Impl*>(user_data);
    const Derivative d = derivative(self->p.body, unpack(N_VGetArrayPointer(y)), self->u);
    sunrealtype* out = N_VGetArrayPointer(ydot);
    pack(d, out);
    double sum = 0.0;
    for (sunindextype i = 0; i < kStateSize; ++i) sum += out[i];
    return std::isfinite(sum) ? 0 : 1;
  }

  static void on_error(int code, const char*, const char* function, char* msg, void* user_data) {
    if (code >= 0) return;  // warnings (code > 0) are not failures
    auto* self = static_cast<Impl*>(user_data);
    std::snprintf(self->message.data(), self->message.size(), "%s: %s", function, msg);
  }

  // Throws for a negative CVODE flag, naming the call, the flag and CVODE's message (and, in
  // a step, the macro-step's communication point: CVODE's own "t" counts from it).
  void check(int flag, const char* call, bool in_step = false) {
    if (flag >= 0) return;
    std::unique_ptr<char, decltype(&std::free)> name(CVodeGetReturnFlagName(flag), &std::free);
    std::string what = std::string("CVODE: ") + call + " failed with " +
                       (name ? name.get() : std::to_string(flag).c_str());
    if (in_step) what += " in the macro-step from t = " + number_text(t);
    if (message[0] != '\0') what += " (" + std::string(message.data()) + ")";
    message[0] = '\0';
    throw std::runtime_error(what);
  }
};

void validate(const ReferenceParameters& p) {
  validate(p.body);
  sdk::require_in_open_interval("rtol", p.rtol, 0.0, 1.0);
  sdk::require_positive_finite("atol", p.atol);
  if (p.max_num_steps <= 0) {
    throw std::invalid_argument("max_num_steps must be positive, got " +
                                std::to_string(p.max_num_steps));
  }
}

Reference::Reference(const ReferenceParameters& p) : impl_(std::make_unique<Impl>()) {
  validate(p);
  Impl& m = *impl_;
  SUNContext context = nullptr;
  if (SUNContext_Create(nullptr, &context) != 0 || !context) {
    throw std::runtime_error("CVODE: SUNContext_Create failed");
  }
  m.context.reset(context);
  m.y.reset(N_VNew_Serial(kStateSize, context));
  if (!m.y) throw std::runtime_error("CVODE: N_VNew_Serial failed");
  N_VConst(0.0, m.y.get());
  m.cvode.reset(CVodeCreate(CV_ADAMS, context));
  if (!m.cvode) throw std::runtime_error("CVODE: CVodeCreate failed");
  void* mem = m.cvode.get();
  m.check(CVodeSetErrHandlerFn(mem, &Impl::on_error, &m), "CVodeSetErrHandlerFn");
  // The initial values are a placeholder: every step() starts with CVodeReInit.
  m.check(CVodeInit(mem, &Impl::rhs, 0.0, m.y.get()), "CVodeInit");
  m.check(CVodeSetUserData(mem, &m), "CVodeSetUserData");
  // Fixed-point iteration without Anderson acceleration (m = 0): functional iteration, the
  // classical partner of Adams for non-stiff problems; no matrix, no linear solver.
  m.solver.reset(SUNNonlinSol_FixedPoint(m.y.get(), 0, context));
  if (!m.solver) throw std::runtime_error("CVODE: SUNNonlinSol_FixedPoint failed");
  m.check(CVodeSetNonlinearSolver(mem, m.solver.get()), "CVodeSetNonlinearSolver");
  configure(p);
}

Reference::~Reference() = default;
Reference::Reference(Reference&&) noexcept = default;
Reference& Reference::operator=(Reference&&) noexcept = default;

void Reference::configure(const ReferenceParameters& p) {
  validate(p);
  Impl& m = *impl_;
  void* mem = m.cvode.get();
  m.check(CVodeSStolerances(mem, p.rtol, p.atol), "CVodeSStolerances");
  m.check(CVodeSetMaxNumSteps(mem, p.max_num_steps), "CVodeSetMaxNumSteps");
  m.p = p;
  m.restart_pending = true;
}

const ReferenceParameters& Reference::parameters() const {
  return impl_->p;
}

const CvodeCounters& Reference::totals() const {
  return impl_->totals;
}

void Reference::restart() {
  impl_->restart_pending = true;
}

CvodeCounters Reference::step(State& s, const Inputs& u, double t, double h) {
  if (!(std::isfinite(h) && h > 0.0)) return {};
  Impl& m = *impl_;
  void* mem = m.cvode.get();
  std::array<sunrealtype, kStateSize> given{};
  pack(s, given.data());
  // Restart where the right-hand side or the state jumps: new thrust (the held inputs of a
  // zero-order hold change only at communication points), a state that is not the one this
  // integrator produced (restored or set from outside), or a request (a saved FMU state, so
  // that the run from the save point and a run from its restoration are the same). Otherwise
  // CVODE goes on with its order and step size: restarting at every communication point
  // would begin each macro-step again at order 1 and let the error grow with the number of
  // macro-steps (see the header).
  const bool same_inputs = std::memcmp(&u.force, &m.u.force, sizeof u.force) == 0 &&
                           std::memcmp(&u.torque, &m.u.torque, sizeof u.torque) == 0;
  const bool same_state =
      m.has_last && std::memcmp(given.data(), m.last.data(), sizeof(sunrealtype) * kStateSize) == 0;
  const bool restart = m.p.restart_every_step || m.restart_pending || !same_inputs || !same_state;
  m.u = u;
  m.t = t;
  if (restart) {
    std::memcpy(N_VGetArrayPointer(m.y.get()), given.data(), sizeof given);
    // CVODE's clock is the time since the restart: (8) and (9) are autonomous (the thrust is
    // held), so t only enters through the step length.
    m.check(CVodeReInit(mem, 0.0, m.y.get()), "CVodeReInit", true);
    m.t_local = 0.0;
    m.reported = {};
    m.restart_pending = false;
  }
  const double t_end = m.t_local + h;
  m.check(CVodeSetStopTime(mem, t_end), "CVodeSetStopTime", true);
  sunrealtype t_reached = 0.0;
  m.check(CVode(mem, t_end, m.y.get(), &t_reached, CV_NORMAL), "CVode", true);
  m.t_local = t_end;
  CvodeCounters now;
  m.check(CVodeGetNumSteps(mem, &now.steps), "CVodeGetNumSteps");
  m.check(CVodeGetNumRhsEvals(mem, &now.rhs_evals), "CVodeGetNumRhsEvals");
  const CvodeCounters c{now.steps - m.reported.steps, now.rhs_evals - m.reported.rhs_evals};
  m.reported = now;
  m.totals.steps += c.steps;
  m.totals.rhs_evals += c.rhs_evals;
  s = unpack(N_VGetArrayPointer(m.y.get()));
  s.q.normalize();  // projection onto |q| = 1 of the output; CVODE goes on with its own y
  pack(s, m.last.data());
  m.has_last = true;
  return c;
}

}  // namespace lifeline::body_dynamics
