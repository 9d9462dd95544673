#include "station.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>

#include "primitives.h"
#include "station_primitives.h"

namespace lifeline::stereo_render {
namespace {

using Affine = Eigen::Affine3f;
using V2 = Eigen::Vector2f;
using Profile = std::vector<V2>;

constexpr float kDeg = std::numbers::pi_v<float> / 180.0f;

// Colours: linear diffuse albedo.
const Vec3f kModule(0.85f, 0.85f, 0.82f);
const Vec3f kSeam(0.72f, 0.72f, 0.69f);   // stiffening rings between debris-shield blankets
const Vec3f kMetal(0.62f, 0.63f, 0.65f);  // berthing rings, rails, gimbals
const Vec3f kHatch(0.50f, 0.51f, 0.53f);
const Vec3f kGlass(0.04f, 0.05f, 0.07f);
const Vec3f kTruss(0.55f, 0.56f, 0.58f);
const Vec3f kMast(0.68f, 0.68f, 0.70f);
const Vec3f kOru(0.76f, 0.76f, 0.74f);   // equipment boxes on the truss
const Vec3f kGold(0.72f, 0.58f, 0.28f);  // insulation blankets on payloads
const Vec3f kCell(0.08f, 0.12f, 0.35f);
const Vec3f kCellFrame(0.62f, 0.60f, 0.52f);
const Vec3f kBlanketBox(0.70f, 0.66f, 0.52f);
const Vec3f kRadiator(0.95f, 0.95f, 0.95f);
const Vec3f kRib(0.86f, 0.87f, 0.90f);
const Vec3f kHandrail(0.9f, 0.75f, 0.1f);

const Vec3f kX = Vec3f::UnitX(), kY = Vec3f::UnitY(), kZ = Vec3f::UnitZ();

// Layout in the WCS. The US and Russian modules share one axis 2.35 m under the origin, so that
// Harmony's top (radius 2.2 m) lies 0.15 m under the handrail the cosmonaut let go of.
constexpr float kAxisX = -2.35f;
// The integrated truss: a 4.5 m square lattice along z, its centre line above Destiny and its
// bottom 1.25 m above Destiny's top; 109 m tip to tip.
constexpr float kTrussX = 3.3f, kTrussY = -7.85f, kTrussSide = 4.5f, kTrussTip = 54.5f;
constexpr float kTrussFore = kTrussY + 0.5f * kTrussSide, kTrussAft = kTrussY - 0.5f * kTrussSide;
constexpr float kTrussBottom = kTrussX - 0.5f * kTrussSide;
constexpr float kZvezdaWingY = -31.98f - 9.1f;  // on Zvezda's large working compartment

// What each level of detail draws.
struct Detail {
  int level;         // 0 finest
  int hull;          // segments around a module
  int panels;        // debris-shield panels around a module (shade-varied); 1: plain
  int ring;          // segments around a ring or port; 0: no rings, ports, windows
  int tube;          // segments around a ring's tube
  int rail;          // handrail rail segments (< 3: square); -1: no handrails
  int strut;         // truss strut segments (< 3: square beams)
  float bay;         // truss bay length
  bool braced;       // diagonals in trusses and masts
  int mast_bays;     // bays of a solar wing's mast; 0: one beam
  int cells_across;  // solar cells across a blanket; 0: plain blankets
  int cells_along;
  int ribs;   // radiator flow tubes per panel and face; 0: one plain radiator slab
  int round;  // segments of small round details
};

constexpr Detail kDetail[3] = {
    {0, 128, 16, 128, 8, 8, 16, 2.25f, true, 50, 24, 250, 32, 24},
    {1, 32, 1, 32, 4, 0, 0, 2.25f, true, 25, 4, 40, 4, 12},
    {2, 12, 1, 0, 0, -1, 0, 6.75f, false, 0, 0, 0, 0, 8},
};

// Segments of a small round detail: real cylinders on the finest level, square beams after.
int fine_only(const Detail& d, int segments) {
  return d.strut >= 3 ? segments : 0;
}

Affine at(float x, float y, float z) {
  return Affine(Eigen::Translation3f(x, y, z));
}
Affine at(const Vec3f& p) {
  return Affine(Eigen::Translation3f(p));
}
Affine turn(float degrees, const Vec3f& axis) {
  return Affine(Eigen::AngleAxisf(degrees * kDeg, axis));
}
// Local x, y, z to the given world directions (cz = cx × cy), origin at o.
Affine basis(const Vec3f& o, const Vec3f& cx, const Vec3f& cy) {
  Affine pose = Affine::Identity();
  pose.linear().col(0) = cx;
  pose.linear().col(1) = cy;
  pose.linear().col(2) = cx.cross(cy);
  pose.translation() = o;
  return pose;
}
// A module's frame: local +z along its axis, local +x towards `up` (angle 0 of its details).
Affine frame(const Vec3f& o, const Vec3f& axis, const Vec3f& up) {
  return basis(o, up, axis.cross(up));
}

void add(Mesh& m, const Mesh& part, const Affine& pose) {
  append_mesh(m, part, pose);
}

LodPart make_part(const char* name, const std::function<Mesh(const Detail&)>& build) {
  LodPart part;
  part.name = name;
  for (const Detail& d : kDetail) part.lods.push_back(build(d));
  bounding_sphere(part.lods[0], part.center, part.radius);
  // Coarse boxes may stick out of the fine cylinders: the sphere must hold every level.
  for (const Mesh& lod : part.lods)
    for (const Vertex& v : lod.vertices)
      part.radius = std::max(
          part.radius, (Vec3f(v.position[0], v.position[1], v.position[2]) - part.center).norm());
  return part;
}

// ---------------------------------------------------------------------------------------------
// Pressurised modules, each in a frame with its axis along local +z from 0 to its length.

struct Port {  // a radial berthing or docking port
  float angle, z, hull_radius, ring_radius;
};
struct Window {
  float angle, z, hull_radius, radius;
};
struct Rails {  // rows of handrails along a cylindrical section
  float radius, z0, z1;
  std::vector<float> angles;
};

struct Module {
  const char* name;
  Affine pose;
  float length;
  Profile profile;
  float fore_ring = 0.0f, aft_ring = 0.0f;  // axial port rings at z = 0 and at the far end
  std::vector<V2> rings = {};               // stiffening rings (radius, z)
  std::vector<Port> ports = {};
  std::vector<Window> windows = {};
  std::vector<Rails> rails = {};
  std::function<void(Mesh&, const Detail&)> extra = nullptr;
};

// A US module: a cylinder of radius r with conical end bulkheads down to the 2 m berthing
// rings; the ends with ports stop 2 cm short so that the hatch covers their caps.
Profile us_profile(float length, float r, bool fore, bool aft) {
  return {{1.0f, fore ? 0.02f : 0.0f}, {1.0f, 0.2f},
          {r - 0.25f, 0.5f},           {r, 0.8f},
          {r, length - 0.8f},          {r - 0.25f, length - 0.5f},
          {1.0f, length - 0.2f},       {1.0f, aft ? length - 0.02f : length}};
}
// A Russian FGB-derived module (Zarya, Nauka): a narrow pressurised adapter ahead of the body.
Profile fgb_profile(float length, float r) {
  return {{0.8f, 0.02f},
          {0.8f, 0.3f},
          {1.45f, 0.75f},
          {1.45f, 2.7f},
          {r, 3.4f},
          {r, length - 0.75f},
          {1.55f, length - 0.3f},
          {0.85f, length - 0.15f},
          {0.85f, length - 0.02f}};
}

void add_rails(Mesh& m, const Rails& r, int segments) {
  constexpr float kPiece = 1.4f, kGap = 0.3f;
  const float span = r.z1 - r.z0;
  const int n = std::max(1, static_cast<int>(std::ceil((span + kGap) / (kPiece + kGap))));
  const float piece = (span - kGap * static_cast<float>(n - 1)) / static_cast<float>(n);
  // Standoffs start 2 cm inside the hull (its chords dip under the radius between vertices);
  // the rail's top stands 6 cm proud of it.
  const Mesh rail = handrail(piece, 0.08f, segments, kHandrail);
  for (float a : r.angles)
    for (int i = 0; i < n; ++i)
      add(m, rail,
          turn(a, kZ) * at(r.radius - 0.02f, 0.0f, r.z0 + static_cast<float>(i) * (piece + kGap)));
}

Mesh module_mesh(const Module& s, const Detail& d) {
  Mesh m = lathe(s.profile, d.hull, kModule, 1.2f, d.panels, d.panels > 1 ? 0.05f : 0.0f);
  if (d.ring > 0) {
    for (const V2& r : s.rings)
      add(m, torus(r.x(), 0.025f, d.ring, d.tube, kSeam), at(0, 0, r.y()));
    // An axial port: its ring spans the 12 cm at the end, the hatch covers the end cap.
    auto end_port = [&](float radius, float z0, float hatch_z) {
      add(m, torus(radius - 0.06f, 0.06f, d.ring / 2, d.tube, kMetal), at(0, 0, z0 + 0.06f));
      add(m, cylinder(0.55f * radius, 0.05f, d.round, kHatch), at(0, 0, hatch_z));
    };
    if (s.fore_ring > 0) end_port(s.fore_ring, 0.0f, 0.0f);
    if (s.aft_ring > 0) end_port(s.aft_ring, s.length - 0.12f, s.length - 0.05f);
    for (const Port& p : s.ports)
      add(m, saddle_ring(p.hull_radius, p.ring_radius, 0.05f, d.ring / 2, d.tube, kMetal),
          at(0, 0, p.z) * turn(p.angle, kZ));
    for (const Window& w : s.windows) {
      const Affine pose = turn(w.angle, kZ) * at(w.hull_radius, 0, w.z) * turn(90, kY);
      add(m, torus(w.radius, 0.03f, d.round, d.tube, kMetal), pose);
      add(m, cylinder(w.radius, 0.02f, d.round, kGlass), pose * at(0, 0, -0.01f));
    }
  }
  if (d.rail >= 0)
    for (const Rails& r : s.rails) add_rails(m, r, d.rail);
  if (s.extra) s.extra(m, d);
  return m;
}

// Docking-port rings on a spherical node of `radius`, facing the given local directions.
void sphere_ports(Mesh& m, float radius, const Vec3f& centre, const std::vector<Vec3f>& dirs,
                  const Detail& d) {
  if (d.ring == 0) return;
  constexpr float kRing = 0.6f;
  const float out = std::sqrt(radius * radius - kRing * kRing);
  for (const Vec3f& dir : dirs)
    add(m, torus(kRing, 0.05f, d.ring / 2, d.tube, kMetal),
        along(centre, centre + dir) * at(0, 0, out));
}

// NOLINTNEXTLINE(readability-function-size): a data table, one row per pressurised module
std::vector<Module> modules() {
  // Chained along y from Harmony aft (-y); each module's far end is the next one's start.
  constexpr float kHarmonyFore = 3.6f, kDestinyFore = -3.6f, kUnityFore = -12.1f;
  constexpr float kPma1Fore = -17.57f, kZaryaFore = -19.43f, kZvezdaFore = -31.98f;
  constexpr float kUnityMid = kUnityFore - 0.5f * 5.47f;
  constexpr float kNodeY = kZvezdaFore - 1.3f;  // Zvezda's spherical transfer compartment
  constexpr float kNodeR = 1.25f;
  // Side modules sink 0.25 m into the hull they berth to, so that no gap shows by the ring.
  constexpr float kSink = 0.25f;
  std::vector<Module> list;

  list.push_back(
      {.name = "Harmony",
       .pose = frame({kAxisX, kHarmonyFore, 0}, -kY, kX),
       .length = 7.2f,
       .profile = us_profile(7.2f, 2.2f, true, true),
       .fore_ring = 1.0f,
       .aft_ring = 1.0f,
       .rings = {{2.2f, 0.8f}, {2.2f, 6.4f}},
       // Kibo (+z, port), Columbus (-z, starboard), nadir; the zenith stays clear
       // for the handrail at the origin.
       .ports = {{90, 3.6f, 2.2f, 0.9f}, {-90, 3.6f, 2.2f, 0.9f}, {180, 3.6f, 2.2f, 0.9f}},
       .rails = {{2.2f, 0.9f, 6.3f, {50, -50, 130, -130}}}});
  list.push_back({.name = "Destiny",
                  .pose = frame({kAxisX, kDestinyFore, 0}, -kY, kX),
                  .length = 8.5f,
                  .profile = us_profile(8.5f, 2.15f, true, true),
                  .fore_ring = 1.0f,
                  .aft_ring = 1.0f,
                  .rings = {{2.15f, 0.8f}, {2.15f, 3.0f}, {2.15f, 5.5f}, {2.15f, 7.7f}},
                  .windows = {{180, 4.25f, 2.15f, 0.3f}},  // the nadir science window
                  .rails = {{2.15f, 0.9f, 7.6f, {45, -45, 90, -90, 135, -135}}}});
  list.push_back({.name = "Unity",
                  .pose = frame({kAxisX, kUnityFore, 0}, -kY, kX),
                  .length = 5.47f,
                  .profile = us_profile(5.47f, 2.285f, true, true),
                  .fore_ring = 1.0f,
                  .aft_ring = 1.0f,
                  .rings = {{2.285f, 0.8f}, {2.285f, 4.67f}},
                  .ports = {{0, 2.735f, 2.285f, 0.9f},
                            {90, 2.735f, 2.285f, 0.9f},
                            {-90, 2.735f, 2.285f, 0.9f},
                            {180, 2.735f, 2.285f, 0.9f}},
                  .rails = {{2.285f, 0.9f, 4.57f, {45, -45, 135, -135}}}});
  list.push_back({.name = "PMA-1",
                  .pose = frame({kAxisX, kPma1Fore, 0}, -kY, kX),
                  .length = 1.86f,
                  .profile = {{0.95f, 0.02f}, {0.95f, 0.25f}, {0.8f, 1.55f}, {0.8f, 1.84f}},
                  .fore_ring = 0.95f,
                  .aft_ring = 0.8f});
  list.push_back(
      {.name = "Zarya",
       .pose = frame({kAxisX, kZaryaFore, 0}, -kY, kX),
       .length = 12.55f,
       .profile = fgb_profile(12.55f, 2.05f),
       .fore_ring = 0.8f,
       .aft_ring = 0.85f,
       .rings = {{2.05f, 3.4f}, {2.05f, 6.2f}, {2.05f, 9.0f}, {2.05f, 11.8f}},
       .ports = {{180, 1.7f, 1.45f, 0.75f}},  // Rassvet
       .windows = {{0, 1.7f, 1.45f, 0.12f}},
       .rails = {{2.05f, 3.6f, 11.6f, {40, -40, 140, -140}}, {1.45f, 0.9f, 2.5f, {90, -90}}}});
  list.push_back(
      {.name = "Zvezda",
       .pose = frame({kAxisX, kZvezdaFore, 0}, -kY, kX),
       .length = 13.1f,
       // Working compartment (small and large), aft transfer chamber; the spherical
       // transfer compartment ahead of it comes in `extra`.
       .profile = {{1.45f, 2.45f},
                   {1.45f, 5.6f},
                   {2.075f, 6.6f},
                   {2.075f, 11.6f},
                   {1.1f, 12.3f},
                   {1.1f, 13.08f}},
       .fore_ring = 0.75f,
       .aft_ring = 0.8f,
       .rings = {{2.075f, 6.6f}, {2.075f, 9.1f}, {2.075f, 11.6f}, {1.45f, 2.45f}},
       .windows = {{60, 4.0f, 1.45f, 0.12f}, {-60, 4.0f, 1.45f, 0.12f}, {180, 8.0f, 2.075f, 0.15f}},
       .rails = {{2.075f, 6.8f, 11.4f, {45, -45, 135, -135}}, {1.45f, 2.7f, 5.4f, {90, -90, 180}}},
       .extra = [=](Mesh& m, const Detail& d) {
         add(m, sphere(kNodeR, d.hull, kModule), at(0, 0, 1.3f));
         add(m, cylinder(0.75f, 0.35f, d.hull / 2, kModule), at(0, 0, 0.02f));
         // Poisk (zenith) and Nauka (nadir) dock to the sphere.
         sphere_ports(m, kNodeR, Vec3f(0, 0, 1.3f), {kX, -kX}, d);
       }});
  list.push_back({.name = "Nauka",
                  .pose = frame({kAxisX - kNodeR + 0.03f, kNodeY, 0}, -kX, kY),
                  .length = 13.0f,
                  .profile = fgb_profile(13.0f, 2.05f),
                  .fore_ring = 0.8f,
                  .aft_ring = 0.85f,
                  .rings = {{2.05f, 3.4f}, {2.05f, 6.3f}, {2.05f, 9.2f}, {2.05f, 12.25f}},
                  .windows = {{0, 1.7f, 1.45f, 0.12f}, {180, 1.7f, 1.45f, 0.12f}},
                  .rails = {{2.05f, 3.6f, 12.0f, {45, -45, 135, -135}}}});
  list.push_back({.name = "Poisk",
                  .pose = frame({kAxisX + kNodeR - 0.05f, kNodeY, 0}, kX, kY),
                  .length = 4.05f,
                  .profile = {{0.75f, 0.02f},
                              {0.75f, 0.3f},
                              {1.275f, 0.7f},
                              {1.275f, 3.35f},
                              {0.75f, 3.75f},
                              {0.75f, 4.03f}},
                  .fore_ring = 0.75f,
                  .aft_ring = 0.75f,
                  .rails = {{1.275f, 0.8f, 3.25f, {0, 90, 180, -90}}}});
  list.push_back({.name = "Rassvet",
                  .pose = frame({kAxisX - 1.45f + 0.05f, kZaryaFore - 1.7f, 0}, -kX, kY),
                  .length = 6.0f,
                  .profile = {{0.75f, 0.02f},
                              {0.75f, 0.3f},
                              {1.175f, 0.6f},
                              {1.175f, 5.4f},
                              {0.75f, 5.7f},
                              {0.75f, 5.98f}},
                  .fore_ring = 0.75f,
                  .aft_ring = 0.75f,
                  .rings = {{1.175f, 3.0f}},
                  .rails = {{1.175f, 0.7f, 5.3f, {90, -90}}}});
  list.push_back({.name = "Columbus",
                  .pose = frame({kAxisX, 0, -(2.2f - kSink)}, -kZ, kX),
                  .length = 6.9f,
                  .profile = {{1.0f, 0.02f},
                              {1.0f, 0.2f},
                              {2.0f, 0.5f},
                              {2.25f, 0.8f},
                              {2.25f, 5.3f},
                              {1.6f, 6.5f},
                              {0.9f, 6.9f}},
                  .fore_ring = 1.0f,
                  .rings = {{2.25f, 0.8f}, {2.25f, 3.05f}, {2.25f, 5.3f}},
                  .rails = {{2.25f, 0.9f, 5.2f, {45, -45, 135, -135}}}});
  list.push_back({.name = "Kibo",
                  .pose = frame({kAxisX, 0, 2.2f - kSink}, kZ, kX),
                  .length = 11.2f,
                  .profile = us_profile(11.2f, 2.2f, true, true),
                  .fore_ring = 1.0f,
                  .aft_ring = 1.0f,
                  .rings = {{2.2f, 0.8f}, {2.2f, 3.9f}, {2.2f, 7.1f}, {2.2f, 10.4f}},
                  .ports = {{0, 2.7f, 2.2f, 0.9f}},  // the logistics module on top
                  .windows = {{35, 10.0f, 2.2f, 0.18f}, {-35, 10.0f, 2.2f, 0.18f}},
                  .rails = {{2.2f, 0.9f, 10.3f, {60, -50, 130, -130}}}});
  list.push_back({.name = "Kibo ELM",
                  .pose = frame({kAxisX + 2.2f - kSink, 0, 2.2f - kSink + 2.7f}, kX, kY),
                  .length = 4.2f,
                  .profile = us_profile(4.2f, 2.2f, true, false),
                  .fore_ring = 1.0f,
                  .rings = {{2.2f, 0.8f}, {2.2f, 3.4f}},
                  .rails = {{2.2f, 0.9f, 3.3f, {45, -45, 135, -135}}}});
  list.push_back({.name = "Tranquility",
                  .pose = frame({kAxisX, kUnityMid, 2.285f - kSink}, kZ, kX),
                  .length = 6.7f,
                  .profile = us_profile(6.7f, 2.24f, true, true),
                  .fore_ring = 1.0f,
                  .aft_ring = 1.0f,
                  .rings = {{2.24f, 0.8f}, {2.24f, 5.9f}},
                  // Cupola (nadir) and Leonardo (forward).
                  .ports = {{180, 2.5f, 2.24f, 0.9f}, {90, 4.0f, 2.24f, 0.9f}},
                  .rails = {{2.24f, 0.9f, 5.8f, {45, -45, 135, -135}}}});
  list.push_back({.name = "Leonardo",
                  .pose = frame({kAxisX, kUnityMid + 2.24f - kSink, 2.285f - kSink + 4.0f}, kY, kX),
                  .length = 6.6f,
                  .profile = us_profile(6.6f, 2.285f, true, false),
                  .fore_ring = 1.0f,
                  .rings = {{2.285f, 0.8f}, {2.285f, 5.8f}},
                  .rails = {{2.285f, 0.9f, 5.7f, {45, -45, 135, -135}}}});
  list.push_back({.name = "Cupola",
                  .pose = frame({kAxisX - 2.24f + 0.2f, kUnityMid, 2.285f - kSink + 2.5f}, -kX, kY),
                  .length = 1.49f,
                  .profile = {{0.95f, 0.02f}, {0.95f, 0.35f}, {1.475f, 0.45f}, {1.475f, 0.85f}},
                  .fore_ring = 0.95f,
                  .extra = [](Mesh& m, const Detail& d) {
                    // Six side windows and the round top one: a glass hexagonal frustum in a frame.
                    append_mesh(m, lathe({{1.4f, 0.85f}, {0.55f, 1.45f}}, 6, kGlass));
                    if (d.ring == 0) return;
                    for (int k = 0; k < 6; ++k) {
                      const float a = 60.0f * static_cast<float>(k) * kDeg;
                      const Vec3f dir(std::cos(a), std::sin(a), 0.0f);
                      append_mesh(m, strut(1.4f * dir + Vec3f(0, 0, 0.85f),
                                           0.55f * dir + Vec3f(0, 0, 1.45f), 0.04f, fine_only(d, 8),
                                           kMetal));
                    }
                    add(m, torus(0.5f, 0.04f, d.ring / 2, d.tube, kMetal), at(0, 0, 1.45f));
                  }});
  list.push_back(
      {.name = "Quest",
       .pose = frame({kAxisX, kUnityMid, -(2.285f - kSink)}, -kZ, kX),
       .length = 5.5f,
       // Equipment lock, then the narrow crew lock with the EVA hatch.
       .profile = {{1.0f, 0.02f},
                   {1.0f, 0.2f},
                   {1.8f, 0.45f},
                   {2.0f, 0.7f},
                   {2.0f, 3.0f},
                   {1.6f, 3.3f},
                   {1.0f, 3.45f},
                   {1.0f, 5.2f},
                   {0.8f, 5.48f}},
       .fore_ring = 1.0f,
       .aft_ring = 0.8f,
       .rings = {{2.0f, 0.7f}, {2.0f, 3.0f}},
       .rails = {{2.0f, 0.8f, 2.9f, {45, -45, 135, -135}}, {1.0f, 3.55f, 5.1f, {0, 90, -90}}}});
  list.push_back({.name = "PMA-2",
                  .pose = frame({kAxisX, kHarmonyFore, 0}, kY, kX),
                  .length = 2.6f,
                  // The adapter's cone, then the docking adapter (IDA) on it.
                  .profile = {{0.95f, 0.02f},
                              {0.95f, 0.25f},
                              {0.78f, 1.55f},
                              {0.78f, 1.9f},
                              {0.85f, 1.9f},
                              {0.85f, 2.58f}},
                  .fore_ring = 0.95f,
                  .aft_ring = 0.85f,
                  .rings = {{0.85f, 2.2f}}});
  return list;
}

// Prichal: the spherical node with six docking ports under Nauka.
LodPart prichal() {
  constexpr float kR = 1.65f;
  const Vec3f centre(kAxisX - 1.22f - 13.0f - kR + 0.1f, -31.98f - 1.3f, 0.0f);
  return make_part("Prichal", [=](const Detail& d) {
    Mesh m = transformed(sphere(kR, d.hull, kModule), at(centre));
    sphere_ports(m, kR, centre, {-kX, kY, -kY, kZ, -kZ}, d);
    return m;
  });
}

// ---------------------------------------------------------------------------------------------
// The integrated truss, in segments along z.

// A segment's lattice in its frame (local z along the truss from 0 to `length`, local x, y as
// the WCS), with EVA handrails on its zenith face, equipment boxes inside and, where the
// Mobile Transporter runs, its rails along the forward face.
Mesh truss_mesh(float length, bool transporter_rails, const Detail& d) {
  constexpr float kHalf = 0.5f * kTrussSide;
  const int bays = std::max(1, static_cast<int>(std::lround(length / d.bay)));
  Mesh m = lattice_truss(length, kTrussSide, kTrussSide, bays, 0.09f, d.strut, d.braced, kTruss);
  if (d.rail >= 0) {
    // EVA handrails in two rows on the zenith face and on the forward and aft faces.
    const int n = std::max(1, static_cast<int>(length / 1.7f));
    const float piece = length / static_cast<float>(n) - 0.3f;
    const Mesh rail = handrail(piece, 0.12f, d.rail, kHandrail);
    for (float face : {0.0f, 90.0f, -90.0f})
      for (float across : {-1.2f, 1.2f})
        for (int i = 0; i < n; ++i)
          add(m, rail,
              turn(face, kZ) *
                  at(kHalf - 0.02f, across, 0.15f + static_cast<float>(i) * (piece + 0.3f)));
    if (transporter_rails)
      for (float x : {-1.4f, 1.4f})
        append_mesh(m, strut(Vec3f(x, kHalf + 0.08f, 0.0f), Vec3f(x, kHalf + 0.08f, length), 0.05f,
                             fine_only(d, 12), kMetal));
  }
  if (d.ring > 0)  // cable bundles along the inside of the longerons
    for (float x : {-1.0f, 1.0f})
      for (float y : {-1.0f, 1.0f})
        append_mesh(m, strut(Vec3f(x * (kHalf - 0.3f), y * (kHalf - 0.3f), 0.0f),
                             Vec3f(x * (kHalf - 0.3f), y * (kHalf - 0.3f), length), 0.04f,
                             fine_only(d, 12), kOru));
  if (d.ring > 0)
    for (int b = 0; b < bays; b += 2) {
      const float z = (static_cast<float>(b) + 0.5f) * length / static_cast<float>(bays);
      const float y = (b / 2) % 2 == 0 ? 0.8f : -0.8f;
      add(m, box(Vec3f(0.5f, 0.6f, 0.7f), kOru), at(-1.0f, y, z));
    }
  return m;
}

LodPart truss_segment(const char* name, float z0, float z1, bool transporter_rails,
                      const std::function<void(Mesh&, const Detail&)>& extra = nullptr) {
  return make_part(name, [=](const Detail& d) {
    Mesh m = transformed(truss_mesh(z1 - z0, transporter_rails, d), at(kTrussX, kTrussY, z0));
    if (extra) extra(m, d);
    return m;
  });
}

// The Solar Alpha Rotary Joint between the inboard truss and a power module.
LodPart sarj(const char* name, float z0) {
  return make_part(name, [=](const Detail& d) {
    const Affine pose = at(kTrussX, kTrussY, z0);
    Mesh m = transformed(cylinder(1.7f, 0.8f, d.hull, kMetal), pose);
    if (d.ring > 0)
      for (float z : {0.06f, 0.74f})
        add(m, torus(1.75f, 0.06f, d.ring, d.tube, kTruss), pose * at(0, 0, z));
    return m;
  });
}

// Battery and electronics boxes of a power module, inside its lattice.
void power_module_boxes(Mesh& m, float z0, float z1, const Detail& d) {
  if (d.ring == 0) return;
  const int n = std::max(1, static_cast<int>((z1 - z0) / 2.0f));
  for (int i = 0; i < n; ++i) {
    const float z = z0 + (static_cast<float>(i) + 0.5f) * (z1 - z0) / static_cast<float>(n);
    add(m, box(Vec3f(0.8f, 0.9f, 0.6f), kOru),
        at(kTrussX - 0.9f, kTrussY + (i % 2 ? 0.9f : -0.9f), z));
  }
}

// ---------------------------------------------------------------------------------------------
// Solar wings and radiators, each in a frame with its length along local +y from the root,
// width along x, faces along ±z.

// A US solar array wing: 34 m from the beta gimbal at the root to the tip bar, 11 m wide; two
// cell blankets on either side of the mast.
Mesh wing_mesh(const Detail& d) {
  constexpr float kMastRoot = 1.6f, kMastLength = 32.0f, kBlanketRoot = 1.3f;
  constexpr float kBlanketWidth = 4.6f, kBlanketLength = 32.3f, kBlanketX = 3.2f;
  const Affine z_to_y = turn(-90, kX);
  const Mesh blanket = cell_grid(kBlanketWidth, kBlanketLength, 0.03f, d.cells_across,
                                 d.cells_along, 0.012f, kCell, kCellFrame);
  const Mesh mast = d.mast_bays > 0
                        ? transformed(lattice_mast(kMastLength, 0.8f, d.mast_bays, 0.03f,
                                                   fine_only(d, 8), d.braced, kMast),
                                      at(0, kMastRoot, 0) * z_to_y)
                        : transformed(box(Vec3f(0.3f, 0.5f * kMastLength, 0.3f), kMast),
                                      at(0, kMastRoot + 0.5f * kMastLength, 0));
  // Half of the station's vertices are in its wings: allocate each wing once.
  Mesh m;
  m.vertices.reserve(2 * blanket.vertices.size() + mast.vertices.size() + 1024);
  m.indices.reserve(2 * blanket.indices.size() + mast.indices.size() + 2048);
  add(m, box(Vec3f(0.5f, 0.4f, 0.5f), kMetal), at(0, 0.4f, 0));             // beta gimbal
  add(m, cylinder(0.55f, 0.8f, d.round, kMetal), at(0, 0.8f, 0) * z_to_y);  // mast canister
  for (float x : {-kBlanketX, kBlanketX}) {
    add(m, box(Vec3f(0.5f * kBlanketWidth, 0.25f, 0.18f), kBlanketBox), at(x, 1.05f, 0));
    add(m, blanket, at(x, kBlanketRoot, 0));
  }
  append_mesh(m, mast);
  add(m, box(Vec3f(5.5f, 0.2f, 0.08f), kMetal), at(0, 33.8f, 0));  // tip bar
  return m;
}

// A heat-rejection radiator: 23 m of eight ribbed panels, 3.4 m wide.
Mesh radiator_mesh(const Detail& d) {
  constexpr int kPanels = 8;
  constexpr float kRoot = 0.3f, kPanel = 2.75f, kGap = 0.1f, kHalfWidth = 1.7f;
  constexpr float kLength = kRoot + kPanels * kPanel + (kPanels - 1) * kGap;  // 23 m
  Mesh m = transformed(box(Vec3f(kHalfWidth, 0.5f * kRoot, 0.3f), kTruss), at(0, 0.5f * kRoot, 0));
  if (d.ribs == 0) {
    add(m, box(Vec3f(kHalfWidth, 0.5f * (kLength - kRoot), 0.025f), kRadiator),
        at(0, 0.5f * (kLength + kRoot), 0));
    return m;
  }
  const Mesh panel = ribbed_panel(2.0f * kHalfWidth, kPanel, 0.05f, d.ribs, 0.012f, fine_only(d, 8),
                                  kRadiator, kRib);
  m.vertices.reserve(kPanels * panel.vertices.size() + 1024);
  m.indices.reserve(kPanels * panel.indices.size() + 2048);
  for (int p = 0; p < kPanels; ++p)
    add(m, panel, at(0, kRoot + static_cast<float>(p) * (kPanel + kGap), 0));
  // The scissor beams that deploy the panels run along both edges.
  for (float x : {-kHalfWidth + 0.05f, kHalfWidth - 0.05f})
    append_mesh(m,
                strut(Vec3f(x, kRoot, 0), Vec3f(x, kLength, 0), 0.025f, fine_only(d, 8), kTruss));
  return m;
}

// One of Zvezda's two wings: a boom, then 11.5 m by 3.3 m of cells.
Mesh russian_wing_mesh(const Detail& d) {
  Mesh m = strut(Vec3f::Zero(), Vec3f(0, 1.0f, 0), 0.08f, fine_only(d, 12), kMetal);
  add(m,
      cell_grid(3.3f, 11.5f, 0.03f, d.cells_across / 2, d.cells_along / 4, 0.012f, kCell,
                kCellFrame),
      at(0, 1.0f, 0));
  return m;
}

// ---------------------------------------------------------------------------------------------

// Z1: the short truss on Unity's zenith with the control-moment gyroscopes and an antenna.
LodPart z1_truss() {
  const Affine pose = frame({kAxisX + 2.285f - 0.05f, -12.1f - 0.5f * 5.47f, 0}, kX, kY);
  return make_part("Z1 truss", [=](const Detail& d) {
    Mesh m = lattice_truss(3.8f, 3.6f, 3.6f, 2, 0.08f, d.strut, d.braced, kTruss);
    for (float x : {-0.9f, 0.9f})
      for (float y : {-0.9f, 0.9f}) add(m, sphere(0.5f, d.round, kOru), at(x, y, 1.9f));
    append_mesh(m, strut(Vec3f(0, 0, 3.8f), Vec3f(0, 0, 4.3f), 0.05f, fine_only(d, 8), kMetal));
    add(m, cone(0.8f, 0.35f, d.round, kModule), at(0, 0, 4.3f));
    return transformed(m, pose);
  });
}

// Kibo's Exposed Facility: a platform with payloads at Kibo's outboard end.
LodPart kibo_ef() {
  const Affine pose = at(kAxisX, 0, 2.2f - 0.25f + 11.2f);
  return make_part("Kibo EF", [=](const Detail& d) {
    Mesh m = transformed(box(Vec3f(0.6f, 0.6f, 0.15f), kMetal), at(0, 0, 0.15f));
    add(m, lattice_truss(5.6f, 1.0f, 5.0f, 4, 0.06f, d.strut, d.braced, kTruss), at(0, 0, 0.3f));
    const Vec3f colours[2] = {kGold, kOru};
    for (int i = 0; i < 4; ++i)
      add(m, box(Vec3f(0.5f, 0.7f, 0.6f), colours[i % 2]),
          at(1.0f, i < 2 ? -1.2f : 1.2f, 1.8f + 2.6f * static_cast<float>(i % 2)));
    return transformed(m, pose);
  });
}

}  // namespace

std::vector<LodPart> build_station() {
  std::vector<LodPart> parts;
  for (const Module& s : modules())
    parts.push_back(
        make_part(s.name, [&](const Detail& d) { return transformed(module_mesh(s, d), s.pose); }));
  parts.push_back(prichal());
  parts.push_back(z1_truss());
  parts.push_back(kibo_ef());

  // The truss: S0 in the middle (on Destiny), then S1/P1, S3/P3, the rotary joints, the power
  // modules S4/P4, the spacers S5/P5 and S6/P6 at the tips. Starboard is -z.
  parts.push_back(truss_segment("S0 truss", -6.7f, 6.7f, true, [](Mesh& m, const Detail& d) {
    // The struts that carry S0 on Destiny's top.
    for (float y : {-6.5f, -9.2f})
      for (float side : {-1.0f, 1.0f}) {
        const Vec3f hull(kAxisX + 2.15f * std::cos(40 * kDeg), y,
                         side * 2.15f * std::sin(40 * kDeg));
        append_mesh(m, strut(hull, Vec3f(kTrussBottom + 0.1f, y, side * 1.8f), 0.1f,
                             fine_only(d, 16), kTruss));
      }
  }));
  for (float s : {-1.0f, 1.0f}) {
    const bool port = s > 0;
    parts.push_back(truss_segment(port ? "P1 truss" : "S1 truss", port ? 6.7f : -20.4f,
                                  port ? 20.4f : -6.7f, true));
    parts.push_back(truss_segment(port ? "P3 truss" : "S3 truss", port ? 20.4f : -27.0f,
                                  port ? 27.0f : -20.4f, true));
    parts.push_back(sarj(port ? "P SARJ" : "S SARJ", port ? 27.0f : -27.8f));
    const float p4 = port ? 27.8f : -40.0f;
    parts.push_back(
        truss_segment(port ? "P4 truss" : "S4 truss", p4, p4 + 12.2f, false,
                      [=](Mesh& m, const Detail& d) { power_module_boxes(m, p4, p4 + 12.2f, d); }));
    parts.push_back(truss_segment(port ? "P5 truss" : "S5 truss", port ? 40.0f : -43.4f,
                                  port ? 43.4f : -40.0f, false));
    const float p6 = port ? 43.4f : -kTrussTip;
    parts.push_back(
        truss_segment(port ? "P6 truss" : "S6 truss", p6, p6 + 11.1f, false,
                      [=](Mesh& m, const Detail& d) { power_module_boxes(m, p6, p6 + 11.1f, d); }));
  }

  // The wings and radiators are alike: build each level once, in its own frame, and place
  // copies (they hold over half of the vertices).
  std::vector<Mesh> wing, radiator, russian_wing;
  for (const Detail& d : kDetail) {
    wing.push_back(wing_mesh(d));
    radiator.push_back(radiator_mesh(d));
    russian_wing.push_back(russian_wing_mesh(d));
  }

  // Eight wings, two per power module, one forward and one aft of the truss (the blankets in
  // the y-z plane, faces towards ±x).
  struct WingSite {
    const char* name;
    float z;
    bool fore;
  };
  const WingSite wings[] = {{"Solar wing 2B", 48.5f, true},  {"Solar wing 4B", 48.5f, false},
                            {"Solar wing 2A", 34.0f, true},  {"Solar wing 4A", 34.0f, false},
                            {"Solar wing 1A", -34.0f, true}, {"Solar wing 3A", -34.0f, false},
                            {"Solar wing 1B", -48.5f, true}, {"Solar wing 3B", -48.5f, false}};
  for (const WingSite& w : wings) {
    const Affine pose = w.fore ? basis({kTrussX, kTrussFore, w.z}, -kZ, kY)
                               : basis({kTrussX, kTrussAft, w.z}, kZ, -kY);
    parts.push_back(
        make_part(w.name, [&](const Detail& d) { return transformed(wing[d.level], pose); }));
  }

  // Three radiators on each of S1 and P1, reaching aft; each turned 25° about its length like
  // slats, as they are turned edge-on to the Sun.
  struct RadiatorSite {
    const char* name;
    float z;
  };
  const RadiatorSite radiators[] = {{"P1 radiator 1", 9.2f},    {"P1 radiator 2", 12.75f},
                                    {"P1 radiator 3", 16.3f},   {"S1 radiator 1", -9.2f},
                                    {"S1 radiator 2", -12.75f}, {"S1 radiator 3", -16.3f}};
  const Vec3f slat(std::sin(25 * kDeg), 0.0f, std::cos(25 * kDeg));
  for (const RadiatorSite& r : radiators) {
    const Affine pose = basis({kTrussX, kTrussAft, r.z}, slat, -kY);
    parts.push_back(
        make_part(r.name, [&](const Detail& d) { return transformed(radiator[d.level], pose); }));
  }

  // Zvezda's own two wings, spanning ±z from its large working compartment.
  parts.push_back(make_part("Zvezda solar wing port", [&](const Detail& d) {
    return transformed(russian_wing[d.level], basis({kAxisX, kZvezdaWingY, 2.0f}, kY, kZ));
  }));
  parts.push_back(make_part("Zvezda solar wing starboard", [&](const Detail& d) {
    return transformed(russian_wing[d.level], basis({kAxisX, kZvezdaWingY, -2.0f}, -kY, -kZ));
  }));

  // The handrail at the origin, where the cosmonaut came loose: along y on Harmony's top.
  parts.push_back(make_part("Handrail (origin)", [](const Detail& d) {
    return transformed(handrail(0.6f, 0.15f, d.rail >= 3 ? 16 : 0, kHandrail),
                       frame({-0.15f, -0.3f, 0.0f}, kY, kX));
  }));
  return parts;
}

std::size_t triangle_count(const std::vector<LodPart>& parts, int lod) {
  std::size_t total = 0;
  for (const LodPart& p : parts) {
    if (p.lods.empty()) continue;
    const auto i = std::min(static_cast<std::size_t>(std::max(lod, 0)), p.lods.size() - 1);
    total += p.lods[i].triangles();
  }
  return total;
}

}  // namespace lifeline::stereo_render
