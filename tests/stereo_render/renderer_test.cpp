// The renderer against geometry it does not compute itself: pixels predicted in closed form
// from the eye tangents, the ipd and the depth; the Earth's disc from its angular radius;
// images compared with and without one change. Small images on llvmpipe, so the suite runs
// in CI with no GPU; exact pixel values are never compared with stored ones.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "cosmonaut.h"
#include "earth.h"
#include "renderer.h"
#include "world/hand.h"
#include "world/panel.h"

namespace lifeline::stereo_render {
namespace {

constexpr int kWidth = 320, kHeight = 360;

RenderSettings alone() {
  RenderSettings s;
  s.width = kWidth;
  s.height = kHeight;
  s.shadow_size = 1024;
  s.station = s.earth = s.cosmonaut = s.hands = s.panel = false;
  return s;
}

struct Pixel {
  double u, v;  // from the left edge of the eye's image and from its bottom row, px
};

// Where a WCS point appears in an eye, from the eye's position and axes alone: u runs over the
// frustum's width [-left, right] of x/depth, v over [-down, up] of y/depth (pixel centres at
// +0.5).
Pixel predict(const Vec3d& p, const Vec3d& eye, const Mat3d& wcs_from_gl, const Frustum& f) {
  const Vec3d local = wcs_from_gl.transpose() * (p - eye);
  const double depth = -local.z();
  return {kWidth * (local.x() / depth + f.left) / (f.left + f.right),
          kHeight * (local.y() / depth + f.down) / (f.down + f.up)};
}

const std::uint8_t* at(const std::vector<std::uint8_t>& image, int eye, int u, int v) {
  return &image[(static_cast<std::size_t>(v) * 2 * kWidth + eye * kWidth + u) * 4];
}

// The centroid of the pixels of one eye that `match`, and their count.
template <class F>
Pixel centroid(const std::vector<std::uint8_t>& image, int eye, F match, int* count = nullptr) {
  double su = 0, sv = 0;
  int n = 0;
  for (int v = 0; v < kHeight; ++v)
    for (int u = 0; u < kWidth; ++u)
      if (match(at(image, eye, u, v))) {
        su += u + 0.5;
        sv += v + 0.5;
        ++n;
      }
  if (count) *count = n;
  return n ? Pixel{su / n, sv / n} : Pixel{NAN, NAN};
}

bool is_marker(const std::uint8_t* p) {
  return p[0] > 200 && p[1] < 40 && p[2] > 200;
}
bool not_black(const std::uint8_t* p) {
  return p[0] + p[1] + p[2] > 24;
}

Mat3d gl_axes_in_lcs() {
  // Looking along LCS +x with LCS -z up: the OpenGL eye's x, y, z axes as LCS columns.
  Mat3d m;
  m.col(0) = Vec3d::UnitY();
  m.col(1) = -Vec3d::UnitZ();
  m.col(2) = -Vec3d::UnitX();
  return m;
}

TEST(StereoRenderer, MarkerAppearsWhereTheProjectionPutsItInEachEye) {
  // An attitude and a head turn that are not the identity, so that every rotation counts.
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.4, Vec3d(0.3, -0.5, 0.8).normalized()));
  const double yaw = 0.25, pitch = -0.15, roll = 0.1;
  const Vec3d r(1.0, 0.5, -0.3);
  const Mat3d head =
      (Eigen::AngleAxisd(yaw, Vec3d::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3d::UnitY()) *
       Eigen::AngleAxisd(roll, Vec3d::UnitX()))
          .toRotationMatrix();
  const Mat3d gaze = q.toRotationMatrix() * head;  // head axes -> WCS
  const Vec3d centre = r + q * eye_point().cast<double>();
  // Markers 1.5 m and 4 m ahead along the gaze, off the axis.
  const Vec3d near_marker = centre + gaze * Vec3d(1.5, 0.2, 0.1);
  const Vec3d far_marker = centre + gaze * Vec3d(4.0, -0.5, -0.3);

