// `lifeline simulate FILE.fmu`: one FMU on its own, the way fmusim and FMPy run one. Fixed
// steps on an integer nanosecond grid (t_n = t0 + n h, exact), every output recorded after
// every step, the FMU's status handled as the standard says (FMI 2.0, 4.2.2).
#include <fmt/core.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdint>
#include <exception>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.h"
#include "fmu.h"
#include "number_text.h"
#include "result_writer.h"
#include "seconds.h"

namespace lifeline::cli {

namespace {

using namespace lifeline::master;

struct SimulateOptions {
  std::string fmu, start_time, stop_time, step_size, output_file, log_level = "info";
  std::vector<std::string> starts;
};

// Bad command-line input: reported as it is, exit code 1.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Decimal seconds ("0.001", "-0.5", "2", "1e-3") to exact integer nanoseconds.
std::int64_t parse_seconds_ns(std::string_view text, const std::string& what) {
  using common::SecondsResult;
  std::int64_t ns = 0;
  const SecondsResult r = common::parse_seconds_ns(text, ns);
  if (r == SecondsResult::ok) return ns;
  const char* why = r == SecondsResult::not_whole_ns   ? "is not a whole number of nanoseconds"
                    : r == SecondsResult::out_of_range ? "is too large"
                                                       : "is not a number of seconds";
  throw UsageError(what + ": \"" + std::string(text) + "\" " + why);
}

// A DefaultExperiment value (read as a double) to ns, through its shortest decimal text, which
// is what the XML said ("0.001" reads back as "0.001").
std::int64_t seconds_ns(double seconds, const std::string& what) {
  return parse_seconds_ns(common::number_text(seconds), what);
}

spdlog::level::level_enum level_of(fmi2Status s) {
  switch (s) {
    case fmi2OK:
    case fmi2Pending:
      return spdlog::level::info;
    case fmi2Warning:
    case fmi2Discard:
      return spdlog::level::warn;
    case fmi2Error:
      return spdlog::level::err;
    case fmi2Fatal:
      return spdlog::level::critical;
  }
  return spdlog::level::err;
}

// Where the outputs go in a row: one list of value references per FMI type.
struct Recorder {
  std::vector<std::string> columns;
  std::vector<fmi2ValueReference> real_vr, int_vr, bool_vr;
  std::vector<std::size_t> real_col, int_col, bool_col;
  std::vector<double> reals, row;
  std::vector<int> ints, bools;

  Recorder(const ModelDescription& md, spdlog::logger& log) {
    for (const auto& v : md.variables) {
      if (v.causality != Causality::output) continue;
      switch (v.type) {
        case VarType::real:
          real_vr.push_back(v.vr);
          real_col.push_back(columns.size());
          break;
        case VarType::integer:
        case VarType::enumeration:
          int_vr.push_back(v.vr);
          int_col.push_back(columns.size());
          break;
        case VarType::boolean:
          bool_vr.push_back(v.vr);
          bool_col.push_back(columns.size());
          break;
        case VarType::string:
          log.info("output '{}' is a String: not recorded", v.name);
          continue;
      }
      columns.push_back(v.name);
    }
    reals.resize(real_vr.size());
    ints.resize(int_vr.size());
    bools.resize(bool_vr.size());
    row.resize(columns.size());
  }

