// devices as an FMU: the operator. One of four sources (docs/interfaces.md `source`) gives the
// hands' targets q_d and the head's angles: none (the rest pose), script:PATH (script.h: readings,
// hand moves and gestures), trace:PATH (a recorded session, trace.h), or udp:HOST:PORT (the
// tracker bridge, udp_bridge.h, for a person in the loop: run it with --realtime). A master's
// drill (`drill`, drill.h) is played instead of the source when given. What was delivered can
// be recorded into a trace (trace.output) and replayed exactly.
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "component.h"
#include "drill.h"
#include "mapping.h"
#include "script.h"
#include "trace.h"
#include "udp_bridge.h"
#include "vector_names.h"
#include "world_interface.h"

namespace lifeline::devices {
namespace {

// Comma-separated IPv4 addresses, or "any".
std::vector<std::string> split_senders(const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(',', start), text.size());
    std::string item = text.substr(start, end - start);
    item.erase(0, item.find_first_not_of(' '));
    item.erase(item.find_last_not_of(' ') + 1);
    if (!item.empty()) out.push_back(item);
    start = end + 1;
  }
  return out;
}

class DevicesComponent final : public sdk::Component {
 public:
  sdk::Identity identity() const override {
    return {"devices",
            "The operator: scripted gestures, recorded traces, or live trackers over UDP",
            {0.0, 60.0, 0.01, 1e-6}};
  }

  void declare(sdk::Ports& p) override {
    using sdk::Feedthrough;
    p.parameter("source", source_, "none",
                "where input comes from: none, script:PATH, trace:PATH or udp:HOST:PORT");
    world::ReadingRefs readings;
    for (int i = 0; i < reading_count; ++i) readings[i] = &readings_[i];
    world_interface::declare_panel_readings(p, sdk::Causality::output, readings);
    p.output("connected", connected_, "a live source is delivering data", Feedthrough::none);
    p.output("packets.received", received_, "bridge: packets accepted", Feedthrough::none);
    p.output("packets.rejected", rejected_, "bridge: packets rejected", Feedthrough::none);
    // After the panel's, so that the older variables keep their value references.
    for (int h = 0; h < kHands; ++h) {
      namespace wi = world_interface;
      const auto hand = static_cast<Hand>(h);
      const world::Side side = hand == Hand::left ? world::Side::left : world::Side::right;
      for (int k = 0; k < kHandCoordinates; ++k) {
        wi::declare_hand_output(p, side, wi::HandBlock::qd, k, targets_.qd[h][k]);
        // The storage starts at the hand's rest, like the script's evaluation before any move.
        p.variables().back().start = hand_rest(hand, k);
        wi::declare_hand_output(p, side, wi::HandBlock::qd_dot, k, targets_.qd_dot[h][k]);
      }
    }
    p.local("time", time_, 0.0, "time of the readings (end of the last step)");
    for (int i = 0; i < kHeadAngles; ++i)
      p.output(std::string(head_angle_name(i)), head_[i], "rad",
               "head rotation relative to the torso (R = Rz(yaw) Ry(pitch) Rx(roll))",
               Feedthrough::none);
    p.output("packets.gaps", gaps_, "bridge: sequence numbers missed", Feedthrough::none);
    p.output("bridge.latency", latency_, "s",
             "bridge: age of the packet used in the last step (arrival to q_d out)",
             Feedthrough::none);
    p.parameter("trace.output", record_, "",
                "record what the source delivered, every step, into this trace (CSV); empty: no");
    p.parameter("bridge.allow", allow_, "127.0.0.1",
                "bridge: IPv4 senders accepted, comma-separated, or any");
    const tracker::BridgeOptions d;
    p.parameter("bridge.timeout", timeout_, d.timeout.count(), "s",
                "bridge: readings older than this are stale (connected goes false)");
    p.parameter("bridge.hold", hold_, d.hold_time.count(), "s",
                "bridge: then the last pose is held this long");
    p.parameter("bridge.ease", ease_, d.ease_time.count(), "s",
                "bridge: then the pose eases to the rest pose over this long");
    p.parameter("drill", drill_, "",
                "a master's drill, its events as JSON (drill.h), played instead of the source; "
                "empty: none");
  }

  void initialize() override {
    load_source();
    time_ = 0;
    have_previous_ = false;
    recorded_start_ = false;
    writer_.reset();
    if (!record_.empty()) {
      try {
        writer_.emplace(record_);
      } catch (const std::exception& e) {
        throw sdk::ModelError(std::string("trace.output: ") + e.what());
      }
    }
  }

  void step(double t, double h) override {
    if (writer_ && !recorded_start_) {  // the first row: the outputs the run started from
      record(t);
      recorded_start_ = true;
    }
    time_ = t + h;
    if (bridge_) take_live_readings(h);
    if (writer_) {
      update_outputs();
      record(time_);
    }
  }

  void record(double t) {
    // After a state restore the run may pass the same times again; the trace keeps the first.
    if (writer_->rows() > 0 && t <= recorded_until_) return;
    recorded_until_ = t;
    tracker::OperatorPose pose;
    pose.qd = targets_.qd;
    pose.head = head_;
    writer_->write(t, pose);
  }

  void update_outputs() override {
    if (bridge_) return;  // set by the step, from the wall clock
    if (trace_) {
      tracker::OperatorPose pose;
      trace_->evaluate(time_, pose, targets_.qd_dot);
      targets_.qd = pose.qd;
      head_ = pose.head;
      return;
    }
    readings_ = evaluate(script_, time_);
    targets_ = evaluate_hands(script_, time_);
    head_ = evaluate_head(script_, time_);
  }

