#include "drill_report.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "seconds.h"

namespace lifeline::master {

DrillScore::DrillScore(const Scenario& scenario, const Plan& plan, const CoSimulation& sim)
    : scenario_(scenario) {
  for (const auto& m : plan.metrics) {
    Tracker t{m.spec, {}};
    for (const auto& v : m.of) t.of.push_back(sim.source(v));
    trackers_.push_back(std::move(t));
  }
}

double DrillScore::measure(const Tracker& t) const {
  const auto& c = t.spec->center;
  double sum = 0, squares = 0;
  for (size_t i = 0; i < t.of.size(); ++i) {
    const double d = t.of[i].get() - (c.empty() ? 0.0 : c[i]);
    sum += d;
    squares += d * d;
  }
  return t.spec->norm ? std::sqrt(squares) : sum;
}

bool DrillScore::within(const Tracker& t) const {
  if (t.spec->norm) return measure(t) <= t.spec->within;
  const auto& c = t.spec->center;
  for (size_t i = 0; i < t.of.size(); ++i)
    if (std::fabs(t.of[i].get() - (c.empty() ? 0.0 : c[i])) > t.spec->within) return false;
  return true;
}

void DrillScore::observe(std::int64_t t_ns, std::int64_t h_ns) {
  for (auto& t : trackers_) {
    switch (t.spec->kind) {
      case MetricKind::settle:
        // The time from which the condition holds to the end of the run.
        if (!within(t)) {
          t.settled = false;
        } else if (!t.settled) {
          t.settled = true;
          t.settled_since_ns = t_ns;
        }
        break;
      case MetricKind::integral:
        // The value after a step stands for the whole step (commands are held over it).
        if (h_ns > 0) t.value += measure(t) * static_cast<double>(h_ns) / 1e9;
        t.has_value = true;
        break;
      case MetricKind::final:
        t.value = measure(t);
        t.has_value = true;
        break;
      case MetricKind::max:
        t.value = t.has_value ? std::max(t.value, measure(t)) : measure(t);
        t.has_value = true;
        break;
    }
  }
}

std::vector<MetricValue> DrillScore::metrics() const {
  std::vector<MetricValue> out;
  for (const auto& t : trackers_) {
    MetricValue v{t.spec->name, t.spec->unit, std::nullopt};
    if (t.spec->kind == MetricKind::settle) {
      if (t.settled) v.value = common::seconds(t.settled_since_ns - scenario_.time.start_ns);
    } else if (t.has_value) {
      v.value = t.value;
    }
    out.push_back(v);
  }
  return out;
}

std::vector<CriterionResult> DrillScore::criteria() const {
  const auto values = metrics();
  std::vector<CriterionResult> out;
  for (const auto& c : scenario_.pass) {
    CriterionResult r{&c, std::nullopt, false};
    for (const auto& v : values)
      if (v.name == c.metric) r.value = v.value;
    for (const auto& v : measured_)
      if (v.name == c.metric) r.value = v.value;
    r.passed = r.value.has_value() && (!c.below || *r.value < *c.below) &&
               (!c.above || *r.value > *c.above);
    out.push_back(r);
  }
  return out;
}

void DrillScore::set_measured(const std::string& name, std::optional<double> value) {
  for (auto& v : measured_)
    if (v.name == name) {
      v.value = value;
      return;
    }
  measured_.push_back(MetricValue{name, "", value});
}

bool DrillScore::passed() const {
  for (const auto& c : criteria())
    if (!c.passed) return false;
  return true;
}

std::string drill_report(const Scenario& scenario, const DrillScore& score,
                         const RunSummary& summary, const std::string& results_file) {
  std::ostringstream o;
  char buf[512];
  const bool has_criteria = !scenario.pass.empty();
  const bool pass = !summary.failed && score.passed();
  o << "Drill " << scenario.name << ": "
    << (summary.failed ? "ABORTED" : (has_criteria ? (pass ? "PASS" : "FAIL") : "done")) << "\n";
  if (!scenario.description.empty()) o << "  " << scenario.description << "\n";
  if (summary.failed || summary.ended_by_component) o << "  " << summary.failure << "\n";
  const auto metrics = score.metrics();
  if (!metrics.empty()) o << "\n  Metrics\n";
  for (const auto& m : metrics) {
    // Small values (a solver residual, a penetration) in scientific notation, where three
    // decimals would show nothing.
    if (m.value && *m.value != 0 && std::abs(*m.value) < 0.01)
      std::snprintf(buf, sizeof buf, "    %-22s %12.3e %s\n", m.name.c_str(), *m.value,
                    m.unit.c_str());
    else if (m.value)
      std::snprintf(buf, sizeof buf, "    %-22s %12.3f %s\n", m.name.c_str(), *m.value,
                    m.unit.c_str());
    else
      std::snprintf(buf, sizeof buf, "    %-22s %12s\n", m.name.c_str(), "never");
    o << buf;
  }
  const auto criteria = score.criteria();
  if (!criteria.empty()) o << "\n  Pass criteria\n";
  for (const auto& c : criteria) {
    char bound[96] = "";
    if (c.criterion->below && c.criterion->above)
      std::snprintf(bound, sizeof bound, "between %g and %g", *c.criterion->above,
                    *c.criterion->below);
    else if (c.criterion->below)
      std::snprintf(bound, sizeof bound, "below %g", *c.criterion->below);
    else if (c.criterion->above)
      std::snprintf(bound, sizeof bound, "above %g", *c.criterion->above);
    std::snprintf(buf, sizeof buf, "    %-4s %-22s %s\n", c.passed ? "ok" : "FAIL",
                  c.criterion->metric.c_str(), bound);
    o << buf;
  }
  std::snprintf(buf, sizeof buf,
                "\n  Run: %lld of %lld steps, %.3f s simulated in %.3f s wall (real-time factor "
                "%.1f), macro-step p50 %.1f us, p99 %.1f us, max %.1f us",
                static_cast<long long>(summary.steps_done),
                static_cast<long long>(summary.steps_planned), summary.simulated_s, summary.wall_s,
                summary.real_time_factor, summary.step_p50_s * 1e6, summary.step_p99_s * 1e6,
                summary.step_max_s * 1e6);
  o << buf;
  if (summary.realtime) o << ", " << summary.overruns << " overruns of the real-time deadline";
  o << "\n";
  for (const auto& c : summary.components) {
    std::snprintf(buf, sizeof buf, "    %-12s %8lld steps, mean %.2f us, max %.1f us\n",
                  c.name.c_str(), static_cast<long long>(c.steps),
                  c.steps ? c.total_s / static_cast<double>(c.steps) * 1e6 : 0.0, c.max_s * 1e6);
    o << buf;
  }
  o << "  Results: " << results_file << "\n";
  return o.str();
}

}  // namespace lifeline::master
