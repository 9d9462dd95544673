#include "node.h"

#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "fmu.h"
#include "lifeline.h"
#include "protocol.h"
#include "raii.h"
#include "seconds.h"

namespace lifeline::dds {

namespace {

using common::seconds;  // as the master computes it, so both agree bit for bit

std::vector<fmi2ValueReference> vrs(const dds_sequence_unsigned_long& s) {
  return {s._buffer, s._buffer + s._length};
}

// A setup that failed on one of the node's components (and one of its parameters).
struct ComponentFailure : std::runtime_error {
  ComponentFailure(const std::string& what, int component_, int parameter_ = -1)
      : std::runtime_error(what), component(component_), parameter(parameter_) {}
  int component, parameter;
};

// A folder of its own for the FMU archives a master sends; removed with the run.
class ArchiveFolder {
 public:
  ArchiveFolder() = default;
  ~ArchiveFolder() {
    std::error_code ec;
    if (!dir_.empty()) std::filesystem::remove_all(dir_, ec);
  }
  ArchiveFolder(const ArchiveFolder&) = delete;
  ArchiveFolder& operator=(const ArchiveFolder&) = delete;
  std::filesystem::path write(const std::string& name, const dds_sequence_octet& bytes) {
    if (dir_.empty()) {
      std::string pattern = (std::filesystem::temp_directory_path() / "lifeline-node-XXXXXX");
      if (!::mkdtemp(pattern.data()))
        throw std::runtime_error("cannot create a folder for the FMUs in " +
                                 std::filesystem::temp_directory_path().string());
      dir_ = pattern;
    }
    const std::string file = std::filesystem::path(name).filename().string();
    const std::filesystem::path path = dir_ / (file.empty() ? "component.fmu" : file);
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes._buffer), bytes._length);
    if (!out.flush()) throw std::runtime_error("cannot write " + path.string());
    return path;
  }

 private:
  std::filesystem::path dir_;
};

// One hosted component and where its values sit in the node's command and result vectors.
struct Hosted {
  std::unique_ptr<master::FmuInstance> instance;
  std::vector<fmi2ValueReference> in_real, in_int, in_bool, out_real, out_int, out_bool;
  std::size_t in_real_at = 0, in_int_at = 0, out_real_at = 0, out_int_at = 0;
};

class Node {
 public:
  explicit Node(const NodeOptions& o)
      : o_(o),
        participant_(o.domain, o.tag, o.network),
        qos_(history_depth),
        setup_topic_(make_topic(participant_, &lifeline_dds_Setup_desc, setup_topic, qos_)),
        command_topic_(
            make_topic(participant_, &lifeline_dds_StepCommand_desc, command_topic, qos_)),
        result_topic_(make_topic(participant_, &lifeline_dds_StepResult_desc, result_topic, qos_)),
        log_topic_(make_topic(participant_, &lifeline_dds_LogMessage_desc, log_topic, qos_)),
        setup_reader_(make_reader(participant_, setup_topic_, qos_, node_partition(o.name))),
        command_reader_(make_reader(participant_, command_topic_, qos_, node_partition(o.name))),
        result_writer_(make_writer(participant_, result_topic_, qos_, "")),
        log_writer_(make_writer(participant_, log_topic_, qos_, "")),
        waitset_(participant_),
        setup_ready_(make_read_condition(setup_reader_)),
        command_ready_(make_read_condition(command_reader_)) {
    // The command reader also wakes the node when the master's writer changes liveliness or
    // goes away, so a master that dies does not leave the node behind.
    check(dds_set_status_mask(command_reader_.get(),
                              DDS_LIVELINESS_CHANGED_STATUS | DDS_SUBSCRIPTION_MATCHED_STATUS),
          "dds_set_status_mask");
    waitset_.attach(setup_ready_.get(), 1);
    waitset_.attach(command_ready_.get(), 2);
    waitset_.attach(command_reader_.get(), 3);
  }

  ~Node() {
    watchdog_stop_ = true;
    if (watchdog_.joinable()) watchdog_.join();
  }

  // One run after another (just one with `once`), until a setup does not come in time.
  int serve() {
    watchdog_ = std::thread([this] { watch_master(); });
    for (;;) {
      const int rc = serve_one();
      if (o_.once || rc != 0) return rc;
    }
  }

