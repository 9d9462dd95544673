// The receiving end of the seed's transit channel (section 2, fig. 3): the headset's process owns
// the Oculus devices and forwards their readings over UDP; this bridge, the seed's "Oculus
// Control" block, receives them for the control scheme. docs/interfaces.md: devices.source =
// udp:HOST:PORT.
//
// A receiver thread validates every datagram (sender, size, packet.h's layout and ranges,
// sequence) and keeps the newest accepted one in a slot that the simulation thread copies out
// with latest(). The simulation never waits on the network: what it uses is decided by
// live_state() from that copy and the current time. Fresh readings are used as they are; when
// they stop, the hands hold their last pose, then ease to a neutral one, so a dropped link
// neither freezes the trainee's hands forever nor snaps them away.
#pragma once

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>
#include <utility>
#include <vector>

#include "device_readings.h"
#include "packet.h"

namespace lifeline::tracker {

// Why the bridge dropped a datagram: decode's reasons, then the bridge's own.
enum class Rejection : std::uint8_t {
  too_short,
  too_long,
  bad_magic,
  bad_version,
  not_finite,
  out_of_range,
  unknown_sender,  // not on the allow-list
  stale,           // sequence not newer than the last accepted (a duplicate or reordered one)
};
inline constexpr std::size_t kRejectionCount = 8;

// "short", "long", "bad_magic", "bad_version", "not_finite", "out_of_range", "unknown_sender",
// "stale".
const char* to_string(Rejection reason);

struct BridgeCounters {
  std::uint64_t received = 0;  // accepted datagrams: ICD packets.received
  std::array<std::uint64_t, kRejectionCount> rejected{};  // per Rejection
  // Sum of the sequence numbers skipped between accepted packets: datagrams lost (or still late).
  std::uint64_t sequence_gaps = 0;

  std::uint64_t rejected_total() const;  // ICD packets.rejected
  std::uint64_t rejected_for(Rejection reason) const {
    return rejected[static_cast<std::size_t>(reason)];
  }
};

// "3 short, 1 bad_magic" (nonzero reasons, in enum order), or "none".
std::string describe_rejections(const BridgeCounters& counters);

struct BridgeOptions {
  // IPv4 addresses a packet may come from; "any" allows every sender. Loopback only by default:
  // the headset's process runs on the same machine, and anything else on the network should not
  // be able to move the trainee's hands.
  std::vector<std::string> allowed_senders{"127.0.0.1"};
  // Readings are fresh (and `connected`) for this long after they arrive: a few missed frames
  // of a 90 Hz headset are not a lost link.
  std::chrono::duration<double> timeout{0.25};
  // Then the last pose is held unchanged for this long, in case the link comes back...
  std::chrono::duration<double> hold_time{0.25};
  // ...and then eased (smoothstep) to the neutral pose over this long, so the hands do not snap.
  std::chrono::duration<double> ease_time{1.0};
};

struct Snapshot {
  bool any = false;  // a packet has been accepted; `packet` and `arrival` are meaningful
  Packet packet{};   // the last accepted packet
  std::chrono::steady_clock::time_point arrival{};  // when it was received (our steady clock)
  BridgeCounters counters{};
  // The last rejected datagram, so a log can name who sent it. Fixed arrays: copying a snapshot
  // must not allocate.
  bool any_rejected = false;
  Rejection last_rejection = Rejection::too_short;
  std::array<char, 24> last_rejected_sender{};  // "ip:port", NUL-terminated
};

enum class LiveMode : std::uint8_t {
  none,     // nothing accepted yet: neutral
  fresh,    // the latest readings, younger than the timeout
  held,     // the last readings, unchanged
  easing,   // between the last readings and neutral
  neutral,  // the link is gone: neutral
};

const char* to_string(LiveMode mode);

struct LiveState {
  DeviceReadings readings{};
  bool connected = false;  // true while fresh (ICD devices.connected)
  LiveMode mode = LiveMode::none;
};

// The readings to use at `now` given the bridge's `snapshot`: pure, no clock read, so a test
// can step through time points. Quaternions are eased by normalised lerp along the shorter arc;
// positions and flex linearly; all by the same smoothstep weight.
LiveState live_state(const Snapshot& snapshot, std::chrono::steady_clock::time_point now,
                     const DeviceReadings& neutral, const BridgeOptions& options);

struct UdpEndpoint {
  std::string host = "127.0.0.1";
  std::uint16_t port = 0;
};

// Parses docs/interfaces.md's source form "udp:HOST:PORT"; "udp:PORT" and "udp::PORT" mean HOST
// 127.0.0.1. Throws std::runtime_error naming the text on a malformed one.
UdpEndpoint parse_udp_source(std::string_view source);

class UdpBridge {
 public:
  // Binds host:port (IPv4 dotted quad or "localhost"; port 0 = an ephemeral one, see port())
  // and starts receiving. Throws std::runtime_error naming host:port and the reason.
  UdpBridge(const std::string& host, std::uint16_t port, BridgeOptions options = {});
  explicit UdpBridge(std::uint16_t port, BridgeOptions options = {})
      : UdpBridge("127.0.0.1", port, std::move(options)) {}
  ~UdpBridge();  // stops and joins the receiver (within one poll timeout)

  UdpBridge(const UdpBridge&) = delete;
  UdpBridge& operator=(const UdpBridge&) = delete;

  std::uint16_t port() const { return port_; }  // the bound port
  std::string local_endpoint() const;           // "ip:port" as the socket reports it
  const BridgeOptions& options() const { return options_; }

  // A copy of the slot: a mutex held for a copy of a few hundred bytes, no allocation.
  Snapshot latest() const;
  std::string describe_rejections() const;  // of latest().counters

 private:
  void receive_loop(std::stop_token stop);
  void handle(const std::uint8_t* data, std::size_t size, std::uint32_t sender_ip,
              std::uint16_t sender_port, std::chrono::steady_clock::time_point arrival);
  void reject(Rejection reason, std::uint32_t sender_ip, std::uint16_t sender_port);

  BridgeOptions options_;
  std::uint16_t port_ = 0;
  int fd_ = -1;
  bool allow_any_ = false;
  std::vector<std::uint32_t> allowed_;  // network byte order

  mutable std::mutex mutex_;
  Snapshot slot_;  // guarded by mutex_; written only by the receiver thread

  std::jthread receiver_;  // last: started once everything above exists
};

// The headset's side, for the `lifeline` streaming subcommand and for tests: unconnected, so a
// receiver that is not up yet costs nothing (no ICMP errors surface on later sends).
class UdpSender {
 public:
  // `bind_host` picks the source address (a test sends from 127.0.0.2); empty = the kernel's.
  UdpSender(const std::string& host, std::uint16_t port, const std::string& bind_host = "");
  ~UdpSender();
  UdpSender(const UdpSender&) = delete;
  UdpSender& operator=(const UdpSender&) = delete;

  void send(const Packet& packet);  // encode and send
  void send_raw(const std::uint8_t* data,
                std::size_t size);  // exactly these bytes; throws on error

 private:
  int fd_ = -1;
  std::string destination_;  // "host:port", for messages
  std::uint32_t ip_ = 0;     // network byte order
  std::uint16_t port_ = 0;   // host byte order
  std::array<std::uint8_t, kPacketSize> buffer_{};
};

}  // namespace lifeline::tracker
