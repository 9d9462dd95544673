#include "udp_bridge.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace lifeline::tracker {
namespace {

// Long enough to stop within a blink of a request, short of a busy loop: 50 wake-ups a second.
constexpr int kPollTimeoutMs = 20;

std::string endpoint_text(const std::string& host, std::uint16_t port) {
  return host + ":" + std::to_string(port);
}

// Dotted-quad IPv4 (plus "localhost", which every tool prints), in network byte order. No DNS:
// a bridge that blocks on a resolver at start-up would stall the simulation's initialisation.
bool parse_ipv4(const std::string& text, std::uint32_t& ip) {
  in_addr address{};
  const std::string& dotted = text == "localhost" ? std::string("127.0.0.1") : text;
  if (inet_pton(AF_INET, dotted.c_str(), &address) != 1) return false;
  ip = address.s_addr;
  return true;
}

sockaddr_in socket_address(std::uint32_t ip, std::uint16_t port) {
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = ip;
  address.sin_port = htons(port);
  return address;
}

std::string errno_text(int error) {
  return std::strerror(error);
}

// "ip:port" into a fixed array: the record lives in the snapshot, which must copy without
// allocating.
std::array<char, 24> sender_text(std::uint32_t ip, std::uint16_t port) {
  char dotted[INET_ADDRSTRLEN] = {};
  in_addr address{};
  address.s_addr = ip;
  ::inet_ntop(AF_INET, &address, dotted, sizeof dotted);
  std::array<char, 24> text{};
  std::snprintf(text.data(), text.size(), "%s:%u", dotted, static_cast<unsigned>(port));
  return text;
}

Rejection rejection_of(PacketStatus status) {
  switch (status) {
    case PacketStatus::too_short:
      return Rejection::too_short;
    case PacketStatus::too_long:
      return Rejection::too_long;
    case PacketStatus::bad_magic:
      return Rejection::bad_magic;
    case PacketStatus::bad_version:
      return Rejection::bad_version;
    case PacketStatus::not_finite:
      return Rejection::not_finite;
    case PacketStatus::ok:  // not a rejection; callers never pass it
    case PacketStatus::out_of_range:
      break;
  }
  return Rejection::out_of_range;
}

double smoothstep(double t) {
  t = std::clamp(t, 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

template <std::size_t N>
std::array<double, N> lerp(const std::array<double, N>& a, const std::array<double, N>& b,
                           double w) {
  std::array<double, N> out{};
  for (std::size_t i = 0; i < N; ++i) out[i] = a[i] + w * (b[i] - a[i]);
  return out;
}

// Normalised lerp along the shorter arc (q and -q are the same rotation). Not constant angular
// speed as slerp would be, but under smoothstep nobody sees the difference, and it cannot
// divide by a vanishing sine.
std::array<double, 4> nlerp(const std::array<double, 4>& a, std::array<double, 4> b, double w) {
  const double dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
  if (dot < 0) {
    for (double& c : b) c = -c;
  }
  std::array<double, 4> q = lerp(a, b, w);
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (norm > 0) {
    for (double& c : q) c /= norm;
  }
  return q;
}

DeviceReadings blend(const DeviceReadings& from, const DeviceReadings& to, double w) {
  DeviceReadings out;
  out.headset = nlerp(from.headset, to.headset, w);
  for (std::size_t side = 0; side < 2; ++side) {
    out.controller[side].position =
        lerp(from.controller[side].position, to.controller[side].position, w);
    out.controller[side].orientation =
        nlerp(from.controller[side].orientation, to.controller[side].orientation, w);
    out.flex[side] = lerp(from.flex[side], to.flex[side], w);
  }
  return out;
}

}  // namespace

const char* to_string(Rejection reason) {
  switch (reason) {
    case Rejection::too_short:
      return "short";
    case Rejection::too_long:
      return "long";
    case Rejection::bad_magic:
      return "bad_magic";
    case Rejection::bad_version:
      return "bad_version";
    case Rejection::not_finite:
      return "not_finite";
    case Rejection::out_of_range:
      return "out_of_range";
    case Rejection::unknown_sender:
      return "unknown_sender";
    case Rejection::stale:
      return "stale";
  }
  return "unknown";
}

const char* to_string(LiveMode mode) {
  switch (mode) {
    case LiveMode::none:
      return "none";
    case LiveMode::fresh:
      return "fresh";
    case LiveMode::held:
      return "held";
    case LiveMode::easing:
      return "easing";
    case LiveMode::neutral:
      return "neutral";
  }
  return "unknown";
}

std::uint64_t BridgeCounters::rejected_total() const {
  std::uint64_t total = 0;
  for (std::uint64_t n : rejected) total += n;
  return total;
}

std::string describe_rejections(const BridgeCounters& counters) {
  std::string text;
  for (std::size_t i = 0; i < kRejectionCount; ++i) {
    if (counters.rejected[i] == 0) continue;
    if (!text.empty()) text += ", ";
    text += std::to_string(counters.rejected[i]);
    text += ' ';
    text += to_string(static_cast<Rejection>(i));
  }
  return text.empty() ? "none" : text;
}

LiveState live_state(const Snapshot& snapshot, std::chrono::steady_clock::time_point now,
                     const DeviceReadings& neutral, const BridgeOptions& options) {
  LiveState state;
  if (!snapshot.any) {
    state.readings = neutral;
    state.mode = LiveMode::none;
    return state;
  }
  // A snapshot taken after `now` was read gives a negative age: that is fresh, not an error.
  const double age = std::chrono::duration<double>(now - snapshot.arrival).count();
  const double held_from = options.timeout.count();
  const double easing_from = held_from + options.hold_time.count();
  const double neutral_from = easing_from + options.ease_time.count();
  const DeviceReadings& last = snapshot.packet.readings;
  if (age < held_from) {
    state.readings = last;
    state.connected = true;
    state.mode = LiveMode::fresh;
  } else if (age < easing_from) {
    state.readings = last;
    state.mode = LiveMode::held;
  } else if (age < neutral_from) {
    const double w = smoothstep((age - easing_from) / options.ease_time.count());
    state.readings = blend(last, neutral, w);
    state.mode = LiveMode::easing;
  } else {
    state.readings = neutral;
    state.mode = LiveMode::neutral;
  }
  return state;
}

UdpEndpoint parse_udp_source(std::string_view source) {
  const auto fail = [&](const char* why) {
    return std::runtime_error("devices: source '" + std::string(source) + "': " + why +
                              " (expected udp:HOST:PORT or udp:PORT)");
  };
  constexpr std::string_view kScheme = "udp:";
  if (!source.starts_with(kScheme)) throw fail("not a udp source");
  std::string_view rest = source.substr(kScheme.size());
  UdpEndpoint endpoint;
  if (const auto colon = rest.rfind(':'); colon != std::string_view::npos) {
    if (colon > 0) endpoint.host = std::string(rest.substr(0, colon));
    rest = rest.substr(colon + 1);
  }
  unsigned value = 0;
  const auto [end, error] = std::from_chars(rest.data(), rest.data() + rest.size(), value);
  if (rest.empty() || error != std::errc{} || end != rest.data() + rest.size() || value > 65535) {
    throw fail("bad port");
  }
  endpoint.port = static_cast<std::uint16_t>(value);
  std::uint32_t ip = 0;
  if (!parse_ipv4(endpoint.host, ip)) throw fail("host is not an IPv4 address");
  return endpoint;
}

// ---- UdpBridge ----------------------------------------------------------------------------

UdpBridge::UdpBridge(const std::string& host, std::uint16_t port, BridgeOptions options)
    : options_(std::move(options)) {
  const std::string where = endpoint_text(host, port);
  std::uint32_t ip = 0;
  if (!parse_ipv4(host, ip)) {
    throw std::runtime_error("devices: cannot bind udp:" + where + ": host is not an IPv4 address");
  }
  for (const std::string& sender : options_.allowed_senders) {
    std::uint32_t allowed = 0;
    if (sender == "any") {
      allow_any_ = true;
    } else if (parse_ipv4(sender, allowed)) {
      allowed_.push_back(allowed);
    } else {
      throw std::runtime_error("devices: udp:" + where + ": allowed sender '" + sender +
                               "' is neither an IPv4 address nor \"any\"");
    }
  }

  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) {
    throw std::runtime_error("devices: cannot open a socket for udp:" + where + ": " +
                             errno_text(errno));
  }
  const sockaddr_in address = socket_address(ip, port);
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
    const int error = errno;
    ::close(fd_);
    throw std::runtime_error("devices: cannot bind udp:" + where + ": " + errno_text(error));
  }
  sockaddr_in bound{};
  socklen_t length = sizeof bound;
  if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&bound), &length) != 0) {
    const int error = errno;
    ::close(fd_);
    throw std::runtime_error("devices: udp:" + where + ": getsockname: " + errno_text(error));
  }
  port_ = ntohs(bound.sin_port);
  try {
    receiver_ = std::jthread([this](std::stop_token stop) { receive_loop(stop); });
  } catch (...) {
    ::close(fd_);
    throw;
  }
}

