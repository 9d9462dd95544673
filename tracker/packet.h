// The trackers' packet: what the headset's process sends the control scheme over UDP, the seed's
// "transit channel" (section 2, fig. 3). Only the process that owns the Oculus devices can read
// them, so it forwards their readings, one datagram per sample, to the devices component.
//
// Version 1: fixed size, 404 bytes, little-endian, no padding; f64 is IEEE-754 binary64. Poses
// are in the calibrated torso frame CCS (device_readings.h); quaternions are w, x, y, z.
//
// | offset | size | type     | field                        | unit | valid range              |
// |-------:|-----:|----------|------------------------------|------|--------------------------|
// |      0 |    4 | u8[4]    | magic                        | –    | the bytes "LFLN"         |
// |      4 |    2 | u16      | version                      | –    | 1                        |
// |      6 |    2 | u16      | flags                        | –    | 0 (reserved, ignored)    |
// |      8 |    4 | u32      | sequence                     | –    | +1 per packet, wraps     |
// |     12 |    8 | u64      | timestamp                    | ns   | sender's clock, any      |
// |     20 |   32 | f64[4]   | headset orientation w,x,y,z  | –    | norm 1 ± 0.01            |
// |     52 |   24 | f64[3]   | left controller position     | m    | each axis within ±3      |
// |     76 |   32 | f64[4]   | left controller orientation  | –    | norm 1 ± 0.01            |
// |    108 |   24 | f64[3]   | right controller position    | m    | each axis within ±3      |
// |    132 |   32 | f64[4]   | right controller orientation | –    | norm 1 ± 0.01            |
// |    164 |  120 | f64[15]  | left glove flex, ICD order   | –    | [-0.001, 1.001]          |
// |    284 |  120 | f64[15]  | right glove flex, ICD order  | –    | [-0.001, 1.001]          |
// |    404 |      |          | end                          |      |                          |
//
// Every f64 must be finite. The tolerances are a little wider than the physical ranges so that a
// tracker's rounding (a flex of 1.0000001, a quaternion normalised in float) is not rejected,
// while garbage is. The flags are reserved for version 1 senders to set later without breaking
// version 1 receivers, so a receiver ignores them; anything incompatible bumps the version.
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
