#include "run_observers.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <thread>

#include "seconds.h"

namespace lifeline::master {

namespace {
using common::seconds;

double monotonic_now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

StepStatistics::StepStatistics(std::int64_t steps_planned,
                               const std::vector<std::string>& components)
    : keep_every_(std::max<std::int64_t>(1, steps_planned / 2'000'000)) {
  step_times_.reserve(static_cast<std::size_t>(steps_planned / keep_every_ + 1));
  for (const auto& name : components) components_.push_back({name, 0, 0, 0});
}

void StepStatistics::before_step(std::int64_t /*step*/, std::int64_t /*t_ns*/) {
  step_wall0_ = monotonic_now_s();
}

void StepStatistics::component_stepped(int component, double wall_s) {
  ComponentTiming& timing = components_[component];
  ++timing.steps;
  timing.total_s += wall_s;
  timing.max_s = std::max(timing.max_s, wall_s);
}

void StepStatistics::after_step(const StepPoint& point, StepControl& /*control*/) {
  const double now = monotonic_now_s();
  if (point.step == 0) {
    wall0_ = now;
    return;
  }
  if ((point.step - 1) % keep_every_ == 0)
    step_times_.push_back(static_cast<float>(now - step_wall0_));
}

void StepStatistics::finished(RunSummary& summary) {
  summary.wall_s = monotonic_now_s() - wall0_;
  summary.real_time_factor = summary.wall_s > 0 ? summary.simulated_s / summary.wall_s : 0;
  summary.components = components_;
  if (step_times_.empty()) return;
  std::sort(step_times_.begin(), step_times_.end());
  auto pct = [&](double p) {
    return static_cast<double>(step_times_[std::min(
        step_times_.size() - 1, static_cast<size_t>(p * static_cast<double>(step_times_.size())))]);
  };
  summary.step_p50_s = pct(0.5);
  summary.step_p99_s = pct(0.99);
  summary.step_max_s = static_cast<double>(step_times_.back());
}

void RealTimePacing::after_step(const StepPoint& point, StepControl& /*control*/) {
  const double now = monotonic_now_s();
  if (point.step == 0) {
    wall0_ = now;
    return;
  }
  const double deadline = wall0_ + seconds(point.t_ns - start_ns_) / speed_;
  if (now > deadline)
    ++overruns_;
  else
    std::this_thread::sleep_for(std::chrono::duration<double>(deadline - now));
}

void RealTimePacing::finished(RunSummary& summary) {
  summary.realtime = true;
  summary.overruns = overruns_;
}

void ProgressLine::after_step(const StepPoint& point, StepControl& /*control*/) {
  const double now = monotonic_now_s();
  if (point.step == 0) {
    wall0_ = last_ = now;
    return;
  }
  if (now - last_ <= 0.2) return;
  last_ = now;
  std::fprintf(stderr, "\r  t = %9.3f / %.3f s   %5.1f%%   RTF %.1f   ", seconds(point.t_ns),
               seconds(stop_ns_),
               100.0 * static_cast<double>(point.step) / static_cast<double>(steps_),
               seconds(point.t_ns - start_ns_) / (now - wall0_));
}

void ProgressLine::finished(RunSummary& /*summary*/) {
  std::fprintf(stderr, "\r%78s\r", "");
}

}  // namespace lifeline::master