  // The hot path: three calls at most, no allocation.
  void record(FmuInstance& fmu, ResultWriter& out, std::int64_t t_ns) {
    fmu.get_real(real_vr.data(), real_vr.size(), reals.data());
    fmu.get_integer(int_vr.data(), int_vr.size(), ints.data());
    fmu.get_boolean(bool_vr.data(), bool_vr.size(), bools.data());
    for (std::size_t i = 0; i < reals.size(); ++i) row[real_col[i]] = reals[i];
    for (std::size_t i = 0; i < ints.size(); ++i) row[int_col[i]] = ints[i];
    for (std::size_t i = 0; i < bools.size(); ++i) row[bool_col[i]] = bools[i] ? 1.0 : 0.0;
    out.write_row(t_ns, row.data(), row.size());
  }
};

std::shared_ptr<spdlog::logger> make_logger(const std::string& level) {
  auto log = std::make_shared<spdlog::logger>(
      "lifeline", std::make_shared<spdlog::sinks::stderr_color_sink_mt>());
  log->set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");
  log->set_level(level == "debug"     ? spdlog::level::debug
                 : level == "warning" ? spdlog::level::warn
                 : level == "error"   ? spdlog::level::err
                                      : spdlog::level::info);
  spdlog::set_default_logger(log);
  return log;
}

// A --start NAME=VALUE, resolved to its variable.
struct Start {
  const ScalarVariable* var;
  std::string text, value;
};

// The run asked for: the options, else the FMU's DefaultExperiment, on the ns grid.
struct Experiment {
  std::int64_t t0 = 0, stop = 0, h = 0;
  std::vector<Start> starts;
};

// The option's time if it is given, else the DefaultExperiment attribute's, else none.
std::optional<std::int64_t> experiment_time(const std::string& option_text, const char* option,
                                            const std::optional<double>& attribute,
                                            const char* attribute_name) {
  if (!option_text.empty()) return parse_seconds_ns(option_text, option);
  if (attribute) return seconds_ns(*attribute, std::string("DefaultExperiment ") + attribute_name);
  return std::nullopt;
}

// Throws UsageError for an option that does not make a run of this FMU.
Experiment read_experiment(const SimulateOptions& o, const ModelDescription& md,
                           const std::string& fmu_name) {
  Experiment x;
  x.t0 = experiment_time(o.start_time, "--start-time", md.start_time, "startTime").value_or(0);
  const auto stop = experiment_time(o.stop_time, "--stop-time", md.stop_time, "stopTime");
  if (!stop)
    throw UsageError("no --stop-time given and " + fmu_name + " has no DefaultExperiment stopTime");
  const auto h = experiment_time(o.step_size, "--step-size", md.step_size, "stepSize");
  if (!h)
    throw UsageError("no --step-size given and " + fmu_name + " has no DefaultExperiment stepSize");
  x.stop = *stop;
  x.h = *h;
  if (x.h <= 0) throw UsageError("the step size must be positive");
  if (x.stop <= x.t0)
    throw UsageError("the stop time (" + format_time_ns(x.stop) +
                     " s) must be after the start time (" + format_time_ns(x.t0) + " s)");
  for (const auto& s : o.starts) {
    auto eq = s.find('=');
    if (eq == std::string::npos || eq == 0)
      throw UsageError("--start: expected NAME=VALUE, got \"" + s + "\"");
    Start st{md.find(std::string_view(s).substr(0, eq)), s, s.substr(eq + 1)};
    if (!st.var)
      throw UsageError("--start: " + fmu_name + " has no variable '" + s.substr(0, eq) + "'");
    x.starts.push_back(std::move(st));
  }
  return x;
}

// The FMU's messages, at the level of their status, with their category.
FmuLogSink log_sink(const std::shared_ptr<spdlog::logger>& log) {
  return [log](const FmuLogMessage& m) {
    if (m.category.empty())
      log->log(level_of(m.status), "[{}] {}", m.instance, m.text);
    else
      log->log(level_of(m.status), "[{}] {}: {}", m.instance, m.category, m.text);
  };
}

// What a discarded step means without rollback: the FMU asked to stop (0), or the run cannot
// go on (2). Says which on stderr.
int discarded(FmuInstance& instance, const std::string& fmu_name, std::int64_t t) {
  auto terminated = instance.terminated_status();
  auto last = instance.last_successful_time();
  std::string when = "at t=" + format_time_ns(t) + " s";
  std::string last_text =
      "last successful time " + (last ? common::number_text(*last) + " s" : std::string("unknown"));
  if (terminated.value_or(false)) {
    fmt::print(stderr, "{} returned fmi2Discard {}: terminated by the FMU ({})\n", fmu_name, when,
               last_text);
    return 0;
  }
  fmt::print(stderr,
             "lifeline simulate: error: {} returned fmi2Discard {}: discarded the step "
             "and cannot roll back ({}; fixed-step simulation without rollback)\n",
             fmu_name, when, last_text);
  return 2;
}

// Steps from x.t0 to x.stop, the last step shortened to end there when it does not fit (the
// caller checked that the FMU allows it), recording after each; t is where the run got to.
// Returns the exit code; throws for an FMU error.
int run_steps(FmuInstance& instance, const Experiment& x, const std::string& fmu_name,
              Recorder& recorder, ResultWriter& out, std::int64_t& t, std::int64_t& steps) {
  const std::int64_t span = x.stop - x.t0;
  const std::int64_t full_steps = span / x.h, remainder = span % x.h;
  const std::int64_t total = full_steps + (remainder != 0 ? 1 : 0);
  for (std::int64_t n = 1; n <= total; ++n) {
    const std::int64_t next = n <= full_steps ? x.t0 + n * x.h : x.stop;
    const std::int64_t step = next - t;
    fmi2Status s = instance.do_step(common::seconds(t), common::seconds(step));
    if (s == fmi2Discard) return discarded(instance, fmu_name, t);
    t = next;
    ++steps;
    recorder.record(instance, out, t);
  }
  return 0;
}

int simulate(const SimulateOptions& o) {
  auto log = make_logger(o.log_level);
  auto error = [&](const std::string& message) {
    fmt::print(stderr, "lifeline simulate: error: {}\n", message);
    return 1;
  };

  std::shared_ptr<Fmu> fmu;
  try {
    fmu = Fmu::load(o.fmu);
  } catch (const std::exception& e) {
    return error(e.what());
  }
  const auto& md = fmu->description();
  const std::string fmu_name = "FMU '" + md.model_name + "'";

  Experiment x;
  try {
    x = read_experiment(o, md, fmu_name);
  } catch (const std::exception& e) {
    return error(e.what());
  }
  std::int64_t span = 0;
  if (__builtin_sub_overflow(x.stop, x.t0, &span)) return error("the time span is too large");
  if (span % x.h != 0 && !md.can_handle_variable_step)
    return error("the run from " + format_time_ns(x.t0) + " s to " + format_time_ns(x.stop) +
                 " s is not a whole number of steps of " + format_time_ns(x.h) + " s, and " +
                 fmu_name +
                 " cannot change its step size (canHandleVariableCommunicationStepSize is "
                 "false): choose a stop time or step size that fits");

  Recorder recorder(md, *log);
  std::optional<ResultWriter> out;
  try {
    out.emplace(o.output_file, recorder.columns);
  } catch (const std::exception& e) {
    return error(e.what());
  }

  const auto wall_start = std::chrono::steady_clock::now();
  std::int64_t steps = 0, t = x.t0;
  int exit_code = 0;
  try {
    FmuInstance instance(fmu, md.model_identifier, log_sink(log), o.log_level == "debug");
    instance.setup_experiment(common::seconds(x.t0), common::seconds(x.stop), md.tolerance);
    for (const auto& s : x.starts) {
      try {
        instance.set_from_text(*s.var, s.value);
      } catch (const std::exception& e) {
        throw std::runtime_error("--start " + s.text + ": " + e.what());
      }
    }
    instance.enter_initialization_mode();
    instance.exit_initialization_mode();
    recorder.record(instance, *out, x.t0);
    exit_code = run_steps(instance, x, fmu_name, recorder, *out, t, steps);
  } catch (const std::exception& e) {
    error(e.what());
    if (out->rows() > 0)
      fmt::print(stderr, "lifeline simulate: the {} rows up to t={} s are in {}\n", out->rows(),
                 format_time_ns(t), o.output_file);
    exit_code = 1;
  }
  if (out->rows() > 0) {  // nothing to sum up if it failed before the first row
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    fmt::print(
        "{}: {} steps of {} s, simulated {} s to {} s in {:.3g} s wall time; {} rows in {}\n",
        md.model_identifier, steps, format_time_ns(x.h), format_time_ns(x.t0), format_time_ns(t),
        wall, out->rows(), o.output_file);
  }
  return exit_code;
}

}  // namespace

void add_simulate_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<SimulateOptions>();
  auto* cmd = app.add_subcommand(
      "simulate",
      "Simulate one FMU on its own with fixed steps and write its outputs to a CSV file.\n"
      "Exit codes: 0 done (or the FMU asked to terminate), 1 error, 2 the FMU discarded a step.");
  cmd->add_option("fmu", o->fmu, "the FMU: a .fmu archive or an unpacked folder")->required();
  cmd->add_option("--start-time", o->start_time,
                  "start time in seconds (default: DefaultExperiment startTime, else 0)");
  cmd->add_option("--stop-time", o->stop_time,
                  "stop time in seconds (default: DefaultExperiment stopTime)");
  cmd->add_option("--step-size", o->step_size,
                  "communication step in seconds, a whole number of ns (default: "
                  "DefaultExperiment stepSize)");
  cmd->add_option("--start", o->starts,
                  "NAME=VALUE: a start value, set before initialisation (repeatable)")
      ->allow_extra_args(false);
  cmd->add_option("--output-file,-o", o->output_file, "the CSV file to write")->required();
  cmd->add_option("--log-level", o->log_level,
                  "info (default), debug (also the FMU's debug "
                  "logging), warning or error")
      ->check(CLI::IsMember({"debug", "info", "warning", "error"}));
  cmd->callback([o, &exit_code] {
    try {
      exit_code = simulate(*o);
    } catch (const std::exception& e) {
      fmt::print(stderr, "lifeline simulate: error: {}\n", e.what());
      exit_code = 1;
    }
  });
}

}  // namespace lifeline::cli
