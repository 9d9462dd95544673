#include "packet.h"

#include <bit>
#include <cmath>
#include <limits>

namespace lifeline::tracker {
namespace {

// Little-endian by shifts rather than memcpy of host values, so the wire format is the same
// whatever the host's byte order and no struct layout is ever assumed.
template <typename Unsigned>
void put(std::uint8_t* at, Unsigned value) {
  for (std::size_t i = 0; i < sizeof(Unsigned); ++i) {
    at[i] = static_cast<std::uint8_t>(value >> (8 * i));
  }
}

template <typename Unsigned>
Unsigned get(const std::uint8_t* at) {
  Unsigned value = 0;
  for (std::size_t i = 0; i < sizeof(Unsigned); ++i) {
    value |= static_cast<Unsigned>(static_cast<Unsigned>(at[i]) << (8 * i));
  }
  return value;
}

static_assert(sizeof(double) == 8 && std::numeric_limits<double>::is_iec559,
              "the packet's f64 is IEEE-754 binary64");

void put_f64(std::uint8_t* at, double value) {
  put(at, std::bit_cast<std::uint64_t>(value));
}
double get_f64(const std::uint8_t* at) {
  return std::bit_cast<double>(get<std::uint64_t>(at));
}

template <std::size_t N>
void put_all(std::uint8_t* at, const std::array<double, N>& values) {
  for (std::size_t i = 0; i < N; ++i) put_f64(at + 8 * i, values[i]);
}

template <std::size_t N>
void get_all(const std::uint8_t* at, std::array<double, N>& values) {
  for (std::size_t i = 0; i < N; ++i) values[i] = get_f64(at + 8 * i);
}

template <std::size_t N>
bool all_finite(const std::array<double, N>& values) {
  for (double v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

bool finite(const DeviceReadings& r) {
  if (!all_finite(r.headset)) return false;
  for (const ControllerPose& c : r.controller) {
    if (!all_finite(c.position) || !all_finite(c.orientation)) return false;
  }
  for (const auto& glove : r.flex) {
    if (!all_finite(glove)) return false;
  }
  return true;
}

bool unit_quaternion(const std::array<double, 4>& q) {
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  return std::abs(norm - 1.0) <= kQuaternionNormTolerance;
}

bool in_range(const DeviceReadings& r) {
  if (!unit_quaternion(r.headset)) return false;
  for (const ControllerPose& c : r.controller) {
    if (!unit_quaternion(c.orientation)) return false;
    for (double p : c.position) {
      if (std::abs(p) > kPositionLimit) return false;
    }
  }
  for (const auto& glove : r.flex) {
    for (double f : glove) {
      if (f < kFlexMin || f > kFlexMax) return false;
    }
  }
  return true;
}

}  // namespace

const char* to_string(PacketStatus status) {
  switch (status) {
    case PacketStatus::ok:
      return "ok";
    case PacketStatus::too_short:
      return "short";
    case PacketStatus::too_long:
      return "long";
    case PacketStatus::bad_magic:
      return "bad_magic";
    case PacketStatus::bad_version:
      return "bad_version";
    case PacketStatus::not_finite:
      return "not_finite";
    case PacketStatus::out_of_range:
      return "out_of_range";
  }
  return "unknown";
}

void encode(const Packet& packet, std::array<std::uint8_t, kPacketSize>& bytes) {
  std::uint8_t* const b = bytes.data();
  for (std::size_t i = 0; i < kPacketMagic.size(); ++i) b[kOffsetMagic + i] = kPacketMagic[i];
  put<std::uint16_t>(b + kOffsetVersion, kPacketVersion);
  put<std::uint16_t>(b + kOffsetFlags, 0);
  put<std::uint32_t>(b + kOffsetSequence, packet.sequence);
  put<std::uint64_t>(b + kOffsetTimestamp, packet.timestamp_ns);
  const DeviceReadings& r = packet.readings;
  put_all(b + kOffsetHeadset, r.headset);
  for (std::size_t side = 0; side < 2; ++side) {
    std::uint8_t* const c = b + kOffsetController + side * kControllerBytes;
    put_all(c, r.controller[side].position);
    put_all(c + 3 * 8, r.controller[side].orientation);
    put_all(b + kOffsetFlex + side * kGloveBytes, r.flex[side]);
  }
}

PacketStatus decode(const std::uint8_t* data, std::size_t size, Packet& out) {
  if (size < kPacketSize) return PacketStatus::too_short;
  if (size > kPacketSize) return PacketStatus::too_long;
  for (std::size_t i = 0; i < kPacketMagic.size(); ++i) {
    if (data[kOffsetMagic + i] != kPacketMagic[i]) return PacketStatus::bad_magic;
  }
  if (get<std::uint16_t>(data + kOffsetVersion) != kPacketVersion) {
    return PacketStatus::bad_version;
  }

  // Decoded aside and copied out only when valid: a bad packet never changes the caller's pose.
  Packet p;
  p.sequence = get<std::uint32_t>(data + kOffsetSequence);
  p.timestamp_ns = get<std::uint64_t>(data + kOffsetTimestamp);
  DeviceReadings& r = p.readings;
  get_all(data + kOffsetHeadset, r.headset);
  for (std::size_t side = 0; side < 2; ++side) {
    const std::uint8_t* const c = data + kOffsetController + side * kControllerBytes;
    get_all(c, r.controller[side].position);
    get_all(c + 3 * 8, r.controller[side].orientation);
    get_all(data + kOffsetFlex + side * kGloveBytes, r.flex[side]);
  }
  // Finiteness first: a NaN fails every range comparison silently, and "not_finite" tells the
  // sender's author more than "out_of_range" would.
  if (!finite(r)) return PacketStatus::not_finite;
  if (!in_range(r)) return PacketStatus::out_of_range;
  out = p;
  return PacketStatus::ok;
}

}  // namespace lifeline::tracker
