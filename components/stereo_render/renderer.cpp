// The stereo renderer (see renderer.h). Set-up makes every GL object once; a frame is a pass
// list: the near shadow map, then per eye the opaque scene and the additive plumes, then the
// read-back. Each pass is a function of the state it uses.
#include "renderer.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "cosmonaut.h"
#include "earth.h"
#include "gl.h"
#include "glove.h"
#include "primitives.h"
#include "shaders.h"
#include "station.h"
#include "world/hand.h"
#include "world/kinematics.h"
#include "world/panel.h"

namespace lifeline::stereo_render {

namespace {

// The near shadow map covers a box this far (m) to each side of the body, across the sun.
constexpr double kNearShadowHalf = 1.6;

// Where a mesh lies in the shared vertex and index buffers.
struct Range {
  GLint base_vertex = 0;
  GLsizeiptr first_index = 0;  // in indices
  GLsizei count = 0;
};

struct StationPart {
  Vec3d center;
  double radius;
  std::vector<Range> lods;
};

GLuint compile(GLenum stage, const std::string& source, const char* what) {
  const GLuint shader = glCreateShader(stage);
  const char* text = source.c_str();
  glShaderSource(shader, 1, &text, nullptr);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(shader, sizeof log, nullptr, log);
    glDeleteShader(shader);
    throw RenderError(std::string("compiling the ") + what + " shader: " + log);
  }
  return shader;
}

GLuint program(const char* defines, const char* fragment, const char* what) {
  const std::string header = std::string("#version 450 core\n") + defines;
  const GLuint vs = compile(GL_VERTEX_SHADER, header + shaders::kVertex, what);
  const GLuint fs = compile(GL_FRAGMENT_SHADER, header + fragment, what);
  const GLuint p = glCreateProgram();
  glAttachShader(p, vs);
  glAttachShader(p, fs);
  glLinkProgram(p);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = GL_FALSE;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetProgramInfoLog(p, sizeof log, nullptr, log);
    throw RenderError(std::string("linking the ") + what + " program: " + log);
  }
  return p;
}

// The uniforms of one program, looked up once.
struct Program {
  GLuint id = 0;
  GLint model = -1, view_projection = -1, shadow = -1, bones = -1, mode = -1, tint = -1, sun = -1,
        zenith = -1, eye = -1, shadow_near = -1, shadow_far = -1, shadow_offset = -1;
  void locate() {
    model = glGetUniformLocation(id, "u_model");
    view_projection = glGetUniformLocation(id, "u_view_projection");
    shadow = glGetUniformLocation(id, "u_shadow");
    bones = glGetUniformLocation(id, "u_bones");
    mode = glGetUniformLocation(id, "u_mode");
    tint = glGetUniformLocation(id, "u_tint");
    sun = glGetUniformLocation(id, "u_sun");
    zenith = glGetUniformLocation(id, "u_zenith");
    eye = glGetUniformLocation(id, "u_eye");
    shadow_near = glGetUniformLocation(id, "u_shadow_near");
    shadow_far = glGetUniformLocation(id, "u_shadow_far");
    shadow_offset = glGetUniformLocation(id, "u_shadow_offset");
  }
};

Mat4f to_float(const Mat4d& m) {
  return m.cast<float>();
}

Mat4d translation(const Vec3d& t) {
  Mat4d m = Mat4d::Identity();
  m.topRightCorner<3, 1>() = t;
  return m;
}

Mat4d rigid(const Mat3d& R, const Vec3d& t) {
  Mat4d m = Mat4d::Identity();
  m.topLeftCorner<3, 3>() = R;
  m.topRightCorner<3, 1>() = t;
  return m;
}

// Orthographic projection of the sun's view of a box: centre c, half width `half` across the
// light, depth range +-depth along it; maps into [0, 1]^3 (x, y for the texture, z depth).
Mat4d sun_projection(const Vec3d& sun, const Vec3d& c, double half, double depth) {
  const Vec3d forward = -sun.normalized();
  const Vec3d helper = std::abs(forward.z()) < 0.9 ? Vec3d::UnitZ() : Vec3d::UnitX();
  const Vec3d right = forward.cross(helper).normalized();
  const Vec3d up = right.cross(forward);
  Mat4d view = Mat4d::Identity();
  view.block<1, 3>(0, 0) = right.transpose();
  view.block<1, 3>(1, 0) = up.transpose();
  view.block<1, 3>(2, 0) = forward.transpose();
  view.topRightCorner<3, 1>() = -view.topLeftCorner<3, 3>() * c;
  Mat4d to_unit = Mat4d::Identity();  // [-half, half]^2 x [-depth, depth] -> [0, 1]^3
  to_unit(0, 0) = to_unit(1, 1) = 0.5 / half;
  to_unit(2, 2) = 0.5 / depth;
  to_unit.topRightCorner<3, 1>() = Vec3d::Constant(0.5);
  return to_unit * view;
}