UdpBridge::~UdpBridge() {
  receiver_.request_stop();
  if (receiver_.joinable()) receiver_.join();
  ::close(fd_);
}

std::string UdpBridge::local_endpoint() const {
  sockaddr_in bound{};
  socklen_t length = sizeof bound;
  if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&bound), &length) != 0) return "?";
  char ip[INET_ADDRSTRLEN] = {};
  ::inet_ntop(AF_INET, &bound.sin_addr, ip, sizeof ip);
  return endpoint_text(ip, ntohs(bound.sin_port));
}

Snapshot UdpBridge::latest() const {
  Snapshot copy;
  {
    std::lock_guard lock(mutex_);
    copy = slot_;
  }
  return copy;
}

std::string UdpBridge::describe_rejections() const {
  return lifeline::tracker::describe_rejections(latest().counters);
}

void UdpBridge::receive_loop(std::stop_token stop) {
  // Larger than a packet, so that a long datagram arrives as long (recvfrom returns the bytes
  // it kept) instead of being cut to a valid-looking size.
  std::array<std::uint8_t, 2 * kPacketSize> buffer{};
  pollfd watched{fd_, POLLIN, 0};
  while (!stop.stop_requested()) {
    watched.revents = 0;
    const int ready = ::poll(&watched, 1, kPollTimeoutMs);
    if (ready < 0 && errno != EINTR) {
      // Not expected on a bound socket; wait rather than spin, and keep trying.
      std::this_thread::sleep_for(std::chrono::milliseconds(kPollTimeoutMs));
      continue;
    }
    if (ready <= 0) continue;
    // Drain everything queued before polling again: a burst must not age in the kernel.
    for (;;) {
      sockaddr_in from{};
      socklen_t length = sizeof from;
      const ssize_t got = ::recvfrom(fd_, buffer.data(), buffer.size(), MSG_DONTWAIT,
                                     reinterpret_cast<sockaddr*>(&from), &length);
      if (got < 0) break;  // EAGAIN: drained (other errors: retried after the next poll)
      const auto arrival = std::chrono::steady_clock::now();
      handle(buffer.data(), static_cast<std::size_t>(got), from.sin_addr.s_addr,
             ntohs(from.sin_port), arrival);
    }
  }
}

