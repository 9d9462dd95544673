#include "station_primitives.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "primitives.h"

namespace lifeline::stereo_render {
namespace {

constexpr float kTwoPi = 2.0f * std::numbers::pi_v<float>;

std::uint32_t next_index(const Mesh& m) {
  return static_cast<std::uint32_t>(m.vertices.size());
}

void put(Mesh& m, const Vec3f& p, const Vec3f& n, const Vec3f& c) {
  m.vertices.push_back({{p.x(), p.y(), p.z()}, {n.x(), n.y(), n.z()}, {c.x(), c.y(), c.z()}});
}

void quad(Mesh& m, std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
  m.indices.insert(m.indices.end(), {a, b, c, a, c, d});
}

// A flat quad with corners p0..p3 counter-clockwise seen from the side `n` points to.
void flat_quad(Mesh& m, const Vec3f& p0, const Vec3f& p1, const Vec3f& p2, const Vec3f& p3,
               const Vec3f& n, const Vec3f& c) {
  const std::uint32_t base = next_index(m);
  for (const Vec3f* p : {&p0, &p1, &p2, &p3}) put(m, *p, n, c);
  quad(m, base, base + 1, base + 2, base + 3);
}

// A value in [0, 1) from three small integers (the shade of a blanket panel).
float hash01(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  std::uint32_t h = a * 0x8da6b343u ^ b * 0xd8163841u ^ c * 0xcb1ab31fu;
  h ^= h >> 13;
  h *= 0x5bd1e995u;
  h ^= h >> 15;
  return static_cast<float>(h & 0xffffffu) / 16777216.0f;
}

// A closed tube of radius `minor` around a closed centre line; `outward[i]` is the direction
// of the tube's first meridian at centre[i] (made normal to the line here).
Mesh sweep_loop(const std::vector<Vec3f>& centre, const std::vector<Vec3f>& outward, float minor,
                int minor_segments, const Vec3f& color) {
  Mesh m;
  const auto n = static_cast<std::uint32_t>(centre.size());
  const auto k = static_cast<std::uint32_t>(std::max(3, minor_segments));
  m.vertices.reserve(n * k);
  for (std::uint32_t i = 0; i < n; ++i) {
    const Vec3f t = (centre[(i + 1) % n] - centre[(i + n - 1) % n]).normalized();
    const Vec3f nn = (outward[i] - t * t.dot(outward[i])).normalized();
    const Vec3f b = t.cross(nn);
    for (std::uint32_t j = 0; j < k; ++j) {
      const float a = kTwoPi * static_cast<float>(j) / static_cast<float>(k);
      const Vec3f d = std::cos(a) * nn + std::sin(a) * b;
      put(m, centre[i] + minor * d, d, color);
    }
  }
  // (t, n, b) is right-handed, so stepping around the tube before along the line runs
  // counter-clockwise seen from outside.
  for (std::uint32_t i = 0; i < n; ++i)
    for (std::uint32_t j = 0; j < k; ++j) {
      const std::uint32_t i1 = (i + 1) % n, j1 = (j + 1) % k;
      quad(m, i * k + j, i * k + j1, i1 * k + j1, i1 * k + j);
    }
  return m;
}

// A lattice along +z through the corner points (x, y) of its cross-section, listed
// counter-clockwise; `cross` adds a diagonal across each frame (four corners only).
Mesh lattice(const std::vector<Eigen::Vector2f>& corners, float length, int bays, float radius,
             int segments, bool braced, bool cross, const Vec3f& color) {
  Mesh m;
  bays = std::max(1, bays);
  const int c = static_cast<int>(corners.size());
  const float thin = 0.6f * radius;
  auto node = [&](int j, int k) {
    const Eigen::Vector2f& p = corners[static_cast<std::size_t>(j % c)];
    return Vec3f(p.x(), p.y(), length * static_cast<float>(k) / static_cast<float>(bays));
  };
  for (int k = 0; k <= bays; ++k) {
    for (int j = 0; j < c; ++j)
      append_mesh(m, strut(node(j, k), node(j + 1, k), thin, segments, color));
    if (braced && cross) append_mesh(m, strut(node(0, k), node(2, k), thin, segments, color));
    if (k == bays) break;
    for (int j = 0; j < c; ++j) {
      append_mesh(m, strut(node(j, k), node(j, k + 1), radius, segments, color));
      if (!braced) continue;
      // Zig-zag: alternate bays lean the other way, as a Warren truss does.
      if (k % 2 == 0)
        append_mesh(m, strut(node(j, k), node(j + 1, k + 1), thin, segments, color));
      else
        append_mesh(m, strut(node(j + 1, k), node(j, k + 1), thin, segments, color));
    }
  }
  return m;
}

// Room for `vertices` and `indices` more, at least doubling when it must grow.
void make_room(Mesh& m, std::size_t vertices, std::size_t indices) {
  if (m.vertices.size() + vertices > m.vertices.capacity())
    m.vertices.reserve(std::max(m.vertices.size() + vertices, 2 * m.vertices.capacity()));
  if (m.indices.size() + indices > m.indices.capacity())
    m.indices.reserve(std::max(m.indices.size() + indices, 2 * m.indices.capacity()));
}

}  // namespace

void append_mesh(Mesh& dst, const Mesh& src) {
  make_room(dst, src.vertices.size(), src.indices.size());
  dst.append(src);  // its own reserve is now a no-op
}

void append_mesh(Mesh& dst, const Mesh& src, const Eigen::Affine3f& pose) {
  make_room(dst, src.vertices.size(), src.indices.size());
  const auto base = next_index(dst);
  const Eigen::Matrix3f rotation = pose.linear();
  for (const Vertex& v : src.vertices) {
    const Vec3f p = pose * Vec3f(v.position[0], v.position[1], v.position[2]);
    const Vec3f n = (rotation * Vec3f(v.normal[0], v.normal[1], v.normal[2])).normalized();
    dst.vertices.push_back(
        {{p.x(), p.y(), p.z()}, {n.x(), n.y(), n.z()}, {v.color[0], v.color[1], v.color[2]}});
  }
  for (std::uint32_t i : src.indices) dst.indices.push_back(base + i);
}

Mesh lathe(const std::vector<Eigen::Vector2f>& profile, int segments, const Vec3f& color,
           float row_length, int panels, float jitter) {
  Mesh m;
  if (profile.size() < 2) return m;
  segments = std::max(segments, 3);
  if (jitter <= 0.0f || panels < 1 || segments % panels != 0) panels = 1;
  const int per_panel = segments / panels;
  for (std::size_t s = 0; s + 1 < profile.size(); ++s) {
    const Eigen::Vector2f p0 = profile[s], d = profile[s + 1] - profile[s];
    const float len = d.norm();
    if (len <= 0.0f) continue;
    // The outward normal of a profile running towards +z, in (r, z).
    const float nr = d.y() / len, nz = -d.x() / len;
    const int rows = (jitter > 0.0f && row_length > 0.0f)
                         ? std::max(1, static_cast<int>(std::ceil(len / row_length)))
                         : 1;
    for (int row = 0; row < rows; ++row) {
      const Eigen::Vector2f a = p0 + d * (static_cast<float>(row) / static_cast<float>(rows));
      const Eigen::Vector2f b = p0 + d * (static_cast<float>(row + 1) / static_cast<float>(rows));
      for (int panel = 0; panel < panels; ++panel) {
        Vec3f c = color;
        if (jitter > 0.0f) {
          const float h = hash01(static_cast<std::uint32_t>(s), static_cast<std::uint32_t>(row),
                                 static_cast<std::uint32_t>(panel));
          c = (color * (1.0f + jitter * (2.0f * h - 1.0f))).cwiseMax(0.0f).cwiseMin(1.0f);
        }
        const std::uint32_t base = next_index(m);
        for (int k = 0; k <= per_panel; ++k) {
          const float angle =
              kTwoPi * static_cast<float>(panel * per_panel + k) / static_cast<float>(segments);
          const float cs = std::cos(angle), sn = std::sin(angle);
          const Vec3f n(nr * cs, nr * sn, nz);
          put(m, Vec3f(a.x() * cs, a.x() * sn, a.y()), n, c);
          put(m, Vec3f(b.x() * cs, b.x() * sn, b.y()), n, c);
        }
        for (int k = 0; k < per_panel; ++k) {
          const std::uint32_t i = base + 2 * static_cast<std::uint32_t>(k);
          quad(m, i, i + 2, i + 3, i + 1);
        }
      }
    }
  }
  if (profile.front().x() > 0.0f)
    disc(m, profile.front().x(), profile.front().y(), segments, -1.0f, color);
  if (profile.back().x() > 0.0f)
    disc(m, profile.back().x(), profile.back().y(), segments, 1.0f, color);
  return m;
}

Mesh frustum(float r0, float r1, float length, int segments, const Vec3f& color) {
  return lathe({{r0, 0.0f}, {r1, length}}, segments, color);
}

Mesh torus(float major, float minor, int major_segments, int minor_segments, const Vec3f& color) {
  std::vector<Vec3f> centre, outward;
  for (int i = 0; i < std::max(3, major_segments); ++i) {
    const float a =
        kTwoPi * static_cast<float>(i) / static_cast<float>(std::max(3, major_segments));
    outward.emplace_back(std::cos(a), std::sin(a), 0.0f);
    centre.push_back(major * outward.back());
  }
  return sweep_loop(centre, outward, minor, minor_segments, color);
}

Mesh saddle_ring(float hull_radius, float ring_radius, float minor, int major_segments,
                 int minor_segments, const Vec3f& color) {
  std::vector<Vec3f> centre, outward;
  for (int i = 0; i < std::max(3, major_segments); ++i) {
    const float a =
        kTwoPi * static_cast<float>(i) / static_cast<float>(std::max(3, major_segments));
    const float v = ring_radius * std::sin(a);  // across the hull
    const float w = std::sqrt(std::max(0.0f, hull_radius * hull_radius - v * v));
    centre.emplace_back(w, v, ring_radius * std::cos(a));
    outward.emplace_back(w / hull_radius, v / hull_radius, 0.0f);
  }
  return sweep_loop(centre, outward, minor, minor_segments, color);
}

Mesh strut(const Vec3f& a, const Vec3f& b, float radius, int segments, const Vec3f& color) {
  const float length = (b - a).norm();
  if (segments >= 3) return transformed(cylinder(radius, length, segments, color), along(a, b));
  const Eigen::Affine3f pose = along(a, b) * Eigen::Translation3f(0.0f, 0.0f, 0.5f * length);
  return transformed(box(Vec3f(radius, radius, 0.5f * length), color), pose);
}

Mesh handrail(float length, float height, int segments, const Vec3f& color) {
  constexpr float kRail = 0.0125f, kPost = 0.01f;  // ISS rails are about 25 mm thick
  const float x_rail = height - kRail;
  Mesh m = strut(Vec3f(x_rail, 0, 0), Vec3f(x_rail, 0, length), kRail, segments, color);
  // Standoffs about every half metre (the ends only on coarse rails).
  const int posts = segments >= 3 ? std::max(2, static_cast<int>(std::ceil(length / 0.5f)) + 1) : 2;
  for (int p = 0; p < posts; ++p) {
    const float z =
        kPost + (length - 2.0f * kPost) * static_cast<float>(p) / static_cast<float>(posts - 1);
    append_mesh(m, box(Vec3f(0.5f * x_rail, kPost, kPost), color),
                Eigen::Affine3f(Eigen::Translation3f(0.5f * x_rail, 0.0f, z)));
  }
  return m;
}

Mesh lattice_truss(float length, float width, float height, int bays, float radius, int segments,
                   bool braced, const Vec3f& color) {
  // Longerons inside the envelope, so that the truss is width x height overall.
  const float hx = 0.5f * width - radius, hy = 0.5f * height - radius;
  return lattice({{hx, hy}, {-hx, hy}, {-hx, -hy}, {hx, -hy}}, length, bays, radius, segments,
                 braced, true, color);
}

Mesh lattice_mast(float length, float side, int bays, float radius, int segments, bool braced,
                  const Vec3f& color) {
  const float rc = side / std::sqrt(3.0f) - radius;
  std::vector<Eigen::Vector2f> corners;
  for (int j = 0; j < 3; ++j) {
    const float a = kTwoPi * (0.25f + static_cast<float>(j) / 3.0f);
    corners.emplace_back(rc * std::cos(a), rc * std::sin(a));
  }
  return lattice(corners, length, bays, radius, segments, braced, false, color);
}

Mesh cell_grid(float width, float length, float thickness, int across, int along, float gap,
               const Vec3f& cell, const Vec3f& frame) {
  const float h = 0.5f * thickness, hw = 0.5f * width;
  const Eigen::Affine3f centre(Eigen::Translation3f(0.0f, 0.5f * length, 0.0f));
  if (across < 1 || along < 1) return transformed(box(Vec3f(hw, 0.5f * length, h), cell), centre);
  // The backing sits a few millimetres under the faces: any crack between the strips and the
  // cells shows frame colour, and nothing lies in the faces' plane to fight them for depth.
  Mesh m =
      transformed(box(Vec3f(hw, 0.5f * length, std::max(h - 0.004f, 0.25f * h)), frame), centre);
  const float pitch_x = (width - gap) / static_cast<float>(across);
  const float pitch_y = (length - gap) / static_cast<float>(along);
  const std::size_t quads = static_cast<std::size_t>(across * along + across + along + 2) * 2;
  m.vertices.reserve(m.vertices.size() + 4 * quads);
  m.indices.reserve(m.indices.size() + 6 * quads);
  for (float side : {1.0f, -1.0f}) {
    const float z = side * h;
    const Vec3f n(0.0f, 0.0f, side);
    auto face = [&](float x0, float y0, float x1, float y1, const Vec3f& c) {
      if (side > 0)
        flat_quad(m, Vec3f(x0, y0, z), Vec3f(x1, y0, z), Vec3f(x1, y1, z), Vec3f(x0, y1, z), n, c);
      else
        flat_quad(m, Vec3f(x0, y0, z), Vec3f(x0, y1, z), Vec3f(x1, y1, z), Vec3f(x1, y0, z), n, c);
    };
    for (int j = 0; j < along; ++j)
      for (int i = 0; i < across; ++i) {
        const float x0 = -hw + gap + static_cast<float>(i) * pitch_x;
        const float y0 = gap + static_cast<float>(j) * pitch_y;
        face(x0, y0, x0 + pitch_x - gap, y0 + pitch_y - gap, cell);
      }
    // Full-length frame strips; where they cross they coincide in plane, colour and normal,
    // so the overlap cannot show.
    for (int j = 0; j <= along; ++j) {
      const float y0 = static_cast<float>(j) * pitch_y;
      face(-hw, y0, hw, y0 + gap, frame);
    }
    for (int i = 0; i <= across; ++i) {
      const float x0 = -hw + static_cast<float>(i) * pitch_x;
      face(x0, 0.0f, x0 + gap, length, frame);
    }
  }
  return m;
}

Mesh ribbed_panel(float width, float length, float thickness, int ribs, float rib_radius,
                  int rib_segments, const Vec3f& color, const Vec3f& rib_color) {
  const float h = 0.5f * thickness, hw = 0.5f * width - rib_radius;
  Mesh m = transformed(box(Vec3f(0.5f * width, 0.5f * length, h), color),
                       Eigen::Affine3f(Eigen::Translation3f(0.0f, 0.5f * length, 0.0f)));
  for (int r = 0; r < ribs; ++r) {
    const float y = length * (static_cast<float>(r) + 0.5f) / static_cast<float>(ribs);
    // Half sunk in the face, as the tubes bonded to a real panel are.
    for (float z : {h, -h})
      append_mesh(m, strut(Vec3f(-hw, y, z), Vec3f(hw, y, z), rib_radius, rib_segments, rib_color));
  }
  return m;
}

}  // namespace lifeline::stereo_render