  void terminate() override {
    if (!bridge_) return;
    const tracker::Snapshot s = bridge_->latest();
    char text[256];
    std::snprintf(
        text, sizeof text,
        "bridge %s: %llu packets accepted, %llu rejected (%s)%s%s%s, %llu missed",
        bridge_->local_endpoint().c_str(), static_cast<unsigned long long>(s.counters.received),
        static_cast<unsigned long long>(s.counters.rejected_total()),
        tracker::describe_rejections(s.counters).c_str(), s.any_rejected ? ", the last from " : "",
        s.any_rejected ? s.last_rejected_sender.data() : "",
        s.any_rejected ? (std::string(" (") + to_string(s.last_rejection) + ")").c_str() : "",
        static_cast<unsigned long long>(s.counters.sequence_gaps));
    log(text, s.counters.rejected_total() > 0);
  }

  void restored() override {
    if (source_ != loaded_source_ || drill_ != loaded_drill_) load_source();
  }

 private:
  // The bridge's latest readings, held or eased when the link is quiet, mapped to q_d. The
  // rate is the backward difference, which a replay of the recording reproduces exactly.
  void take_live_readings(double h) {
    const tracker::Snapshot s = bridge_->latest();
    const auto now = std::chrono::steady_clock::now();
    const tracker::LiveState live = tracker::live_state(s, now, neutral_, options_);
    const tracker::OperatorPose pose = tracker::to_operator_pose(
        live.readings, tracker::figure2_mapping(), have_previous_ ? &previous_ : nullptr);
    for (int hand = 0; hand < kHands; ++hand)
      for (int k = 0; k < kHandCoordinates; ++k) {
        targets_.qd_dot[hand][k] =
            have_previous_ ? (pose.qd[hand][k] - previous_.qd[hand][k]) / h : 0.0;
        targets_.qd[hand][k] = pose.qd[hand][k];
      }
    head_ = pose.head;
    previous_ = pose;
    have_previous_ = true;
    connected_ = live.connected;
    received_ = static_cast<int>(s.counters.received);
    rejected_ = static_cast<int>(s.counters.rejected_total());
    gaps_ = static_cast<int>(s.counters.sequence_gaps);
    latency_ = live.mode == tracker::LiveMode::fresh
                   ? std::chrono::duration<double>(now - s.arrival).count()
                   : 0.0;
  }

  // A relative path is looked up in the working directory first, then in resources/.
  std::string resolve(std::string path) const {
    if (!path.empty() && path[0] != '/' && !resource_dir().empty()) {
      if (FILE* f = std::fopen(path.c_str(), "r"))
        std::fclose(f);
      else
        path = resource_dir() + "/" + path;
    }
    return path;
  }

  void load_source() {
    script_ = Script{};
    trace_.reset();
    bridge_.reset();
    loaded_source_ = source_;
    loaded_drill_ = drill_;
    if (!drill_.empty()) {
      try {
        script_ = parse_drill(drill_);
      } catch (const DrillError& e) {
        throw sdk::ModelError(e.what());  // "drill event K: ...", which the master places
      }
      return;
    }
    if (source_ == "none" || source_.empty()) return;
    auto starts = [&](const char* prefix) { return source_.rfind(prefix, 0) == 0; };
    try {
      if (starts("script:")) {
        script_ = load_script(resolve(source_.substr(7)));
      } else if (starts("trace:")) {
        trace_ = tracker::Trace::load(resolve(source_.substr(6)), tracker::figure2_mapping());
      } else if (starts("udp:")) {
        const tracker::UdpEndpoint where = tracker::parse_udp_source(source_);
        options_ = tracker::BridgeOptions{};
        options_.allowed_senders = split_senders(allow_);
        options_.timeout = std::chrono::duration<double>(timeout_);
        options_.hold_time = std::chrono::duration<double>(hold_);
        options_.ease_time = std::chrono::duration<double>(ease_);
        tracker::OperatorPose rest;
        for (int hand = 0; hand < kHands; ++hand)
          for (int k = 0; k < kHandCoordinates; ++k)
            rest.qd[hand][k] = hand_rest(static_cast<Hand>(hand), k);
        neutral_ = tracker::to_device_readings(rest, tracker::figure2_mapping());
        bridge_ = std::make_unique<tracker::UdpBridge>(where.host, where.port, options_);
        log("bridge listening on " + bridge_->local_endpoint());
      } else {
        throw std::runtime_error("'" + source_ +
                                 "' is not a source (none, script:PATH, trace:PATH or "
                                 "udp:HOST:PORT)");
      }
    } catch (const std::exception& e) {
      throw sdk::ModelError(std::string("source: ") + e.what());
    }
  }

  std::string source_, loaded_source_, record_, allow_ = "127.0.0.1";
  std::string drill_, loaded_drill_;
  double timeout_ = 0.25, hold_ = 0.25, ease_ = 1.0;
  Script script_;
  std::optional<tracker::Trace> trace_;
  std::unique_ptr<tracker::UdpBridge> bridge_;
  tracker::BridgeOptions options_;
  tracker::DeviceReadings neutral_;
  tracker::OperatorPose previous_;
  bool have_previous_ = false, recorded_start_ = false;
  std::optional<tracker::TraceWriter> writer_;
  PanelReadings readings_{};
  HandTargets targets_{};
  std::array<double, 3> head_{};
  bool connected_ = false;
  int received_ = 0, rejected_ = 0, gaps_ = 0;
  double latency_ = 0.0;
  double recorded_until_ = 0.0;
  double time_ = 0;
};

}  // namespace
}  // namespace lifeline::devices

LIFELINE_COMPONENT(lifeline::devices::DevicesComponent)
