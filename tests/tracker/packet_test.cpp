// tracker: the trackers' packet (packet.h): a bit-for-bit round trip, the documented offsets
// and byte order, and every way decode refuses a datagram without touching its output.
#include "packet.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace tk = lifeline::tracker;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// A packet whose every field differs from every other and from the defaults, so a field written
// at the wrong offset shows.
tk::Packet sample_packet() {
  tk::Packet p;
  p.sequence = 0x01020304u;
  p.timestamp_ns = 0x1122334455667788ull;
  const double h = std::sqrt(0.5);
  p.readings.headset = {h, 0.0, h, 0.0};
  p.readings.controller[0].position = {0.31, -0.22, 0.13};
  p.readings.controller[0].orientation = {0.5, 0.5, -0.5, 0.5};
  p.readings.controller[1].position = {0.29, 0.24, -0.11};
  p.readings.controller[1].orientation = {0.0, 0.0, 0.0, 1.0};
  for (int side = 0; side < 2; ++side) {
    for (int j = 0; j < tk::kGloveJoints; ++j) {
      p.readings.flex[side][j] = (side * tk::kGloveJoints + j + 1) / 31.0;
    }
  }
  return p;
}

std::array<std::uint8_t, tk::kPacketSize> bytes_of(const tk::Packet& p) {
  std::array<std::uint8_t, tk::kPacketSize> bytes{};
  tk::encode(p, bytes);
  return bytes;
}

std::uint64_t bits(double v) {
  return std::bit_cast<std::uint64_t>(v);
}

// The f64 at `offset`, read little-endian independently of packet.cpp.
double f64_at(const std::array<std::uint8_t, tk::kPacketSize>& b, std::size_t offset) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | b[offset + i];
  return std::bit_cast<double>(v);
}

// Readings equal bit for bit (so -0.0 and NaN payloads would count).
void expect_same(const tk::Packet& a, const tk::Packet& b) {
  EXPECT_EQ(a.sequence, b.sequence);
  EXPECT_EQ(a.timestamp_ns, b.timestamp_ns);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(bits(a.readings.headset[i]), bits(b.readings.headset[i]));
  for (int s = 0; s < 2; ++s) {
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(bits(a.readings.controller[s].position[i]),
                bits(b.readings.controller[s].position[i]));
    }
    for (int i = 0; i < 4; ++i) {
      EXPECT_EQ(bits(a.readings.controller[s].orientation[i]),
                bits(b.readings.controller[s].orientation[i]));
    }
    for (int j = 0; j < tk::kGloveJoints; ++j) {
      EXPECT_EQ(bits(a.readings.flex[s][j]), bits(b.readings.flex[s][j]));
    }
  }
}

// A sentinel output: decode must leave it exactly as it is when it refuses.
tk::Packet sentinel() {
  tk::Packet p;
  p.sequence = 777;
  p.timestamp_ns = 888;
  p.readings.flex[1][14] = 0.5;
  return p;
}

void expect_refused(const std::uint8_t* data, std::size_t size, tk::PacketStatus want,
                    const std::string& what) {
  tk::Packet out = sentinel();
  EXPECT_EQ(tk::decode(data, size, out), want) << what;
  expect_same(out, sentinel());
}

// ---- Layout -----------------------------------------------------------------------------------

TEST(PacketLayout, SizeAndOffsetsAreTheDocumentedOnes) {
  EXPECT_EQ(tk::kPacketSize, 404u);
  EXPECT_EQ(tk::kOffsetHeadset, 20u);
  EXPECT_EQ(tk::kOffsetController, 52u);
  EXPECT_EQ(tk::kOffsetController + tk::kControllerBytes, 108u);
  EXPECT_EQ(tk::kOffsetFlex, 164u);
  EXPECT_EQ(tk::kOffsetFlex + tk::kGloveBytes, 284u);
}

TEST(PacketLayout, HeaderBytesAreLittleEndianAtTheirOffsets) {
  const auto b = bytes_of(sample_packet());
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(b.data()), 4), "LFLN");
  EXPECT_EQ(b[4], 1);  // version 1, little-endian
  EXPECT_EQ(b[5], 0);
  EXPECT_EQ(b[6], 0);  // flags
  EXPECT_EQ(b[7], 0);
  EXPECT_EQ(b[8], 0x04);  // sequence 0x01020304
  EXPECT_EQ(b[9], 0x03);
  EXPECT_EQ(b[10], 0x02);
  EXPECT_EQ(b[11], 0x01);
  const std::uint8_t timestamp[8] = {0x88, 0x77, 0x66, 0x55, 0x44, 0x33, 0x22, 0x11};
  for (int i = 0; i < 8; ++i) EXPECT_EQ(b[12 + i], timestamp[i]) << "timestamp byte " << i;
}

