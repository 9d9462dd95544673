#include "node_process.h"

#include <signal.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <random>
#include <stdexcept>

namespace lifeline::dds {

std::uint64_t new_run_id() {
  std::random_device rd;
  std::uint64_t id = (static_cast<std::uint64_t>(rd()) << 32) ^ rd();
  id ^= static_cast<std::uint64_t>(::getpid()) << 16;
  return id;
}

std::string run_tag(std::uint64_t run_id) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "run-%016llx", static_cast<unsigned long long>(run_id));
  return buf;
}

NodeProcesses::~NodeProcesses() {
  finish(2.0);
}

void NodeProcesses::spawn(const std::string& exe, const std::string& name, int domain,
                          const std::string& tag) {
  // Everything the child needs is built before fork: after fork only exec is safe (the
  // master may already run threads).
  const std::string d = std::to_string(domain);
  std::vector<std::string> args = {exe, "node", "--name", name, "--domain", d, "--tag", tag};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    // The report goes to stdout; a node only ever writes to stderr.
    ::dup2(STDERR_FILENO, STDOUT_FILENO);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  pids_.push_back(pid);
}

void NodeProcesses::kill(std::size_t index) {
  if (index < pids_.size()) ::kill(pids_[index], SIGKILL);
}

void NodeProcesses::finish(double grace_s) {
  timespec t0{};
  clock_gettime(CLOCK_MONOTONIC, &t0);
  auto elapsed = [&] {
    timespec t{};
    clock_gettime(CLOCK_MONOTONIC, &t);
    return static_cast<double>(t.tv_sec - t0.tv_sec) +
           1e-9 * static_cast<double>(t.tv_nsec - t0.tv_nsec);
  };
  std::vector<pid_t> left;
  for (;;) {
    left.clear();
    for (pid_t p : pids_) {
      int status = 0;
      const pid_t r = ::waitpid(p, &status, WNOHANG);
      if (r == 0) left.push_back(p);
    }
    pids_ = left;
    if (pids_.empty() || elapsed() > grace_s) break;
    ::usleep(2000);
  }
  for (pid_t p : pids_) {
    ::kill(p, SIGKILL);
    int status = 0;
    ::waitpid(p, &status, 0);
  }
  pids_.clear();
}

}  // namespace lifeline::dds