void UdpBridge::handle(const std::uint8_t* data, std::size_t size, std::uint32_t sender_ip,
                       std::uint16_t sender_port, std::chrono::steady_clock::time_point arrival) {
  // The sender first: an unknown host's bytes are not even decoded.
  if (!allow_any_ && std::find(allowed_.begin(), allowed_.end(), sender_ip) == allowed_.end()) {
    reject(Rejection::unknown_sender, sender_ip, sender_port);
    return;
  }
  Packet packet;
  if (const PacketStatus status = decode(data, size, packet); status != PacketStatus::ok) {
    reject(rejection_of(status), sender_ip, sender_port);
    return;
  }
  {
    std::lock_guard lock(mutex_);
    if (slot_.any) {
      // Serial-number arithmetic (RFC 1982): the u32 difference read as signed says which is
      // newer across the wrap-around from 0xFFFFFFFF to 0.
      const auto ahead = static_cast<std::int32_t>(packet.sequence - slot_.packet.sequence);
      // After a silence longer than the timeout the sender may have restarted, its counter
      // from 0: accept whatever comes, or a restarted headset would be locked out.
      const bool silent = arrival - slot_.arrival > options_.timeout;
      if (ahead <= 0 && !silent) {
        ++slot_.counters.rejected[static_cast<std::size_t>(Rejection::stale)];
        slot_.any_rejected = true;
        slot_.last_rejection = Rejection::stale;
        slot_.last_rejected_sender = sender_text(sender_ip, sender_port);
        return;
      }
      if (ahead > 0) slot_.counters.sequence_gaps += static_cast<std::uint64_t>(ahead) - 1;
    }
    slot_.any = true;
    slot_.packet = packet;
    slot_.arrival = arrival;
    ++slot_.counters.received;
  }
}