 private:
  void say(const std::string& what) const {
    std::fprintf(stderr, "node %s: %s\n", o_.name.c_str(), what.c_str());
  }

  int serve_one() {
    const bool forever = !o_.once && o_.setup_timeout_s <= 0;
    const double wait_s = o_.setup_timeout_s > 0 ? o_.setup_timeout_s : 30;
    const dds_time_t deadline = dds_time() + static_cast<dds_duration_t>(wait_s * 1e9);
    while (!take_setup()) {
      // Also reads (and so resets) the reader's statuses, which would keep the waitset
      // triggered.
      if (master_gone()) {
        say("the master left before the setup");
        if (o_.once) return 1;
        master_seen_ = false;
      }
      const dds_time_t until = forever ? dds_time() + DDS_SECS(1) : deadline;
      if (!waitset_.wait_until(until) && !forever) {
        char limit[32];
        std::snprintf(limit, sizeof limit, "%g", wait_s);
        say(std::string("no setup from a master within ") + limit + " s");
        return 1;
      }
    }
    while (!stopped_) {
      take_repeated_setups();
      take_commands();
      if (stopped_) break;
      if (master_gone()) {
        say("the master is gone; releasing the components");
        break;
      }
      waitset_.wait_until(dds_time() + DDS_SECS(1));
    }
    if (rejected_ > 0)
      say(std::to_string(rejected_) + " commands rejected (stale, duplicate or out of order)");
    release();
    return 0;
  }

  // Back to waiting for a master: the FMUs terminated and freed, their files removed.
  void release() {
    in_run_ = false;
    hosted_.clear();
    links_.clear();
    archives_.reset();
    stopped_ = false;
    master_seen_ = false;
    run_id_ = 0;
    expected_seq_ = 1;
    node_index_ = -1;
    rejected_ = 0;
    master_writer_ = 0;
  }

  // A component stuck in an FMI call cannot be released, and the loop that would notice
  // the master's loss is stuck with it: this thread notices instead and ends the process,
  // so no node outlives its master by more than a few seconds.
  void watch_master() {
    while (!watchdog_stop_) {
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      const std::int64_t since = busy_since_ns_.load();
      if (since == 0 || dds_time() - since < DDS_SECS(1)) continue;
      if (!master_seen_) continue;
      if (matched_writers(command_reader_) == 0) {
        say("the master is gone while a component is stuck in an FMI call; exiting");
        std::fflush(stderr);
        ::_exit(3);
      }
    }
  }

  // The run's master has left: its command writer is no longer matched, or (before its first
  // command, or as it dies) no writer is alive. The writer is followed by its own handle, so
  // that the next master, already matched on the same topic, does not hide the departure of
  // the last one whose stop was lost.
  bool master_gone() {
    if (master_writer_ != 0 && !writer_matched(command_reader_, master_writer_)) return true;
    dds_liveliness_changed_status_t live{};
    check(dds_get_liveliness_changed_status(command_reader_.get(), &live),
          "dds_get_liveliness_changed_status");
    const std::uint32_t matched = matched_writers(command_reader_);
    if (live.alive_count > 0 || matched > 0) master_seen_ = true;
    return master_seen_ && (matched == 0 || (live.alive_count == 0 && live.not_alive_count > 0));
  }

  // Takes one setup sample, and calls use(setup) if it is addressed to this node (while the
  // sample is on loan). Returns whether there was a sample at all.
  template <class Use>
  bool take_one_setup(Use&& use) {
    void* samples[1] = {nullptr};
    dds_sample_info_t info[1];
    const int n = check(dds_take(setup_reader_.get(), samples, info, 1, 1), "dds_take");
    if (n <= 0) return false;
    const auto& s = *static_cast<const lifeline_dds_Setup*>(samples[0]);
    if (info[0].valid_data && s.node && o_.name == s.node) use(s);
    dds_return_loan(setup_reader_.get(), samples, n);
    return true;
  }

  bool take_setup() {
    bool done = false;
    take_one_setup([&](const lifeline_dds_Setup& s) {
      configure(s);
      done = true;
    });
    return done;
  }