// The same box as OpenGL clip coordinates for rendering the map (x, y in [-1, 1], z in
// [0, 1] under glClipControl's zero-to-one depth).
Mat4d shadow_clip(const Mat4d& unit) {
  Mat4d m = Mat4d::Identity();
  m(0, 0) = m(1, 1) = 2.0;
  m(0, 3) = m(1, 3) = -1.0;
  return m * unit;
}

// ---- What set-up makes ----------------------------------------------------------------------

// The four programs: lit for the eyes, depth for the shadow maps, each also skinned (the
// gloves).
struct Programs {
  Program lit, lit_skinned, depth, depth_skinned;
};

// Every mesh, uploaded once: the rigid ones in one pair of buffers, the skinned gloves in
// another.
struct Meshes {
  GLuint static_vao = 0, static_vbo = 0, static_ibo = 0;
  GLuint skinned_vao = 0, skinned_vbo = 0, skinned_ibo = 0;
  Range earth, suit, unit_box, unit_cylinder, unit_sphere, plume, glove[2];
};

// The station's parts with their levels of detail, and the order a pass draws them in (sorted
// in place, nearest first: no allocation).
struct StationLods {
  std::vector<StationPart> parts;
  std::vector<int> order;
  std::vector<double> distance;  // squared, per part, this pass
};

// What skins the gloves: the hands' models, this frame's pose, the bind pose and the bones.
struct GloveSkinning {
  world::HandModel hands[2] = {world::make_hand(world::Side::left),
                               world::make_hand(world::Side::right)};
  world::HandKinematics posed[2], bind[2];
  BoneMatrices bones[2];
};

// Where a frame is drawn: both eyes side by side (colour, reverse-Z float depth), and the
// shadow maps, [0] near (the body and what is around it, every frame), [1] far (the station,
// once).
struct RenderTargets {
  GLuint frame_fbo = 0, frame_color = 0, frame_depth = 0;
  GLuint shadow_fbo[2] = {0, 0}, shadow_map[2] = {0, 0};
};

struct Marker {
  Vec3d position;
  double radius;
  Vec3f color;
};

}  // namespace

struct StereoRenderer::Gpu {
  GlContext context;
  Programs programs;
  Meshes meshes;
  StationLods station;
  GloveSkinning gloves;
  RenderTargets targets;
  std::vector<Marker> markers;
  Vec3d eye_point, chest;  // LCS
  Mat4d far_shadow_unit;   // WCS -> far shadow map (static: the station does not move)

  explicit Gpu(const RenderSettings& s, const WindowSpec* window) : context(s.platform, window) {}
};

