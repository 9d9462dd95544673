// The master algorithm: instantiate and initialise every component as FMI 2.0 says, then
// advance them at a fixed macro-step counted in integer nanoseconds, exchanging values
// Jacobi-style (everyone steps on the outputs of the last communication point) or
// Gauss-Seidel-style (in the order derived from the graph, each on the freshest values).
// A component with rate divider k steps every k-th macro-step with k times the step.
// The components live in component groups (component_group.h), in this process or on other
// hosts; the algorithm only calls groups. Whatever watches or steers the run between steps
// is a StepObserver (step_observer.h).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "component_group.h"
#include "fmu.h"
#include "result_writer.h"
#include "step_observer.h"
#include "wiring.h"

namespace lifeline::master {

// Read access to the current value of any variable in the exchange (no lookup per step).
struct ValueSource {
  const double* real = nullptr;
  const int* integer = nullptr;  // Integer and Boolean
  double get() const { return real ? *real : static_cast<double>(*integer); }
};

struct RunOptions {
  bool realtime = false;  // pace against absolute wall-clock deadlines
  double speed = 1.0;     // simulated seconds per wall second when pacing
  bool progress = false;  // a one-line progress display on stderr
};

class CoSimulation final : private StepControl {
 public:
  CoSimulation(const Scenario& scenario, Plan& plan, FmuLogSink sink);
  ~CoSimulation();

  // Places component c in the group named group_of[c] on `host` ("": in this process);
  // components given one name share a group. Call before initialize(); the host must
  // outlive the run. The algorithm is the same, so results are the same bit for bit:
  // Jacobi makes one call per group per macro-step, all groups at once; Gauss-Seidel one per
  // run of consecutive components (in its order) of one group, which steps them in order
  // and feeds each the fresh outputs of those before it.
  void distribute(GroupHost& host, const std::vector<std::string>& group_of);
  // Every component in a group of its own, named after the component.
  void distribute(GroupHost& host);

  // Instantiate, set parameters, initialise (throws FmiError / ScenarioError naming the
  // component and the parameter).
  void initialize();

  // Runs to the stop time, the first failure or an observer's stop; rows go to `results` as
  // they are made. The observers are called in their order, then the run's statistics, its
  // pacing (options.realtime) and its progress line (options.progress).
  RunSummary run(ResultWriter& results, const RunOptions& options,
                 const std::vector<StepObserver*>& observers = {});

  ValueSource source(const VariableRef& v) const;
  std::vector<std::string> column_names() const;  // of plan.recorded, as "component.variable"

 private:
  struct Exchange;
  struct Loop;
  void place(GroupHost* host, const std::vector<std::string>& group_of);
  // The group's members and links; sets its components' slots.
  GroupSpec group_spec(int group);
  std::vector<GroupLink> group_links(int group) const;
  void record(ResultWriter& results, std::int64_t t_ns);
  // Copies c's inputs into its group's next call and adds c to it.
  void stage(int c, std::int64_t step_ns);
  // After c's group answered: throws ComponentFailure if the call failed, else copies c's
  // outputs into the exchange (unless c discarded the step) and returns c's status.
  fmi2Status receive(int c);
  void copy_outputs(int c);
  // The end of the run of components from sequence[i] on that are in the group of
  // sequence[i] (skipping those `skip` says do not act now).
  template <class Skip>
  std::size_t same_group_run(const std::vector<int>& sequence, std::size_t i, Skip skip) const;
  void set_up_groups();
  // Initialisation's propagation in Gauss-Seidel order: each component's inputs set, its
  // outputs read, one call per run of components of one group.
  void propagate();
  void exit_initialization();
  // One macro-step; the component that discarded it, or -1.
  int jacobi_step(Loop& loop);
  int gauss_seidel_step(Loop& loop);
  void report_discard(Loop& loop, int c, RunSummary& summary) const;
  void notify(Loop& loop, const StepPoint& point);

  // StepControl, for the observers.
  void stop(const std::string& reason) override;
  void set_real(const VariableRef& variable, double value) override;
  void set_integer(const VariableRef& variable, int value) override;
  void check_settable(const VariableRef& variable, bool real) const;

  const Scenario& scenario_;
  Plan& plan_;
  FmuLogSink sink_;
  std::vector<Exchange> exchange_;
  std::vector<double> reals_;  // every output's current value, slot per variable
  std::vector<int> integers_;
  std::vector<ValueSource> recorded_;
  std::vector<double> row_;
  std::vector<std::unique_ptr<ComponentGroup>> groups_;  // the one in this process first
  std::vector<std::vector<int>> group_members_;          // per group: its components
  std::vector<int> group_of_, member_of_;                // per component
  std::vector<const CallResult*> answer_;                // per group: its last call's result
  std::vector<char> called_;                             // per group: a call is out (Jacobi)
  Loop* loop_ = nullptr;                                 // the run under way
};

}  // namespace lifeline::master