  RenderSettings s = alone();
  const FieldOfView fov;
  const double ipd = s.ipd;
  double disparity[2];
  int index = 0;
  for (const Vec3d& marker : {near_marker, far_marker}) {
    StereoRenderer renderer(s);
    // About 4 px across at either depth.
    renderer.add_marker(marker, 0.01 * (marker - centre).norm(), Vec3f(1, 0, 1));
    ViewState view;
    view.r = r;
    view.q = q;
    view.yaw = yaw;
    view.pitch = pitch;
    view.roll = roll;
    const auto& image = renderer.render(view);
    Pixel seen[2];
    for (int eye = 0; eye < 2; ++eye) {
      const double side = eye == 0 ? -0.5 : 0.5;
      const Vec3d eye_position = centre + gaze * Vec3d(0, side * ipd, 0);
      const Frustum f = eye == 0 ? Frustum{fov.outward, fov.inward, fov.down, fov.up}
                                 : Frustum{fov.inward, fov.outward, fov.down, fov.up};
      const Pixel expected = predict(marker, eye_position, gaze * gl_axes_in_lcs(), f);
      int n = 0;
      seen[eye] = centroid(image, eye, is_marker, &n);
      ASSERT_GT(n, 4) << "marker " << index << " not found in eye " << eye;
      EXPECT_NEAR(seen[eye].u, expected.u, 1.0) << "eye " << eye;
      EXPECT_NEAR(seen[eye].v, expected.v, 1.0) << "eye " << eye;
    }
    // Parallel axes: no vertical parallax.
    EXPECT_NEAR(seen[0].v, seen[1].v, 0.5);
    disparity[index++] = seen[0].u - seen[1].u;
  }
  // Crossed disparity grows as ipd / depth: between 1.5 m and 4 m it changes by
  // width ipd (1/1.5 - 1/4) / (tan_out + tan_in), and the nearer marker has the larger one.
  const double expected = kWidth * ipd * (1 / 1.5 - 1 / 4.0) / (fov.outward + fov.inward);
  EXPECT_GT(disparity[0], disparity[1]);
  EXPECT_NEAR(disparity[0] - disparity[1], expected, 0.5);
}

TEST(StereoRenderer, EarthDiscIsWhereTheAttitudeSays) {
  RenderSettings s = alone();
  s.earth = true;
  s.sun = Vec3d(1, 0, 0);  // the whole near side of the Earth in daylight
  StereoRenderer renderer(s);
  // Turn the body about y until it looks 70 deg away from the nadir (-x, the Earth): the limb,
  // at asin(R / (R + h)) = 70 deg from the nadir, then crosses the middle of the view.
  ViewState view;
  view.q = Eigen::Quaterniond(Eigen::AngleAxisd(110.0 * std::numbers::pi / 180.0, Vec3d::UnitY()));
  const auto& image = renderer.render(view);
  const double limb = std::asin(kEarthRadius / (kEarthRadius + kOrbitAltitude));
  const Vec3d nadir = -Vec3d::UnitX();
  const FieldOfView fov;
  int checked = 0, wrong = 0;
  for (int eye = 0; eye < 2; ++eye) {
    const EyePose e = renderer.eye(view, eye == 0 ? Eye::left : Eye::right);
    const Frustum f = eye_frustum(fov, eye == 0 ? Eye::left : Eye::right);
    for (int v = 0; v < kHeight; v += 3)
      for (int u = 0; u < kWidth; u += 3) {
        const double x = (u + 0.5) / kWidth * (f.left + f.right) - f.left;
        const double y = (v + 0.5) / kHeight * (f.down + f.up) - f.down;
        const Vec3d ray = (e.rotation * Vec3d(x, y, -1)).normalized();
        const double angle = std::acos(std::clamp(ray.dot(nadir), -1.0, 1.0));
        if (std::abs(angle - limb) < 0.02) continue;  // the faceted limb itself
        ++checked;
        if ((angle < limb) != not_black(at(image, eye, u, v))) ++wrong;
      }
  }
  ASSERT_GT(checked, 5000);
  EXPECT_LT(wrong, checked / 200) << wrong << " of " << checked << " pixels disagree";
  // Looking straight up (LCS x along WCS x, away from the Earth) there is no Earth at all.
  view.q = Eigen::Quaterniond::Identity();
  int lit = 0;
  centroid(renderer.render(view), 0, not_black, &lit);
  EXPECT_EQ(lit, 0);
}

// Head angles that point the eyes' axis at a point given in LCS.
void look_at(ViewState& view, const Vec3d& target_lcs) {
  const Vec3d d = target_lcs - eye_point().cast<double>();
  view.yaw = std::atan2(d.y(), d.x());
  view.pitch = std::atan2(-d.z(), std::hypot(d.x(), d.y()));
  view.roll = 0.0;
}

struct Box2 {
  double u0 = 1e9, v0 = 1e9, u1 = -1e9, v1 = -1e9;
  void add(const Pixel& p) {
    u0 = std::min(u0, p.u), v0 = std::min(v0, p.v), u1 = std::max(u1, p.u), v1 = std::max(v1, p.v);
  }
  bool contains(double u, double v, double margin) const {
    return u > u0 - margin && u < u1 + margin && v > v0 - margin && v < v1 + margin;
  }
};

