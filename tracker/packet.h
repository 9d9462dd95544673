// The trackers' packet: what the headset's process sends the control scheme over UDP, the
// seed's "transit channel" (section 2, fig. 3), one datagram per sample. Version 1, 404 bytes,
// little-endian; the layout table and the valid ranges: docs/operator.md, "The tracker packet".
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "device_readings.h"

namespace lifeline::tracker {

inline constexpr std::array<std::uint8_t, 4> kPacketMagic{'L', 'F', 'L', 'N'};
inline constexpr std::uint16_t kPacketVersion = 1;

// Field offsets, in bytes from the start of the datagram (the table above).
inline constexpr std::size_t kOffsetMagic = 0;
inline constexpr std::size_t kOffsetVersion = 4;
inline constexpr std::size_t kOffsetFlags = 6;
inline constexpr std::size_t kOffsetSequence = 8;
inline constexpr std::size_t kOffsetTimestamp = 12;
inline constexpr std::size_t kOffsetHeadset = 20;
inline constexpr std::size_t kControllerBytes = (3 + 4) * 8;
inline constexpr std::size_t kOffsetController = kOffsetHeadset + 4 * 8;  // [0] left, [1] right
inline constexpr std::size_t kGloveBytes = kGloveJoints * 8;
inline constexpr std::size_t kOffsetFlex = kOffsetController + 2 * kControllerBytes;
inline constexpr std::size_t kPacketSize = kOffsetFlex + 2 * kGloveBytes;
static_assert(kPacketSize == 404, "the documented layout");

// Validity limits of the table above.
inline constexpr double kQuaternionNormTolerance = 0.01;
inline constexpr double kPositionLimit = 3.0;  // m, per axis
inline constexpr double kFlexMin = -0.001;
inline constexpr double kFlexMax = 1.001;

struct Packet {
  std::uint32_t sequence = 0;
  std::uint64_t timestamp_ns = 0;  // sender's clock; not comparable with ours
  DeviceReadings readings{};
};

// Why decode refused a datagram; `short` and `long` are keywords, hence too_*.
enum class PacketStatus : std::uint8_t {
  ok,
  too_short,
  too_long,
  bad_magic,
  bad_version,
  not_finite,
  out_of_range,
};
inline constexpr int kPacketStatusCount = 7;

// "ok", "short", "long", "bad_magic", "bad_version", "not_finite", "out_of_range".
const char* to_string(PacketStatus status);

// Writes the packet, version 1, flags 0. Values are written as they are, even invalid ones, so
// that a test can build a bad packet.
void encode(const Packet& packet, std::array<std::uint8_t, kPacketSize>& bytes);

// Reads and validates one datagram of `size` bytes. `out` is written only when the result is ok,
// so a bad packet never changes the pose a caller holds.
PacketStatus decode(const std::uint8_t* data, std::size_t size, Packet& out);

}  // namespace lifeline::tracker
