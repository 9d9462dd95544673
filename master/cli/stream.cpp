// lifeline stream TRACE: plays a recorded trace into a UDP bridge as the headset's process
// would (the seed's transit channel), one packet.h packet per tick, paced by the wall clock.
// A way to test a bridge end to end, and the reference a real tracker bridge is written
// against. A coordinates trace is turned into raw device readings by the inverse mapping.
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "commands.h"
#include "mapping.h"
#include "packet.h"
#include "trace.h"
#include "udp_bridge.h"

namespace lifeline::cli {

void add_stream_command(CLI::App& app, int& exit_code) {
  auto* cmd =
      app.add_subcommand("stream",
                         "Send a recorded trace (CSV, docs in tracker/trace.h) to a UDP bridge as "
                         "tracker packets, paced by the wall clock.");
  struct Options {
    std::string file, to = "udp:127.0.0.1:47800";
    double rate = 500.0, speed = 1.0, delay = 0.0;
  };
  auto o = std::make_shared<Options>();
  cmd->add_option("TRACE", o->file, "trace file (CSV)")->required();
  cmd->add_option("--to", o->to, "where the bridge listens: udp:HOST:PORT (HOST 127.0.0.1)")
      ->capture_default_str();
  cmd->add_option("--rate", o->rate, "packets per second")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 10000.0));
  cmd->add_option("--speed", o->speed, "trace seconds per wall second")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--delay", o->delay, "wall seconds to wait before the first packet")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->callback([o, &exit_code] {
    try {
      const tracker::MappingParameters& mapping = tracker::figure2_mapping();
      const tracker::Trace trace = tracker::Trace::load(o->file, mapping);
      const tracker::UdpEndpoint to = tracker::parse_udp_source(o->to);
      tracker::UdpSender sender(to.host, to.port);
      std::this_thread::sleep_for(std::chrono::duration<double>(o->delay));
      using clock = std::chrono::steady_clock;
      const auto start = clock::now();
      const double duration = trace.end() - trace.start();
      const long packets = std::lround(std::floor(duration / o->speed * o->rate)) + 1;
      tracker::OperatorPose pose;
      std::array<std::array<double, 21>, 2> rates{};
      tracker::Packet packet;
      for (long k = 0; k < packets; ++k) {
        const auto due = start + std::chrono::duration_cast<clock::duration>(
                                     std::chrono::duration<double>(k / o->rate));
        std::this_thread::sleep_until(due);  // absolute deadlines: no drift
        trace.evaluate(trace.start() + std::min(duration, k / o->rate * o->speed), pose, rates);
        packet.sequence = static_cast<std::uint32_t>(k + 1);
        packet.timestamp_ns = static_cast<std::uint64_t>(
            std::chrono::duration_cast<std::chrono::nanoseconds>(clock::now() - start).count());
        packet.readings = tracker::to_device_readings(pose, mapping);
        sender.send(packet);
      }
      spdlog::info("stream: {} packets to {}:{} over {:.3f} s", packets, to.host, to.port,
                   std::chrono::duration<double>(clock::now() - start).count());
      exit_code = 0;
    } catch (const std::exception& e) {
      spdlog::error("stream: {}", e.what());
      exit_code = 2;
    }
  });
}

}  // namespace lifeline::cli