TEST(StereoRenderer, FlippingPwrChangesThePanelAndNothingElse) {
  RenderSettings s = alone();
  s.station = s.earth = s.cosmonaut = s.hands = s.panel = true;
  s.sun = Vec3d(0, 0, -1);  // overhead in LCS: the lever's shadow falls on the housing below it
  StereoRenderer renderer(s);
  const world::PanelParameters& panel = world::safer_hand_controller();
  const Vec3d chest = chest_origin().cast<double>();
  ViewState view;
  view.left = world::neutral_pose(world::Side::left);
  view.right = world::neutral_pose(world::Side::right);
  look_at(view, chest + panel.housing.center);
  const std::vector<std::uint8_t> off = renderer.render(view);
  view.panel.pwr_switch = 1.0;
  const std::vector<std::uint8_t>& on = renderer.render(view);

  // The panel's region in each eye: the housing's corners and the PWR lever at both ends.
  std::vector<Vec3d> corners;
  for (int i = 0; i < 8; ++i)
    corners.push_back(panel.housing.center +
                      panel.housing.rotation * Vec3d((i & 1 ? 1 : -1) * panel.housing.half.x(),
                                                     (i & 2 ? 1 : -1) * panel.housing.half.y(),
                                                     (i & 4 ? 1 : -1) * panel.housing.half.z()));
  for (double reading : {0.0, 1.0}) {
    world::PanelReadings r;
    r.pwr_switch = reading;
    const world::Capsule lever =
        world::panel_pose(panel, world::panel_coordinates(panel, r)).capsule[world::kPwrLever];
    for (const Vec3d& end : {lever.a, lever.b})
      for (int i = 0; i < 8; ++i)
        corners.push_back(end +
                          lever.radius * Vec3d(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1));
  }
  int changed_total = 0;
  for (int eye = 0; eye < 2; ++eye) {
    const EyePose e = renderer.eye(view, eye == 0 ? Eye::left : Eye::right);
    const Frustum f = eye_frustum(FieldOfView{}, eye == 0 ? Eye::left : Eye::right);
    Box2 region;
    for (const Vec3d& c : corners)
      region.add(predict(view.r + view.q * (chest + c), e.position, e.rotation, f));
    for (int v = 0; v < kHeight; ++v)
      for (int u = 0; u < kWidth; ++u) {
        const std::uint8_t* a = at(off, eye, u, v);
        const std::uint8_t* b = at(on, eye, u, v);
        if (a[0] == b[0] && a[1] == b[1] && a[2] == b[2]) continue;
        ++changed_total;
        EXPECT_TRUE(region.contains(u + 0.5, v + 0.5, 2.0))
            << "eye " << eye << " pixel " << u << "," << v << " changed outside the panel ["
            << region.u0 << "," << region.u1 << "] x [" << region.v0 << "," << region.v1 << "]";
        if (::testing::Test::HasFailure()) return;
      }
  }
  EXPECT_GT(changed_total, 20) << "the lever did not move visibly";
}

TEST(StereoRenderer, FiringThrustersShowPlumes) {
  RenderSettings s = alone();
  s.cosmonaut = true;
  StereoRenderer renderer(s);
  ViewState view;
  view.force = Vec3d(0, s.thrust, 0);  // +y translation: jets toward -y, on the left
  const auto levels =
      thruster_levels(view.force.cast<float>(), view.torque.cast<float>(),
                      static_cast<float>(s.thrust), static_cast<float>(s.torque_max));
  Vec3d target = Vec3d::Zero();
  int firing = 0;
  for (int i = 0; i < 24; ++i)
    if (levels[i] > 0) {
      target +=
          (safer_thrusters()[i].position + 0.3f * safer_thrusters()[i].direction).cast<double>();
      ++firing;
    }
  ASSERT_GT(firing, 0);
  look_at(view, target / firing);
  const std::vector<std::uint8_t> on = renderer.render(view);
  view.force.setZero();
  const std::vector<std::uint8_t>& off = renderer.render(view);
  int brighter = 0, darker = 0;
  for (int eye = 0; eye < 2; ++eye)
    for (int v = 0; v < kHeight; ++v)
      for (int u = 0; u < kWidth; ++u) {
        const std::uint8_t* a = at(off, eye, u, v);
        const std::uint8_t* b = at(on, eye, u, v);
        if (b[2] > a[2] + 8) ++brighter;
        if (b[0] < a[0] || b[1] < a[1] || b[2] < a[2]) ++darker;
      }
  EXPECT_GT(brighter, 200) << "no plume where the jets fire";
  EXPECT_EQ(darker, 0) << "a plume only adds light";
}

