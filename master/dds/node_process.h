// Local node processes for `lifeline run --distributed`: the same `lifeline` binary started
// as `lifeline node --name NAME --domain D --tag T`, stopped and reaped at the end.
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <string>
#include <vector>

namespace lifeline::dds {

// A fresh run id (random, so two runs at once differ) and the tag derived from it.
std::uint64_t new_run_id();
std::string run_tag(std::uint64_t run_id);

class NodeProcesses {
 public:
  NodeProcesses() = default;
  ~NodeProcesses();  // finish(2 s)
  NodeProcesses(const NodeProcesses&) = delete;
  NodeProcesses& operator=(const NodeProcesses&) = delete;

  // fork/exec of `exe node --name NAME --domain D --tag T`; throws if fork fails.
  void spawn(const std::string& exe, const std::string& name, int domain, const std::string& tag);
  // Waits up to grace_s for every node to exit (after the master told them to stop), then
  // SIGKILLs the rest; reaps all.
  void finish(double grace_s);
  // SIGKILLs the index-th node spawned (one that will not obey a stop: hung or lost); it is
  // reaped by finish(). Before finish() only.
  void kill(std::size_t index);
  // The nodes' pids in spawn order (tests of a lost node); empty after finish().
  const std::vector<pid_t>& pids() const { return pids_; }

 private:
  std::vector<pid_t> pids_;
};

}  // namespace lifeline::dds