TEST(PacketLayout, ValuesSitAtTheirOffsets) {
  const tk::Packet p = sample_packet();
  const auto b = bytes_of(p);
  EXPECT_EQ(f64_at(b, 20), p.readings.headset[0]);  // headset w
  EXPECT_EQ(f64_at(b, 28), p.readings.headset[1]);  // headset x
  EXPECT_EQ(f64_at(b, 44), p.readings.headset[3]);  // headset z
  EXPECT_EQ(f64_at(b, 52), p.readings.controller[0].position[0]);
  EXPECT_EQ(f64_at(b, 68), p.readings.controller[0].position[2]);
  EXPECT_EQ(f64_at(b, 76), p.readings.controller[0].orientation[0]);
  EXPECT_EQ(f64_at(b, 108), p.readings.controller[1].position[0]);
  EXPECT_EQ(f64_at(b, 132), p.readings.controller[1].orientation[0]);
  EXPECT_EQ(f64_at(b, 156), p.readings.controller[1].orientation[3]);
  EXPECT_EQ(f64_at(b, 164), p.readings.flex[0][0]);
  EXPECT_EQ(f64_at(b, 276), p.readings.flex[0][14]);
  EXPECT_EQ(f64_at(b, 284), p.readings.flex[1][0]);
  EXPECT_EQ(f64_at(b, 396), p.readings.flex[1][14]);
  // 1.0's IEEE-754 bytes, low first: the headset w of an identity quaternion.
  tk::Packet identity;
  const auto i = bytes_of(identity);
  const std::uint8_t one[8] = {0, 0, 0, 0, 0, 0, 0xF0, 0x3F};
  for (int k = 0; k < 8; ++k) EXPECT_EQ(i[20 + k], one[k]);
}

// ---- Round trip -------------------------------------------------------------------------------

TEST(PacketRoundTrip, DecodeGivesBackWhatWasEncodedBitForBit) {
  const tk::Packet p = sample_packet();
  const auto b = bytes_of(p);
  tk::Packet back;
  ASSERT_EQ(tk::decode(b.data(), b.size(), back), tk::PacketStatus::ok);
  expect_same(back, p);
}

TEST(PacketRoundTrip, ExtremesWithinTheLimitsAreAccepted) {
  tk::Packet p = sample_packet();
  p.sequence = 0xFFFFFFFFu;
  p.timestamp_ns = 0xFFFFFFFFFFFFFFFFull;
  p.readings.controller[0].position = {3.0, -3.0, -0.0};
  p.readings.flex[0][0] = tk::kFlexMin;
  p.readings.flex[1][14] = tk::kFlexMax;
  p.readings.headset = {1.0099, 0, 0, 0};
  const auto b = bytes_of(p);
  tk::Packet back;
  ASSERT_EQ(tk::decode(b.data(), b.size(), back), tk::PacketStatus::ok);
  expect_same(back, p);
}

TEST(PacketRoundTrip, ReservedFlagsAreIgnored) {
  auto b = bytes_of(sample_packet());
  b[6] = 0x01;
  tk::Packet back;
  EXPECT_EQ(tk::decode(b.data(), b.size(), back), tk::PacketStatus::ok);
}

// ---- Refusals ---------------------------------------------------------------------------------

TEST(PacketRefusal, ShortAndLong) {
  const auto b = bytes_of(sample_packet());
  expect_refused(b.data(), 0, tk::PacketStatus::too_short, "empty");
  expect_refused(b.data(), 3, tk::PacketStatus::too_short, "part of the magic");
  expect_refused(b.data(), b.size() - 1, tk::PacketStatus::too_short, "one byte short");
  std::vector<std::uint8_t> longer(b.begin(), b.end());
  longer.push_back(0);
  expect_refused(longer.data(), longer.size(), tk::PacketStatus::too_long, "one byte long");
}

