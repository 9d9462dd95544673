#include "run.h"

#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>

#include <algorithm>
#include <ctime>
#include <fstream>
#include <optional>

#include "cluster.h"
#include "comparison.h"
#include "drill_report.h"
#include "node_process.h"

namespace lifeline::master {

namespace {

std::filesystem::path default_output_dir(const Scenario& s) {
  const std::time_t now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
  std::filesystem::path dir = std::filesystem::path("results") / (s.name + "-" + stamp);
  for (int i = 2; std::filesystem::exists(dir); ++i)
    dir = std::filesystem::path("results") / (s.name + "-" + stamp + "-" + std::to_string(i));
  return dir;
}

// What a run holds, released in the reverse order: the components first, then the cluster,
// which tells the nodes to stop, then the nodes' processes, reaped.
struct Run {
  explicit Run(const RunRequest& r) : request(r) {}
  const RunRequest& request;
  Scenario scenario;
  std::filesystem::path dir;
  std::shared_ptr<spdlog::logger> log;
  std::unique_ptr<dds::NodeProcesses> nodes;
  std::unique_ptr<dds::Cluster> cluster;
  std::optional<Plan> plan;
  std::unique_ptr<CoSimulation> sim;
  std::vector<ComparisonPlan> comparisons;
};

// Where each component runs: --distributed puts each on a node of its own, else the
// scenario's placement ("" = in this process). With any node, the cluster and (when the run
// starts its own) the node processes.
void place_components(Run& run) {
  const RunRequest& o = run.request;
  std::vector<std::string> node_of;
  for (const auto& c : run.plan->components)
    node_of.push_back(o.distributed ? c.name : run.scenario.node_of(c.name));
  if (std::all_of(node_of.begin(), node_of.end(), [](const auto& n) { return n.empty(); })) return;
  const bool spawn = o.distributed || o.local_nodes;
  // A run id of its own: with local nodes the discovery tag and the domain id derive from
  // it. Two runs at once pick the same domain one time in 200 (or always, with
  // --dds-domain); that is harmless: Cyclone ignores every participant whose discovery tag
  // differs (the tag is made from the run id), so the two runs' readers and writers never
  // match; even if they did, every command and result carries its run id and one of another
  // run is counted and never used (protocol.h). The ports do not collide either:
  // ParticipantIndex auto takes the first free index in the domain. (distributed_test runs
  // two drills at once on one pinned domain.)
  const std::uint64_t run_id = dds::new_run_id();
  const std::string tag = spawn ? dds::run_tag(run_id) : o.dds_tag;
  const int domain = o.dds_domain >= 0 ? o.dds_domain
                     : spawn           ? dds::Participant::domain_for(run_id)
                                       : 0;
  dds::Network network{o.dds_interface, o.dds_peers};
  run.cluster = std::make_unique<dds::Cluster>(run_id, domain, tag, network);
  run.sim->distribute(*run.cluster, node_of);
  run.cluster->set_setup_timeout(o.node_timeout_s);
  if (spawn) {
    const std::string exe = o.node_executable.empty()
                                ? std::filesystem::read_symlink("/proc/self/exe").string()
                                : o.node_executable.string();
    run.nodes = std::make_unique<dds::NodeProcesses>();
    for (int i = 0; i < run.cluster->size(); ++i)
      run.nodes->spawn(exe, run.cluster->name(i), domain, tag, network);
  }
  std::string where;
  for (int i = 0; i < run.cluster->size(); ++i) where += (i ? ", " : "") + run.cluster->describe(i);
  run.log->info("distributed over {} {} nodes, DDS domain {}, tag '{}', interface {}: {}",
                run.cluster->size(), spawn ? "local" : "external", domain, tag, network.address,
                where);
}

// Everything before the first step; false (the error logged) when something is invalid.
bool set_up(Run& run) {
  try {
    run.plan = prepare_plan(run.scenario, run.dir / "drill.json");
    run.comparisons = plan_comparisons(run.scenario, *run.plan);
    DrillErrors drill_errors(run.scenario);
    run.sim = std::make_unique<CoSimulation>(run.scenario, *run.plan,
                                             drill_errors.watch(fmu_log_sink(run.log)));
    place_components(run);
    try {
      run.sim->initialize();
    } catch (...) {
      drill_errors.rethrow();  // a drill event the operator cannot play, at its place
    }
  } catch (const std::exception& e) {
    run.log->error("{}", e.what());
    if (run.cluster && run.nodes && run.cluster->lost_node() >= 0)
      run.nodes->kill(static_cast<std::size_t>(run.cluster->lost_node()));
    return false;
  }
  const Scenario& s = run.scenario;
  run.log->info("{}: {} components, {} connections, {} steps of {} s, {}", s.name,
                run.plan->components.size(), run.plan->links.size(),
                (s.time.stop_ns - s.time.start_ns) / s.time.step_ns, format_time_ns(s.time.step_ns),
                s.algorithm == Algorithm::jacobi ? "Jacobi" : "Gauss-Seidel");
  return true;
}

// After the run, with nodes: what they rejected; how a lost node's process ended (a crash:
// the signal) goes into the summary's failure. One that hung would not obey the stop: it is
// killed, so no process outlives the run. The other nodes are told to stop and their ends
// are logged: a crash takes down only its own node.
void end_nodes(Run& run, RunSummary& summary) {
  dds::Cluster& cluster = *run.cluster;
  cluster.drain_log();
  std::uint64_t rejected = 0;
  for (int i = 0; i < cluster.size(); ++i) rejected += cluster.reply(i).rejected;
  run.log->info("distributed: results rejected by the master {}, commands rejected by nodes {}",
                cluster.rejected_results(), rejected);
  if (cluster.lost_node() >= 0) {
    const int lost = cluster.lost_node();
    std::string how = "it was started elsewhere, so how it ended is not known here";
    if (run.nodes) how = "its process " + run.nodes->reap(static_cast<std::size_t>(lost), 1.0);
    run.log->error("distributed: {} was given up; {}", cluster.describe(lost), how);
    summary.failure += " [" + cluster.describe(lost) + ": " + how + "]";
  }
  if (run.nodes) {
    cluster.stop_all();
    const auto ends = run.nodes->finish(2.0);
    for (std::size_t i = 0; i < ends.size(); ++i)
      if (!ends[i].empty())
        run.log->info("distributed: {} {}", cluster.describe(static_cast<int>(i)), ends[i]);
  }
}

// The run proper: results.csv (and a study's divergence.csv) as it goes, then report.txt.
void step_and_report(Run& run, RunResult& result) {
  const Scenario& scenario = run.scenario;
  ResultWriter results(run.dir / "results.csv", run.sim->column_names());
  DrillScore score(scenario, *run.plan, *run.sim);
  // A verification study: the divergence of each compared pair, row by row beside
  // results.csv, with its plot and table after the run.
  std::unique_ptr<DivergenceStudy> study;
  std::unique_ptr<ResultWriter> divergence;
  std::vector<StepObserver*> observers = {&score};
  if (!run.comparisons.empty()) {
    study = std::make_unique<DivergenceStudy>(scenario, *run.plan, std::move(run.comparisons),
                                              *run.sim);
    divergence = std::make_unique<ResultWriter>(run.dir / "divergence.csv", study->column_names());
    study->write_rows_to(divergence.get());
    observers.push_back(study.get());
  }
  observers.insert(observers.end(), run.request.observers.begin(), run.request.observers.end());
  RunSummary summary = run.sim->run(results, run.request.options, observers);
  if (run.cluster) end_nodes(run, summary);
  if (summary.failed)
    run.log->error("{}", summary.failure);
  else if (summary.ended_by_component)
    run.log->warn("{}", summary.failure);

  std::string study_report;
  if (study) {
    for (const auto& r : study->results()) score.set_measured(r.column, r.max);
    const std::filesystem::path plot = run.dir / "divergence.svg";
    std::ofstream svg(plot);
    svg << study->svg();
    if (!svg.flush()) run.log->error("cannot write {}", plot.string());
    study_report = study->report(summary) + "  Divergence: " + divergence->file().string() + ", " +
                   plot.string() + "\n";
  }
  result.report =
      drill_report(scenario, score, summary, (run.dir / "results.csv").string()) + study_report;
  std::ofstream(run.dir / "report.txt") << result.report;
  result.exit_code = summary.failed ? 3 : (score.passed() ? 0 : 1);
  result.summary = std::move(summary);
}

}  // namespace

RunResult run_scenario(const RunRequest& request) {
  RunResult result;
  Run run(request);
  try {
    run.scenario = load_scenario(request.scenario_file);
  } catch (const std::exception& e) {
    result.error = e.what();
    result.exit_code = 2;
    return result;
  }
  run.dir = request.output_dir.empty() ? default_output_dir(run.scenario) : request.output_dir;
  result.output_dir = run.dir;
  std::error_code ec;
  std::filesystem::create_directories(run.dir, ec);
  if (ec) {
    result.error = "cannot create " + run.dir.string() + ": " + ec.message();
    result.exit_code = 2;
    return result;
  }
  run.log = make_run_log(run.dir / "run.log", request.log_level);
  if (!set_up(run)) {
    result.exit_code = 2;
    return result;
  }
  step_and_report(run, result);
  return result;
}

std::shared_ptr<spdlog::logger> make_run_log(const std::filesystem::path& file,
                                             const std::string& level) {
  auto console = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
  auto disk = std::make_shared<spdlog::sinks::basic_file_sink_mt>(file.string(), true);
  auto log = std::make_shared<spdlog::logger>("lifeline", spdlog::sinks_init_list{console, disk});
  log->set_level(spdlog::level::from_str(level));
  log->flush_on(spdlog::level::warn);
  return log;
}

FmuLogSink fmu_log_sink(std::shared_ptr<spdlog::logger> log) {
  return [log](const FmuLogMessage& m) {
    const auto level = m.status >= fmi2Error     ? spdlog::level::err
                       : m.status >= fmi2Warning ? spdlog::level::warn
                                                 : spdlog::level::info;
    log->log(level, "[{}] {}", m.instance, m.text);
  };
}

Plan prepare_plan(const Scenario& scenario, const std::filesystem::path& drill_file) {
  Plan plan = plan_scenario(scenario, builtin_fmu_dir());
  attach_drill(plan, scenario, drill_file);
  place_outputs(plan, drill_file.parent_path());
  return plan;
}

}  // namespace lifeline::master
