// The observers every run has: its statistics (the macro-step's wall-time percentiles and
// each component's time), and as asked real-time pacing and a progress line on stderr.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "step_observer.h"

namespace lifeline::master {

// Wall time of each macro-step (for the percentiles; thinned on very long runs) and of each
// component's steps; the run's wall time and real-time factor.
class StepStatistics : public StepObserver {
 public:
  StepStatistics(std::int64_t steps_planned, const std::vector<std::string>& components);
  void before_step(std::int64_t step, std::int64_t t_ns) override;
  void component_stepped(int component, double wall_s) override;
  void after_step(const StepPoint& point, StepControl& control) override;
  void finished(RunSummary& summary) override;

 private:
  std::int64_t keep_every_ = 1;
  std::vector<float> step_times_;
  std::vector<ComponentTiming> components_;
  double wall0_ = 0, step_wall0_ = 0;
};

// Paces the run against absolute wall-clock deadlines: the time reached, over `speed`, after
// the initial point. A step that ends after its deadline is an overrun.
class RealTimePacing : public StepObserver {
 public:
  RealTimePacing(std::int64_t start_ns, double speed) : start_ns_(start_ns), speed_(speed) {}
  void after_step(const StepPoint& point, StepControl& control) override;
  void finished(RunSummary& summary) override;

 private:
  std::int64_t start_ns_;
  double speed_;
  double wall0_ = 0;
  std::int64_t overruns_ = 0;
};

// "t = 12.340 / 150.000 s  8.2%  RTF 3.1" on stderr, at most five times a second, cleared at
// the end.
class ProgressLine : public StepObserver {
 public:
  ProgressLine(std::int64_t start_ns, std::int64_t stop_ns, std::int64_t steps_planned)
      : start_ns_(start_ns), stop_ns_(stop_ns), steps_(steps_planned) {}
  void after_step(const StepPoint& point, StepControl& control) override;
  void finished(RunSummary& summary) override;

 private:
  std::int64_t start_ns_, stop_ns_, steps_;
  double wall0_ = 0, last_ = 0;
};

}  // namespace lifeline::master
