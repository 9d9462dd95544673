#include "node.h"

#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "fmu.h"
#include "lifeline.h"
#include "protocol.h"
#include "raii.h"

namespace lifeline::dds {

namespace {

double seconds(std::int64_t ns) {
  return static_cast<double>(ns) / 1e9;  // as the master computes it, so both agree bit for bit
}

std::vector<fmi2ValueReference> vrs(const dds_sequence_unsigned_long& s) {
  return {s._buffer, s._buffer + s._length};
}

template <class Seq, class T>
void point(Seq& seq, std::vector<T>& v) {
  seq._buffer = v.data();
  seq._length = seq._maximum = static_cast<std::uint32_t>(v.size());
  seq._release = false;
}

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
        participant_(o.domain, o.tag),
        qos_(history_depth),
        setup_topic_(make_topic(participant_, &lifeline_dds_Setup_desc, setup_topic, qos_)),
        command_topic_(
            make_topic(participant_, &lifeline_dds_StepCommand_desc, command_topic, qos_)),
        result_topic_(make_topic(participant_, &lifeline_dds_StepResult_desc, result_topic, qos_)),
        setup_reader_(make_reader(participant_, setup_topic_, qos_, node_partition(o.name))),
        command_reader_(make_reader(participant_, command_topic_, qos_, node_partition(o.name))),
        result_writer_(make_writer(participant_, result_topic_, qos_, "")),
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

  int serve() {
    const dds_time_t deadline = dds_time() + static_cast<dds_duration_t>(o_.setup_timeout_s * 1e9);
    while (!take_setup()) {
      // Also reads (and so resets) the reader's statuses, which would keep the waitset
      // triggered.
      if (master_gone()) {
        std::fprintf(stderr, "node %s: the master left before the setup\n", o_.name.c_str());
        return 1;
      }
      if (!waitset_.wait_until(deadline)) {
        std::fprintf(stderr, "node %s: no setup from a master within %g s\n", o_.name.c_str(),
                     o_.setup_timeout_s);
        return 1;
      }
    }
    while (!stopped_) {
      take_commands();
      if (stopped_) break;
      if (master_gone()) {
        std::fprintf(stderr, "node %s: the master is gone; exiting\n", o_.name.c_str());
        break;
      }
      waitset_.wait_until(dds_time() + DDS_SECS(1));
    }
    if (rejected_ > 0)
      std::fprintf(stderr, "node %s: %u commands rejected (stale, duplicate or out of order)\n",
                   o_.name.c_str(), rejected_);
    return 0;
  }

 private:
  bool master_gone() {
    dds_liveliness_changed_status_t live{};
    check(dds_get_liveliness_changed_status(command_reader_.get(), &live),
          "dds_get_liveliness_changed_status");
    const std::uint32_t matched = matched_writers(command_reader_);
    if (live.alive_count > 0 || matched > 0) master_seen_ = true;
    return master_seen_ && (matched == 0 || (live.alive_count == 0 && live.not_alive_count > 0));
  }

  bool take_setup() {
    void* samples[1] = {nullptr};
    dds_sample_info_t info[1];
    const int n = check(dds_take(setup_reader_.get(), samples, info, 1, 1), "dds_take");
    bool done = false;
    if (n > 0 && info[0].valid_data) {
      const auto& s = *static_cast<const lifeline_dds_Setup*>(samples[0]);
      if (s.node && o_.name == s.node) {
        configure(s);
        done = true;
      }
    }
    if (n > 0) dds_return_loan(setup_reader_.get(), samples, n);
    return done;
  }

  void configure(const lifeline_dds_Setup& s) {
    run_id_ = s.run_id;
    node_index_ = s.node_index;
    clear_result(0, -1);
    try {
      std::size_t in_r = 0, in_i = 0, out_r = 0, out_i = 0;
      for (std::uint32_t i = 0; i < s.components._length; ++i) {
        const auto& c = s.components._buffer[i];
        Hosted h;
        auto fmu = master::Fmu::load(c.fmu_path);
        const std::string node = o_.name;
        h.instance = std::make_unique<master::FmuInstance>(
            fmu, c.instance, [node](const master::FmuLogMessage& m) {
              if (m.status >= fmi2Warning)
                std::fprintf(stderr, "node %s: [%s] %s\n", node.c_str(), m.instance.c_str(),
                             m.text.c_str());
            });
        for (std::uint32_t p = 0; p < c.parameters._length; ++p) {
          const auto& par = c.parameters._buffer[p];
          const master::ScalarVariable* v = fmu->description().find(par.name);
          if (!v) throw std::runtime_error(std::string("no variable '") + par.name + "'");
          try {
            h.instance->set_from_text(*v, par.value);
          } catch (const std::exception& e) {
            throw std::runtime_error(std::string(c.instance) + ": parameter " + par.name + " = " +
                                     par.value + ": " + e.what());
          }
        }
        h.instance->setup_experiment(s.start_time, s.stop_time, std::nullopt);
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
      for (auto& h : hosted_) h.instance->enter_initialization_mode();
      for (auto& h : hosted_) get_outputs(h);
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
      ++expected_seq_;
      execute(c);
    }
    if (n > 0) dds_return_loan(command_reader_.get(), samples, n);
  }

  void execute(const lifeline_dds_StepCommand& c) {
    const auto op = static_cast<Op>(c.op);
    if (op == Op::stop) {
      stopped_ = true;
      return;
    }
    clear_result(c.seq, c.step);
    int current = -1;
    try {
      if (op != Op::exchange && op != Op::exit_init && op != Op::step)
        throw std::runtime_error("malformed command: unknown op " + std::to_string(c.op));
      if (c.reals._length != in_reals_ || c.integers._length != in_integers_ ||
          (op == Op::step && c.step_ns._length != hosted_.size()))
        throw std::runtime_error("malformed command: the value counts do not match the setup");
      for (std::size_t j = 0; j < hosted_.size(); ++j) {
        Hosted& h = hosted_[j];
        current = static_cast<int>(j);
        if (op == Op::exit_init) {
          h.instance->exit_initialization_mode();
          continue;
        }
        if (op == Op::step && c.step_ns._buffer[j] == 0) continue;
        set_inputs(h, c);
        if (op == Op::step) {
          const fmi2Status st =
              h.instance->do_step(seconds(c.time_ns), seconds(c.step_ns._buffer[j]));
          if (st == fmi2Discard && result_.component < 0) {
            result_.component = current;
            const auto terminated = h.instance->terminated_status();
            const auto last = h.instance->last_successful_time();
            result_.terminated = terminated.value_or(false);
            result_.has_last_time = last.has_value();
            result_.last_successful_time = last.value_or(0.0);
          }
          result_.status = std::max(result_.status, static_cast<std::int32_t>(st));
          if (st == fmi2Discard) continue;
        }
        get_outputs(h);
      }
    } catch (const std::exception& e) {
      fail(e.what(), current);
    }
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
  Topic setup_topic_, command_topic_, result_topic_;
  Reader setup_reader_, command_reader_;
  Writer result_writer_;
  WaitSet waitset_;
  Condition setup_ready_, command_ready_;

  std::uint64_t run_id_ = 0, expected_seq_ = 1;
  std::int32_t node_index_ = -1;
  std::uint32_t rejected_ = 0;
  bool stopped_ = false, master_seen_ = false;
  std::vector<Hosted> hosted_;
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
