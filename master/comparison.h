// Verification studies: two components with the same interface run side by side, fed the same
// inputs, compared every macro-step; the members' structure chooses the measure (attitude angle,
// Euclidean norm, absolute difference): docs/verification.md, "How a comparison measures".
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "co_simulation.h"
#include "fmu.h"
#include "result_writer.h"
#include "scenario.h"
#include "wiring.h"

namespace lifeline::master {

enum class MeasureKind {
  absolute,  // one scalar: |a - b|
  norm,      // several members: the Euclidean norm of a - b
  attitude,  // members w, x, y, z: the angle between the two attitudes, rad
};

// One listed variable of a comparison, resolved on both components.
struct Measure {
  std::string name;         // as listed: "r"
  std::string unit;         // of the measure: the members' unit; "rad" for an attitude
  std::string description;  // of the first member in a's model description
  MeasureKind kind = MeasureKind::absolute;
  std::vector<const ScalarVariable*> a, b;  // member by member; w, x, y, z for an attitude
};

struct ComparisonPlan {
  const Comparison* spec = nullptr;
  int a = -1, b = -1;  // component indices in the plan
  std::vector<Measure> measures;
};

// Expands the comparison's variables on the two model descriptions (labels name the
// components in messages, e.g. "'body_sie' (body_dynamics)"). Throws ScenarioError at the
// listed variable, field "<field>.variables[i]", when a member is missing on one side, is not
// an output, is a String, or differs in type or unit.
std::vector<Measure> resolve_measures(const Comparison& comparison, const std::string& field,
                                      const std::string& a_label, const ModelDescription& a,
                                      const std::string& b_label, const ModelDescription& b);

// Every comparison of the scenario against the plan's FMUs (field "compare[i]").
std::vector<ComparisonPlan> plan_comparisons(const Scenario& scenario, const Plan& plan);

// The angle between the attitudes of two quaternions (w, x, y, z; any non-zero scale),
// rad in [0, pi].
double attitude_angle(const double* qa, const double* qb);

// One measure of one comparison after (or during) the run.
struct MeasureResult {
  std::string column;  // "pair.variable"
  std::string unit;
  std::optional<double> max;  // absent before the first observation; NaN if it became NaN
  std::int64_t max_t_ns = 0;  // first time the largest value was reached
  double final = 0;
};

class DivergenceStudy : public StepObserver {
 public:
  // Points per plotted line: each is the largest value of its share of the macro-steps.
  static constexpr int kPlotPoints = 2000;

  DivergenceStudy(const Scenario& scenario, const Plan& plan,
                  std::vector<ComparisonPlan> comparisons, const CoSimulation& sim);
  DivergenceStudy(const DivergenceStudy&) = delete;  // its tracks point into comparisons_
  DivergenceStudy& operator=(const DivergenceStudy&) = delete;

  // divergence.csv's columns after `time`: "pair.variable", one per measure.
  std::vector<std::string> column_names() const;
  // Where the rows go (nullptr: nowhere): one at each row of results.csv (record.every).
  void write_rows_to(ResultWriter* csv) { csv_ = csv; }

  // After every macro-step (h_ns = 0 for the initial point). Allocates nothing.
  void observe(std::int64_t t_ns, std::int64_t h_ns);
  void after_step(const StepPoint& p, StepControl&) override { observe(p.t_ns, p.h_ns); }

  std::vector<MeasureResult> results() const;  // in column order
  // The largest divergence of "pair.variable"; absent if unknown or never observed.
  std::optional<double> max_of(const std::string& column) const;

  // The table: per comparison, each measure's largest value, its time and the final value,
  // then the cost of each component per simulated second and their ratio.
  std::string report(const RunSummary& summary) const;
  // The plot: one panel per variable name, log-scale y, one line per comparison.
  std::string svg() const;

  const std::vector<ComparisonPlan>& comparisons() const { return comparisons_; }

 private:
  struct Track {
    int comparison = 0;
    const Measure* measure = nullptr;
    std::size_t begin = 0, end = 0;  // members in a_ / b_
    std::string column;
    double max = 0, final = 0;
    std::int64_t max_t_ns = 0;
    bool observed = false;
    std::vector<double> bucket_max;  // kPlotPoints, preallocated
    std::vector<std::int64_t> bucket_t_ns;
    std::vector<char> bucket_filled;
  };
  double measure(const Track& t) const;

  const Scenario& scenario_;
  std::vector<std::string> names_;   // of the plan's components
  std::vector<std::string> models_;  // their model names
  std::vector<ComparisonPlan> comparisons_;
  std::vector<ValueSource> a_, b_;
  std::vector<Track> tracks_;
  std::vector<double> row_;
  ResultWriter* csv_ = nullptr;
  std::int64_t steps_ = 0;
};

}  // namespace lifeline::master
