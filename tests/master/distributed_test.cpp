// Distributed runs over Cyclone DDS (loopback): `lifeline run --distributed` gives the same
// results.csv, byte for byte, as the in-process run (Gauss-Seidel, Jacobi, failures and
// discards); a killed node is named within 1 s and the completed steps are kept; nodes leave
// when the master dies; the master's macro-step allocates nothing; and a node and the master
// both count and ignore stale, duplicate, foreign and out-of-order samples; a node hung in
// doStep is given up after the scenario's step_timeout; two runs at once, even on one DDS
// domain, stay apart; and a node or a master of another protocol version is refused.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <ctime>
#include <iomanip>
#include <sstream>
#include <thread>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "allocation_counter.h"
#include "cluster.h"
#include "co_simulation.h"
#include "drill_report.h"
#include "lifeline.h"
#include "node_process.h"
#include "processes.h"
#include "scenario.h"
#include "scratch_dir.h"
#include "test_files.h"
#include "wiring.h"

namespace fs = std::filesystem;
using lifeline::testing::children;
using lifeline::testing::lines;
using lifeline::testing::running;
using lifeline::testing::slurp;
using lifeline::testing::start;
namespace dds = lifeline::dds;

namespace {

using Result = lifeline::testing::CommandResult;
Result lifeline(const std::string& args) {
  return lifeline::testing::run_lifeline(args);
}

class Distributed : public lifeline::testing::ScratchDirTest {
 protected:
  // Runs `scenario` in process and distributed; both results.csv files.
  std::pair<std::string, std::string> both_ways(const fs::path& scenario) {
    const auto a =
        lifeline("run " + scenario.string() + " --no-progress -o " + (dir_ / "a").string());
    EXPECT_EQ(a.code, 0) << a.output;
    const auto b = lifeline("run " + scenario.string() + " --no-progress --distributed -o " +
                            (dir_ / "b").string());
    EXPECT_EQ(b.code, 0) << b.output;
    EXPECT_NE(b.output.find("distributed over 3 local nodes"), std::string::npos) << b.output;
    return {slurp(dir_ / "a" / "results.csv"), slurp(dir_ / "b" / "results.csv")};
  }

  const fs::path drill_ = fs::path(LIFELINE_SOURCE_DIR) / "scenarios" / "tumble_arrest.yaml";
};

TEST_F(Distributed, GaussSeidelResultsAreByteIdenticalToInProcess) {
  const auto [in_process, distributed] = both_ways(drill_);
  ASSERT_GT(in_process.size(), 100000u);
  EXPECT_TRUE(in_process == distributed) << "results.csv differs";
}

TEST_F(Distributed, JacobiResultsAreByteIdenticalToInProcess) {
  std::string text = slurp(drill_);
  const std::string gs = "algorithm: gauss_seidel";
  ASSERT_NE(text.find(gs), std::string::npos);
  text.replace(text.find(gs), gs.size(), "algorithm: jacobi");
  const fs::path scenario = dir_ / "jacobi.yaml";
  std::ofstream(scenario) << text;
  const auto [in_process, distributed] = both_ways(scenario);
  ASSERT_GT(in_process.size(), 100000u);
  EXPECT_TRUE(in_process == distributed) << "results.csv differs";
}

// A component that fails, discards a step, or ends the run: the same exit code, the same
// message (naming the component, the step and the time) and the same results either way.
TEST_F(Distributed, FailuresAndDiscardsAreReportedAsInProcess) {
  const std::string head =
      "time: {stop: 2, step: 0.1}\ncomponents:\n  decay: {fmu: exp_decay, parameters: {k: 1, "
      "x0: 1}}\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"broken", "  broken: {fmu: error_at, parameters: {t_error: 0.5}}\n"},
      {"discards", "  odd: {fmu: discard_at, parameters: {t_discard: 0.7}}\n"},
      {"ends", "  odd: {fmu: discard_at, parameters: {t_discard: 0.7, terminate: true}}\n"}};
  for (const auto& [name, component] : cases) {
    const fs::path file = dir_ / (name + ".yaml");
    std::ofstream(file) << "scenario: " << name << "\n" << head << component;
    const auto a = lifeline("run " + file.string() + " --no-progress -o " + (dir_ / name).string());
    const auto b = lifeline("run " + file.string() + " --no-progress --distributed -o " +
                            (dir_ / (name + "-d")).string());
    EXPECT_EQ(a.code, b.code) << a.output << b.output;
    auto failure = [](const std::string& out) {
      const auto at = out.find("\n  component '");
      return at == std::string::npos ? std::string("(none)")
                                     : out.substr(at, out.find('\n', at + 1) - at);
    };
    EXPECT_NE(failure(a.output), "(none)") << a.output;
    EXPECT_EQ(failure(a.output), failure(b.output)) << name;
    EXPECT_EQ(slurp(dir_ / name / "results.csv"), slurp(dir_ / (name + "-d") / "results.csv"))
        << name;
  }
}

