// The component group in this process: its members' FMU instances, each acting in the order
// of the call on the inputs it was given (in a fresh call, over the group's links, on the new
// outputs of the members before it). A run's in-process components are one; a node process
// hosts one for the components placed on it, so both step them the same way.
#pragma once

#include <memory>
#include <vector>

#include "component_group.h"

namespace lifeline::master {

class LocalGroup : public ComponentGroup {
 public:
  LocalGroup(GroupSpec spec, FmuLogSink log);
  ~LocalGroup() override;
  LocalGroup(const LocalGroup&) = delete;
  LocalGroup& operator=(const LocalGroup&) = delete;

  void set_up(double start_time, double stop_time) override;
  std::span<double> real_inputs() override { return in_reals_; }
  std::span<int> integer_inputs() override { return in_integers_; }
  void add(int member, std::int64_t step_ns = 0) override;
  void set_real(int member, fmi2ValueReference vr, double value) override;
  void set_integer(int member, fmi2ValueReference vr, int value, bool boolean) override;
  void start(Act act, std::int64_t step, std::int64_t time_ns, bool fresh) override;
  const CallResult& finish() override;
  std::span<const double> real_outputs() const override { return out_reals_; }
  std::span<const int> integer_outputs() const override { return out_integers_; }

  int size() const;
  // The outputs as vectors, for a transport that points a sample at them.
  std::vector<double>& real_output_values() { return out_reals_; }
  std::vector<int>& integer_output_values() { return out_integers_; }

 private:
  struct Member;
  // An input or parameter set between calls, applied before the next one acts.
  struct Setting {
    int member = 0;
    fmi2ValueReference vr = 0;
    VarType type = VarType::real;
    double real = 0;
    int integer = 0;
  };
  void act(int member, std::size_t position);
  void apply_links(int member);
  void apply_settings(int& current);  // current: the member being set
  void set_inputs(Member& m);
  void get_outputs(Member& m);

  FmuLogSink log_;
  std::vector<Member> members_;
  std::vector<double> in_reals_, out_reals_;
  std::vector<int> in_integers_, out_integers_;
  std::vector<int> active_;  // the next call's members, in order (capacity: every member)
  std::vector<std::int64_t> step_ns_;
  std::size_t active_count_ = 0;
  std::vector<char> acted_;  // per member, in the call under way
  std::vector<Setting> settings_;
  Act act_ = Act::step;
  std::int64_t time_ns_ = 0;
  bool fresh_ = false;
  CallResult result_;
};

}  // namespace lifeline::master
