// Scoring a drill: the scenario's metrics, measured as the run goes (time to arrest a
// tumble, time to return, thruster-seconds, final distance, ...), its pass criteria, and the
// short report printed at the end and written beside results.csv.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "co_simulation.h"
#include "scenario.h"
#include "wiring.h"

namespace lifeline::master {

struct MetricValue {
  std::string name, unit;
  std::optional<double> value;  // absent: a settle metric that never settled
};

struct CriterionResult {
  const Criterion* criterion = nullptr;
  std::optional<double> value;
  bool passed = false;
};

class DrillScore : public StepObserver {
 public:
  DrillScore(const Scenario& scenario, const Plan& plan, const CoSimulation& sim);
  // After every macro-step (h_ns = 0 for the initial point). Allocates nothing.
  void observe(std::int64_t t_ns, std::int64_t h_ns);
  void after_step(const StepPoint& p, StepControl&) override { observe(p.t_ns, p.h_ns); }
  std::vector<MetricValue> metrics() const;
  std::vector<CriterionResult> criteria() const;
  bool passed() const;  // every criterion holds (true when there are none)
  // The value of a criterion's metric measured elsewhere: a comparison's "pair.variable"
  // (master/comparison.h), set once after the run, before criteria() and the report.
  void set_measured(const std::string& name, std::optional<double> value);

 private:
  struct Tracker {
    const Metric* spec;
    std::vector<ValueSource> of;
    double value = 0;  // integral / final / max
    bool has_value = false;
    std::int64_t settled_since_ns = 0;
    bool settled = false;
  };
  double measure(const Tracker& t) const;  // the norm or the sum of (of - center)
  bool within(const Tracker& t) const;
  std::vector<Tracker> trackers_;
  std::vector<MetricValue> measured_;  // set_measured()
  const Scenario& scenario_;
};

// The report: metrics, criteria, run statistics. Also the text written to report.txt.
std::string drill_report(const Scenario& scenario, const DrillScore& score,
                         const RunSummary& summary, const std::string& results_file);

}  // namespace lifeline::master
