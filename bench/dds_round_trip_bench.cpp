// What a distributed macro-step costs, against what a bare DDS round trip costs on the same
// loopback configuration (master/dds/raii.cpp: lo only, no multicast, unicast peer
// 127.0.0.1, a discovery tag of its own):
//   - 1 to 5 feedthrough FMUs (tests/fmus), chained u_real <- y_real, each on a node process
//     of its own, Jacobi (the nodes step in parallel), 2000 macro-steps each: the wall time
//     per macro-step, median and p99 (RunSummary, measured by the master);
//   - ddsperf ping-pong (cyclonedds-tools) between two processes for 5 s, with the same
//     configuration in CYCLONEDDS_URI: its per-second medians and 99th percentiles of the
//     round trip (ping written to pong received), the median of those.
// It prints both and their ratio. Not part of ctest (a plain program, not Google Benchmark:
// it needs percentiles of its own samples). Run, on an otherwise idle machine:
//   build/release/bin/dds_round_trip_bench [steps]
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cluster.h"
#include "co_simulation.h"
#include "node_process.h"
#include "raii.h"
#include "result_writer.h"
#include "scenario.h"
#include "wiring.h"

namespace fs = std::filesystem;
namespace dds = lifeline::dds;
namespace m = lifeline::master;

namespace {

struct Percentiles {
  double median_us = 0, p99_us = 0;
  bool ok = false;
};

Percentiles macro_step(const fs::path& dir, int nodes, int steps) {
  const fs::path file = dir / ("chain" + std::to_string(nodes) + ".yaml");
  {
    std::ofstream out(file);
    out << "scenario: chain" << nodes << "\ntime: {stop: " << steps
        << ", step: 1}\nalgorithm: jacobi\ncomponents:\n";
    for (int i = 0; i < nodes; ++i) out << "  ft" << i << ": {fmu: feedthrough}\n";
    if (nodes > 1) out << "connections:\n";
    for (int i = 1; i < nodes; ++i)
      out << "  - {from: ft" << i - 1 << ".y_real, to: ft" << i << ".u_real}\n";
  }
  const m::Scenario s = m::load_scenario(file);
  m::Plan plan = m::plan_scenario(s, LIFELINE_FMU_DIR);
  const std::uint64_t run = dds::new_run_id();
  const int domain = dds::Participant::domain_for(run);
  const std::string tag = dds::run_tag(run);
  dds::NodeProcesses processes;
  for (const auto& c : plan.components) processes.spawn(LIFELINE_EXE, c.name, domain, tag);
  dds::Cluster cluster(run, domain, tag);
  m::CoSimulation sim(s, plan, [](const m::FmuLogMessage&) {});
  sim.distribute(cluster);
  sim.initialize();
  m::ResultWriter results(dir / ("results" + std::to_string(nodes) + ".csv"), sim.column_names());
  const m::RunSummary summary = sim.run(results, {}, {});
  Percentiles p;
  p.ok = !summary.failed && summary.steps_done == steps;
  if (!p.ok) std::fprintf(stderr, "%d nodes: %s\n", nodes, summary.failure.c_str());
  p.median_us = summary.step_p50_s * 1e6;
  p.p99_us = summary.step_p99_s * 1e6;
  return p;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

// The number after `key` in `line` ("50% 22.6us" -> 22.6), or -1.
double field(const std::string& line, const std::string& key) {
  const auto at = line.find(key);
  if (at == std::string::npos) return -1;
  return std::atof(line.c_str() + at + key.size());
}

// ddsperf ping against ddsperf pong, each a process of its own, for `seconds` s.
Percentiles ddsperf(const std::string& exe, int seconds) {
  Percentiles p;
  const std::uint64_t run = dds::new_run_id();
  const std::string domain = std::to_string(dds::Participant::domain_for(run));
  ::setenv("CYCLONEDDS_URI", dds::loopback_config(dds::run_tag(run) + "-ddsperf").c_str(), 1);
  // pong: a child of ours, stopped and reaped after the ping.
  const std::string limit = std::to_string(seconds + 5);
  std::vector<std::string> args = {exe, "-i", domain, "-D", limit, "pong", "waitset"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pong = ::fork();
  if (pong < 0) return p;
  if (pong == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, STDOUT_FILENO);
    ::dup2(null, STDERR_FILENO);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  const std::string ping =
      exe + " -i " + domain + " -D " + std::to_string(seconds) + " ping waitset 2>&1";
  FILE* out = ::popen(ping.c_str(), "r");
  if (!out) return p;
  std::vector<double> medians, p99s;
  char buf[1024];
  bool first = true;
  while (std::fgets(buf, sizeof buf, out)) {
    const std::string line = buf;
    if (line.find(" size ") == std::string::npos || line.find(" cnt ") == std::string::npos)
      continue;
    if (first) {  // the first second includes discovery and warm-up
      first = false;
      continue;
    }
    const double med = field(line, " 50% "), p99 = field(line, " 99% ");
    if (med > 0 && p99 > 0) {
      medians.push_back(med);
      p99s.push_back(p99);
    }
  }
  ::pclose(out);
  ::kill(pong, SIGTERM);
  int status = 0;
  ::waitpid(pong, &status, 0);
  ::unsetenv("CYCLONEDDS_URI");
  p.ok = !medians.empty();
  p.median_us = median(medians);
  p.p99_us = median(p99s);
  return p;
}

std::string find_ddsperf() {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin";
  for (std::size_t at = 0; at <= dirs.size();) {
    const std::size_t end = std::min(dirs.find(':', at), dirs.size());
    const fs::path candidate = fs::path(dirs.substr(at, end - at)) / "ddsperf";
    if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
    at = end + 1;
  }
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  const int steps = argc > 1 ? std::atoi(argv[1]) : 2000;
  if (steps < 100) {
    std::fprintf(stderr, "usage: %s [steps >= 100]\n", argv[0]);
    return 2;
  }
  const fs::path dir =
      fs::temp_directory_path() / ("lifeline-dds-bench-" + std::to_string(::getpid()));
  fs::create_directories(dir);

  std::printf(
      "Distributed macro-step, feedthrough chain, Jacobi, one node per component, %d steps\n",
      steps);
  std::vector<Percentiles> rows;
  for (int n = 1; n <= 5; ++n) {
    rows.push_back(macro_step(dir, n, steps));
    std::printf("  %d node%s  median %8.1f us   p99 %8.1f us%s\n", n, n == 1 ? " " : "s",
                rows.back().median_us, rows.back().p99_us, rows.back().ok ? "" : "  (FAILED)");
    std::fflush(stdout);
  }

  const std::string exe = find_ddsperf();
  Percentiles perf;
  if (exe.empty()) {
    std::printf("ddsperf not found (apt-get install cyclonedds-tools): no DDS baseline\n");
  } else {
    perf = ddsperf(exe, 5);
    std::printf("ddsperf ping-pong round trip, same loopback configuration, 5 s (%s)\n",
                exe.c_str());
    if (perf.ok)
      std::printf("  median %8.1f us   p99 %8.1f us   (medians of the per-second figures)\n",
                  perf.median_us, perf.p99_us);
    else
      std::printf("  no ddsperf figures (could not parse its output)\n");
  }
  if (perf.ok) {
    std::printf("Ratio macro-step / DDS round trip (median, p99)\n");
    for (int n = 1; n <= 5; ++n)
      std::printf("  %d node%s  %6.2f x   %6.2f x\n", n, n == 1 ? " " : "s",
                  rows[n - 1].median_us / perf.median_us, rows[n - 1].p99_us / perf.p99_us);
  }
  std::error_code ec;
  fs::remove_all(dir, ec);
  bool ok = perf.ok || exe.empty();
  for (const auto& r : rows) ok = ok && r.ok;
  return ok ? 0 : 1;
}