  // Setups that come during a run. One of this run, sent again, means the master has not had
  // our reply: it went out before the master's reader had matched our writer, which the
  // reader of a master just gone can hide from wait_for_master_reader(). So it is answered
  // again, as long as no command has come. One of another run is dropped: its master sends
  // it again until this run is over. Taking them also keeps the waitset from spinning.
  void take_repeated_setups() {
    bool again = false;
    while (take_one_setup([&](const lifeline_dds_Setup& s) {
      again = again || (s.run_id == run_id_ && expected_seq_ == 1);
    })) {
    }
    if (again) {
      wait_for_master_reader();
      reply(0, -1);
    }
  }

  void log(const master::FmuLogMessage& m) {
    if (!o_.once && m.status >= fmi2Warning) say("[" + m.instance + "] " + m.text);
    lifeline_dds_LogMessage out{};
    out.run_id = run_id_;
    out.node = const_cast<char*>(o_.name.c_str());
    out.instance = const_cast<char*>(m.instance.c_str());
    out.status = m.status;
    out.category = const_cast<char*>(m.category.c_str());
    out.text = const_cast<char*>(m.text.c_str());
    if (dds_write(log_writer_.get(), &out) < 0) say("[" + m.instance + "] " + m.text);
  }

  void configure(const lifeline_dds_Setup& s) {
    run_id_ = s.run_id;
    node_index_ = s.node_index;
    in_run_ = true;
    clear_result(0, -1);
    result_.parameter = -1;
    archives_ = std::make_unique<ArchiveFolder>();
    try {
      std::size_t in_r = 0, in_i = 0, out_r = 0, out_i = 0;
      for (std::uint32_t i = 0; i < s.components._length; ++i) {
        const auto& c = s.components._buffer[i];
        const int index = static_cast<int>(i);
        Hosted h;
        std::shared_ptr<master::Fmu> fmu;
        try {
          fmu =
              master::Fmu::load(c.fmu_archive._length > 0
                                    ? archives_->write(c.fmu_name ? c.fmu_name : "", c.fmu_archive)
                                    : std::filesystem::path(c.fmu_path ? c.fmu_path : ""));
          h.instance = std::make_unique<master::FmuInstance>(
              fmu, c.instance, [this](const master::FmuLogMessage& m) { log(m); });
        } catch (const std::exception& e) {
          throw ComponentFailure(e.what(), index);
        }
        for (std::uint32_t p = 0; p < c.parameters._length; ++p) {
          const auto& par = c.parameters._buffer[p];
          const master::ScalarVariable* v = fmu->description().find(par.name);
          try {
            if (!v) throw std::runtime_error(std::string("no variable '") + par.name + "'");
            h.instance->set_from_text(*v, par.value);
          } catch (const std::exception& e) {
            throw ComponentFailure(e.what(), index, static_cast<int>(p));
          }
        }
        try {
          h.instance->setup_experiment(s.start_time, s.stop_time, std::nullopt);
        } catch (const std::exception& e) {
          throw ComponentFailure(e.what(), index);
        }
        h.in_real = vrs(c.in_real);
        h.in_int = vrs(c.in_int);
        h.in_bool = vrs(c.in_bool);
        h.out_real = vrs(c.out_real);
        h.out_int = vrs(c.out_int);
        h.out_bool = vrs(c.out_bool);
        h.in_real_at = in_r;
        h.in_int_at = in_i;
        h.out_real_at = out_r;
        h.out_int_at = out_i;
        in_r += h.in_real.size();
        in_i += h.in_int.size() + h.in_bool.size();
        out_r += h.out_real.size();
        out_i += h.out_int.size() + h.out_bool.size();
        hosted_.push_back(std::move(h));
      }
      in_reals_ = in_r;
      in_integers_ = in_i;
      out_reals_.assign(out_r, 0.0);
      out_integers_.assign(out_i, 0);
      for (std::uint32_t k = 0; k < s.links._length; ++k) {
        const auto& l = s.links._buffer[k];
        const std::size_t outs = l.integer ? out_i : out_r, ins = l.integer ? in_i : in_r;
        const auto n = static_cast<std::int32_t>(hosted_.size());
        if (l.from_output >= outs || l.to_input >= ins || l.from_component < 0 ||
            l.from_component >= n || l.to_component < 0 || l.to_component >= n)
          throw std::runtime_error("malformed setup: a local link out of range");
        links_.push_back(l);
      }
      acted_.assign(hosted_.size(), false);
      for (std::size_t j = 0; j < hosted_.size(); ++j) {
        try {
          hosted_[j].instance->enter_initialization_mode();
          get_outputs(hosted_[j]);
        } catch (const std::exception& e) {
          throw ComponentFailure(e.what(), static_cast<int>(j));
        }
      }
    } catch (const ComponentFailure& e) {
      fail(e.what(), e.component);
      result_.parameter = e.parameter;
    } catch (const std::exception& e) {
      fail(e.what(), -1);
    }
    wait_for_master_reader();
    reply(0, -1);
  }

