// The station's and the Earth's procedural geometry, checked against published facts (DLR/NASA
// module dimensions, the truss span, the wing size, the orbit altitude) rather than against
// the numbers the builder uses.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <string>

#include "earth.h"
#include "station.h"

namespace lifeline::stereo_render {
namespace {

Vec3f position(const Vertex& v) {
  return Vec3f(v.position[0], v.position[1], v.position[2]);
}
Vec3f normal(const Vertex& v) {
  return Vec3f(v.normal[0], v.normal[1], v.normal[2]);
}

struct Box {
  Vec3f lo = Vec3f::Constant(std::numeric_limits<float>::infinity());
  Vec3f hi = Vec3f::Constant(-std::numeric_limits<float>::infinity());
  void add(const Mesh& m) {
    for (const Vertex& v : m.vertices) {
      lo = lo.cwiseMin(position(v));
      hi = hi.cwiseMax(position(v));
    }
  }
  void add(const Box& b) {
    lo = lo.cwiseMin(b.lo);
    hi = hi.cwiseMax(b.hi);
  }
  Vec3f extent() const { return hi - lo; }
  Vec3f centre() const { return 0.5f * (lo + hi); }
  bool contains(const Vec3f& p) const {
    return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all();
  }
};

Box finest_box(const LodPart& p) {
  Box b;
  b.add(p.lods.front());
  return b;
}
Box any_lod_box(const LodPart& p) {
  Box b;
  for (const Mesh& m : p.lods) b.add(m);
  return b;
}

const std::vector<LodPart>& station() {
  static const std::vector<LodPart> parts = build_station();
  return parts;
}

const LodPart* find(const std::string& name) {
  for (const LodPart& p : station())
    if (name == p.name) return &p;
  return nullptr;
}

bool starts_with(const char* name, const std::string& prefix) {
  return std::string(name).rfind(prefix, 0) == 0;
}

// Every triangle: indices in range, and its winding agrees with its vertices' normals
// (counter-clockwise seen from the side the normals point to). Returns the failures.
int bad_triangles(const Mesh& m) {
  int bad = 0;
  const std::size_t n = m.vertices.size();
  for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    const std::uint32_t i0 = m.indices[t], i1 = m.indices[t + 1], i2 = m.indices[t + 2];
    if (i0 >= n || i1 >= n || i2 >= n) {
      ++bad;
      continue;
    }
    const Vertex &a = m.vertices[i0], &b = m.vertices[i1], &c = m.vertices[i2];
    const Eigen::Vector3d pa = position(a).cast<double>(), pb = position(b).cast<double>(),
                          pc = position(c).cast<double>();
    const Eigen::Vector3d face = (pb - pa).cross(pc - pa);
    const double scale = std::max({(pb - pa).squaredNorm(), (pc - pa).squaredNorm(), 1e-30});
    if (face.norm() < 1e-6 * scale) continue;  // degenerate (a pole, a cone's apex)
    const Eigen::Vector3d n_sum = (normal(a) + normal(b) + normal(c)).cast<double>();
    if (face.dot(n_sum) <= 0.0) ++bad;
  }
  return bad;
}

// --- Pressurised modules ---------------------------------------------------------------------

struct ModuleFact {
  const char* name;
  float length, diameter;  // m, DLR ISS data (Columbus: ESA)
  int axis;                // WCS axis the module lies along
};

TEST(Station, ModulesMatchPublishedDimensions) {
  const ModuleFact facts[] = {{"Harmony", 7.2f, 4.4f, 1},  {"Destiny", 8.5f, 4.3f, 1},
                              {"Unity", 5.47f, 4.57f, 1},  {"Zarya", 12.55f, 4.1f, 1},
                              {"Zvezda", 13.1f, 4.15f, 1}, {"Kibo", 11.2f, 4.4f, 2},
                              {"Nauka", 13.0f, 4.1f, 0},   {"Columbus", 6.9f, 4.5f, 2}};
  for (const ModuleFact& f : facts) {
    const LodPart* part = find(f.name);
    ASSERT_NE(part, nullptr) << f.name;
    const Vec3f e = finest_box(*part).extent();
    EXPECT_NEAR(e[f.axis], f.length, 0.05f * f.length) << f.name << " length";
    for (int k = 1; k <= 2; ++k)
      EXPECT_NEAR(e[(f.axis + k) % 3], f.diameter, 0.05f * f.diameter) << f.name << " diameter";
  }
}

TEST(Station, ModulesAreLaidOutLikeTheIss) {
  // Harmony forward, over the origin; then aft along -y Destiny, Unity, Zarya, Zvezda.
  const char* chain[] = {"Harmony", "Destiny", "Unity", "PMA-1", "Zarya", "Zvezda"};
  float previous = std::numeric_limits<float>::infinity();
  for (const char* name : chain) {
    const LodPart* part = find(name);
    ASSERT_NE(part, nullptr) << name;
    const Box b = finest_box(*part);
    EXPECT_LT(b.centre().y(), previous) << name;
    EXPECT_NEAR(b.centre().z(), 0.0f, 0.3f) << name;
    previous = b.centre().y();
  }
  const Box harmony = finest_box(*find("Harmony"));
  EXPECT_LT(harmony.lo.y(), 0.0f);
  EXPECT_GT(harmony.hi.y(), 0.0f);
  // Columbus on Harmony's starboard side (-z), Kibo on its port side (+z).
  const Box columbus = finest_box(*find("Columbus")), kibo = finest_box(*find("Kibo"));
  EXPECT_LT(columbus.hi.z(), -harmony.hi.z() + 0.5f);
  EXPECT_GT(kibo.lo.z(), harmony.hi.z() - 0.5f);
  EXPECT_NEAR(columbus.centre().y(), 0.0f, 0.5f);
  EXPECT_NEAR(kibo.centre().y(), 0.0f, 0.5f);
  // Nauka under Zvezda (nadir, -x).
  const Box zvezda = finest_box(*find("Zvezda")), nauka = finest_box(*find("Nauka"));
  EXPECT_LT(nauka.hi.x(), zvezda.centre().x());
  EXPECT_GT(nauka.centre().y(), zvezda.lo.y());
  EXPECT_LT(nauka.centre().y(), zvezda.hi.y());
  // The truss clears the modules it spans (S0's own struts reach down to Destiny).
  const Box destiny = finest_box(*find("Destiny")), unity = finest_box(*find("Unity"));
  for (const char* name : {"S1 truss", "P1 truss", "S3 truss", "P3 truss"}) {
    ASSERT_NE(find(name), nullptr) << name;
    EXPECT_GT(finest_box(*find(name)).lo.x(), std::max(destiny.hi.x(), unity.hi.x())) << name;
  }
}

// --- The whole station -----------------------------------------------------------------------

TEST(Station, SpanWingsAndRadiators) {
  Box all, truss, wings;
  int wing_count = 0, radiator_count = 0;
  for (const LodPart& p : station()) {
    const Box b = finest_box(p);
    all.add(b);
    const std::string name = p.name;
    if (name.size() > 6 && name.substr(name.size() - 6) == " truss" && name != "Z1 truss")
      truss.add(b);
    if (starts_with(p.name, "Solar wing")) {
      ++wing_count;
      wings.add(b);
      // A US wing is about 34 m long (along y, away from the truss) by 11 m wide.
      EXPECT_NEAR(b.extent().y(), 34.0f, 0.05f * 34.0f) << name;
      EXPECT_NEAR(b.extent().z(), 11.0f, 0.05f * 11.0f) << name;
    }
    if (name.find("radiator") != std::string::npos) {
      ++radiator_count;
      EXPECT_NEAR(b.extent().maxCoeff(), 23.0f, 0.05f * 23.0f) << name;
    }
  }
  EXPECT_EQ(wing_count, 8);
  EXPECT_EQ(radiator_count, 6);
  // ≈109 m span across the truss and arrays.
  EXPECT_GE(all.extent().z(), 100.0f);
  EXPECT_LE(all.extent().z(), 115.0f);
  EXPECT_GE(truss.extent().z(), 100.0f);
  EXPECT_LE(truss.extent().z(), 115.0f);
  // The wings reach fore and aft of the truss: about two wing lengths plus the truss.
  EXPECT_GE(wings.extent().y(), 65.0f);
  EXPECT_LE(wings.extent().y(), 85.0f);
  EXPECT_LT(wings.lo.y(), truss.lo.y());
  EXPECT_GT(wings.hi.y(), truss.hi.y());
  // The wings sit outboard near the truss ends.
  EXPECT_GT(std::min(std::abs(wings.lo.z()), std::abs(wings.hi.z())), 45.0f);
}

TEST(Station, TriangleBudgets) {
  const auto& parts = station();
  const std::size_t fine = triangle_count(parts, 0), middle = triangle_count(parts, 1),
                    coarse = triangle_count(parts, 2);
  EXPECT_GE(fine, 800'000u);
  EXPECT_LE(fine, 1'500'000u);
  EXPECT_LE(coarse, 40'000u);
  EXPECT_LT(coarse, middle);
  EXPECT_LT(middle, fine);
  EXPECT_EQ(triangle_count(parts, 7), coarse);  // clamped to the coarsest level
  std::size_t sum = 0;
  for (const LodPart& p : parts) {
    ASSERT_EQ(p.lods.size(), 3u) << p.name;
    sum += p.lods[0].triangles();
    EXPECT_GT(p.lods[2].triangles(), 0u) << p.name;
    for (std::size_t k = 0; k + 1 < p.lods.size(); ++k)
      EXPECT_LE(p.lods[k + 1].triangles(), p.lods[k].triangles()) << p.name << " lod " << k;
    // Only the simplest parts may keep the same count from the finest to the coarsest level.
    if (p.lods[0].triangles() > 100) {
      EXPECT_LT(p.lods[2].triangles(), p.lods[0].triangles()) << p.name;
    }
  }
  EXPECT_EQ(sum, fine);
}

TEST(Station, MeshesAreWellFormed) {
  std::set<std::string> names;
  for (const LodPart& p : station()) {
    EXPECT_TRUE(names.insert(p.name).second) << "duplicate " << p.name;
    EXPECT_FALSE(std::string(p.name).empty());
    for (std::size_t k = 0; k < p.lods.size(); ++k) {
      const Mesh& m = p.lods[k];
      ASSERT_FALSE(m.vertices.empty()) << p.name << " lod " << k;
      ASSERT_EQ(m.indices.size() % 3, 0u) << p.name;
      EXPECT_EQ(bad_triangles(m), 0) << p.name << " lod " << k;
      for (const Vertex& v : m.vertices) {
        ASSERT_NEAR(normal(v).norm(), 1.0f, 1e-3f) << p.name << " lod " << k;
        for (float c : v.color) ASSERT_TRUE(c >= 0.0f && c <= 1.0f) << p.name;
        // The bounding sphere holds every level.
        ASSERT_LE((position(v) - p.center).norm(), p.radius + 1e-3f) << p.name << " lod " << k;
      }
    }
  }
}

TEST(Station, OriginIsTheHandrailOnHarmony) {
  const Vec3f start(1.0f, 0.0f, 0.0f);  // the cosmonaut's start point, 1 m above the handrail
  for (const LodPart& p : station()) {
    EXPECT_FALSE(any_lod_box(p).contains(start)) << p.name;
    if (!starts_with(p.name, "Handrail")) {
      EXPECT_FALSE(any_lod_box(p).contains(Vec3f::Zero())) << p.name;
    }
  }
  // Harmony's top 0.1-0.3 m under the origin.
  const float top = finest_box(*find("Harmony")).hi.x();
  EXPECT_GE(-top, 0.1f);
  EXPECT_LE(-top, 0.3f);
  // The handrail itself: from Harmony's skin up to the origin, about 0.6 m along y.
  const LodPart* rail = find("Handrail (origin)");
  ASSERT_NE(rail, nullptr);
  const Box b = any_lod_box(*rail);
  EXPECT_NEAR(b.hi.x(), 0.0f, 0.01f);
  EXPECT_NEAR(b.lo.x(), -0.15f, 0.01f);
  EXPECT_NEAR(b.extent().y(), 0.6f, 0.1f);
  EXPECT_TRUE(b.contains(Vec3f(-0.01f, 0.0f, 0.0f)));
}

// --- The Earth -------------------------------------------------------------------------------

TEST(Earth, SphereUnderTheStation) {
  const Vec3f c = earth_center();
  EXPECT_FLOAT_EQ(c.x(), static_cast<float>(-(6371.0e3 + 410.0e3)));
  EXPECT_EQ(c.y(), 0.0f);
  EXPECT_EQ(c.z(), 0.0f);

  const Mesh earth = build_earth(128);
  ASSERT_FALSE(earth.vertices.empty());
  EXPECT_EQ(bad_triangles(earth), 0);
  const Eigen::Vector3d centre(-(6371.0e3 + 410.0e3), 0.0, 0.0);
  double nearest = std::numeric_limits<double>::infinity();
  for (const Vertex& v : earth.vertices) {
    const Eigen::Vector3d p = position(v).cast<double>();
    ASSERT_NEAR((p - centre).norm(), 6371.0e3, 1e-3 * 6371.0e3);
    ASSERT_NEAR(normal(v).norm(), 1.0f, 1e-3f);
    ASSERT_GT(normal(v).cast<double>().dot(p - centre), 0.0);  // outward
    nearest = std::min(nearest, p.norm());
  }
  // The ground straight under the station is 410 km below it.
  EXPECT_NEAR(nearest, 410.0e3, 2.0e3);
}

TEST(Earth, ColoursShowOceansLandAndIce) {
  const Mesh earth = build_earth(128);
  std::size_t ocean = 0, land = 0, ice = 0;
  for (const Vertex& v : earth.vertices) {
    const float r = v.color[0], g = v.color[1], b = v.color[2];
    if (r > 0.85f && g > 0.85f && b > 0.85f)
      ++ice;
    else if (b > r + 0.15f && b > g + 0.1f)
      ++ocean;
    else if (r >= b || g >= b)
      ++land;
  }
  const double n = static_cast<double>(earth.vertices.size());
  EXPECT_GT(ocean / n, 0.3);
  EXPECT_GT(land / n, 0.1);
  EXPECT_GT(ice / n, 0.01);
  // Deterministic: the same map every time.
  const Mesh again = build_earth(128);
  ASSERT_EQ(again.vertices.size(), earth.vertices.size());
  for (std::size_t i = 0; i < earth.vertices.size(); ++i)
    for (int k = 0; k < 3; ++k) ASSERT_EQ(again.vertices[i].color[k], earth.vertices[i].color[k]);
}

}  // namespace
}  // namespace lifeline::stereo_render