TEST(StereoRenderer, HandPoseChangeMovesTheGlove) {
  RenderSettings s = alone();
  s.hands = true;
  StereoRenderer renderer(s);
  ViewState view;
  view.left = world::neutral_pose(world::Side::left);
  view.left[0] = -1.0;  // the left hand out of sight, behind the chest
  view.right = world::neutral_pose(world::Side::right);
  const Vec3d chest = chest_origin().cast<double>();
  const Vec3d wrist = view.right.head<3>();
  look_at(view, chest + wrist + Vec3d(0.08, 0, 0));
  const Pixel before = centroid(renderer.render(view), 0, not_black);
  const Vec3d shift(0, 0.05, 0);  // 5 cm to the right in CCS
  view.right.head<3>() += shift;
  const Pixel after = centroid(renderer.render(view), 0, not_black);
  const EyePose e = renderer.eye(view, Eye::left);
  const Frustum f = eye_frustum(FieldOfView{}, Eye::left);
  const Vec3d palm = chest + wrist + Vec3d(0.08, 0, 0);
  const Pixel p0 = predict(view.r + view.q * palm, e.position, e.rotation, f);
  const Pixel p1 = predict(view.r + view.q * (palm + shift), e.position, e.rotation, f);
  ASSERT_FALSE(std::isnan(before.u));
  EXPECT_NEAR(after.u - before.u, p1.u - p0.u, 0.25 * std::abs(p1.u - p0.u));
  EXPECT_NEAR(after.v - before.v, p1.v - p0.v, 3.0);
}

// The suit's arms are drawn where arm_pose puts them and follow the hand: a hand raised
// forward above the eyes puts its forearm against empty sky, where it must show in both eyes;
// with the hand back at its waiting pose, the same pixels are sky again.
TEST(StereoRenderer, ArmsFollowTheHands) {
  RenderSettings s = alone();
  s.cosmonaut = s.hands = true;
  StereoRenderer renderer(s);
  ViewState view;
  view.left = world::neutral_pose(world::Side::left);
  view.right = world::neutral_pose(world::Side::right);
  view.right.head<3>() = Vec3d(0.30, 0.25, -0.30);
  const Vec3d chest = chest_origin().cast<double>();
  const ArmPose arm = arm_pose(true, view.right.head<3>());
  const Vec3d middle = chest + 0.5 * (arm.elbow + arm.cuff);
  look_at(view, middle);
  const std::vector<std::uint8_t> raised = renderer.render(view);
  view.right = world::neutral_pose(world::Side::right);
  const std::vector<std::uint8_t>& waiting = renderer.render(view);
  for (int eye = 0; eye < 2; ++eye) {
    const EyePose e = renderer.eye(view, eye == 0 ? Eye::left : Eye::right);
    const Frustum f = eye_frustum(FieldOfView{}, eye == 0 ? Eye::left : Eye::right);
    for (const double along : {0.25, 0.5, 0.75}) {
      const Vec3d point = chest + arm.elbow + along * (arm.cuff - arm.elbow);
      const Pixel p = predict(view.r + view.q * point, e.position, e.rotation, f);
      const int u = static_cast<int>(p.u), v = static_cast<int>(p.v);
      ASSERT_TRUE(u >= 0 && u < kWidth && v >= 0 && v < kHeight) << "eye " << eye;
      EXPECT_TRUE(not_black(at(raised, eye, u, v))) << "eye " << eye << " forearm at " << along;
      EXPECT_FALSE(not_black(at(waiting, eye, u, v))) << "eye " << eye << " at " << along;
    }
  }
}

TEST(GlContext, DeviceOnlyFailsCleanlyWithoutAGpu) {
  {
    const GlContext any;
    EXPECT_NE(any.version().find("4.5"), std::string::npos) << any.version();
    if (!any.software()) GTEST_SKIP() << "a hardware EGL device is present: " << any.renderer();
  }
  try {
    GlContext device(Platform::device);
    FAIL() << "a software-only machine gave a device context";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("no EGL display"), std::string::npos) << e.what();
  }
}

TEST(StereoRenderer, RejectsBadSettingsByName) {
  RenderSettings s = alone();
  s.width = 0;
  try {
    StereoRenderer r(s);
    FAIL();
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("width"), std::string::npos);
  }
  EXPECT_THROW(parse_platform("x11"), RenderError);
}

}  // namespace
}  // namespace lifeline::stereo_render
