// The master algorithm: instantiate and initialise every component as FMI 2.0 says, then
// advance them at a fixed macro-step counted in integer nanoseconds, exchanging values
// Jacobi-style (everyone steps on the outputs of the last communication point) or
// Gauss-Seidel-style (in the order derived from the graph, each on the freshest values).
// A component with rate divider k steps every k-th macro-step with k times the step.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "fmu.h"
#include "result_writer.h"
#include "wiring.h"

namespace lifeline::dds {
class Cluster;
}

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

struct ComponentTiming {
  std::string name;
  std::int64_t steps = 0;
  double total_s = 0, max_s = 0;
};

struct RunSummary {
  std::int64_t steps_planned = 0, steps_done = 0;
  double simulated_s = 0, wall_s = 0, real_time_factor = 0;
  bool realtime = false;
  std::int64_t overruns = 0;  // macro-steps finished after their deadline (realtime only)
  double step_p50_s = 0, step_p99_s = 0, step_max_s = 0;
  std::vector<ComponentTiming> components;
  bool failed = false;
  bool ended_by_component = false;  // a component asked to terminate (Discard + Terminated)
  std::string failure;              // names the component, the step and the time
};

// Called after every macro-step with the time reached and the step taken.
using StepObserver = std::function<void(std::int64_t t_ns, std::int64_t h_ns)>;

class CoSimulation {
 public:
  CoSimulation(const Scenario& scenario, Plan& plan, FmuLogSink sink);
  ~CoSimulation();

  // Places every component on a node of its own in `cluster` (named after the component)
  // instead of in this process. Call before initialize(); the cluster must outlive the run.
  // The algorithm is the same: one round trip per node where an in-process run calls the
  // component, so results are the same bit for bit.
  void distribute(dds::Cluster& cluster);

  // Instantiate, set parameters, initialise (throws FmiError / ScenarioError naming the
  // component and the parameter).
  void initialize();

  // Runs to the stop time or the first failure; rows go to `results` as they are made.
  RunSummary run(ResultWriter& results, const RunOptions& options, const StepObserver& observer);

  ValueSource source(const VariableRef& v) const;
  std::vector<std::string> column_names() const;  // of plan.recorded, as "component.variable"

 private:
  struct Exchange;
  void set_inputs(int c);
  void get_outputs(int c);
  void record(ResultWriter& results, std::int64_t t_ns);
  void initialize_distributed();
  bool remote(int /*c*/) const { return cluster_ != nullptr; }  // all, or none, for now
  // Copies c's inputs into its node's command and writes it.
  void send(int c, int op, std::int64_t k, std::int64_t t_ns, std::int64_t h_ns);
  // After the node answered: throws if it failed, else copies its outputs (unless Discard)
  // and returns its status.
  fmi2Status receive(int c);

  const Scenario& scenario_;
  Plan& plan_;
  FmuLogSink sink_;
  std::vector<std::unique_ptr<FmuInstance>> instances_;
  std::vector<Exchange> exchange_;
  std::vector<double> reals_;  // every output's current value, slot per variable
  std::vector<int> integers_;
  std::vector<ValueSource> recorded_;
  std::vector<double> row_;
  dds::Cluster* cluster_ = nullptr;  // components run on nodes, node c = component c
};

}  // namespace lifeline::master
