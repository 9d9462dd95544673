#include "primitives.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace lifeline::stereo_render {
namespace {

constexpr float kTwoPi = 2.0f * std::numbers::pi_v<float>;

void put(Mesh& m, const Vec3f& p, const Vec3f& n, const Vec3f& c) {
  m.vertices.push_back({{p.x(), p.y(), p.z()}, {n.x(), n.y(), n.z()}, {c.x(), c.y(), c.z()}});
}

void triangle(Mesh& m, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  m.indices.insert(m.indices.end(), {a, b, c});
}

void quad(Mesh& m, std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
  triangle(m, a, b, c);
  triangle(m, a, c, d);
}

// A surface of revolution about z through the profile points (r, z), normals (nr, nz).
void revolve(Mesh& m, const std::vector<Eigen::Vector4f>& profile, int segments,
             const Vec3f& color) {
  const auto base = static_cast<std::uint32_t>(m.vertices.size());
  const auto rings = static_cast<std::uint32_t>(profile.size());
  for (const Eigen::Vector4f& p : profile) {
    for (int i = 0; i <= segments; ++i) {
      const float a = kTwoPi * static_cast<float>(i) / static_cast<float>(segments);
      const float c = std::cos(a), s = std::sin(a);
      put(m, Vec3f(p[0] * c, p[0] * s, p[1]), Vec3f(p[2] * c, p[2] * s, p[3]).normalized(), color);
    }
  }
  const auto stride = static_cast<std::uint32_t>(segments + 1);
  for (std::uint32_t r = 0; r + 1 < rings; ++r)
    for (std::uint32_t i = 0; i < static_cast<std::uint32_t>(segments); ++i) {
      const std::uint32_t a = base + r * stride + i, b = a + 1;
      quad(m, a, b, b + stride, a + stride);
    }
}

}  // namespace

void disc(Mesh& m, float radius, float z, int segments, float up, const Vec3f& color) {
  const auto centre = static_cast<std::uint32_t>(m.vertices.size());
  const Vec3f n(0, 0, up);
  put(m, Vec3f(0, 0, z), n, color);
  for (int i = 0; i < segments; ++i) {
    const float a = kTwoPi * static_cast<float>(i) / static_cast<float>(segments);
    put(m, Vec3f(radius * std::cos(a), radius * std::sin(a), z), n, color);
  }
  for (int i = 0; i < segments; ++i) {
    const std::uint32_t p = centre + 1 + static_cast<std::uint32_t>(i);
    const std::uint32_t q = centre + 1 + static_cast<std::uint32_t>((i + 1) % segments);
    if (up > 0)
      triangle(m, centre, p, q);
    else
      triangle(m, centre, q, p);
  }
}

Mesh box(const Vec3f& half, const Vec3f& color) {
  Mesh m;
  for (int axis = 0; axis < 3; ++axis)
    for (float sign : {-1.0f, 1.0f}) {
      Vec3f n = Vec3f::Zero();
      n[axis] = sign;
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const auto base = static_cast<std::uint32_t>(m.vertices.size());
      const float corners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
      for (const auto& c : corners) {
        Vec3f p;
        p[axis] = sign * half[axis];
        p[u] = c[0] * half[u];
        p[v] = c[1] * half[v];
        put(m, p, n, color);
      }
      // (u, v, n) is right-handed, so the corners run counter-clockwise seen along +n.
      if (sign > 0)
        quad(m, base, base + 1, base + 2, base + 3);
      else
        quad(m, base, base + 3, base + 2, base + 1);
    }
  return m;
}

Mesh cylinder(float radius, float length, int segments, const Vec3f& color) {
  Mesh m;
  revolve(m, {{radius, 0, 1, 0}, {radius, length, 1, 0}}, segments, color);
  disc(m, radius, 0, segments, -1, color);
  disc(m, radius, length, segments, 1, color);
  return m;
}

Mesh cone(float radius, float length, int segments, const Vec3f& color) {
  Mesh m;
  const float slope = radius / length;  // the side's normal leans up by this much per unit r
  revolve(m, {{radius, 0, 1, slope}, {0, length, 1, slope}}, segments, color);
  disc(m, radius, 0, segments, -1, color);
  return m;
}

Mesh sphere(float radius, int segments, const Vec3f& color) {
  Mesh m;
  const int rings = std::max(2, segments / 2);
  std::vector<Eigen::Vector4f> profile;
  for (int j = 0; j <= rings; ++j) {
    const float polar = std::numbers::pi_v<float> * static_cast<float>(j) / rings;
    const float r = std::sin(polar), z = -std::cos(polar);
    profile.emplace_back(radius * r, radius * z, r, z);
  }
  revolve(m, profile, segments, color);
  return m;
}

Mesh capsule(float radius, float length, int segments, const Vec3f& color) {
  Mesh m;
  const int quarter = std::max(1, segments / 4);
  std::vector<Eigen::Vector4f> profile;
  for (int j = 0; j <= quarter; ++j) {  // the bottom hemisphere, pole first
    const float a = 0.5f * std::numbers::pi_v<float> * static_cast<float>(j) / quarter;
    profile.emplace_back(radius * std::sin(a), -radius * std::cos(a), std::sin(a), -std::cos(a));
  }
  for (int j = 0; j <= quarter; ++j) {  // the top one, equator first
    const float a = 0.5f * std::numbers::pi_v<float> * static_cast<float>(j) / quarter;
    profile.emplace_back(radius * std::cos(a), length + radius * std::sin(a), std::cos(a),
                         std::sin(a));
  }
  revolve(m, profile, segments, color);
  return m;
}

Mesh transformed(Mesh mesh, const Eigen::Affine3f& pose) {
  const Eigen::Matrix3f rotation = pose.linear();
  for (Vertex& v : mesh.vertices) {
    const Vec3f p = pose * Vec3f(v.position[0], v.position[1], v.position[2]);
    const Vec3f n = (rotation * Vec3f(v.normal[0], v.normal[1], v.normal[2])).normalized();
    for (int i = 0; i < 3; ++i) {
      v.position[i] = p[i];
      v.normal[i] = n[i];
    }
  }
  return mesh;
}

Eigen::Affine3f along(const Vec3f& a, const Vec3f& b) {
  const Vec3f d = (b - a).normalized();
  Eigen::Affine3f pose = Eigen::Affine3f::Identity();
  pose.linear() = Eigen::Quaternionf::FromTwoVectors(Vec3f::UnitZ(), d).toRotationMatrix();
  pose.translation() = a;
  return pose;
}

void bounding_sphere(const Mesh& mesh, Vec3f& center, float& radius) {
  Vec3f lo = Vec3f::Constant(INFINITY), hi = Vec3f::Constant(-INFINITY);
  for (const Vertex& v : mesh.vertices) {
    const Vec3f p(v.position[0], v.position[1], v.position[2]);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  center = 0.5f * (lo + hi);
  radius = 0.0f;
  for (const Vertex& v : mesh.vertices)
    radius = std::max(radius, (Vec3f(v.position[0], v.position[1], v.position[2]) - center).norm());
}

}  // namespace lifeline::stereo_render
