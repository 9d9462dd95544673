// Observers of the step loop: whatever watches a run step by step (its statistics, real-time
// pacing, the progress line, the drill's metrics, a verification study) and may act on the
// run between two steps through StepControl. The planned ones (a check for non-finite
// outputs, scenario events, checkpoints, an instructor station) are observers too; pausing
// and saving the state will join StepControl when they come.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "wiring.h"

namespace lifeline::master {

struct ComponentTiming {
  std::string name;
  std::int64_t steps = 0;
  double total_s = 0, max_s = 0;
};

// How a run went: filled by the step loop (steps, failures) and its observers (timing).
struct RunSummary {
  std::int64_t steps_planned = 0, steps_done = 0;
  double simulated_s = 0, wall_s = 0, real_time_factor = 0;
  bool realtime = false;
  std::int64_t overruns = 0;  // macro-steps finished after their deadline (realtime only)
  double step_p50_s = 0, step_p99_s = 0, step_max_s = 0;
  std::vector<ComponentTiming> components;
  bool failed = false;
  bool ended_by_component = false;  // a component asked to terminate (Discard + Terminated)
  bool stopped = false;             // an observer stopped the run (StepControl::stop)
  std::string failure;              // names the component (or the stop), the step and the time
};

// Where the run stands when an observer is called.
struct StepPoint {
  std::int64_t step = 0;  // macro-steps done: 0 at the initial point
  std::int64_t t_ns = 0;  // the time reached
  std::int64_t h_ns = 0;  // the macro-step just taken; 0 at the initial point
};

// What an observer may do to the run between two macro-steps. None of it allocates.
class StepControl {
 public:
  // Ends the run at this point: the rows written so far stay in results.csv, and the summary
  // says the run was stopped, with `reason`.
  virtual void stop(const std::string& reason) = 0;
  // An input that no connection feeds, or a tunable parameter, of one component takes this
  // value from the component's next step on. Throws std::invalid_argument for another
  // variable, or a value of another type (set_integer: Integer, Enumeration or Boolean).
  virtual void set_real(const VariableRef& variable, double value) = 0;
  virtual void set_integer(const VariableRef& variable, int value) = 0;

 protected:
  ~StepControl() = default;
};

class StepObserver {
 public:
  virtual ~StepObserver() = default;
  // Before macro-step `step` (0-based) from time t_ns.
  virtual void before_step(std::int64_t /*step*/, std::int64_t /*t_ns*/) {}
  // A component's step took wall_s (on a node: the round trip of its group's call).
  virtual void component_stepped(int /*component*/, double /*wall_s*/) {}
  // At the initial point and after every macro-step, once the row due (record.every) is
  // written.
  virtual void after_step(const StepPoint& point, StepControl& control) = 0;
  // The run is over (at its stop time, a failure or a stop): what was measured goes into the
  // summary.
  virtual void finished(RunSummary& /*summary*/) {}
};

}  // namespace lifeline::master
