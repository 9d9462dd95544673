// lifeline run FILE.yaml: a drill or study from its scenario, results and report on disk.
#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>

#include "cluster.h"
#include "co_simulation.h"
#include "commands.h"
#include "comparison.h"
#include "drill_report.h"
#include "node_process.h"
#include "run_setup.h"
#include "scenario.h"
#include "wiring.h"

namespace lifeline::cli {

namespace {

std::filesystem::path default_output_dir(const master::Scenario& s) {
  const std::time_t now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
  std::filesystem::path dir = std::filesystem::path("results") / (s.name + "-" + stamp);
  for (int i = 2; std::filesystem::exists(dir); ++i)
    dir = std::filesystem::path("results") / (s.name + "-" + stamp + "-" + std::to_string(i));
  return dir;
}

}  // namespace

void add_run_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "run",
      "Run a scenario: results.csv, report.txt, run.log and the drill script in the output "
      "folder.\nExit status: 0 passed (or no criteria), 1 the drill failed its criteria, 2 the "
      "scenario or an FMU is invalid, 3 the run was aborted by a component failure.");
  struct Options {
    std::string file, output_dir, log_level = "info";
    bool realtime = false, no_progress = false, distributed = false, local_nodes = false;
    double speed = 1.0, node_timeout = 20.0;
    int dds_domain = -1;
    std::string dds_tag, dds_interface = "127.0.0.1";
    std::vector<std::string> dds_peers;
  };
  auto o = std::make_shared<Options>();
  cmd->add_option("FILE", o->file, "scenario file (YAML)")->required();
  cmd->add_option("--output-dir,-o", o->output_dir,
                  "folder for the results (default: results/<scenario>-<date>-<time>)");
  cmd->add_flag("--realtime", o->realtime, "pace the run against the wall clock");
  cmd->add_option("--speed", o->speed, "with --realtime: simulated seconds per wall second")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--distributed", o->distributed,
                "run every component in a node process of its own (`lifeline node`), over "
                "Cyclone DDS on the loopback interface; the results are the same bit for bit");
  cmd->add_flag("--local-nodes", o->local_nodes,
                "start the nodes the scenario's placement names as local processes, instead "
                "of using nodes started with `lifeline node`");
  cmd->add_option("--dds-domain", o->dds_domain,
                  "the DDS domain id: with --distributed or --local-nodes one derived from the "
                  "run id unless given (runs that share a domain are kept apart by their "
                  "discovery tags); with a placement of external nodes 0 unless given")
      ->check(CLI::Range(0, 200));
  cmd->add_option("--node-timeout", o->node_timeout,
                  "seconds to wait for the nodes to appear and set up (default 20)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--dds-tag", o->dds_tag,
                  "the discovery tag of external nodes (as their --tag); default none");
  cmd->add_option("--dds-interface", o->dds_interface,
                  "the IPv4 address of the interface to use (default 127.0.0.1: this machine "
                  "only); across machines, this machine's address")
      ->check(CLI::ValidIPV4);
  cmd->add_option("--dds-peer", o->dds_peers,
                  "across machines: the address of a machine with nodes (repeat for each)")
      ->check(CLI::ValidIPV4);
  cmd->add_flag("--no-progress", o->no_progress, "no progress line even on a terminal");
  cmd->add_option("--log-level", o->log_level, "trace, debug, info, warn, error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
  cmd->callback([o, &exit_code] {
    master::Scenario scenario;
    try {
      scenario = master::load_scenario(o->file);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "error: %s\n", e.what());
      exit_code = 2;
      return;
    }
    const std::filesystem::path dir =
        o->output_dir.empty() ? default_output_dir(scenario) : std::filesystem::path(o->output_dir);
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) {
      std::fprintf(stderr, "error: cannot create %s: %s\n", dir.c_str(), ec.message().c_str());
      exit_code = 2;
      return;
    }
    auto log = make_run_log(dir / "run.log", o->log_level);

    // Declared first so that they go last: the cluster tells the nodes to stop, then the
    // processes are reaped.
    std::unique_ptr<dds::NodeProcesses> nodes;
    std::unique_ptr<dds::Cluster> cluster;
    std::optional<master::Plan> plan;
    std::unique_ptr<master::CoSimulation> sim;
    std::vector<master::ComparisonPlan> comparisons;
    master::DrillErrors drill_errors(scenario);
    try {
      plan = prepare_plan(scenario, dir / "drill.json");
      comparisons = master::plan_comparisons(scenario, *plan);
      sim = std::make_unique<master::CoSimulation>(scenario, *plan,
                                                   drill_errors.watch(fmu_log_sink(log)));
      // Where each component runs: --distributed puts each on a node of its own, else the
      // scenario's placement ("" = in this process).
      std::vector<std::string> node_of;
      for (const auto& c : plan->components)
        node_of.push_back(o->distributed ? c.name : scenario.node_of(c.name));
      const bool spawn = o->distributed || o->local_nodes;
      if (std::any_of(node_of.begin(), node_of.end(), [](const auto& n) { return !n.empty(); })) {
        // A run id of its own: with local nodes the discovery tag and the domain id derive
        // from it. Two runs at once pick the same domain one time in 200 (or always, with
        // --dds-domain); that is harmless: Cyclone ignores every participant whose discovery
        // tag differs (the tag is made from the run id), so the two runs' readers and
        // writers never match; even if they did, every command and result carries its run
        // id and one of another run is counted and never used (protocol.h). The ports do
        // not collide either: ParticipantIndex auto takes the first free index in the
        // domain. (distributed_test runs two drills at once on one pinned domain.)
        const std::uint64_t run_id = dds::new_run_id();
        const std::string tag = spawn ? dds::run_tag(run_id) : o->dds_tag;
        const int domain = o->dds_domain >= 0 ? o->dds_domain
                           : spawn            ? dds::Participant::domain_for(run_id)
                                              : 0;
        dds::Network network{o->dds_interface, o->dds_peers};
        cluster = std::make_unique<dds::Cluster>(run_id, domain, tag, network);
        sim->distribute(*cluster, node_of);
        sim->set_node_timeout(o->node_timeout);
        if (spawn) {
          const std::string exe = std::filesystem::read_symlink("/proc/self/exe").string();
          nodes = std::make_unique<dds::NodeProcesses>();
          for (int i = 0; i < cluster->size(); ++i)
            nodes->spawn(exe, cluster->name(i), domain, tag, network);
        }
        std::string where;
        for (int i = 0; i < cluster->size(); ++i) where += (i ? ", " : "") + cluster->describe(i);
        log->info("distributed over {} {} nodes, DDS domain {}, tag '{}', interface {}: {}",
                  cluster->size(), spawn ? "local" : "external", domain, tag, network.address,
                  where);
      }
      try {
        sim->initialize();
      } catch (...) {
        drill_errors.rethrow();  // a drill event the operator cannot play, at its place
      }
    } catch (const std::exception& e) {
      log->error("{}", e.what());
      if (cluster && nodes && cluster->lost_node() >= 0)
        nodes->kill(static_cast<std::size_t>(cluster->lost_node()));
      exit_code = 2;
      return;
    }
    log->info("{}: {} components, {} connections, {} steps of {} s, {}", scenario.name,
              plan->components.size(), plan->links.size(),
              (scenario.time.stop_ns - scenario.time.start_ns) / scenario.time.step_ns,
              master::format_time_ns(scenario.time.step_ns),
              scenario.algorithm == master::Algorithm::jacobi ? "Jacobi" : "Gauss-Seidel");

    master::ResultWriter results(dir / "results.csv", sim->column_names());
    master::DrillScore score(scenario, *plan, *sim);
    // A verification study: the divergence of each compared pair, row by row beside
    // results.csv, with its plot and table after the run.
    std::unique_ptr<master::DivergenceStudy> study;
    std::unique_ptr<master::ResultWriter> divergence;
    if (!comparisons.empty()) {
      study =
          std::make_unique<master::DivergenceStudy>(scenario, *plan, std::move(comparisons), *sim);
      divergence =
          std::make_unique<master::ResultWriter>(dir / "divergence.csv", study->column_names());
      study->write_rows_to(divergence.get());
    }
    master::RunOptions options;
    options.realtime = o->realtime;
    options.speed = o->speed;
    options.progress = !o->no_progress && ::isatty(STDERR_FILENO);
    master::RunSummary summary = sim->run(results, options, [&](std::int64_t t, std::int64_t h) {
      score.observe(t, h);
      if (study) study->observe(t, h);
    });
    if (cluster) {
      cluster->drain_log();
      std::uint64_t rejected = 0;
      for (int i = 0; i < cluster->size(); ++i) rejected += cluster->reply(i).rejected;
      log->info("distributed: results rejected by the master {}, commands rejected by nodes {}",
                cluster->rejected_results(), rejected);
    }
    // A lost node: how its process ended (a crash: the signal) goes into the report. One
    // that hung would not obey the stop: it is killed, so no process outlives the run. The
    // other nodes are told to stop and their ends are logged: a crash takes down only its
    // own node.
    if (cluster && cluster->lost_node() >= 0) {
      const int lost = cluster->lost_node();
      std::string how = "it was started elsewhere, so how it ended is not known here";
      if (nodes) how = "its process " + nodes->reap(static_cast<std::size_t>(lost), 1.0);
      log->error("distributed: {} was given up; {}", cluster->describe(lost), how);
      summary.failure += " [" + cluster->describe(lost) + ": " + how + "]";
    }
    if (nodes) {
      cluster->stop_all();
      const auto ends = nodes->finish(2.0);
      for (std::size_t i = 0; i < ends.size(); ++i)
        if (!ends[i].empty())
          log->info("distributed: {} {}", cluster->describe(static_cast<int>(i)), ends[i]);
    }
    if (summary.failed)
      log->error("{}", summary.failure);
    else if (summary.ended_by_component)
      log->warn("{}", summary.failure);

    std::string study_report;
    if (study) {
      for (const auto& r : study->results()) score.set_measured(r.column, r.max);
      const std::filesystem::path plot = dir / "divergence.svg";
      std::ofstream svg(plot);
      svg << study->svg();
      if (!svg.flush()) log->error("cannot write {}", plot.string());
      study_report = study->report(summary) + "  Divergence: " + divergence->file().string() +
                     ", " + plot.string() + "\n";
    }
    const std::string report =
        master::drill_report(scenario, score, summary, (dir / "results.csv").string()) +
        study_report;
    std::ofstream(dir / "report.txt") << report;
    std::cout << report << std::flush;
    exit_code = summary.failed ? 3 : (score.passed() ? 0 : 1);
  });
}

}  // namespace lifeline::cli
