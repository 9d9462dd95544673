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
  std::int64_t ns = 0;
  const char* why = "is not a number of seconds";
  switch (common::parse_seconds_ns(text, ns)) {
    case common::SecondsResult::ok:
      return ns;
    case common::SecondsResult::not_a_number:
      break;
    case common::SecondsResult::not_whole_ns:
      why = "is not a whole number of nanoseconds";
      break;
    case common::SecondsResult::out_of_range:
      why = "is too large";
      break;
  }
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

int simulate(const SimulateOptions& o) {
  auto log = std::make_shared<spdlog::logger>(
      "lifeline", std::make_shared<spdlog::sinks::stderr_color_sink_mt>());
  log->set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");
  const bool debug = o.log_level == "debug";
  log->set_level(debug                      ? spdlog::level::debug
                 : o.log_level == "warning" ? spdlog::level::warn
                 : o.log_level == "error"   ? spdlog::level::err
                                            : spdlog::level::info);
  spdlog::set_default_logger(log);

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

  std::int64_t t0 = 0, stop = 0, h = 0;
  struct Start {
    const ScalarVariable* var;
    std::string text, value;
  };
  std::vector<Start> starts;
  try {
    if (!o.start_time.empty())
      t0 = parse_seconds_ns(o.start_time, "--start-time");
    else if (md.start_time)
      t0 = seconds_ns(*md.start_time, "DefaultExperiment startTime");
    if (!o.stop_time.empty())
      stop = parse_seconds_ns(o.stop_time, "--stop-time");
    else if (md.stop_time)
      stop = seconds_ns(*md.stop_time, "DefaultExperiment stopTime");
    else
      throw UsageError("no --stop-time given and " + fmu_name +
                       " has no DefaultExperiment stopTime");
    if (!o.step_size.empty())
      h = parse_seconds_ns(o.step_size, "--step-size");
    else if (md.step_size)
      h = seconds_ns(*md.step_size, "DefaultExperiment stepSize");
    else
      throw UsageError("no --step-size given and " + fmu_name +
                       " has no DefaultExperiment stepSize");
    if (h <= 0) throw UsageError("the step size must be positive");
    if (stop <= t0)
      throw UsageError("the stop time (" + format_time_ns(stop) +
                       " s) must be after the start time (" + format_time_ns(t0) + " s)");
    for (const auto& s : o.starts) {
      auto eq = s.find('=');
      if (eq == std::string::npos || eq == 0)
        throw UsageError("--start: expected NAME=VALUE, got \"" + s + "\"");
      Start st{md.find(std::string_view(s).substr(0, eq)), s, s.substr(eq + 1)};
      if (!st.var)
        throw UsageError("--start: " + fmu_name + " has no variable '" + s.substr(0, eq) + "'");
      starts.push_back(std::move(st));
    }
  } catch (const std::exception& e) {
    return error(e.what());
  }
  std::int64_t span = 0;
  if (__builtin_sub_overflow(stop, t0, &span)) return error("the time span is too large");
  const std::int64_t full_steps = span / h, remainder = span % h;
  if (remainder != 0 && !md.can_handle_variable_step)
    return error("the run from " + format_time_ns(t0) + " s to " + format_time_ns(stop) +
                 " s is not a whole number of steps of " + format_time_ns(h) + " s, and " +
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
  std::int64_t steps = 0, t = t0;
  int exit_code = 0;
  auto summary = [&] {
    double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    fmt::print(
        "{}: {} steps of {} s, simulated {} s to {} s in {:.3g} s wall time; {} rows in {}\n",
        md.model_identifier, steps, format_time_ns(h), format_time_ns(t0), format_time_ns(t), wall,
        out->rows(), o.output_file);
  };
  try {
    auto sink = [log](const FmuLogMessage& m) {
      if (m.category.empty())
        log->log(level_of(m.status), "[{}] {}", m.instance, m.text);
      else
        log->log(level_of(m.status), "[{}] {}: {}", m.instance, m.category, m.text);
    };
    FmuInstance instance(fmu, md.model_identifier, sink, debug);
    instance.setup_experiment(common::seconds(t0), common::seconds(stop), md.tolerance);
    for (const auto& s : starts) {
      try {
        instance.set_from_text(*s.var, s.value);
      } catch (const std::exception& e) {
        throw std::runtime_error("--start " + s.text + ": " + e.what());
      }
    }
    instance.enter_initialization_mode();
    instance.exit_initialization_mode();
    recorder.record(instance, *out, t0);

    const std::int64_t total = full_steps + (remainder != 0 ? 1 : 0);
    for (std::int64_t n = 1; n <= total; ++n) {
      const std::int64_t next = n <= full_steps ? t0 + n * h : stop;
      const std::int64_t step = next - t;
      fmi2Status s = instance.do_step(common::seconds(t), common::seconds(step));
      if (s == fmi2Discard) {
        auto terminated = instance.terminated_status();
        auto last = instance.last_successful_time();
        std::string when = "at t=" + format_time_ns(t) + " s";
        std::string last_text = "last successful time " +
                                (last ? common::number_text(*last) + " s" : std::string("unknown"));
        if (terminated.value_or(false)) {
          fmt::print(stderr, "{} returned fmi2Discard {}: terminated by the FMU ({})\n", fmu_name,
                     when, last_text);
          exit_code = 0;
        } else {
          fmt::print(stderr,
                     "lifeline simulate: error: {} returned fmi2Discard {}: discarded the step "
                     "and cannot roll back ({}; fixed-step simulation without rollback)\n",
                     fmu_name, when, last_text);
          exit_code = 2;
        }
        break;
      }
      t = next;
      ++steps;
      recorder.record(instance, *out, t);
    }
  } catch (const std::exception& e) {
    error(e.what());
    if (out->rows() > 0)
      fmt::print(stderr, "lifeline simulate: the {} rows up to t={} s are in {}\n", out->rows(),
                 format_time_ns(t), o.output_file);
    exit_code = 1;
  }
  if (out->rows() > 0) summary();  // nothing to sum up if it failed before the first row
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