void UdpBridge::reject(Rejection reason, std::uint32_t sender_ip, std::uint16_t sender_port) {
  const std::array<char, 24> sender = sender_text(sender_ip, sender_port);
  std::lock_guard lock(mutex_);
  ++slot_.counters.rejected[static_cast<std::size_t>(reason)];
  slot_.any_rejected = true;
  slot_.last_rejection = reason;
  slot_.last_rejected_sender = sender;
}

// ---- UdpSender ----------------------------------------------------------------------------

UdpSender::UdpSender(const std::string& host, std::uint16_t port, const std::string& bind_host)
    : destination_(endpoint_text(host, port)), port_(port) {
  if (!parse_ipv4(host, ip_)) {
    throw std::runtime_error("devices: cannot send to udp:" + destination_ +
                             ": host is not an IPv4 address");
  }
  std::uint32_t source_ip = 0;
  if (!bind_host.empty() && !parse_ipv4(bind_host, source_ip)) {
    throw std::runtime_error("devices: cannot send from " + bind_host + ": not an IPv4 address");
  }
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) {
    throw std::runtime_error("devices: cannot open a socket to udp:" + destination_ + ": " +
                             errno_text(errno));
  }
  if (!bind_host.empty()) {
    const sockaddr_in source = socket_address(source_ip, 0);
    if (::bind(fd_, reinterpret_cast<const sockaddr*>(&source), sizeof source) != 0) {
      const int error = errno;
      ::close(fd_);
      throw std::runtime_error("devices: cannot bind the sender to " + bind_host + ": " +
                               errno_text(error));
    }
  }
}

UdpSender::~UdpSender() {
  ::close(fd_);
}

void UdpSender::send(const Packet& packet) {
  encode(packet, buffer_);
  send_raw(buffer_.data(), buffer_.size());
}

void UdpSender::send_raw(const std::uint8_t* data, std::size_t size) {
  const sockaddr_in destination = socket_address(ip_, port_);
  const ssize_t sent = ::sendto(fd_, data, size, 0, reinterpret_cast<const sockaddr*>(&destination),
                                sizeof destination);
  if (sent < 0 || static_cast<std::size_t>(sent) != size) {
    const int error = sent < 0 ? errno : EMSGSIZE;
    throw std::runtime_error("devices: cannot send to udp:" + destination_ + ": " +
                             errno_text(error));
  }
}

}  // namespace lifeline::tracker
