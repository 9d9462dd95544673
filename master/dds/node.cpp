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
#include "local_group.h"
#include "protocol.h"
#include "raii.h"
#include "seconds.h"

namespace lifeline::dds {

namespace {

std::vector<fmi2ValueReference> vrs(const dds_sequence_unsigned_long& s) {
  return {s._buffer, s._buffer + s._length};
}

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
    set_up_ = false;
    group_.reset();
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
      if (s.version != protocol_version) {
        const std::string why = "the master speaks version " + std::to_string(s.version) +
                                " of Lifeline's DDS protocol, this node version " +
                                std::to_string(protocol_version);
        say("refused a setup: " + why);
        throw std::runtime_error(why);
      }
      group_ = std::make_unique<master::LocalGroup>(
          group_spec(s), [this](const master::FmuLogMessage& m) { log(m); });
      group_->set_up(s.start_time, s.stop_time);
      set_up_ = true;
    } catch (const master::MemberFailure& e) {
      fail(e.what(), e.member);
      result_.parameter = e.parameter;
    } catch (const std::exception& e) {
      fail(e.what(), -1);
    }
    wait_for_master_reader();
    reply(0, -1);
  }

  // The group the setup describes, its FMUs loaded (from the archives the setup carries).
  master::GroupSpec group_spec(const lifeline_dds_Setup& s) {
    master::GroupSpec spec;
    for (std::uint32_t i = 0; i < s.components._length; ++i) {
      const auto& c = s.components._buffer[i];
      master::MemberSpec m;
      m.instance = c.instance ? c.instance : "";
      try {
        m.fmu_file = c.fmu_archive._length > 0
                         ? archives_->write(c.fmu_name ? c.fmu_name : "", c.fmu_archive)
                         : std::filesystem::path(c.fmu_path ? c.fmu_path : "");
        m.fmu = master::Fmu::load(m.fmu_file);
      } catch (const std::exception& e) {
        throw master::MemberFailure(e.what(), static_cast<int>(i));
      }
      for (std::uint32_t p = 0; p < c.parameters._length; ++p) {
        const auto& par = c.parameters._buffer[p];
        m.parameters.emplace_back(par.name ? par.name : "", par.value ? par.value : "");
      }
      m.in_real = vrs(c.in_real);
      m.in_int = vrs(c.in_int);
      m.in_bool = vrs(c.in_bool);
      m.out_real = vrs(c.out_real);
      m.out_int = vrs(c.out_int);
      m.out_bool = vrs(c.out_bool);
      spec.members.push_back(std::move(m));
    }
    for (std::uint32_t k = 0; k < s.links._length; ++k) {
      const auto& l = s.links._buffer[k];
      spec.links.push_back(
          {l.integer, l.from_output, l.to_input, l.from_component, l.to_component});
    }
    return spec;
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

  // One call of the group: the command's inputs and settings, its components in its order.
  void execute(const lifeline_dds_StepCommand& c) {
    const auto op = static_cast<Op>(c.op);
    if (op == Op::stop) {
      stopped_ = true;
      return;
    }
    clear_result(c.seq, c.step);
    busy_since_ns_ = dds_time();
    try {
      check_command(c);
      master::LocalGroup& g = *group_;
      std::copy_n(c.reals._buffer, c.reals._length, g.real_inputs().data());
      std::copy_n(c.integers._buffer, c.integers._length, g.integer_inputs().data());
      for (std::uint32_t i = 0; i < c.sets._length; ++i) {
        const auto& v = c.sets._buffer[i];
        if (v.type == 0)
          g.set_real(v.component, v.vr, v.real);
        else
          g.set_integer(v.component, v.vr, v.integer, v.type == 2);
      }
      for (std::uint32_t a = 0; a < c.active._length; ++a)
        g.add(c.active._buffer[a], c.step_ns._buffer[a]);
      g.start(static_cast<master::Act>(op), c.step, c.time_ns, c.fresh);
      const master::CallResult& r = g.finish();
      if (r.failed) {
        fail(r.message, r.failed_member);
      } else {
        result_.status = static_cast<std::int32_t>(r.status);
        result_.component = r.discarded;
        result_.terminated = r.terminated;
        result_.has_last_time = r.last_successful_time.has_value();
        result_.last_successful_time = r.last_successful_time.value_or(0.0);
      }
    } catch (const std::exception& e) {
      fail(e.what(), -1);
    }
    busy_since_ns_ = 0;
    reply(c.seq, c.step);
  }

  // Throws for a command that does not fit the setup.
  void check_command(const lifeline_dds_StepCommand& c) const {
    const auto op = static_cast<Op>(c.op);
    if (op != Op::exchange && op != Op::exit_init && op != Op::step)
      throw std::runtime_error("malformed command: unknown op " + std::to_string(c.op));
    if (!set_up_) throw std::runtime_error("malformed command: the node's setup failed");
    const auto members = static_cast<std::int32_t>(group_->size());
    if (c.reals._length != group_->real_inputs().size() ||
        c.integers._length != group_->integer_inputs().size() ||
        c.step_ns._length != c.active._length ||
        c.active._length > static_cast<std::uint32_t>(members))
      throw std::runtime_error("malformed command: the value counts do not match the setup");
    for (std::uint32_t a = 0; a < c.active._length; ++a)
      if (c.active._buffer[a] < 0 || c.active._buffer[a] >= members)
        throw std::runtime_error("malformed command: no component " +
                                 std::to_string(c.active._buffer[a]));
    for (std::uint32_t i = 0; i < c.sets._length; ++i)
      if (c.sets._buffer[i].component < 0 || c.sets._buffer[i].component >= members ||
          c.sets._buffer[i].type < 0 || c.sets._buffer[i].type > 2)
        throw std::runtime_error("malformed command: a setting out of range");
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
    result_.version = protocol_version;
    result_.run_id = run_id_;
    result_.node_index = node_index_;
    result_.seq = seq;
    result_.step = step;
    result_.node = const_cast<char*>(o_.name.c_str());
    result_.message = message_.data();
    result_.rejected = rejected_;
    point(result_.reals, group_ ? group_->real_output_values() : no_reals_);
    point(result_.integers, group_ ? group_->integer_output_values() : no_integers_);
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
  bool stopped_ = false, in_run_ = false, set_up_ = false;
  std::atomic<bool> master_seen_ = false, watchdog_stop_ = false;
  std::atomic<std::int64_t> busy_since_ns_ = 0;  // dds_time() of the FMI call under way, or 0
  std::thread watchdog_;
  std::unique_ptr<ArchiveFolder> archives_;
  std::unique_ptr<master::LocalGroup> group_;  // the run's components
  std::vector<double> no_reals_;               // the outputs of a setup that failed
  std::vector<int> no_integers_;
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
