#include "earth.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace lifeline::stereo_render {
namespace {

using V3d = Eigen::Vector3d;

constexpr double kPi = std::numbers::pi;
constexpr std::uint32_t kSeed = 0x1f2e3d4cu;
constexpr double kSeaLevel = 0.55;  // of the elevation noise: leaves about 30 % land, as on Earth
constexpr double kIceLatitude = 70.0;  // degrees
// The orbit's inclination: the Earth's axis leans this far from the orbit normal (WCS z). The
// station is placed at its ascending node, over the equator and heading north-east, so the
// north pole lies towards +y and +z.
constexpr double kInclination = 51.64 * kPi / 180.0;

// A value in [0, 1) for an integer lattice point.
double lattice_value(int x, int y, int z, std::uint32_t seed) {
  std::uint32_t h = seed;
  h ^= static_cast<std::uint32_t>(x) * 0x9e3779b1u;
  h = (h ^ (h >> 16)) * 0x85ebca6bu;
  h ^= static_cast<std::uint32_t>(y) * 0xc2b2ae35u;
  h = (h ^ (h >> 13)) * 0x27d4eb2fu;
  h ^= static_cast<std::uint32_t>(z) * 0x165667b1u;
  h = (h ^ (h >> 16)) * 0x85ebca6bu;
  h ^= h >> 13;
  return static_cast<double>(h & 0xffffffu) / 16777216.0;
}

// Value noise: lattice values blended with a smoothstep, in [0, 1).
double value_noise(const V3d& p, std::uint32_t seed) {
  const V3d f = p.array().floor();
  const int x = static_cast<int>(f.x()), y = static_cast<int>(f.y()), z = static_cast<int>(f.z());
  const V3d t = p - f;
  const V3d w = t.array() * t.array() * (3.0 - 2.0 * t.array());
  double sum = 0.0;
  for (int c = 0; c < 8; ++c) {
    const int dx = c & 1, dy = (c >> 1) & 1, dz = (c >> 2) & 1;
    const double weight =
        (dx ? w.x() : 1.0 - w.x()) * (dy ? w.y() : 1.0 - w.y()) * (dz ? w.z() : 1.0 - w.z());
    sum += weight * lattice_value(x + dx, y + dy, z + dz, seed);
  }
  return sum;
}

// Fractal sum of `octaves` of value noise, normalised to [0, 1).
double fbm(const V3d& p, int octaves, std::uint32_t seed) {
  double sum = 0.0, amplitude = 0.5, norm = 0.0;
  V3d q = p;
  for (int o = 0; o < octaves; ++o) {
    sum += amplitude * value_noise(q, seed + 0x632be5abu * static_cast<std::uint32_t>(o));
    norm += amplitude;
    amplitude *= 0.5;
    q *= 2.03;  // not 2: keeps the octaves' lattices from lining up
  }
  return sum / norm;
}

Vec3f mix(const Vec3f& a, const Vec3f& b, double t) {
  const float s = static_cast<float>(std::clamp(t, 0.0, 1.0));
  return (1.0f - s) * a + s * b;
}

// The albedo at a unit direction from the Earth's centre.
Vec3f surface_color(const V3d& dir, const V3d& pole) {
  const double latitude = std::asin(std::clamp(dir.dot(pole), -1.0, 1.0)) * 180.0 / kPi;
  if (std::abs(latitude) > kIceLatitude) return Vec3f(0.92f, 0.94f, 0.96f);
  const double elevation = fbm(1.8 * dir + V3d(11.3, -7.1, 3.7), 6, kSeed);
  if (elevation < kSeaLevel) {
    // Shelf seas lighter, the deep ocean darker, about (0.05, 0.15, 0.45) on average.
    return mix(Vec3f(0.07f, 0.20f, 0.52f), Vec3f(0.03f, 0.10f, 0.38f),
               (kSeaLevel - elevation) / 0.08);
  }
  // Dry land (brown) more likely in the subtropical desert belts, forest (green) elsewhere;
  // the highest ground greyer.
  const double belt = std::exp(-std::pow((std::abs(latitude) - 25.0) / 10.0, 2.0));
  const double dryness = fbm(4.0 * dir + V3d(-5.2, 8.8, 1.9), 4, kSeed + 1u) + 0.2 * belt;
  const Vec3f land =
      mix(Vec3f(0.13f, 0.30f, 0.10f), Vec3f(0.45f, 0.36f, 0.22f), (dryness - 0.45) * 5.0);
  return mix(land, Vec3f(0.42f, 0.40f, 0.37f), (elevation - kSeaLevel - 0.12) * 10.0);
}

}  // namespace

Vec3f earth_center() {
  return Vec3f(static_cast<float>(-(kEarthRadius + kOrbitAltitude)), 0, 0);
}

Mesh build_earth(int segments) {
  segments = std::max(8, (segments + 3) / 4 * 4);
  const int rings = segments / 2;  // even: the equator is a ring, through the point under us
  const V3d centre(-(kEarthRadius + kOrbitAltitude), 0.0, 0.0);
  const V3d pole(0.0, std::sin(kInclination), std::cos(kInclination));
  Mesh m;
  m.vertices.reserve(static_cast<std::size_t>((rings + 1) * (segments + 1)));
  m.indices.reserve(static_cast<std::size_t>(rings * segments * 6));
  // Rings from the -z pole to the +z one, around z from +x: the tessellation's own poles lie
  // off the station's ground track, so the view down meets regular quads.
  for (int j = 0; j <= rings; ++j) {
    const double polar = kPi * static_cast<double>(j) / static_cast<double>(rings);
    for (int i = 0; i <= segments; ++i) {
      const double azimuth = 2.0 * kPi * static_cast<double>(i) / static_cast<double>(segments);
      const V3d dir(std::sin(polar) * std::cos(azimuth), std::sin(polar) * std::sin(azimuth),
                    -std::cos(polar));
      const V3d p = centre + kEarthRadius * dir;
      const Vec3f c = surface_color(dir, pole);
      m.vertices.push_back(
          {{static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())},
           {static_cast<float>(dir.x()), static_cast<float>(dir.y()), static_cast<float>(dir.z())},
           {c.x(), c.y(), c.z()}});
    }
  }
  const auto stride = static_cast<std::uint32_t>(segments + 1);
  for (std::uint32_t j = 0; j < static_cast<std::uint32_t>(rings); ++j)
    for (std::uint32_t i = 0; i < static_cast<std::uint32_t>(segments); ++i) {
      const std::uint32_t a = j * stride + i, b = a + 1;
      // Counter-clockwise seen from outside (azimuth, then towards +z).
      m.indices.insert(m.indices.end(), {a, b, b + stride, a, b + stride, a + stride});
    }
  return m;
}

}  // namespace lifeline::stereo_render