namespace {

// ---- Set-up ---------------------------------------------------------------------------------

// Appends a mesh to CPU-side arrays and returns where it will be.
template <class V>
Range stage(std::vector<V>& vertices, std::vector<std::uint32_t>& indices,
            const BasicMesh<V>& mesh) {
  Range r;
  r.base_vertex = static_cast<GLint>(vertices.size());
  r.first_index = static_cast<GLsizeiptr>(indices.size());
  r.count = static_cast<GLsizei>(mesh.indices.size());
  vertices.insert(vertices.end(), mesh.vertices.begin(), mesh.vertices.end());
  indices.insert(indices.end(), mesh.indices.begin(), mesh.indices.end());
  return r;
}

template <class V>
void upload(GLuint& vao, GLuint& vbo, GLuint& ibo, const std::vector<V>& vertices,
            const std::vector<std::uint32_t>& indices, bool skinned) {
  glCreateVertexArrays(1, &vao);
  glCreateBuffers(1, &vbo);
  glCreateBuffers(1, &ibo);
  glNamedBufferStorage(vbo, static_cast<GLsizeiptr>(vertices.size() * sizeof(V)), vertices.data(),
                       0);
  glNamedBufferStorage(ibo, static_cast<GLsizeiptr>(indices.size() * sizeof(std::uint32_t)),
                       indices.data(), 0);
  glVertexArrayVertexBuffer(vao, 0, vbo, 0, sizeof(V));
  glVertexArrayElementBuffer(vao, ibo);
  auto attribute = [&](GLuint index, GLint size, GLenum type, std::size_t offset) {
    glEnableVertexArrayAttrib(vao, index);
    if (type == GL_FLOAT)
      glVertexArrayAttribFormat(vao, index, size, type, GL_FALSE, static_cast<GLuint>(offset));
    else
      glVertexArrayAttribIFormat(vao, index, size, type, static_cast<GLuint>(offset));
    glVertexArrayAttribBinding(vao, index, 0);
  };
  attribute(0, 3, GL_FLOAT, offsetof(V, position));
  attribute(1, 3, GL_FLOAT, offsetof(V, normal));
  attribute(2, 3, GL_FLOAT, offsetof(V, color));
  if (skinned) {
    attribute(3, 4, GL_UNSIGNED_BYTE, offsetof(SkinnedVertex, bones));
    attribute(4, 4, GL_FLOAT, offsetof(SkinnedVertex, weights));
  }
}

void make_programs(Programs& p) {
  p.lit.id = program("", shaders::kFragment, "lit");
  p.lit_skinned.id = program("#define SKINNED 1\n", shaders::kFragment, "skinned lit");
  p.depth.id = program("", shaders::kDepthFragment, "shadow depth");
  p.depth_skinned.id = program("#define SKINNED 1\n", shaders::kDepthFragment, "skinned depth");
  for (Program* each : {&p.lit, &p.lit_skinned, &p.depth, &p.depth_skinned}) each->locate();
}

// Every rigid mesh the settings draw, in one pair of buffers; `round`: segments around round
// shapes.
void upload_rigid_meshes(const RenderSettings& settings, bool full, int round, Meshes& meshes,
                         StationLods& station) {
  std::vector<Vertex> vertices;
  std::vector<std::uint32_t> indices;
  const Vec3f white(1, 1, 1);
  meshes.unit_box = stage(vertices, indices, box(Vec3f::Ones(), white));
  meshes.unit_cylinder = stage(vertices, indices, cylinder(1, 1, round, white));
  meshes.unit_sphere = stage(vertices, indices, sphere(1, round, white));
  {
    // The plume: a cone whose glow fades from the nozzle (the apex, z = 1) to nothing at its
    // open end, so that additive blending draws a soft jet rather than a solid disc.
    Mesh plume = cone(1, 1, 16, white);
    for (Vertex& v : plume.vertices)
      for (float& c : v.color) c = v.position[2] * v.position[2];
    meshes.plume = stage(vertices, indices, plume);
  }
  if (settings.earth) meshes.earth = stage(vertices, indices, build_earth(full ? 256 : 64));
  if (settings.cosmonaut) meshes.suit = stage(vertices, indices, build_suit_and_jetpack(round));
  if (settings.station)
    for (const LodPart& part : build_station()) {
      StationPart p{part.center.cast<double>(), part.radius, {}};
      for (const Mesh& lod : part.lods) p.lods.push_back(stage(vertices, indices, lod));
      station.parts.push_back(std::move(p));
    }
  upload(meshes.static_vao, meshes.static_vbo, meshes.static_ibo, vertices, indices, false);
  station.distance.assign(station.parts.size(), 0.0);
  for (std::size_t i = 0; i < station.parts.size(); ++i)
    station.order.push_back(static_cast<int>(i));
}

void upload_gloves(int round, Meshes& meshes, GloveSkinning& gloves) {
  std::vector<SkinnedVertex> skinned;
  std::vector<std::uint32_t> skinned_indices;
  for (int h = 0; h < 2; ++h) {
    const Glove glove = make_glove(h == 0 ? world::Side::left : world::Side::right, round);
    meshes.glove[h] = stage(skinned, skinned_indices, glove.mesh);
    gloves.bind[h] = glove.bind;
  }
  upload(meshes.skinned_vao, meshes.skinned_vbo, meshes.skinned_ibo, skinned, skinned_indices,
         true);
}

// The frame (both eyes side by side in one colour buffer, a float depth for reverse-Z) and
// the two shadow maps, shadow_size px square.
void make_render_targets(int frame_width, int frame_height, int shadow_size, RenderTargets& t) {
  glCreateFramebuffers(1, &t.frame_fbo);
  glCreateRenderbuffers(1, &t.frame_color);
  glCreateRenderbuffers(1, &t.frame_depth);
  glNamedRenderbufferStorage(t.frame_color, GL_RGBA8, frame_width, frame_height);
  glNamedRenderbufferStorage(t.frame_depth, GL_DEPTH_COMPONENT32F, frame_width, frame_height);
  glNamedFramebufferRenderbuffer(t.frame_fbo, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, t.frame_color);
  glNamedFramebufferRenderbuffer(t.frame_fbo, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, t.frame_depth);
  if (glCheckNamedFramebufferStatus(t.frame_fbo, GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw RenderError("the stereo framebuffer is incomplete at " + std::to_string(frame_width) +
                      " x " + std::to_string(frame_height));
  for (int i = 0; i < 2; ++i) {
    glCreateTextures(GL_TEXTURE_2D, 1, &t.shadow_map[i]);
    glTextureStorage2D(t.shadow_map[i], 1, GL_DEPTH_COMPONENT32F, shadow_size, shadow_size);
    glTextureParameteri(t.shadow_map[i], GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTextureParameteri(t.shadow_map[i], GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTextureParameteri(t.shadow_map[i], GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTextureParameteri(t.shadow_map[i], GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTextureParameteri(t.shadow_map[i], GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
    glTextureParameteri(t.shadow_map[i], GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
    glCreateFramebuffers(1, &t.shadow_fbo[i]);
    glNamedFramebufferTexture(t.shadow_fbo[i], GL_DEPTH_ATTACHMENT, t.shadow_map[i], 0);
    glNamedFramebufferDrawBuffer(t.shadow_fbo[i], GL_NONE);
    if (glCheckNamedFramebufferStatus(t.shadow_fbo[i], GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw RenderError("a shadow framebuffer is incomplete");
  }
}

void draw(const Range& r, std::size_t& triangles) {
  glDrawElementsBaseVertex(GL_TRIANGLES, r.count, GL_UNSIGNED_INT,
                           reinterpret_cast<const void*>(r.first_index * sizeof(std::uint32_t)),
                           r.base_vertex);
  triangles += static_cast<std::size_t>(r.count) / 3;
}

void set_model(const Program& p, const Mat4d& m) {
  const Mat4f f = to_float(m);
  glProgramUniformMatrix4fv(p.id, p.model, 1, GL_FALSE, f.data());
}

void set_tint(const Program& p, const Vec3f& color) {
  if (p.tint >= 0) glProgramUniform4f(p.id, p.tint, color.x(), color.y(), color.z(), 1);
}

// The far shadow map holds the station alone, seen from the sun: neither moves, so it is drawn
// once, at set-up. Returns the map's projection (WCS -> [0, 1]^3) and sets the lit programs'
// depth offsets for both maps. (The cosmonaut's own shadows come from the near map.)
Mat4d draw_far_shadow_map(const Vec3d& sun, const StationLods& station, const Meshes& meshes,
                          Programs& programs, const RenderTargets& targets, int shadow_size) {
  Vec3d lo = Vec3d::Constant(1e30), hi = Vec3d::Constant(-1e30);
  for (const StationPart& p : station.parts) {
    lo = lo.cwiseMin(p.center - Vec3d::Constant(p.radius));
    hi = hi.cwiseMax(p.center + Vec3d::Constant(p.radius));
  }
  const Vec3d centre = station.parts.empty() ? Vec3d::Zero() : Vec3d(0.5 * (lo + hi));
  const double extent = station.parts.empty() ? 1.0 : 0.5 * (hi - lo).norm();
  const Mat4d far_unit = sun_projection(sun, centre, extent, extent);
  const float offsets[2] = {static_cast<float>(1.5 * 2 * kNearShadowHalf / shadow_size),
                            static_cast<float>(1.5 * 2 * extent / shadow_size)};
  for (Program* p : {&programs.lit, &programs.lit_skinned})
    glProgramUniform1fv(p->id, p->shadow_offset, 2, offsets);
  glBindFramebuffer(GL_FRAMEBUFFER, targets.shadow_fbo[1]);
  glViewport(0, 0, shadow_size, shadow_size);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glClearDepth(1.0);
  glClear(GL_DEPTH_BUFFER_BIT);
  const Program& depth = programs.depth;
  glUseProgram(depth.id);
  glBindVertexArray(meshes.static_vao);
  const Mat4f far_clip = to_float(shadow_clip(far_unit));
  glProgramUniformMatrix4fv(depth.id, depth.view_projection, 1, GL_FALSE, far_clip.data());
  set_model(depth, Mat4d::Identity());
  std::size_t ignored = 0;
  for (const StationPart& p : station.parts)
    draw(p.lods[std::min<std::size_t>(1, p.lods.size() - 1)], ignored);
  return far_unit;
}

// ---- A frame --------------------------------------------------------------------------------

// What every pass of one frame uses: the body's pose in the render world (its origin at the
// body, so that float coordinates stay small near it), the hands' joints, the panel at its
// readings, the sun and its two shadow maps, the plumes' levels.
struct FramePose {
  Vec3d origin;                              // WCS: where the render world's origin is
  Mat3d body_rotation;                       // LCS -> WCS
  Mat4d body;                                // LCS -> render world
  Mat4d chest;                               // CCS -> render world
  const world::JointVector* hand_joints[2];  // left, right: q[1..21]
  world::PanelPose panel;
  Vec3d sun;                      // toward the sun, unit
  Mat4d near_shadow, far_shadow;  // render world -> each map's [0, 1]^3
  std::array<float, 24> plumes;   // each thruster's level, 0..1
};

// One eye's camera.
struct EyeView {
  EyePose pose;
  Frustum frustum;
  Mat4d view;  // render world -> eye
  Mat4f view_projection;
  double pixels_per_radian;
  int viewport_x;  // its half of the frame
};

// What drawing the scene needs, whichever pass draws it, and the triangle count it adds to.
struct Scene {
  const RenderSettings& settings;
  Detail detail;
  const Meshes& meshes;
  StationLods& station;
  const GloveSkinning& gloves;
  const FramePose& frame;
  std::size_t& triangles;
};

// The station parts the near shadow map covers (render world, bounding spheres).
struct InNearShadowBox {
  bool operator()(const Vec3d& c, double r) const {
    return (c.cwiseAbs() - Vec3d::Constant(r)).maxCoeff() < 2.0 * kNearShadowHalf;
  }
};

// A bounding sphere (render world) against an eye frustum's four sides and its near plane.
struct InFrustum {
  const EyeView& eye;
  double near;
  bool operator()(const Vec3d& c, double r) const {
    const Frustum& f = eye.frustum;
    const double sides[4][3] = {
        {1, 0, -f.left}, {-1, 0, -f.right}, {0, 1, -f.down}, {0, -1, -f.up}};
    const Vec3d v = (eye.view * c.homogeneous()).head<3>();
    if (-v.z() < near - r) return false;
    for (const auto& n : sides)
      if ((n[0] * v.x() + n[1] * v.y() + n[2] * v.z()) / std::sqrt(1 + n[2] * n[2] + 0.0) < -r)
        return false;
    return true;
  }
};

// Unit shapes stretched onto the capsules and boxes of CCS (the arms, the panel).
struct ChestShapes {
  const Program& program;
  const Scene& scene;

  void capsule(const world::Capsule& c, const Vec3f& color) const {
    set_tint(program, color);
    const Eigen::Affine3d a = along(c.a.cast<float>(), c.b.cast<float>()).cast<double>();
    Mat4d m = a.matrix();
    m.topLeftCorner<3, 3>() *= Vec3d(c.radius, c.radius, (c.b - c.a).norm()).asDiagonal();
    set_model(program, scene.frame.chest * m);
    draw(scene.meshes.unit_cylinder, scene.triangles);
    for (const Vec3d& end : {c.a, c.b}) {
      Mat4d cap = translation(end);
      cap.topLeftCorner<3, 3>() *= c.radius;
      set_model(program, scene.frame.chest * cap);
      draw(scene.meshes.unit_sphere, scene.triangles);
    }
  }
  void box(const world::Box& b, const Vec3f& color) const {
    Mat4d m = Mat4d::Identity();
    m.topLeftCorner<3, 3>() = b.rotation * b.half.asDiagonal();
    m.topRightCorner<3, 1>() = b.center;
    set_model(program, scene.frame.chest * m);
    set_tint(program, color);
    draw(scene.meshes.unit_box, scene.triangles);
  }
};

FramePose pose_frame(const ViewState& state, const RenderSettings& settings, const Vec3d& chest,
                     const Mat4d& far_shadow_unit, GloveSkinning& gloves) {
  FramePose frame;
  frame.body_rotation = state.q.normalized().toRotationMatrix();
  frame.origin = state.r;
  frame.body = rigid(frame.body_rotation, state.r - frame.origin);
  frame.chest = frame.body * translation(chest);
  frame.hand_joints[0] = &state.left;
  frame.hand_joints[1] = &state.right;
  if (settings.hands)
    for (int h = 0; h < 2; ++h) {
      gloves.posed[h].q = *frame.hand_joints[h];
      world::forward_kinematics(gloves.hands[h], gloves.posed[h]);
      bone_matrices(gloves.hands[h], gloves.posed[h], gloves.bind[h], gloves.bones[h]);
    }
  const world::PanelParameters& panel = world::safer_hand_controller();
  frame.panel = world::panel_pose(panel, world::panel_coordinates(panel, state.panel));
  frame.sun = settings.sun.normalized();
  // The near shadow map: a 3 m box around the body, everything in it, from the sun.
  frame.near_shadow = sun_projection(frame.sun, Vec3d::Zero(), kNearShadowHalf, 20.0);
  frame.far_shadow = far_shadow_unit * translation(frame.origin);
  frame.plumes =
      thruster_levels(state.force.cast<float>(), state.torque.cast<float>(),
                      static_cast<float>(settings.thrust), static_cast<float>(settings.torque_max));
  return frame;
}

EyeView eye_view(const ViewState& state, const FramePose& frame, const RenderSettings& settings,
                 const Vec3d& eye_point, Eye which) {
  EyeView e;
  const Mat3d head = head_rotation(state.yaw, state.pitch, state.roll);
  e.pose = eye_pose(state.r, frame.body_rotation, eye_point, head, settings.ipd, which);
  e.frustum = eye_frustum(settings.fov, which);
  e.view = view_matrix(e.pose, frame.origin);
  e.view_projection = to_float(projection(e.frustum, settings.near) * e.view);
  e.pixels_per_radian = settings.height / (std::atan(e.frustum.down) + std::atan(e.frustum.up));
  e.viewport_x = which == Eye::left ? 0 : settings.width;
  return e;
}

// ---- The scene's parts, nearest first, so that llvmpipe's early depth test rejects what they
// hide (the renderer is fill-bound on a CPU).

void draw_gloves(const Scene& scene, const Program& skinned) {
  glUseProgram(skinned.id);
  glBindVertexArray(scene.meshes.skinned_vao);
  set_model(skinned, scene.frame.chest);
  for (int h = 0; h < 2; ++h) {
    glProgramUniformMatrix4fv(skinned.id, skinned.bones, 16, GL_FALSE,
                              scene.gloves.bones[h][0].data());
    draw(scene.meshes.glove[h], scene.triangles);
  }
}

// The suit's arms, to the gloves (cosmonaut.h).
void draw_arms(const ChestShapes& shapes) {
  for (int h = 0; h < 2; ++h) {
    const ArmPose arm = arm_pose(h == 1, shapes.scene.frame.hand_joints[h]->head<3>());
    shapes.capsule({arm.shoulder, arm.elbow, kUpperArmRadius}, kSuitColor);
    shapes.capsule({arm.elbow, arm.cuff, kForearmRadius}, kSuitColor);
  }
  set_tint(shapes.program, Vec3f(1, 1, 1));
}

// The hand controller at its readings.
void draw_panel(const ChestShapes& shapes) {
  const world::PanelPose& pose = shapes.scene.frame.panel;
  shapes.box(pose.box[world::kHousing], Vec3f(0.35, 0.36, 0.38));
  shapes.capsule(pose.capsule[world::kPwrLever], Vec3f(0.85, 0.15, 0.1));
  shapes.capsule(pose.capsule[world::kModeLever], Vec3f(0.15, 0.35, 0.85));
  shapes.box(pose.box[world::kRtrnCap], Vec3f(0.95, 0.8, 0.1));
  shapes.capsule(pose.capsule[world::kGrip], Vec3f(0.12, 0.12, 0.12));
  shapes.box(pose.box[world::kAahCap], Vec3f(0.1, 0.8, 0.2));
  set_tint(shapes.program, Vec3f(1, 1, 1));
}

// The station front to back, each visible part at the level of detail its projected size
// (px, at `pixels_per_radian` from `viewpoint`, WCS) asks for.
template <class Visible>
void draw_station(const Scene& scene, const Program& p, const Vec3d& viewpoint,
                  double pixels_per_radian, const Visible& visible) {
  StationLods& station = scene.station;
  const Vec3d& origin = scene.frame.origin;
  set_model(p, translation(-origin));
  const bool full = scene.detail == Detail::full;
  const int finest = full ? 0 : 1;
  for (std::size_t i = 0; i < station.order.size(); ++i)
    station.distance[i] = (station.parts[i].center - viewpoint).squaredNorm();
  std::sort(station.order.begin(), station.order.end(),
            [&](int a, int b) { return station.distance[a] < station.distance[b]; });
  for (const int index : station.order) {
    const StationPart& part = station.parts[index];
    const Vec3d c = part.center - origin;
    if (!visible(c, part.radius)) continue;
    const double distance = std::max((part.center - viewpoint).norm(), 1e-3);
    const double size = part.radius / distance * pixels_per_radian;  // projected radius, px
    // Light detail keeps the middle level for what is close and big in view.
    int lod = full ? (size > 400 ? 0 : size > 60 ? 1 : 2) : (size > 250 ? 1 : 2);
    lod = std::clamp(lod, finest, static_cast<int>(part.lods.size()) - 1);
    draw(part.lods[lod], scene.triangles);
  }
}

// Everything that casts or receives light, with program p (lit or depth) and its skinned
// twin.
template <class Visible>
void draw_scene(const Scene& scene, const Program& p, const Program& skinned,
                const Vec3d& viewpoint, double pixels_per_radian, const Visible& visible) {
  const RenderSettings& settings = scene.settings;
  if (settings.hands) draw_gloves(scene, skinned);
  glUseProgram(p.id);
  glBindVertexArray(scene.meshes.static_vao);
  const ChestShapes shapes{p, scene};
  if (settings.cosmonaut && settings.hands) draw_arms(shapes);
  if (settings.panel) draw_panel(shapes);
  if (settings.cosmonaut) {
    set_model(p, scene.frame.body);
    draw(scene.meshes.suit, scene.triangles);
  }
  if (!scene.station.parts.empty()) draw_station(scene, p, viewpoint, pixels_per_radian, visible);
}

// ---- The passes -----------------------------------------------------------------------------

// The near shadow map: the scene around the body, from the sun, into shadow_fbo[0].
void shadow_pass(const Scene& scene, const Programs& programs, const RenderTargets& targets,
                 int shadow_size, const Vec3d& body_position) {
  glBindFramebuffer(GL_FRAMEBUFFER, targets.shadow_fbo[0]);
  glViewport(0, 0, shadow_size, shadow_size);
  glDisable(GL_BLEND);
  glDepthMask(GL_TRUE);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glClearDepth(1.0);
  glClear(GL_DEPTH_BUFFER_BIT);
  const Mat4f clip = to_float(shadow_clip(scene.frame.near_shadow));
  for (const Program* p : {&programs.depth, &programs.depth_skinned})
    glProgramUniformMatrix4fv(p->id, p->view_projection, 1, GL_FALSE, clip.data());
  draw_scene(scene, programs.depth, programs.depth_skinned, body_position, 100.0,
             InNearShadowBox{});
}

// Clears the frame (reverse-Z: depth 0 is infinitely far) and gives the lit programs what
// both eyes share: the shadow maps, the sun and the zenith.
void begin_eyes(const FramePose& frame, Programs& programs, const RenderTargets& targets,
                int frame_width, int frame_height) {
  glBindFramebuffer(GL_FRAMEBUFFER, targets.frame_fbo);
  glViewport(0, 0, frame_width, frame_height);
  glClearColor(0, 0, 0, 1);
  glClearDepth(0.0);
  glDepthMask(GL_TRUE);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glDepthFunc(GL_GREATER);
  glBindTextureUnit(0, targets.shadow_map[0]);
  glBindTextureUnit(1, targets.shadow_map[1]);
  const Mat4f shadows[2] = {to_float(frame.near_shadow), to_float(frame.far_shadow)};
  const Vec3f sun_f = frame.sun.cast<float>();
  const Vec3f zenith_f(1, 0, 0);
  for (const Program* p : {&programs.lit, &programs.lit_skinned}) {
    glProgramUniformMatrix4fv(p->id, p->shadow, 2, GL_FALSE, shadows[0].data());
    glProgramUniform3fv(p->id, p->sun, 1, sun_f.data());
    glProgramUniform3fv(p->id, p->zenith, 1, zenith_f.data());
    glProgramUniform1i(p->id, p->mode, 0);
    glProgramUniform4f(p->id, p->tint, 1, 1, 1, 1);
  }
}

// One eye's opaque scene: the lit scene, then the Earth behind everything (a far depth: most
// of its hidden fragments fail early), then the markers, unlit.
void opaque_pass(const Scene& scene, const Programs& programs, const EyeView& eye,
                 const std::vector<Marker>& markers) {
  const RenderSettings& settings = scene.settings;
  const Vec3d& origin = scene.frame.origin;
  glViewport(eye.viewport_x, 0, settings.width, settings.height);
  const Vec3f eye_f = (eye.pose.position - origin).cast<float>();
  for (const Program* p : {&programs.lit, &programs.lit_skinned}) {
    glProgramUniformMatrix4fv(p->id, p->view_projection, 1, GL_FALSE, eye.view_projection.data());
    glProgramUniform3fv(p->id, p->eye, 1, eye_f.data());
  }
  draw_scene(scene, programs.lit, programs.lit_skinned, eye.pose.position, eye.pixels_per_radian,
             InFrustum{eye, settings.near});
  const Program& lit = programs.lit;
  if (settings.earth) {
    glUseProgram(lit.id);
    glBindVertexArray(scene.meshes.static_vao);
    glProgramUniform1i(lit.id, lit.mode, 2);
    set_model(lit, translation(-origin));
    draw(scene.meshes.earth, scene.triangles);
    glProgramUniform1i(lit.id, lit.mode, 0);
  }
  glUseProgram(lit.id);
  glBindVertexArray(scene.meshes.static_vao);
  glProgramUniform1i(lit.id, lit.mode, 1);
  for (const Marker& m : markers) {
    Mat4d t = translation(m.position - origin);
    t.topLeftCorner<3, 3>() *= m.radius;
    set_model(lit, t);
    glProgramUniform4f(lit.id, lit.tint, m.color.x(), m.color.y(), m.color.z(), 1);
    draw(scene.meshes.unit_sphere, scene.triangles);
  }
}

// One eye's thruster plumes, last: additive, tested against depth but not writing it. Leaves
// the lit program lit and untinted.
void plume_pass(const Scene& scene, const Program& lit) {
  if (scene.settings.cosmonaut) {
    glEnable(GL_BLEND);
    glBlendFunc(GL_ONE, GL_ONE);
    glDepthMask(GL_FALSE);
    glDisable(GL_CULL_FACE);
    const auto& thrusters = safer_thrusters();
    const std::array<float, 24>& plumes = scene.frame.plumes;
    for (int i = 0; i < 24; ++i) {
      if (plumes[i] <= 0.0f) continue;
      const Vec3d nozzle = thrusters[i].position.cast<double>();
      const Vec3d jet = thrusters[i].direction.cast<double>();
      const double length = 0.25 + 0.35 * plumes[i];
      // A cone with its apex at the nozzle, widening along the jet.
      const Eigen::Affine3d a =
          along((nozzle + jet * length).cast<float>(), nozzle.cast<float>()).cast<double>();
      Mat4d m = a.matrix();
      m.topLeftCorner<3, 3>() *= Vec3d(0.2 * length, 0.2 * length, length).asDiagonal();
      set_model(lit, scene.frame.body * m);
      const float level = 0.8f * plumes[i];
      glProgramUniform4f(lit.id, lit.tint, 0.55f * level, 0.7f * level, level, 1);
      draw(scene.meshes.plume, scene.triangles);
    }
    glEnable(GL_CULL_FACE);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
  }
  glProgramUniform1i(lit.id, lit.mode, 0);
  glProgramUniform4f(lit.id, lit.tint, 1, 1, 1, 1);
}

// The finished frame into `pixels`, and into the window if there is one.
void read_back(GlContext& context, const RenderTargets& targets, int frame_width, int frame_height,
               std::vector<std::uint8_t>& pixels) {
  glReadPixels(0, 0, frame_width, frame_height, GL_RGBA, GL_UNSIGNED_BYTE, pixels.data());
  context.present(targets.frame_fbo, frame_width, frame_height);
  check_gl("drawing a frame");  // cheap: glGetError does not wait for the GPU
}

}  // namespace

StereoRenderer::StereoRenderer(const RenderSettings& settings) : settings_(settings) {
  if (settings_.width < 1 || settings_.height < 1 || settings_.width > 8192 ||
      settings_.height > 8192)
    throw RenderError("width and height must be 1 to 8192 px per eye, not " +
                      std::to_string(settings_.width) + " x " + std::to_string(settings_.height));
  if (!(settings_.ipd >= 0.0 && settings_.ipd < 1.0))
    throw RenderError("ipd must be in [0, 1) m, not " + std::to_string(settings_.ipd));
  if (!(settings_.sun.norm() > 0.0)) throw RenderError("the sun direction is zero");
  WindowSpec window;
  window.width = frame_width();
  window.height = frame_height();
  window.display = settings_.window_display;
  window.title = "Lifeline: the trainee's view (left eye left)";
  gpu_ = std::make_unique<Gpu>(settings_, settings_.window ? &window : nullptr);
  Gpu& g = *gpu_;
  detail_ = settings_.detail != Detail::automatic ? settings_.detail
            : g.context.software()                ? Detail::light
                                                  : Detail::full;

  make_programs(g.programs);
  const bool full = detail_ == Detail::full;
  const int round = full ? 48 : 16;  // segments around round shapes
  upload_rigid_meshes(settings_, full, round, g.meshes, g.station);
  upload_gloves(round, g.meshes, g.gloves);
  g.eye_point = eye_point().cast<double>();
  g.chest = chest_origin().cast<double>();

  shadow_size_ = settings_.shadow_size > 0 ? std::max(256, settings_.shadow_size)
                 : g.context.software()    ? 1024
                                           : 2048;
  make_render_targets(frame_width(), frame_height(), shadow_size_, g.targets);
  glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
  glEnable(GL_CULL_FACE);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  for (Program* p : {&g.programs.lit, &g.programs.lit_skinned}) {
    glProgramUniform1i(p->id, p->shadow_near, 0);
    glProgramUniform1i(p->id, p->shadow_far, 1);
  }
  g.far_shadow_unit = draw_far_shadow_map(settings_.sun.normalized(), g.station, g.meshes,
                                          g.programs, g.targets, shadow_size_);
  check_gl("setting up the renderer");
  pixels_.assign(static_cast<std::size_t>(frame_width()) * frame_height() * 4, 0);
}

StereoRenderer::~StereoRenderer() {
  if (!gpu_) return;
  Gpu& g = *gpu_;
  try {
    g.context.make_current();
  } catch (const RenderError&) {
    return;
  }
  Programs& p = g.programs;
  for (Program* each : {&p.lit, &p.lit_skinned, &p.depth, &p.depth_skinned})
    glDeleteProgram(each->id);
  const Meshes& m = g.meshes;
  const GLuint vaos[] = {m.static_vao, m.skinned_vao};
  glDeleteVertexArrays(2, vaos);
  const GLuint buffers[] = {m.static_vbo, m.static_ibo, m.skinned_vbo, m.skinned_ibo};
  glDeleteBuffers(4, buffers);
  RenderTargets& t = g.targets;
  glDeleteFramebuffers(1, &t.frame_fbo);
  glDeleteFramebuffers(2, t.shadow_fbo);
  const GLuint renderbuffers[] = {t.frame_color, t.frame_depth};
  glDeleteRenderbuffers(2, renderbuffers);
  glDeleteTextures(2, t.shadow_map);
}

const GlContext& StereoRenderer::context() const {
  return gpu_->context;
}

void StereoRenderer::add_marker(const Vec3d& position, double radius, const Vec3f& color) {
  gpu_->markers.push_back({position, radius, color});
}

EyePose StereoRenderer::eye(const ViewState& s, Eye which) const {
  return eye_pose(s.r, s.q.normalized().toRotationMatrix(), gpu_->eye_point,
                  head_rotation(s.yaw, s.pitch, s.roll), settings_.ipd, which);
}

// The pass list: the near shadow map, each eye's opaque scene and plumes, the read-back.
const std::vector<std::uint8_t>& StereoRenderer::render(const ViewState& state) {
  Gpu& g = *gpu_;
  g.context.make_current();
  triangles_drawn_ = 0;
  const FramePose frame = pose_frame(state, settings_, g.chest, g.far_shadow_unit, g.gloves);
  const Scene scene{settings_, detail_, g.meshes, g.station, g.gloves, frame, triangles_drawn_};
  shadow_pass(scene, g.programs, g.targets, shadow_size_, state.r);
  begin_eyes(frame, g.programs, g.targets, frame_width(), frame_height());
  for (const Eye which : {Eye::left, Eye::right}) {
    const EyeView eye = eye_view(state, frame, settings_, g.eye_point, which);
    opaque_pass(scene, g.programs, eye, g.markers);
    plume_pass(scene, g.programs.lit);
  }
  read_back(g.context, g.targets, frame_width(), frame_height(), pixels_);
  return pixels_;
}

}  // namespace lifeline::stereo_render