  // Volatile samples sent before both ends matched would be lost: our reply before we see
  // the master's reader, the first command before we see the master's command writer.
  void wait_for_master_reader() {
    const dds_time_t deadline = dds_time() + DDS_SECS(10);
    while ((matched_readers(result_writer_) == 0 || matched_writers(command_reader_) == 0) &&
           dds_time() < deadline)
      dds_sleepfor(DDS_MSECS(1));
  }

  void take_commands() {
    constexpr int max = 16;
    void* samples[max] = {nullptr};
    dds_sample_info_t info[max];
    const int n = check(dds_take(command_reader_.get(), samples, info, max, max), "dds_take");
    for (int i = 0; i < n && !stopped_; ++i) {
      if (!info[i].valid_data) continue;
      const auto& c = *static_cast<const lifeline_dds_StepCommand*>(samples[i]);
      const Verdict v = c.node_index == node_index_
                            ? classify(c.run_id, run_id_, c.seq, expected_seq_)
                            : Verdict::foreign_run;
      if (v != Verdict::use) {
        ++rejected_;
        continue;
      }
      if (master_writer_ == 0) master_writer_ = info[i].publication_handle;
      ++expected_seq_;
      execute(c);
    }
    if (n > 0) dds_return_loan(command_reader_.get(), samples, n);
  }

  // Gauss-Seidel inside one command: inputs fed by a component that already acted in it
  // take that component's new outputs, as the master would have given them in process.
  void apply_links(std::int32_t to, const lifeline_dds_StepCommand& c) {
    for (const auto& l : links_) {
      if (l.to_component != to || !acted_[static_cast<std::size_t>(l.from_component)]) continue;
      if (l.integer)
        const_cast<std::int32_t*>(c.integers._buffer)[l.to_input] = out_integers_[l.from_output];
      else
        const_cast<double*>(c.reals._buffer)[l.to_input] = out_reals_[l.from_output];
    }
  }

  void execute(const lifeline_dds_StepCommand& c) {
    const auto op = static_cast<Op>(c.op);
    if (op == Op::stop) {
      stopped_ = true;
      return;
    }
    clear_result(c.seq, c.step);
    int current = -1;
    busy_since_ns_ = dds_time();
    try {
      if (op != Op::exchange && op != Op::exit_init && op != Op::step)
        throw std::runtime_error("malformed command: unknown op " + std::to_string(c.op));
      if (c.reals._length != in_reals_ || c.integers._length != in_integers_ ||
          c.step_ns._length != c.active._length || c.active._length > hosted_.size())
        throw std::runtime_error("malformed command: the value counts do not match the setup");
      std::fill(acted_.begin(), acted_.end(), false);
      for (std::uint32_t a = 0; a < c.active._length; ++a) {
        const std::int32_t j = c.active._buffer[a];
        if (j < 0 || j >= static_cast<std::int32_t>(hosted_.size()))
          throw std::runtime_error("malformed command: no component " + std::to_string(j));
        Hosted& h = hosted_[static_cast<std::size_t>(j)];
        current = j;
        if (op == Op::exit_init) {
          h.instance->exit_initialization_mode();
          continue;
        }
        if (c.fresh) apply_links(j, c);
        set_inputs(h, c);
        if (op == Op::step) {
          const fmi2Status st =
              h.instance->do_step(seconds(c.time_ns), seconds(c.step_ns._buffer[a]));
          if (st == fmi2Discard && result_.component < 0) {
            result_.component = current;
            const auto terminated = h.instance->terminated_status();
            const auto last = h.instance->last_successful_time();
            result_.terminated = terminated.value_or(false);
            result_.has_last_time = last.has_value();
            result_.last_successful_time = last.value_or(0.0);
          }
          result_.status = std::max(result_.status, static_cast<std::int32_t>(st));
          if (st == fmi2Discard) {
            if (c.fresh) break;  // Gauss-Seidel stops at a discarded step, as in process
            continue;
          }
        }
        get_outputs(h);
        acted_[static_cast<std::size_t>(j)] = true;
      }
    } catch (const std::exception& e) {
      fail(e.what(), current);
    }
    busy_since_ns_ = 0;
    reply(c.seq, c.step);
  }

