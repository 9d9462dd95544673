#include "glove.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "cosmonaut.h"
#include "primitives.h"

namespace lifeline::stereo_render {
namespace {

const Vec3f kGloveWhite(0.82f, 0.82f, 0.80f);
const Vec3f kFingertipGrey(0.45f, 0.46f, 0.48f);  // the rubber-dipped tip caps
const Vec3f kCuffGrey(0.6f, 0.6f, 0.6f);          // the wrist disconnect, like the suit's joints

constexpr int bone_of(int body) {
  return body - world::kPalm;  // bone_body's inverse: the palm and the phalanges are contiguous
}
static_assert(bone_body(kBones - 1) == world::kDof - 1 && bone_of(bone_body(7)) == 7);

Eigen::Affine3f body_pose(const world::HandKinematics& data, int body) {
  Eigen::Affine3f pose = Eigen::Affine3f::Identity();
  pose.linear() = world::body_rotation(data, body).cast<float>();
  pose.translation() = world::body_origin(data, body).cast<float>();
  return pose;
}

// A proper rotation taking the primitives' axis (+z) to a body's x and their x to its y. Every
// ring of a primitive with an even segment count is symmetric under x -> -x, so the left hand's
// mesh comes out the exact mirror image of the right one's.
Eigen::Matrix3f z_to_x() {
  Eigen::Matrix3f c;
  c << 0, 0, 1, 1, 0, 0, 0, 1, 0;
  return c;
}

float smoothstep(float t) {
  t = std::clamp(t, 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

SkinnedVertex rigid(const Vertex& v, int bone) {
  SkinnedVertex s{};
  std::copy(v.position, v.position + 3, s.position);
  std::copy(v.normal, v.normal + 3, s.normal);
  std::copy(v.color, v.color + 3, s.color);
  s.bones[0] = static_cast<std::uint8_t>(bone);
  s.weights[0] = 1.0f;
  return s;
}

void append_rigid(SkinnedMesh& out, const Mesh& part, int bone) {
  const auto base = static_cast<std::uint32_t>(out.vertices.size());
  for (const Vertex& v : part.vertices) out.vertices.push_back(rigid(v, bone));
  for (std::uint32_t i : part.indices) out.indices.push_back(base + i);
}

// A capsule along +z from 0 to `length` (primitives.h's capsule) with extra rings on its
// cylinder at `cuts` (0 < cut < length), where the skinning weights bend: `around` segments,
// `quarter` rings per quarter turn of the ends.
Mesh ringed_capsule(float radius, float length, const std::vector<float>& cuts, int around,
                    int quarter, const Vec3f& color) {
  std::vector<Eigen::Vector4f> profile;  // (r, z, normal r, normal z)
  const float quarter_turn = 0.5f * std::numbers::pi_v<float>;
  for (int j = 0; j <= quarter; ++j) {  // the proximal end, pole first
    const float a = quarter_turn * static_cast<float>(j) / static_cast<float>(quarter);
    profile.emplace_back(radius * std::sin(a), -radius * std::cos(a), std::sin(a), -std::cos(a));
  }
  for (float z : cuts) profile.emplace_back(radius, z, 1.0f, 0.0f);
  for (int j = 0; j <= quarter; ++j) {  // the distal end, equator first
    const float a = quarter_turn * static_cast<float>(j) / static_cast<float>(quarter);
    profile.emplace_back(radius * std::cos(a), length + radius * std::sin(a), std::cos(a),
                         std::sin(a));
  }
  Mesh m;
  for (const Eigen::Vector4f& p : profile)
    for (int i = 0; i <= around; ++i) {
      const float t =
          2.0f * std::numbers::pi_v<float> * static_cast<float>(i) / static_cast<float>(around);
      const float c = std::cos(t), s = std::sin(t);
      const Vec3f n = Vec3f(p[2] * c, p[2] * s, p[3]).normalized();
      m.vertices.push_back(
          {{p[0] * c, p[0] * s, p[1]}, {n.x(), n.y(), n.z()}, {color.x(), color.y(), color.z()}});
    }
  const auto stride = static_cast<std::uint32_t>(around + 1);
  for (std::uint32_t r = 0; r + 1 < profile.size(); ++r)
    for (std::uint32_t i = 0; i < static_cast<std::uint32_t>(around); ++i) {
      const std::uint32_t a = r * stride + i, b = a + 1;  // counter-clockwise from outside
      m.indices.insert(m.indices.end(), {a, b, b + stride, a, b + stride, a + stride});
    }
  return m;
}

// Phalanx p of finger f: a capsule in its body's frame. Along the phalanx (s from the proximal
// joint) a vertex blends from the parent to its own body over s in [-h0, h0] and from its own to
// the child's over [L - h1, L + h1], h the radius of the phalanx beyond each joint: both
// capsules at a joint then weigh a point there alike (their axes are collinear at q = 0).
void append_phalanx(SkinnedMesh& out, const world::HandModel& model,
                    const world::HandKinematics& bind, const world::FingerParameters& finger, int f,
                    int p, int around) {
  const world::PhalanxParameters& ph = finger.phalanges[p];
  const int body = world::finger_body(f, p);
  const bool distal = p + 1 == world::kPhalangesPerFinger;
  const auto length = static_cast<float>(ph.length), radius = static_cast<float>(ph.radius);
  const float h0 = radius;
  const float h1 = distal ? 0.0f : static_cast<float>(finger.phalanges[p + 1].radius);
  const int bones[3] = {bone_of(body), bone_of(model.parent(body)),
                        distal ? 0 : bone_of(world::finger_body(f, p + 1))};

  // Rings where the blends start, end and turn, so that a bent joint deforms there and the
  // part between stays rigid.
  std::vector<float> cuts;
  for (float z : {0.5f * h0, h0, length - h1, length - 0.5f * h1})
    if (z > 1e-4f && z < length - 1e-4f && (cuts.empty() || z > cuts.back() + 1e-4f))
      cuts.push_back(z);

  const Eigen::Affine3f pose = body_pose(bind, body);
  Eigen::Affine3f frame = pose;
  frame.linear() = pose.linear() * z_to_x();
  const Mesh m = transformed(
      ringed_capsule(radius, length, cuts, around, std::max(2, around / 4), kGloveWhite), frame);
  const Eigen::Affine3f to_body = pose.inverse();

  const auto base = static_cast<std::uint32_t>(out.vertices.size());
  for (const Vertex& v : m.vertices) {
    const float s = (to_body * Vec3f(v.position[0], v.position[1], v.position[2])).x();
    const float w_parent = 1.0f - smoothstep((s + h0) / (2.0f * h0));
    const float w_child = distal ? 0.0f : smoothstep((s - length + h1) / (2.0f * h1));
    // Where the two blends would overlap (a phalanx shorter than its joints' widths) the own
    // weight is what is left, kept non-negative.
    const float total = std::max(1.0f, w_parent + w_child);
    const float w[3] = {std::max(0.0f, 1.0f - w_parent - w_child), w_parent / total,
                        w_child / total};
    SkinnedVertex sv = rigid(v, bones[0]);
    sv.weights[0] = 0.0f;
    int slot = 0;
    float sum = 0.0f;
    for (int k = 0; k < 3; ++k) {
      if (w[k] <= 0.0f) continue;
      sv.bones[slot] = static_cast<std::uint8_t>(bones[k]);
      sv.weights[slot] = w[k];
      sum += w[k];
      ++slot;
    }
    for (int k = 0; k < slot; ++k) sv.weights[k] /= sum;
    if (distal && s > length + 1e-3f * radius)
      std::copy(kFingertipGrey.data(), kFingertipGrey.data() + 3, sv.color);
    out.vertices.push_back(sv);
  }
  for (std::uint32_t i : m.indices) out.indices.push_back(base + i);
}

}  // namespace

SkinnedMesh build_glove(const world::HandModel& model, const world::HandParameters& params,
                        int segments) {
  const int n = std::max(8, segments + segments % 2);  // even: see z_to_x
  world::HandKinematics bind;                          // q = 0
  world::forward_kinematics(model, bind);
  const Eigen::Affine3f palm = body_pose(bind, world::kPalm);

  SkinnedMesh out;
  // The palm: a box of the table's sizes about its centre of mass (world/hand.h: also the box's
  // centre), edges rounded like a pressurised glove's.
  const Vec3f half =
      0.5f * Vec3f(static_cast<float>(params.palm_length), static_cast<float>(params.palm_width),
                   static_cast<float>(params.palm_thickness));
  const Vec3f center = model.body(world::kPalm).com.cast<float>();
  append_rigid(out,
               transformed(rounded_box(half, 0.8f * half.minCoeff(), n, kGloveWhite),
                           palm * Eigen::Translation3f(center)),
               0);
  // The cuff: an oval tube from just inside the palm back over the wrist, so that the glove
  // does not end open where no forearm is drawn.
  {
    const float length = half.x();
    Eigen::Affine3f cuff = palm * Eigen::Translation3f(0.2f * half.x(), 0.0f, 0.0f);
    cuff.linear() =
        cuff.linear() *
        Eigen::AngleAxisf(-0.5f * std::numbers::pi_v<float>, Vec3f::UnitY()).toRotationMatrix();
    const Mesh tube =
        scaled(cylinder(1.0f, 1.0f, n, kCuffGrey), Vec3f(1.2f * half.z(), 0.8f * half.y(), length));
    append_rigid(out, transformed(tube, cuff), 0);
  }
  // A finger is a fifth of the palm across: half the segments keep its silhouette as smooth.
  const int around = std::max(8, 2 * (n / 4));
  for (int f = 0; f < world::kFingerCount; ++f)
    for (int p = 0; p < world::kPhalangesPerFinger; ++p)
      append_phalanx(out, model, bind, params.fingers[f], f, p, around);
  return out;
}

Glove make_glove(world::Side side, int segments) {
  const world::HandModel model = world::make_hand(side);
  Glove g;
  g.bind.q.setZero();
  world::forward_kinematics(model, g.bind);
  g.mesh = build_glove(model, world::eva_glove_hand(), segments);
  return g;
}

void bone_matrices(const world::HandModel& /*model: the bones are its bodies, fixed by bone_body*/,
                   const world::HandKinematics& posed, const world::HandKinematics& bind,
                   BoneMatrices& out) {
  for (int b = 0; b < kBones; ++b) {
    const int i = bone_body(b);
    const world::Mat3 r =
        world::body_rotation(posed, i) * world::body_rotation(bind, i).transpose();
    const world::Vec3 t = world::body_origin(posed, i) - r * world::body_origin(bind, i);
    Mat4f& m = out[static_cast<std::size_t>(b)];
    m.setIdentity();
    m.topLeftCorner<3, 3>() = r.cast<float>();
    m.topRightCorner<3, 1>() = t.cast<float>();
  }
}

void skin(const SkinnedMesh& mesh, const BoneMatrices& m, std::vector<Vec3f>& positions) {
  positions.resize(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const SkinnedVertex& v = mesh.vertices[i];
    const Eigen::Vector4f p(v.position[0], v.position[1], v.position[2], 1.0f);
    Eigen::Vector4f q = Eigen::Vector4f::Zero();
    for (int k = 0; k < 4; ++k) q += v.weights[k] * (m[v.bones[k]] * p);
    positions[i] = q.head<3>();
  }
}

}  // namespace lifeline::stereo_render