// A node killed mid-run: the master notices by liveliness (500 ms lease), names the node,
// its component, the step and the time, exits 3, and results.csv keeps every completed step.
TEST_F(Distributed, AKilledNodeIsNamedAndTheCompletedStepsAreKept) {
  const fs::path out = dir_ / "out", log = dir_ / "run.txt";
  // Paced at 10x real time so that the run is still going when the node is killed.
  const pid_t run = start({"run", drill_.string(), "--no-progress", "--realtime", "--speed", "10",
                           "--distributed", "-o", out.string()},
                          log);
  ASSERT_GT(run, 0);
  using clock = std::chrono::steady_clock;
  const auto give_up = clock::now() + std::chrono::seconds(20);
  std::vector<pid_t> body;
  while ((body.empty() || lines(out / "results.csv") < 300) && clock::now() < give_up) {
    body = children(run, "--name body");
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_EQ(body.size(), 1u) << slurp(log);
  const std::vector<pid_t> all_nodes = children(run, " node ");
  ASSERT_EQ(all_nodes.size(), 3u);
  const auto killed_wall = std::chrono::system_clock::now();
  ASSERT_EQ(::kill(body[0], SIGKILL), 0);
  const auto killed = clock::now();
  int status = 0;
  ASSERT_EQ(::waitpid(run, &status, 0), run);
  const double took = std::chrono::duration<double>(clock::now() - killed).count();
  const std::string text = slurp(log);
  ASSERT_TRUE(WIFEXITED(status)) << text;
  EXPECT_EQ(WEXITSTATUS(status), 3) << text;
  // Noticed within 1 s (the lease is 500 ms): the error's log time against the kill's.
  // The first error line's time stamp, "[YYYY-mm-dd HH:MM:SS.mmm] [lifeline] [error]" (parsed
  // by hand: GCC 12's std::regex trips -Wmaybe-uninitialized in the sanitizer build).
  const std::size_t error_at = text.find("] [lifeline] [error]");
  ASSERT_NE(error_at, std::string::npos) << text;
  const std::size_t stamp_at = text.rfind('[', error_at);
  ASSERT_NE(stamp_at, std::string::npos) << text;
  const std::string stamp = text.substr(stamp_at + 1, error_at - stamp_at - 1);
  ASSERT_EQ(stamp.size(), 23u) << stamp;
  std::tm tm{};
  std::istringstream(stamp.substr(0, 19)) >> std::get_time(&tm, "%Y-%m-%d %H:%M:%S");
  tm.tm_isdst = -1;
  const auto logged = std::chrono::system_clock::from_time_t(std::mktime(&tm)) +
                      std::chrono::milliseconds(std::stoi(stamp.substr(20, 3)));
  const double noticed = std::chrono::duration<double>(logged - killed_wall).count();
  EXPECT_LT(noticed, 1.0) << text;
  EXPECT_GT(noticed, -0.01) << text;
  // The rest is the report and the other nodes' exit.
  EXPECT_LT(took, 3.0) << text;
  const std::string failed = "component 'body' failed at step ";
  const std::size_t at = text.find(failed);
  ASSERT_NE(at, std::string::npos) << text;
  std::size_t used = 0;
  const long step = std::stol(text.substr(at + failed.size()), &used);
  const std::string rest = text.substr(at + failed.size() + used);
  ASSERT_EQ(rest.rfind(" (t = ", 0), 0u) << rest;
  const double t = std::stod(rest.substr(6));
  EXPECT_NE(rest.find(" s): node 'body' (component: body) lost liveliness"), std::string::npos)
      << rest;
  EXPECT_GT(step, 200);
  EXPECT_DOUBLE_EQ(t, 0.01 * static_cast<double>(step));
  // The header, the row at t = 0 and one row per completed step.
  EXPECT_EQ(lines(out / "results.csv"), static_cast<std::size_t>(step) + 2);
  // Every node process is gone (reaped by the master).
  for (pid_t p : all_nodes) EXPECT_NE(::kill(p, 0), 0) << p;
}

// A node whose FMU hangs in doStep (tests/fmus/hang_at) stays alive for DDS (AUTOMATIC
// liveliness is asserted by Cyclone's threads), so only the step timeout catches it: the same
// clean failure as a lost node, exit 3, the node, its component, the step and the time named,
// every completed row kept, every node process killed and reaped, and all within seconds.
TEST_F(Distributed, AHungNodeIsGivenUpAfterTheStepTimeout) {
  for (const std::string algorithm : {"gauss_seidel", "jacobi"}) {
    SCOPED_TRACE(algorithm);
    const fs::path file = dir_ / (algorithm + ".yaml"), out = dir_ / algorithm,
                   log = dir_ / (algorithm + ".txt");
    std::ofstream(file) << "scenario: hang\ntime: {stop: 2, step: 0.1}\nalgorithm: " << algorithm
                        << "\nstep_timeout: 1\ncomponents:\n"
                           "  decay: {fmu: exp_decay, parameters: {k: 1, x0: 1}}\n"
                           "  hang: {fmu: hang_at, parameters: {t_hang: 0.5}}\n";
    using clock = std::chrono::steady_clock;
    const auto started = clock::now();
    const pid_t run =
        start({"run", file.string(), "--no-progress", "--distributed", "-o", out.string()}, log);
    ASSERT_GT(run, 0);
    // The nodes, seen while the master waits for the hung one.
    std::vector<pid_t> nodes;
    int status = 0;
    pid_t done = 0;
    while (done == 0 && clock::now() - started < std::chrono::seconds(20)) {
      if (nodes.size() < 2) nodes = children(run, " node ");
      done = ::waitpid(run, &status, WNOHANG);
      if (done == 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (done == 0) {
      ::kill(run, SIGKILL);
      ::waitpid(run, &status, 0);
    }
    const double took = std::chrono::duration<double>(clock::now() - started).count();
    const std::string text = slurp(log);
    ASSERT_EQ(done, run) << "the run did not end within 20 s\n" << text;
    ASSERT_TRUE(WIFEXITED(status)) << text;
    EXPECT_EQ(WEXITSTATUS(status), 3) << text;
    EXPECT_NE(text.find("component 'hang' failed at step 5 (t = 0.5 s): node 'hang' (component: "
                        "hang) did not answer within 1 s (step timeout)"),
              std::string::npos)
        << text;
    // Started, set up, five steps, one second of waiting, the report: a few seconds at most.
    EXPECT_LT(took, 6.0) << text;
    // The header, the row at t = 0 and the five completed steps.
    EXPECT_EQ(lines(out / "results.csv"), 7u) << text;
    ASSERT_EQ(nodes.size(), 2u) << text;
    for (pid_t p : nodes) {
      EXPECT_NE(::kill(p, 0), 0) << "node process " << p << " outlived the run";
      ::kill(p, SIGKILL);  // never leave one behind, even when the test fails
    }
  }
}

// The master killed mid-run: its nodes notice (liveliness) and leave on their own.
TEST_F(Distributed, NodesLeaveWhenTheMasterIsKilled) {
  const fs::path out = dir_ / "out", log = dir_ / "run.txt";
  const pid_t run = start({"run", drill_.string(), "--no-progress", "--realtime", "--speed", "10",
                           "--distributed", "-o", out.string()},
                          log);
  ASSERT_GT(run, 0);
  using clock = std::chrono::steady_clock;
  const auto give_up = clock::now() + std::chrono::seconds(20);
  std::vector<pid_t> nodes;
  while ((nodes.size() < 3 || lines(out / "results.csv") < 300) && clock::now() < give_up) {
    nodes = children(run, " node ");
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_EQ(nodes.size(), 3u) << slurp(log);
  ASSERT_EQ(::kill(run, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(run, &status, 0), run);
  const auto killed = clock::now();
  for (pid_t p : nodes)
    while (running(p) && clock::now() - killed < std::chrono::seconds(5))
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const double took = std::chrono::duration<double>(clock::now() - killed).count();
  for (pid_t p : nodes) EXPECT_FALSE(running(p)) << p;
  EXPECT_LT(took, 3.0);
  EXPECT_NE(slurp(log).find("the master is gone"), std::string::npos) << slurp(log);
}

// The master's side of a distributed macro-step allocates nothing in Lifeline's code (the
// counter sees operator new; Cyclone DDS allocates with malloc, which it does not count):
// the allocations of run() do not grow with the number of steps.
TEST_F(Distributed, MacroStepsAllocateNothingOnTheMasterSide) {
  namespace m = lifeline::master;
  auto allocations_for = [&](const std::string& stop) {
    std::string text = slurp(drill_);
    text.replace(text.find("stop: 150"), 9, "stop: " + stop);
    const fs::path file = dir_ / ("a" + stop + ".yaml");
    std::ofstream(file) << text;
    m::Scenario s = m::load_scenario(file);
    m::Plan p = m::plan_scenario(s, LIFELINE_FMU_DIR);
    m::attach_drill(p, s, dir_ / "drill.json");
    const std::uint64_t run = dds::new_run_id();
    const int domain = dds::Participant::domain_for(run);
    dds::NodeProcesses nodes;
    for (const auto& c : p.components)
      nodes.spawn(std::string(LIFELINE_BIN_DIR) + "/lifeline", c.name, domain, dds::run_tag(run));
    dds::Cluster cluster(run, domain, dds::run_tag(run));
    m::CoSimulation sim(s, p, [](const m::FmuLogMessage&) {});
    sim.distribute(cluster);
    sim.initialize();
    m::DrillScore score(s, p, sim);
    m::ResultWriter results(dir_ / "results.csv", sim.column_names());
    const long before = lifeline::testing::allocation_count();
    const m::RunSummary summary = sim.run(results, {}, {&score});
    EXPECT_FALSE(summary.failed) << summary.failure;
    EXPECT_EQ(summary.steps_done, summary.steps_planned);
    return lifeline::testing::allocation_count() - before;
  };
  const long short_run = allocations_for("2"), long_run = allocations_for("10");
  EXPECT_EQ(long_run, short_run) << "allocations grow with the number of macro-steps";
}

// A node that never hears from a master gives up (it never hangs).
TEST(DistributedNode, GivesUpWithoutAMaster) {
  const auto r = lifeline("node --name lonely --domain 7 --tag nobody-" +
                          std::to_string(::getpid()) + " --setup-timeout 0.3");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("node lonely: no setup from a master within 0.3 s"), std::string::npos)
      << r.output;
}

// The feedthrough test FMU as a node's one component, every input and output exchanged.
lifeline::master::MemberSpec feedthrough() {
  lifeline::master::MemberSpec ft;
  ft.instance = "ft";
  ft.fmu_file = fs::path(LIFELINE_FMU_DIR) / "feedthrough.fmu";
  ft.in_real = {0};
  ft.in_int = {1};
  ft.in_bool = {2};
  ft.out_real = {4};
  ft.out_int = {5};
  ft.out_bool = {6};
  return ft;
}

// The test plays the master through dds::Cluster, and an intruder beside it with raw
// writers in the same participant.
TEST(DistributedProtocol, StaleDuplicateForeignAndOutOfOrderSamplesAreCountedNotUsed) {
  const std::uint64_t run = dds::new_run_id();
  const int domain = dds::Participant::domain_for(run);
  const std::string tag = dds::run_tag(run);
  dds::NodeProcesses nodes;
  nodes.spawn(std::string(LIFELINE_BIN_DIR) + "/lifeline", "n1", domain, tag);
  dds::Cluster cluster(run, domain, tag);
  ASSERT_EQ(cluster.add_node("n1", {feedthrough()}), 0);
  cluster.setup(0.0, 1.0, 20.0);  // reply seq 0
  cluster.activate(0, 0);
  cluster.send(0, dds::Op::exit_init, -1, 0);  // seq 1
  cluster.wait();
  auto step = [&](double u, int i, int b, std::int64_t k) {
    cluster.real_inputs(0)[0] = u;
    cluster.integer_inputs(0) = {i, b};
    cluster.activate(0, 0, 10'000'000);
    cluster.send(0, dds::Op::step, k, k * 10'000'000);
    cluster.wait();
    const auto& r = cluster.reply(0);
    ASSERT_EQ(r.status, 0) << r.message;
    EXPECT_EQ(r.reals[0], u);
    EXPECT_EQ(r.integers[0], i);
    EXPECT_EQ(r.integers[1], b);
  };
  step(1.5, 7, 1, 0);  // seq 2
  EXPECT_EQ(cluster.reply(0).rejected, 0u);

  // Commands the node must not use: a duplicate of seq 2, a stale seq 1, seq 3 of another
  // run, seq 5 before 4. Each would set the input to 99.
  const dds::Qos qos(dds::history_depth);
  const auto topic = dds::make_topic(cluster.participant(), &lifeline_dds_StepCommand_desc,
                                     dds::command_topic, qos);
  const auto intruder =
      dds::make_writer(cluster.participant(), topic, qos, dds::node_partition("n1"));
  while (dds::matched_readers(intruder) == 0) dds_sleepfor(DDS_MSECS(1));
  std::vector<double> bad_reals = {99.0};
  std::vector<int> bad_ints = {99, 0};
  std::vector<std::int64_t> bad_steps = {10'000'000};
  std::vector<std::int32_t> first = {0};
  auto inject = [&](std::uint64_t run_id, std::uint64_t seq) {
    lifeline_dds_StepCommand c{};
    c.run_id = run_id;
    c.node_index = 0;
    c.seq = seq;
    c.step = 1;
    c.op = static_cast<std::int32_t>(dds::Op::step);
    c.step_ns = {1, 1, bad_steps.data(), false};
    c.active = {1, 1, first.data(), false};
    c.reals = {1, 1, bad_reals.data(), false};
    c.integers = {2, 2, bad_ints.data(), false};
    ASSERT_EQ(dds_write(intruder.get(), &c), 0);
  };
  inject(run, 2);
  inject(run, 1);
  inject(run + 1, 3);
  inject(run, 5);
  ASSERT_EQ(dds_wait_for_acks(intruder.get(), DDS_SECS(5)), 0);
  step(2.5, 8, 0, 1);  // seq 3: used, and the node has rejected the four
  EXPECT_EQ(cluster.reply(0).rejected, 4u);

  // Results the master must not use: a stale answer (seq 1) and one from another run.
  const auto rtopic =
      dds::make_topic(cluster.participant(), &lifeline_dds_StepResult_desc, dds::result_topic, qos);
  const auto fake = dds::make_writer(cluster.participant(), rtopic, qos, "");
  while (dds::matched_readers(fake) < 1) dds_sleepfor(DDS_MSECS(1));
  auto forge = [&](std::uint64_t run_id, std::uint64_t seq) {
    lifeline_dds_StepResult r{};
    r.run_id = run_id;
    r.node_index = 0;
    r.seq = seq;
    r.node = const_cast<char*>("n1");
    r.message = const_cast<char*>("");
    r.reals = {1, 1, bad_reals.data(), false};
    r.integers = {2, 2, bad_ints.data(), false};
    ASSERT_EQ(dds_write(fake.get(), &r), 0);
  };
  forge(run, 1);
  forge(run + 1, 4);
  ASSERT_EQ(dds_wait_for_acks(fake.get(), DDS_SECS(5)), 0);
  step(3.5, 9, 1, 2);  // seq 4, answered by the node, not by the forgeries
  EXPECT_EQ(cluster.rejected_results(), 2u);
  EXPECT_EQ(cluster.reply(0).rejected, 4u);
}

// The first sample `reader` takes within 10 s (false: none came), copied: its numbers only,
// its strings and sequences pointed into the loan returned.
template <class Sample>
bool take_one(const dds::Reader& reader, Sample& out) {
  const dds_time_t deadline = dds_time() + DDS_SECS(10);
  while (dds_time() < deadline) {
    void* samples[1] = {nullptr};
    dds_sample_info_t info[1];
    const int n = dds_take(reader.get(), samples, info, 1, 1);
    if (n > 0) {
      const bool valid = info[0].valid_data;
      if (valid) out = *static_cast<const Sample*>(samples[0]);
      dds_return_loan(reader.get(), samples, n);
      if (valid) return true;
    }
    dds_sleepfor(DDS_MSECS(5));
  }
  return false;
}

// A node refuses a setup of another protocol version, and says which two versions met. The
// test plays a master of the next version with raw readers and writers.
TEST(DistributedProtocol, ANodeRefusesAMasterOfAnotherVersionNamingBoth) {
  const std::uint64_t run = dds::new_run_id();
  const int domain = dds::Participant::domain_for(run);
  const std::string tag = dds::run_tag(run);
  dds::NodeProcesses nodes;
  nodes.spawn(std::string(LIFELINE_BIN_DIR) + "/lifeline", "n1", domain, tag);
  const dds::Participant participant(domain, tag);
  const dds::Qos qos(dds::history_depth);
  const auto setup_topic =
      dds::make_topic(participant, &lifeline_dds_Setup_desc, dds::setup_topic, qos);
  const auto command_topic =
      dds::make_topic(participant, &lifeline_dds_StepCommand_desc, dds::command_topic, qos);
  const auto result_topic =
      dds::make_topic(participant, &lifeline_dds_StepResult_desc, dds::result_topic, qos);
  const auto setups = dds::make_writer(participant, setup_topic, qos, dds::node_partition("n1"));
  const auto commands =
      dds::make_writer(participant, command_topic, qos, dds::node_partition("n1"));
  const auto results = dds::make_reader(participant, result_topic, qos, "");
  const dds_time_t deadline = dds_time() + DDS_SECS(20);
  while ((dds::matched_readers(setups) == 0 || dds::matched_readers(commands) == 0 ||
          dds::matched_writers(results) == 0) &&
         dds_time() < deadline)
    dds_sleepfor(DDS_MSECS(1));
  lifeline_dds_Setup s{};
  s.version = dds::protocol_version + 1;
  s.run_id = run;
  s.node = const_cast<char*>("n1");
  s.stop_time = 1.0;
  ASSERT_EQ(dds_write(setups.get(), &s), 0);
  void* samples[1] = {nullptr};
  dds_sample_info_t info[1];
  int n = 0;
  while (n <= 0 && dds_time() < deadline + DDS_SECS(10)) {
    n = dds_take(results.get(), samples, info, 1, 1);
    if (n <= 0) dds_sleepfor(DDS_MSECS(5));
  }
  ASSERT_EQ(n, 1) << "no answer from the node";
  const auto& r = *static_cast<const lifeline_dds_StepResult*>(samples[0]);
  EXPECT_EQ(r.version, dds::protocol_version);
  EXPECT_EQ(r.status, dds::status_failed);
  EXPECT_EQ(r.run_id, run);
  EXPECT_EQ(std::string(r.message ? r.message : ""),
            "the master speaks version " + std::to_string(dds::protocol_version + 1) +
                " of Lifeline's DDS protocol, this node version " +
                std::to_string(dds::protocol_version));
  dds_return_loan(results.get(), samples, n);
}

// A master refuses a node of another protocol version at setup, naming the node and both
// versions. The test plays a node of the next version beside the master, in its participant.
TEST(DistributedProtocol, AMasterRefusesANodeOfAnotherVersionNamingBoth) {
  const std::uint64_t run = dds::new_run_id();
  const int domain = dds::Participant::domain_for(run);
  dds::Cluster cluster(run, domain, dds::run_tag(run));
  ASSERT_EQ(cluster.add_node("next", {feedthrough()}), 0);
  const dds::Participant& p = cluster.participant();
  const dds::Qos qos(dds::history_depth);
  const auto setup_topic = dds::make_topic(p, &lifeline_dds_Setup_desc, dds::setup_topic, qos);
  const auto command_topic =
      dds::make_topic(p, &lifeline_dds_StepCommand_desc, dds::command_topic, qos);
  const auto result_topic =
      dds::make_topic(p, &lifeline_dds_StepResult_desc, dds::result_topic, qos);
  const auto setups = dds::make_reader(p, setup_topic, qos, dds::node_partition("next"));
  const auto commands = dds::make_reader(p, command_topic, qos, dds::node_partition("next"));
  const auto results = dds::make_writer(p, result_topic, qos, "");
  std::thread node([&] {
    lifeline_dds_Setup s{};
    if (!take_one(setups, s)) return;
    lifeline_dds_StepResult r{};
    r.version = dds::protocol_version + 1;
    r.run_id = s.run_id;
    r.node_index = 0;
    r.seq = 0;
    r.status = dds::status_failed;
    r.node = const_cast<char*>("next");
    r.message = const_cast<char*>("the master speaks an older version");
    dds_write(results.get(), &r);
  });
  std::string error;
  try {
    cluster.setup(0.0, 1.0, 20.0);
  } catch (const std::exception& e) {
    error = e.what();
  }
  node.join();
  EXPECT_EQ(error, "node 'next' (component: ft) speaks version " +
                       std::to_string(dds::protocol_version + 1) +
                       " of Lifeline's DDS protocol, this master version " +
                       std::to_string(dds::protocol_version) +
                       ": run the same Lifeline on the master and its nodes");
}

// Two distributed drills started at the same time on this machine: both succeed and both
// give results.csv byte-identical to the in-process run, and neither sees a sample of the
// other (nothing is rejected). Their domains are random (1 in 200 the same); the second test
// pins both onto one domain, where only the discovery tags (one per run) keep them apart.
class DistributedIsolation : public Distributed {
 protected:
  void two_at_once(const std::vector<std::string>& extra) {
    const auto base =
        lifeline("run " + drill_.string() + " --no-progress -o " + (dir_ / "base").string());
    ASSERT_EQ(base.code, 0) << base.output;
    const std::string expected = slurp(dir_ / "base" / "results.csv");
    ASSERT_GT(expected.size(), 100000u);
    pid_t runs[2];
    for (int i = 0; i < 2; ++i) {
      std::vector<std::string> args = {"run",
                                       drill_.string(),
                                       "--no-progress",
                                       "--distributed",
                                       "-o",
                                       (dir_ / std::to_string(i)).string()};
      args.insert(args.end(), extra.begin(), extra.end());
      runs[i] = start(args, dir_ / (std::to_string(i) + ".txt"));
      ASSERT_GT(runs[i], 0);
    }
    using clock = std::chrono::steady_clock;
    const auto give_up = clock::now() + std::chrono::seconds(90);
    for (int i = 0; i < 2; ++i) {
      int status = 0;
      pid_t done = 0;
      while ((done = ::waitpid(runs[i], &status, WNOHANG)) == 0 && clock::now() < give_up)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      if (done == 0) {  // never hang the suite: a run that mixed with the other may wait
        ::kill(runs[i], SIGKILL);
        ::waitpid(runs[i], &status, 0);
      }
      const std::string text = slurp(dir_ / (std::to_string(i) + ".txt"));
      ASSERT_EQ(done, runs[i]) << "run " << i << " did not end within 90 s\n" << text;
      ASSERT_TRUE(WIFEXITED(status)) << text;
      EXPECT_EQ(WEXITSTATUS(status), 0) << text;
      EXPECT_NE(text.find("distributed over 3 local nodes"), std::string::npos) << text;
      EXPECT_NE(text.find("results rejected by the master 0, commands rejected by nodes 0"),
                std::string::npos)
          << text;
      EXPECT_TRUE(slurp(dir_ / std::to_string(i) / "results.csv") == expected)
          << "run " << i << ": results.csv differs from the in-process run";
    }
  }
};

TEST_F(DistributedIsolation, TwoRunsAtOnceDoNotSeeEachOther) {
  two_at_once({});
}

TEST_F(DistributedIsolation, TwoRunsOnTheSameDomainAreKeptApartByTheirTags) {
  two_at_once({"--dds-domain", "77"});
  // Both really were on domain 77, with different tags.
  const std::string a = slurp(dir_ / "0" / "run.log"), b = slurp(dir_ / "1" / "run.log");
  auto tag = [](const std::string& log) {
    const auto at = log.find("DDS domain 77, tag '");
    return at == std::string::npos ? std::string() : log.substr(at + 20, 20);
  };
  EXPECT_FALSE(tag(a).empty()) << a;
  EXPECT_FALSE(tag(b).empty()) << b;
  EXPECT_NE(tag(a), tag(b));
}

// A component that crashes (SIGSEGV in doStep) takes down only its own node: the master
// names the node, the component, the step and the signal in the report, keeps every
// completed row, and the other nodes end normally. The warning the component logged on its
// first step reached the master's run.log from the node.
TEST_F(Distributed, ACrashTakesDownOnlyItsNodeAndTheReportSaysSo) {
  const fs::path file = dir_ / "crash.yaml", out = dir_ / "out";
  std::ofstream(file) << "scenario: crash\ntime: {stop: 2, step: 0.1}\ncomponents:\n"
                         "  decay: {fmu: exp_decay, parameters: {k: 1, x0: 1}}\n"
                         "  crash: {fmu: crash_at, parameters: {t_crash: 0.5}}\n";
  const auto r =
      lifeline("run " + file.string() + " --no-progress --distributed -o " + out.string());
  EXPECT_EQ(r.code, 3) << r.output;
  const std::string report = slurp(out / "report.txt");
  EXPECT_NE(report.find("component 'crash' failed at step 5 (t = 0.5 s): node 'crash' "
                        "(component: crash) lost liveliness"),
            std::string::npos)
      << report;
  EXPECT_NE(report.find("[node 'crash' (component: crash): its process killed by signal "),
            std::string::npos)
      << report;
  const std::string log = slurp(out / "run.log");
  EXPECT_NE(log.find("node 'decay' (component: decay) exited with status 0"), std::string::npos)
      << log;
  EXPECT_NE(log.find("[warning] [crash] armed: crashes at t=0.5 (on node crash)"),
            std::string::npos)
      << log;
  EXPECT_EQ(lines(out / "results.csv"), 7u);  // header, t = 0 and the five completed steps
}

// The master killed while a node's component hangs in doStep: the node's loop is stuck in
// the call, so its watchdog notices the master is gone and ends the process. No node
// outlives the master by more than a few seconds.
TEST_F(Distributed, AHungNodeLeavesWhenTheMasterIsKilled) {
  const fs::path file = dir_ / "hang.yaml", out = dir_ / "out", log = dir_ / "run.txt";
  std::ofstream(file) << "scenario: hang\ntime: {stop: 2, step: 0.1}\nstep_timeout: 60\n"
                         "components:\n"
                         "  decay: {fmu: exp_decay, parameters: {k: 1, x0: 1}}\n"
                         "  hang: {fmu: hang_at, parameters: {t_hang: 0.5}}\n";
  const pid_t run =
      start({"run", file.string(), "--no-progress", "--distributed", "-o", out.string()}, log);
  ASSERT_GT(run, 0);
  using clock = std::chrono::steady_clock;
  const auto give_up = clock::now() + std::chrono::seconds(20);
  std::vector<pid_t> nodes;
  while ((nodes.size() < 2 || lines(out / "results.csv") < 6) && clock::now() < give_up) {
    nodes = children(run, " node ");
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_EQ(nodes.size(), 2u) << slurp(log);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // well inside the hang
  ASSERT_EQ(::kill(run, SIGKILL), 0);
  ASSERT_EQ(::waitpid(run, nullptr, 0), run);
  const auto killed = clock::now();
  for (pid_t p : nodes)
    while (running(p) && clock::now() - killed < std::chrono::seconds(10))
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const double took = std::chrono::duration<double>(clock::now() - killed).count();
  for (pid_t p : nodes) {
    EXPECT_FALSE(running(p)) << "node process " << p << " outlived its master";
    ::kill(p, SIGKILL);
  }
  EXPECT_LT(took, 5.0);
  EXPECT_NE(slurp(log).find("node hang: the master is gone while a component is stuck in an FMI "
                            "call; exiting"),
            std::string::npos)
      << slurp(log);
}

// Real-time pacing works distributed: the run takes the simulated time on the wall clock
// (here at speed 2), and the report gives the overruns of the deadline.
TEST_F(Distributed, RealTimePacingWorksDistributed) {
  std::string text = slurp(drill_);
  text.replace(text.find("stop: 150"), 9, "stop: 3");
  std::string pass = text.substr(text.find("\npass:"));
  text = text.substr(0, text.find("\npass:")) + "\n";  // 3 s cannot pass the drill
  const fs::path file = dir_ / "short.yaml", out = dir_ / "out";
  std::ofstream(file) << text;
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  const auto r = lifeline("run " + file.string() +
                          " --no-progress --distributed --realtime --speed 2 -o " + out.string());
  const double took = std::chrono::duration<double>(clock::now() - t0).count();
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_GE(took, 1.5) << r.output;
  const std::string report = slurp(out / "report.txt");
  EXPECT_NE(report.find("300 of 300 steps, 3.000 s simulated in 1.5"), std::string::npos) << report;
  EXPECT_NE(report.find(" overruns of the real-time deadline"), std::string::npos) << report;
}

// A parameter that the node's instance rejects is the scenario's error, with its place in
// the file, exactly as in process.
TEST_F(Distributed, AParameterRejectedOnANodeIsNamedWithItsPlace) {
  std::string text = slurp(drill_);
  text.replace(text.find("mass: 270"), 9, "mass: nan");
  const fs::path file = dir_ / "bad.yaml";
  std::ofstream(file) << text;
  const auto a = lifeline("run " + file.string() + " --no-progress -o " + (dir_ / "a").string());
  const auto b =
      lifeline("run " + file.string() + " --no-progress --distributed -o " + (dir_ / "b").string());
  EXPECT_EQ(a.code, 2) << a.output;
  EXPECT_EQ(b.code, 2) << b.output;
  // The line of `integrator:` in the drill, column of the key.
  int line = 1;
  for (char c : text.substr(0, text.find("mass: nan"))) line += c == '\n';
  const std::string place = file.string() + ":" + std::to_string(line) +
                            ":7: "
                            "components.body.parameters.mass: ";
  EXPECT_NE(a.output.find(place), std::string::npos) << a.output;
  EXPECT_NE(b.output.find(place), std::string::npos) << b.output;
  EXPECT_NE(b.output.find("node 'body' (component: body): setup failed"), std::string::npos)
      << b.output;  // it was the node's instance that refused it
}

}  // namespace