  void set_inputs(Hosted& h, const lifeline_dds_StepCommand& c) {
    auto& f = *h.instance;
    const int* ints = c.integers._buffer + h.in_int_at;
    if (!h.in_real.empty())
      f.set_real(h.in_real.data(), h.in_real.size(), c.reals._buffer + h.in_real_at);
    if (!h.in_int.empty()) f.set_integer(h.in_int.data(), h.in_int.size(), ints);
    if (!h.in_bool.empty())
      f.set_boolean(h.in_bool.data(), h.in_bool.size(), ints + h.in_int.size());
  }

  void get_outputs(Hosted& h) {
    auto& f = *h.instance;
    int* ints = out_integers_.data() + h.out_int_at;
    if (!h.out_real.empty())
      f.get_real(h.out_real.data(), h.out_real.size(), out_reals_.data() + h.out_real_at);
    if (!h.out_int.empty()) f.get_integer(h.out_int.data(), h.out_int.size(), ints);
    if (!h.out_bool.empty())
      f.get_boolean(h.out_bool.data(), h.out_bool.size(), ints + h.out_int.size());
  }

  void clear_result(std::uint64_t seq, std::int64_t step) {
    result_.status = fmi2OK;
    result_.component = -1;
    result_.terminated = result_.has_last_time = false;
    result_.last_successful_time = 0;
    result_.seq = seq;
    result_.step = step;
    message_.clear();
  }

  void fail(const std::string& what, int component) {
    result_.status = status_failed;
    result_.component = component;
    message_ = what;
  }

  void reply(std::uint64_t seq, std::int64_t step) {
    result_.run_id = run_id_;
    result_.node_index = node_index_;
    result_.seq = seq;
    result_.step = step;
    result_.node = const_cast<char*>(o_.name.c_str());
    result_.message = message_.data();
    result_.rejected = rejected_;
    point(result_.reals, out_reals_);
    point(result_.integers, out_integers_);
    check(dds_write(result_writer_.get(), &result_), "dds_write");
  }

  NodeOptions o_;
  Participant participant_;
  Qos qos_;
  Topic setup_topic_, command_topic_, result_topic_, log_topic_;
  Reader setup_reader_, command_reader_;
  Writer result_writer_, log_writer_;
  WaitSet waitset_;
  Condition setup_ready_, command_ready_;

  std::uint64_t run_id_ = 0, expected_seq_ = 1;
  std::int32_t node_index_ = -1;
  std::uint32_t rejected_ = 0;
  dds_instance_handle_t master_writer_ = 0;  // the run's command writer, from its first command
  bool stopped_ = false, in_run_ = false;
  std::atomic<bool> master_seen_ = false, watchdog_stop_ = false;
  std::atomic<std::int64_t> busy_since_ns_ = 0;  // dds_time() of the FMI call under way, or 0
  std::thread watchdog_;
  std::unique_ptr<ArchiveFolder> archives_;
  std::vector<Hosted> hosted_;
  std::vector<lifeline_dds_LocalLink> links_;
  std::vector<bool> acted_;
  std::size_t in_reals_ = 0, in_integers_ = 0;
  std::vector<double> out_reals_;
  std::vector<int> out_integers_;
  lifeline_dds_StepResult result_{};
  std::string message_;
};

}  // namespace

int run_node(const NodeOptions& options) {
  try {
    Node node(options);
    return node.serve();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "node %s: %s\n", options.name.c_str(), e.what());
    return 1;
  }
}

}  // namespace lifeline::dds
