// tracker: the UDP bridge (udp_bridge.h) over real loopback sockets: it binds loopback by
// default, accepts good packets, rejects and counts every bad kind without touching the pose,
// counts gaps and stale packets across the u32 wrap-around, and, through live_state at
// synthetic times, holds, eases and forgets the pose when the link goes quiet. Every wait is
// bounded, so a lost datagram fails a test instead of hanging it.
#include "udp_bridge.h"

#include <gtest/gtest.h>

#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "thrown.h"

namespace tk = lifeline::tracker;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {

constexpr auto kWait = 2s;  // far beyond a loopback hop; only a failure waits this long

bool wait_until(const std::function<bool()>& done, std::chrono::milliseconds limit = kWait) {
  const auto deadline = Clock::now() + limit;
  while (!done()) {
    if (Clock::now() > deadline) return false;
    std::this_thread::sleep_for(200us);
  }
  return true;
}

tk::Packet packet(std::uint32_t sequence) {
  tk::Packet p;
  p.sequence = sequence;
  p.timestamp_ns = 1000ull * sequence;
  p.readings.controller[1].position = {0.3, 0.2, -0.1};
  p.readings.flex[0][4] = 0.75;
  return p;
}

// Sends and waits until the bridge has taken it (accepted or rejected: the total moves).
bool deliver(tk::UdpBridge& bridge, tk::UdpSender& sender, const tk::Packet& p) {
  const auto before = bridge.latest().counters;
  sender.send(p);
  return wait_until([&] {
    const auto now = bridge.latest().counters;
    return now.received + now.rejected_total() > before.received + before.rejected_total();
  });
}

std::string message_of(const std::function<void()>& f) {
  return lifeline::testing::message_of<std::runtime_error>(f, "no error");
}

// ---- Binding ----------------------------------------------------------------------------------

TEST(UdpBridge, BindsLoopbackOnAnEphemeralPortByDefault) {
  tk::UdpBridge bridge(0);
  ASSERT_NE(bridge.port(), 0);
  EXPECT_EQ(bridge.local_endpoint(), "127.0.0.1:" + std::to_string(bridge.port()));
  const tk::Snapshot s = bridge.latest();
  EXPECT_FALSE(s.any);
  EXPECT_EQ(s.counters.received, 0u);
  EXPECT_EQ(bridge.describe_rejections(), "none");
}

TEST(UdpBridge, ErrorsNameHostPortAndReason) {
  EXPECT_NE(message_of([] { tk::UdpBridge b("300.1.2.3", 5000); }).find("300.1.2.3:5000"),
            std::string::npos);
  tk::UdpBridge first(0);
  const std::uint16_t taken = first.port();
  const std::string busy = message_of([&] { tk::UdpBridge b("127.0.0.1", taken); });
  EXPECT_NE(busy.find("127.0.0.1:" + std::to_string(taken)), std::string::npos) << busy;
  EXPECT_NE(busy.find(std::strerror(EADDRINUSE)), std::string::npos) << busy;
  tk::BridgeOptions options;
  options.allowed_senders = {"headset.local"};
  EXPECT_NE(message_of([&] { tk::UdpBridge b(0, options); }).find("headset.local"),
            std::string::npos);
  EXPECT_NE(message_of([] { tk::UdpSender s("nowhere", 1); }).find("nowhere:1"), std::string::npos);
}

TEST(UdpBridge, StopsPromptly) {
  const auto start = Clock::now();
  { tk::UdpBridge bridge(0); }
  EXPECT_LT(Clock::now() - start, 500ms);
}

TEST(UdpSource, ParsesIcdForms) {
  const tk::UdpEndpoint full = tk::parse_udp_source("udp:127.0.0.1:6000");
  EXPECT_EQ(full.host, "127.0.0.1");
  EXPECT_EQ(full.port, 6000);
  EXPECT_EQ(tk::parse_udp_source("udp::6001").host, "127.0.0.1");
  EXPECT_EQ(tk::parse_udp_source("udp::6001").port, 6001);
  EXPECT_EQ(tk::parse_udp_source("udp:6002").port, 6002);
  EXPECT_EQ(tk::parse_udp_source("udp:0.0.0.0:6003").host, "0.0.0.0");
  for (const char* bad : {"udp:", "udp:host:1", "udp:1.2.3.4:70000", "udp:1.2.3.4:12x",
                          "tcp:1.2.3.4:5", "udp:1.2.3.4:"}) {
    EXPECT_NE(message_of([&] { tk::parse_udp_source(bad); }).find(bad), std::string::npos) << bad;
  }
}

// ---- Accepting and rejecting --------------------------------------------------------------

TEST(UdpBridge, AcceptsAGoodPacket) {
  tk::UdpBridge bridge(0);
  tk::UdpSender sender("127.0.0.1", bridge.port());
  const auto sent_at = Clock::now();
  ASSERT_TRUE(deliver(bridge, sender, packet(5)));
  const tk::Snapshot s = bridge.latest();
  ASSERT_TRUE(s.any);
  EXPECT_EQ(s.counters.received, 1u);
  EXPECT_EQ(s.packet.sequence, 5u);
  EXPECT_EQ(s.packet.timestamp_ns, 5000u);
  EXPECT_EQ(s.packet.readings.controller[1].position[1], 0.2);
  EXPECT_EQ(s.packet.readings.flex[0][4], 0.75);
  EXPECT_GE(s.arrival, sent_at);
  const tk::LiveState live = tk::live_state(s, Clock::now(), {}, bridge.options());
  EXPECT_TRUE(live.connected);
  EXPECT_EQ(live.mode, tk::LiveMode::fresh);
}

TEST(UdpBridge, EveryMalformedKindIsCountedAndLeavesThePose) {
  tk::UdpBridge bridge(0);
  tk::UdpSender sender("127.0.0.1", bridge.port());
  ASSERT_TRUE(deliver(bridge, sender, packet(1)));
  const tk::Snapshot good = bridge.latest();

  std::array<std::uint8_t, tk::kPacketSize> bytes{};
  tk::encode(packet(2), bytes);
  std::vector<std::uint8_t> longer(tk::kPacketSize + 100, 0);
  std::copy(bytes.begin(), bytes.end(), longer.begin());
  auto bad_magic = bytes;
  bad_magic[0] = 'X';
  auto bad_version = bytes;
  bad_version[4] = 9;
  tk::Packet nan = packet(2);
  nan.readings.headset[1] = std::numeric_limits<double>::quiet_NaN();
  tk::Packet far = packet(2);
  far.readings.controller[0].position[0] = 4.0;

  struct Case {
    tk::Rejection reason;
    std::function<void()> send;
  };
  const Case cases[] = {
      {tk::Rejection::too_short, [&] { sender.send_raw(bytes.data(), 100); }},
      {tk::Rejection::too_long, [&] { sender.send_raw(longer.data(), longer.size()); }},
      {tk::Rejection::bad_magic, [&] { sender.send_raw(bad_magic.data(), bad_magic.size()); }},
      {tk::Rejection::bad_version,
       [&] { sender.send_raw(bad_version.data(), bad_version.size()); }},
      {tk::Rejection::not_finite, [&] { sender.send(nan); }},
      {tk::Rejection::out_of_range, [&] { sender.send(far); }},
  };
  for (const Case& c : cases) {
    const std::uint64_t before = bridge.latest().counters.rejected_for(c.reason);
    c.send();
    ASSERT_TRUE(wait_until([&] {
      return bridge.latest().counters.rejected_for(c.reason) > before;
    })) << tk::to_string(c.reason);
    const tk::Snapshot s = bridge.latest();
    EXPECT_EQ(s.counters.rejected_for(c.reason), 1u) << tk::to_string(c.reason);
    EXPECT_EQ(s.counters.received, 1u);
    EXPECT_EQ(s.packet.sequence, good.packet.sequence);
    EXPECT_EQ(s.packet.readings.headset, good.packet.readings.headset);
    EXPECT_EQ(s.packet.readings.controller[0].position,
              good.packet.readings.controller[0].position);
    EXPECT_EQ(s.arrival, good.arrival) << "a rejected packet must not refresh the pose";
    EXPECT_TRUE(s.any_rejected);
    EXPECT_EQ(s.last_rejection, c.reason);
    EXPECT_EQ(std::string(s.last_rejected_sender.data()).rfind("127.0.0.1:", 0), 0u)
        << s.last_rejected_sender.data();
  }
  EXPECT_EQ(bridge.describe_rejections(),
            "1 short, 1 long, 1 bad_magic, 1 bad_version, 1 not_finite, 1 out_of_range");
  EXPECT_EQ(bridge.latest().counters.rejected_total(), 6u);
}

TEST(UdpBridge, SenderOffTheAllowListIsRejected) {
  tk::BridgeOptions options;
  options.allowed_senders = {"127.0.0.2"};
  tk::UdpBridge bridge(0, options);
  tk::UdpSender sender("127.0.0.1", bridge.port());
  ASSERT_TRUE(deliver(bridge, sender, packet(1)));
  const tk::Snapshot s = bridge.latest();
  EXPECT_FALSE(s.any);
  EXPECT_EQ(s.counters.received, 0u);
  EXPECT_EQ(s.counters.rejected_for(tk::Rejection::unknown_sender), 1u);
  EXPECT_EQ(s.last_rejection, tk::Rejection::unknown_sender);
  EXPECT_EQ(bridge.describe_rejections(), "1 unknown_sender");
}

TEST(UdpBridge, OnlyLoopback127001IsAllowedByDefault) {
  tk::UdpBridge bridge(0);
  std::unique_ptr<tk::UdpSender> other;
  try {
    // All of 127/8 is routed to lo on Linux; elsewhere this source may not exist.
    other = std::make_unique<tk::UdpSender>("127.0.0.1", bridge.port(), "127.0.0.2");
  } catch (const std::runtime_error& e) {
    GTEST_SKIP() << e.what();
  }
  tk::UdpSender local("127.0.0.1", bridge.port());
  ASSERT_TRUE(deliver(bridge, local, packet(1)));
  ASSERT_TRUE(deliver(bridge, *other, packet(2)));
  const tk::Snapshot s = bridge.latest();
  EXPECT_EQ(s.counters.received, 1u);
  EXPECT_EQ(s.packet.sequence, 1u);
  EXPECT_EQ(s.counters.rejected_for(tk::Rejection::unknown_sender), 1u);
  EXPECT_EQ(std::string(s.last_rejected_sender.data()).rfind("127.0.0.2:", 0), 0u)
      << s.last_rejected_sender.data();

  tk::BridgeOptions any;
  any.allowed_senders = {"any"};
  tk::UdpBridge open_bridge(0, any);
  tk::UdpSender to_open("127.0.0.1", open_bridge.port(), "127.0.0.2");
  ASSERT_TRUE(deliver(open_bridge, to_open, packet(3)));
  EXPECT_EQ(open_bridge.latest().counters.received, 1u);
}

// ---- Sequence ---------------------------------------------------------------------------------

TEST(UdpBridge, CountsSequenceGaps) {
  tk::UdpBridge bridge(0);
  tk::UdpSender sender("127.0.0.1", bridge.port());
  for (std::uint32_t seq : {10u, 11u, 14u, 20u}) ASSERT_TRUE(deliver(bridge, sender, packet(seq)));
  const tk::Snapshot s = bridge.latest();
  EXPECT_EQ(s.counters.received, 4u);
  EXPECT_EQ(s.counters.sequence_gaps, 2u + 5u);
  EXPECT_EQ(s.packet.sequence, 20u);
}

TEST(UdpBridge, RejectsDuplicateAndOlderPackets) {
  tk::UdpBridge bridge(0);
  tk::UdpSender sender("127.0.0.1", bridge.port());
  ASSERT_TRUE(deliver(bridge, sender, packet(10)));
  const auto arrival = bridge.latest().arrival;
  tk::Packet duplicate = packet(10);
  duplicate.readings.flex[0][4] = 0.1;  // if it were taken, the pose would show it
  ASSERT_TRUE(deliver(bridge, sender, duplicate));
  ASSERT_TRUE(deliver(bridge, sender, packet(9)));
  const tk::Snapshot s = bridge.latest();
  EXPECT_EQ(s.counters.received, 1u);
  EXPECT_EQ(s.counters.rejected_for(tk::Rejection::stale), 2u);
  EXPECT_EQ(s.packet.readings.flex[0][4], 0.75);
  EXPECT_EQ(s.arrival, arrival);
  EXPECT_EQ(s.last_rejection, tk::Rejection::stale);
  EXPECT_EQ(bridge.describe_rejections(), "2 stale");
}

TEST(UdpBridge, SequenceWrapsAroundSerially) {
  tk::UdpBridge bridge(0);
  tk::UdpSender sender("127.0.0.1", bridge.port());
  for (std::uint32_t seq : {0xFFFFFFFEu, 0xFFFFFFFFu, 0u, 2u}) {
    ASSERT_TRUE(deliver(bridge, sender, packet(seq)));
  }
  ASSERT_TRUE(deliver(bridge, sender, packet(0xFFFFFFFFu)));  // from before the wrap: stale
  const tk::Snapshot s = bridge.latest();
  EXPECT_EQ(s.counters.received, 4u);
  EXPECT_EQ(s.counters.sequence_gaps, 1u);  // 1 skipped
  EXPECT_EQ(s.counters.rejected_for(tk::Rejection::stale), 1u);
  EXPECT_EQ(s.packet.sequence, 2u);
}

TEST(UdpBridge, RestartedSenderIsAcceptedAfterASilence) {
  tk::BridgeOptions options;
  options.timeout = 100ms;  // generous: the stale one below must come within it on a busy host
  tk::UdpBridge bridge(0, options);
  tk::UdpSender sender("127.0.0.1", bridge.port());
  ASSERT_TRUE(deliver(bridge, sender, packet(5000)));
  ASSERT_TRUE(deliver(bridge, sender, packet(0)));  // right away: a stale one
  EXPECT_EQ(bridge.latest().counters.rejected_for(tk::Rejection::stale), 1u);
  std::this_thread::sleep_for(150ms);
  ASSERT_TRUE(deliver(bridge, sender, packet(0)));  // after the silence: a new stream
  const tk::Snapshot s = bridge.latest();
  EXPECT_EQ(s.counters.received, 2u);
  EXPECT_EQ(s.packet.sequence, 0u);
  EXPECT_EQ(s.counters.sequence_gaps, 0u);
}

// ---- Live state at synthetic times ----------------------------------------------------------

tk::BridgeOptions short_options() {
  tk::BridgeOptions o;
  o.timeout = 50ms;
  o.hold_time = 50ms;
  o.ease_time = 100ms;
  return o;
}

tk::Snapshot snapshot_at(Clock::time_point arrival) {
  tk::Snapshot s;
  s.any = true;
  s.arrival = arrival;
  s.packet = packet(1);
  const double h = std::sqrt(0.5);
  s.packet.readings.headset = {h, 0, 0, h};  // 90° about z
  s.packet.readings.controller[0].position = {0.4, -0.2, 0.0};
  s.packet.readings.flex[1][0] = 1.0;
  return s;
}

TEST(LiveState, NothingYetIsNeutralAndDisconnected) {
  tk::DeviceReadings neutral;
  neutral.flex[0][0] = 0.2;
  const tk::LiveState live = tk::live_state({}, Clock::now(), neutral, short_options());
  EXPECT_FALSE(live.connected);
  EXPECT_EQ(live.mode, tk::LiveMode::none);
  EXPECT_EQ(live.readings.flex[0][0], 0.2);
}

TEST(LiveState, FreshThenHeldThenEasedThenNeutral) {
  const auto t0 = Clock::time_point{} + 10s;
  const tk::Snapshot s = snapshot_at(t0);
  const tk::DeviceReadings& last = s.packet.readings;
  const tk::DeviceReadings neutral;  // identity quaternions, zero positions, straight fingers
  const auto at = [&](std::chrono::microseconds dt) {
    return tk::live_state(s, t0 + dt, neutral, short_options());
  };

  for (auto dt : {-1ms, 0ms, 49ms}) {
    const tk::LiveState live = at(dt);
    EXPECT_EQ(live.mode, tk::LiveMode::fresh) << dt.count();
    EXPECT_TRUE(live.connected);
    EXPECT_EQ(live.readings.controller[0].position, last.controller[0].position);
  }
  for (auto dt : {50ms, 75ms, 99ms}) {
    const tk::LiveState live = at(dt);
    EXPECT_EQ(live.mode, tk::LiveMode::held) << dt.count();
    EXPECT_FALSE(live.connected);
    EXPECT_EQ(live.readings.headset, last.headset);
    EXPECT_EQ(live.readings.flex, last.flex);
  }
  // Halfway through the ease smoothstep is 1/2: positions and flex halfway, the quaternion at
  // 45° (nlerp of 0° and 90° halfway is exactly the bisector).
  const tk::LiveState mid = at(150ms);
  EXPECT_EQ(mid.mode, tk::LiveMode::easing);
  EXPECT_FALSE(mid.connected);
  EXPECT_NEAR(mid.readings.controller[0].position[0], 0.2, 1e-12);
  EXPECT_NEAR(mid.readings.controller[0].position[1], -0.1, 1e-12);
  EXPECT_NEAR(mid.readings.flex[1][0], 0.5, 1e-12);
  EXPECT_NEAR(mid.readings.headset[0], std::cos(std::numbers::pi / 8), 1e-12);
  EXPECT_NEAR(mid.readings.headset[3], std::sin(std::numbers::pi / 8), 1e-12);
  // Monotone along the ease, from the last value to the neutral one, and unit throughout.
  double previous = last.controller[0].position[0];
  for (int ms = 100; ms <= 200; ms += 5) {
    const tk::LiveState live = at(std::chrono::milliseconds(ms));
    const double x = live.readings.controller[0].position[0];
    EXPECT_LE(x, previous + 1e-15) << ms;
    previous = x;
    const auto& q = live.readings.headset;
    EXPECT_NEAR(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1.0, 1e-12) << ms;
  }
  for (auto dt : {200ms, 1000ms}) {
    const tk::LiveState live = at(dt);
    EXPECT_EQ(live.mode, tk::LiveMode::neutral) << dt.count();
    EXPECT_FALSE(live.connected);
    EXPECT_EQ(live.readings.controller[0].position, neutral.controller[0].position);
    EXPECT_EQ(live.readings.headset, neutral.headset);
    EXPECT_EQ(live.readings.flex, neutral.flex);
  }
}

TEST(LiveState, EasesAlongTheShorterArc) {
  const auto t0 = Clock::time_point{} + 10s;
  tk::Snapshot s = snapshot_at(t0);
  s.packet.readings.headset = {-1, 0, 0, 0};  // the identity, written the other way round
  const tk::LiveState mid = tk::live_state(s, t0 + 150ms, {}, short_options());
  // q and -q are one rotation: easing between them must stay put, not swing through 360°.
  EXPECT_NEAR(std::abs(mid.readings.headset[0]), 1.0, 1e-12);
}

TEST(LiveState, NoEaseTimeGoesStraightToNeutral) {
  const auto t0 = Clock::time_point{} + 10s;
  tk::BridgeOptions o = short_options();
  o.ease_time = std::chrono::duration<double>(0);
  const tk::Snapshot s = snapshot_at(t0);
  EXPECT_EQ(tk::live_state(s, t0 + 99ms, {}, o).mode, tk::LiveMode::held);
  EXPECT_EQ(tk::live_state(s, t0 + 100ms, {}, o).mode, tk::LiveMode::neutral);
}

TEST(LiveState, RealLinkGoesQuiet) {
  tk::UdpBridge bridge(0, short_options());
  tk::UdpSender sender("127.0.0.1", bridge.port());
  ASSERT_TRUE(deliver(bridge, sender, packet(1)));
  const tk::Snapshot s = bridge.latest();
  // Evaluated against the packet's real arrival: the bridge's clock is the steady one.
  EXPECT_TRUE(tk::live_state(s, s.arrival + 1ms, {}, bridge.options()).connected);
  std::this_thread::sleep_for(60ms);
  const tk::LiveState quiet = tk::live_state(bridge.latest(), Clock::now(), {}, bridge.options());
  EXPECT_FALSE(quiet.connected);
  EXPECT_NE(quiet.mode, tk::LiveMode::fresh);
}

// ---- Latency ----------------------------------------------------------------------------------

TEST(UdpBridge, LatencyFromSendToSnapshot) {
  tk::UdpBridge bridge(0);
  tk::UdpSender sender("127.0.0.1", bridge.port());
  constexpr int kPackets = 200;
  std::vector<double> to_snapshot_us;
  std::vector<double> to_arrival_us;
  to_snapshot_us.reserve(kPackets);
  to_arrival_us.reserve(kPackets);
  for (int i = 1; i <= kPackets; ++i) {
    const auto sequence = static_cast<std::uint32_t>(i);
    const auto sent = Clock::now();
    sender.send(packet(sequence));
    tk::Snapshot s;
    const auto deadline = sent + kWait;
    do {
      s = bridge.latest();
    } while (!(s.any && s.packet.sequence == sequence) && Clock::now() < deadline);
    const auto seen = Clock::now();
    ASSERT_EQ(s.packet.sequence, sequence) << "packet " << i << " not seen within the wait";
    to_snapshot_us.push_back(std::chrono::duration<double, std::micro>(seen - sent).count());
    to_arrival_us.push_back(std::chrono::duration<double, std::micro>(s.arrival - sent).count());
  }
  const auto percentile = [](std::vector<double> v, double p) {
    std::sort(v.begin(), v.end());
    return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))];
  };
  std::printf(
      "[ latency  ] %d packets, send -> recvfrom: median %.1f us, p99 %.1f us; send -> "
      "snapshot: median %.1f us, p99 %.1f us\n",
      kPackets, percentile(to_arrival_us, 0.5), percentile(to_arrival_us, 0.99),
      percentile(to_snapshot_us, 0.5), percentile(to_snapshot_us, 0.99));
  EXPECT_EQ(bridge.latest().counters.received, static_cast<std::uint64_t>(kPackets));
}

}  // namespace