TEST(PacketRefusal, WrongMagicOrVersion) {
  auto b = bytes_of(sample_packet());
  b[3] = 'M';
  expect_refused(b.data(), b.size(), tk::PacketStatus::bad_magic, "LFLM");
  b = bytes_of(sample_packet());
  b[0] = 'N';
  b[3] = 'L';
  expect_refused(b.data(), b.size(), tk::PacketStatus::bad_magic, "byte-swapped magic");
  b = bytes_of(sample_packet());
  b[4] = 2;
  expect_refused(b.data(), b.size(), tk::PacketStatus::bad_version, "version 2");
  b = bytes_of(sample_packet());
  b[4] = 0;
  b[5] = 1;
  expect_refused(b.data(), b.size(), tk::PacketStatus::bad_version, "big-endian version 1");
}

using Mutation = std::function<void(tk::DeviceReadings&)>;

struct Bad {
  const char* what;
  Mutation mutate;
};

TEST(PacketRefusal, NotFiniteInEveryFieldGroup) {
  const Bad cases[] = {
      {"headset NaN", [](tk::DeviceReadings& r) { r.headset[2] = kNaN; }},
      {"headset inf", [](tk::DeviceReadings& r) { r.headset[0] = kInf; }},
      {"left position NaN", [](tk::DeviceReadings& r) { r.controller[0].position[1] = kNaN; }},
      {"right position -inf", [](tk::DeviceReadings& r) { r.controller[1].position[2] = -kInf; }},
      {"left orientation NaN",
       [](tk::DeviceReadings& r) { r.controller[0].orientation[0] = kNaN; }},
      {"right orientation NaN",
       [](tk::DeviceReadings& r) { r.controller[1].orientation[3] = kNaN; }},
      {"left flex NaN", [](tk::DeviceReadings& r) { r.flex[0][7] = kNaN; }},
      {"right flex NaN", [](tk::DeviceReadings& r) { r.flex[1][14] = kNaN; }},
  };
  for (const Bad& c : cases) {
    tk::Packet p = sample_packet();
    c.mutate(p.readings);
    const auto b = bytes_of(p);
    expect_refused(b.data(), b.size(), tk::PacketStatus::not_finite, c.what);
  }
}

TEST(PacketRefusal, OutOfRangeInEveryFieldGroup) {
  const Bad cases[] = {
      {"headset norm 1.02",
       [](tk::DeviceReadings& r) {
         r.headset = {1.02, 0, 0, 0};
       }},
      {"headset zero",
       [](tk::DeviceReadings& r) {
         r.headset = {0, 0, 0, 0};
       }},
      {"left orientation norm 0.98",
       [](tk::DeviceReadings& r) {
         r.controller[0].orientation = {0, 0.98, 0, 0};
       }},
      {"right orientation norm 2",
       [](tk::DeviceReadings& r) {
         r.controller[1].orientation = {1, 1, 1, 1};
       }},
      {"left position x 3.001", [](tk::DeviceReadings& r) { r.controller[0].position[0] = 3.001; }},
      {"right position z -3.5", [](tk::DeviceReadings& r) { r.controller[1].position[2] = -3.5; }},
      {"left flex -0.002", [](tk::DeviceReadings& r) { r.flex[0][0] = -0.002; }},
      {"right flex 1.002", [](tk::DeviceReadings& r) { r.flex[1][3] = 1.002; }},
  };
  for (const Bad& c : cases) {
    tk::Packet p = sample_packet();
    c.mutate(p.readings);
    const auto b = bytes_of(p);
    expect_refused(b.data(), b.size(), tk::PacketStatus::out_of_range, c.what);
  }
}

TEST(PacketStatusNames, AreTheDocumentedOnes) {
  EXPECT_STREQ(tk::to_string(tk::PacketStatus::ok), "ok");
  EXPECT_STREQ(tk::to_string(tk::PacketStatus::too_short), "short");
  EXPECT_STREQ(tk::to_string(tk::PacketStatus::too_long), "long");
  EXPECT_STREQ(tk::to_string(tk::PacketStatus::bad_magic), "bad_magic");
  EXPECT_STREQ(tk::to_string(tk::PacketStatus::bad_version), "bad_version");
  EXPECT_STREQ(tk::to_string(tk::PacketStatus::not_finite), "not_finite");
  EXPECT_STREQ(tk::to_string(tk::PacketStatus::out_of_range), "out_of_range");
}

}  // namespace
