// A component group: components hosted together, in this process or in a node process, that
// the master algorithm drives by calls ("these members, in this order, with these inputs:
// act, then give back your outputs and statuses"). The algorithm (co_simulation.h) knows
// groups only; a transport is an implementation of ComponentGroup (local_group.h in this
// process, dds/node_group.h over DDS, whose node process hosts a LocalGroup).
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "fmi2.h"
#include "fmu.h"

namespace lifeline::master {

// What a group is told about one member: its FMU, its parameters, and the value references
// it exchanges, in exchange order (Real; Integer and Enumeration; Boolean).
struct MemberSpec {
  std::string instance;
  std::filesystem::path fmu_file;  // absolute; a transport may send its bytes
  std::shared_ptr<Fmu> fmu;        // loaded: what a LocalGroup instantiates
  std::vector<std::pair<std::string, std::string>> parameters;  // name, text as written
  std::vector<fmi2ValueReference> in_real, in_int, in_bool, out_real, out_int, out_bool;
};

// A connection between two members, by position in the group's value vectors (integer: the
// Integer-then-Boolean vector). In a call made `fresh` (Gauss-Seidel), an input whose source
// member acted earlier in the same call takes that member's new output.
struct GroupLink {
  bool integer = false;
  std::uint32_t from_output = 0, to_input = 0;
  std::int32_t from_member = 0, to_member = 0;
};

struct GroupSpec {
  std::vector<MemberSpec> members;
  std::vector<GroupLink> links;
};

// Where one member's values sit in its group's vectors (integers: its Integer values, then
// its Boolean ones).
struct MemberSlots {
  std::size_t in_real = 0, in_int = 0, out_real = 0, out_int = 0;
};
// Each member's slots, in order; *totals gets the vectors' sizes.
std::vector<MemberSlots> member_slots(const std::vector<MemberSpec>& members,
                                      MemberSlots* totals = nullptr);

// What the members of one call do. The numbers are the DDS protocol's (dds/protocol.h).
enum class Act : std::int32_t {
  exchange = 1,   // set inputs, get outputs (the initialisation's propagation)
  exit_init = 2,  // exit initialisation mode
  step = 3,       // set inputs, do_step, get outputs
};

// What one call gave back.
struct CallResult {
  fmi2Status status = fmi2OK;  // the worst status returned (OK, Warning, Discard)
  // The first member that returned fmi2Discard (its outputs are not read), else -1; with
  // fmi2GetBooleanStatus(fmi2Terminated) and fmi2GetRealStatus(LastSuccessfulTime).
  int discarded = -1;
  bool terminated = false;
  std::optional<double> last_successful_time;
  // An FMI call threw (or the call was malformed): in member failed_member (-1: the group as
  // a whole), saying `message`. The members after it in the call did not act.
  bool failed = false;
  int failed_member = -1;
  std::string message;
  // Per member: the wall time of its act in the last call it was in (on a node: the round
  // trip of that call).
  std::vector<double> wall_s;
};

// A set-up that failed on one member (and, when setting a parameter failed, the index of
// the parameter in its MemberSpec); what() says why.
struct MemberFailure : std::runtime_error {
  MemberFailure(const std::string& what, int member_, int parameter_ = -1)
      : std::runtime_error(what), member(member_), parameter(parameter_) {}
  int member, parameter;
};

class ComponentGroup {
 public:
  virtual ~ComponentGroup() = default;

  // Instantiates every member, sets its parameters, sets up the experiment and enters
  // initialisation; the outputs then hold the initial ones. Throws MemberFailure.
  virtual void set_up(double start_time, double stop_time) = 0;

  // The next call's inputs, member after member (member_slots), to fill before start().
  virtual std::span<double> real_inputs() = 0;
  virtual std::span<int> integer_inputs() = 0;
  // Member m acts in the next call, after those added before it, stepping by step_ns.
  virtual void add(int member, std::int64_t step_ns = 0) = 0;
  // An input or tunable parameter of member m takes this value before the next call.
  virtual void set_real(int member, fmi2ValueReference vr, double value) = 0;
  virtual void set_integer(int member, fmi2ValueReference vr, int value, bool boolean) = 0;
  // Starts the call: the members added act in their order, at time_ns of macro-step `step`
  // (-1 in initialisation). fresh: the links apply (GroupLink).
  virtual void start(Act act, std::int64_t step, std::int64_t time_ns, bool fresh) = 0;
  // Waits for the call to end; a group in this process acts here, so its work overlaps with
  // that of the groups started before it. Throws when the group stopped answering (lost).
  virtual const CallResult& finish() = 0;
  // Every member's outputs after the last call, member after member.
  virtual std::span<const double> real_outputs() const = 0;
  virtual std::span<const int> integer_outputs() const = 0;
};

// What hosts groups outside this process (the nodes of a cluster): it makes group `name`
// from its spec. call_timeout_ns: how long one call may take before the group is given up
// (the scenario's step_timeout); log: the members' FMU log messages.
class GroupHost {
 public:
  virtual ~GroupHost() = default;
  virtual std::unique_ptr<ComponentGroup> make_group(const std::string& name, GroupSpec spec,
                                                     std::int64_t call_timeout_ns,
                                                     FmuLogSink log) = 0;
};

}  // namespace lifeline::master
