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

}  // namespace

struct StereoRenderer::Gpu {
  GlContext context;
  Program lit, lit_skinned, depth, depth_skinned;
  GLuint static_vao = 0, static_vbo = 0, static_ibo = 0;
  GLuint skinned_vao = 0, skinned_vbo = 0, skinned_ibo = 0;
  GLuint frame_fbo = 0, frame_color = 0, frame_depth = 0;
  GLuint shadow_fbo[2] = {0, 0}, shadow_map[2] = {0, 0};

  std::vector<StationPart> station;
  std::vector<int> order;        // station parts, nearest first
  std::vector<double> distance;  // squared, per part, this pass
  Range earth, suit, unit_box, unit_cylinder, unit_sphere, plume, glove[2];
  struct Marker {
    Vec3d position;
    double radius;
    Vec3f color;
  };
  std::vector<Marker> markers;

  world::HandModel hands[2] = {world::make_hand(world::Side::left),
                               world::make_hand(world::Side::right)};
  world::HandKinematics posed[2], bind[2];
  BoneMatrices bones[2];
  Vec3d eye_point, chest;      // LCS
  Mat4d far_shadow_unit;       // WCS -> far shadow map (static: the station does not move)
  Vec3d near_shadow_origin{};  // render origin the near map was made for

  explicit Gpu(const RenderSettings& s, const WindowSpec* window) : context(s.platform, window) {}
};

namespace {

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

  g.lit.id = program("", shaders::kFragment, "lit");
  g.lit_skinned.id = program("#define SKINNED 1\n", shaders::kFragment, "skinned lit");
  g.depth.id = program("", shaders::kDepthFragment, "shadow depth");
  g.depth_skinned.id = program("#define SKINNED 1\n", shaders::kDepthFragment, "skinned depth");
  for (Program* p : {&g.lit, &g.lit_skinned, &g.depth, &g.depth_skinned}) p->locate();

  // Every mesh, once.
  std::vector<Vertex> vertices;
  std::vector<std::uint32_t> indices;
  const bool full = detail_ == Detail::full;
  const int round = full ? 48 : 16;  // segments around round shapes
  const Vec3f white(1, 1, 1);
  g.unit_box = stage(vertices, indices, box(Vec3f::Ones(), white));
  g.unit_cylinder = stage(vertices, indices, cylinder(1, 1, round, white));
  g.unit_sphere = stage(vertices, indices, sphere(1, round, white));
  {
    // The plume: a cone whose glow fades from the nozzle (the apex, z = 1) to nothing at its
    // open end, so that additive blending draws a soft jet rather than a solid disc.
    Mesh plume = cone(1, 1, 16, white);
    for (Vertex& v : plume.vertices)
      for (float& c : v.color) c = v.position[2] * v.position[2];
    g.plume = stage(vertices, indices, plume);
  }
  if (settings_.earth) g.earth = stage(vertices, indices, build_earth(full ? 256 : 64));
  if (settings_.cosmonaut) g.suit = stage(vertices, indices, build_suit_and_jetpack(round));
  if (settings_.station)
    for (const LodPart& part : build_station()) {
      StationPart p{part.center.cast<double>(), part.radius, {}};
      for (const Mesh& lod : part.lods) p.lods.push_back(stage(vertices, indices, lod));
      g.station.push_back(std::move(p));
    }
  upload(g.static_vao, g.static_vbo, g.static_ibo, vertices, indices, false);
  g.distance.assign(g.station.size(), 0.0);
  for (std::size_t i = 0; i < g.station.size(); ++i) g.order.push_back(static_cast<int>(i));

  std::vector<SkinnedVertex> skinned;
  std::vector<std::uint32_t> skinned_indices;
  for (int h = 0; h < 2; ++h) {
    const Glove glove = make_glove(h == 0 ? world::Side::left : world::Side::right, round);
    g.glove[h] = stage(skinned, skinned_indices, glove.mesh);
    g.bind[h] = glove.bind;
  }
  upload(g.skinned_vao, g.skinned_vbo, g.skinned_ibo, skinned, skinned_indices, true);
  g.eye_point = eye_point().cast<double>();
  g.chest = chest_origin().cast<double>();

  // The frame: both eyes side by side in one colour buffer, a float depth for reverse-Z.
  glCreateFramebuffers(1, &g.frame_fbo);
  glCreateRenderbuffers(1, &g.frame_color);
  glCreateRenderbuffers(1, &g.frame_depth);
  glNamedRenderbufferStorage(g.frame_color, GL_RGBA8, frame_width(), frame_height());
  glNamedRenderbufferStorage(g.frame_depth, GL_DEPTH_COMPONENT32F, frame_width(), frame_height());
  glNamedFramebufferRenderbuffer(g.frame_fbo, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, g.frame_color);
  glNamedFramebufferRenderbuffer(g.frame_fbo, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, g.frame_depth);
  if (glCheckNamedFramebufferStatus(g.frame_fbo, GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw RenderError("the stereo framebuffer is incomplete at " + std::to_string(frame_width()) +
                      " x " + std::to_string(frame_height()));

  shadow_size_ = settings_.shadow_size > 0 ? std::max(256, settings_.shadow_size)
                 : g.context.software()    ? 1024
                                           : 2048;
  const int shadow_size = shadow_size_;
  for (int i = 0; i < 2; ++i) {
    glCreateTextures(GL_TEXTURE_2D, 1, &g.shadow_map[i]);
    glTextureStorage2D(g.shadow_map[i], 1, GL_DEPTH_COMPONENT32F, shadow_size, shadow_size);
    glTextureParameteri(g.shadow_map[i], GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTextureParameteri(g.shadow_map[i], GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTextureParameteri(g.shadow_map[i], GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTextureParameteri(g.shadow_map[i], GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTextureParameteri(g.shadow_map[i], GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
    glTextureParameteri(g.shadow_map[i], GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
    glCreateFramebuffers(1, &g.shadow_fbo[i]);
    glNamedFramebufferTexture(g.shadow_fbo[i], GL_DEPTH_ATTACHMENT, g.shadow_map[i], 0);
    glNamedFramebufferDrawBuffer(g.shadow_fbo[i], GL_NONE);
    if (glCheckNamedFramebufferStatus(g.shadow_fbo[i], GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw RenderError("a shadow framebuffer is incomplete");
  }
  glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
  glEnable(GL_CULL_FACE);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  for (Program* p : {&g.lit, &g.lit_skinned}) {
    glProgramUniform1i(p->id, p->shadow_near, 0);
    glProgramUniform1i(p->id, p->shadow_far, 1);
  }

  // The far shadow map holds the station alone, seen from the sun: neither moves, so it is
  // drawn once here. (The cosmonaut's own shadows come from the near map.)
  const Vec3d sun = settings_.sun.normalized();
  Vec3d lo = Vec3d::Constant(1e30), hi = Vec3d::Constant(-1e30);
  for (const StationPart& p : g.station) {
    lo = lo.cwiseMin(p.center - Vec3d::Constant(p.radius));
    hi = hi.cwiseMax(p.center + Vec3d::Constant(p.radius));
  }
  const Vec3d centre = g.station.empty() ? Vec3d::Zero() : Vec3d(0.5 * (lo + hi));
  const double extent = g.station.empty() ? 1.0 : 0.5 * (hi - lo).norm();
  g.far_shadow_unit = sun_projection(sun, centre, extent, extent);
  const float offsets[2] = {static_cast<float>(1.5 * 2 * kNearShadowHalf / shadow_size),
                            static_cast<float>(1.5 * 2 * extent / shadow_size)};
  for (Program* p : {&g.lit, &g.lit_skinned})
    glProgramUniform1fv(p->id, p->shadow_offset, 2, offsets);
  glBindFramebuffer(GL_FRAMEBUFFER, g.shadow_fbo[1]);
  glViewport(0, 0, shadow_size, shadow_size);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glClearDepth(1.0);
  glClear(GL_DEPTH_BUFFER_BIT);
  glUseProgram(g.depth.id);
  glBindVertexArray(g.static_vao);
  const Mat4f far_clip = to_float(shadow_clip(g.far_shadow_unit));
  glProgramUniformMatrix4fv(g.depth.id, g.depth.view_projection, 1, GL_FALSE, far_clip.data());
  set_model(g.depth, Mat4d::Identity());
  std::size_t ignored = 0;
  for (const StationPart& p : g.station)
    draw(p.lods[std::min<std::size_t>(1, p.lods.size() - 1)], ignored);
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
  for (Program* p : {&g.lit, &g.lit_skinned, &g.depth, &g.depth_skinned}) glDeleteProgram(p->id);
  const GLuint vaos[] = {g.static_vao, g.skinned_vao};
  glDeleteVertexArrays(2, vaos);
  const GLuint buffers[] = {g.static_vbo, g.static_ibo, g.skinned_vbo, g.skinned_ibo};
  glDeleteBuffers(4, buffers);
  glDeleteFramebuffers(1, &g.frame_fbo);
  glDeleteFramebuffers(2, g.shadow_fbo);
  const GLuint renderbuffers[] = {g.frame_color, g.frame_depth};
  glDeleteRenderbuffers(2, renderbuffers);
  glDeleteTextures(2, g.shadow_map);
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

const std::vector<std::uint8_t>& StereoRenderer::render(const ViewState& s) {
  Gpu& g = *gpu_;
  g.context.make_current();
  triangles_drawn_ = 0;
  const Mat3d R = s.q.normalized().toRotationMatrix();
  const Vec3d origin = s.r;  // render-world origin: float coordinates stay small near the body
  const Mat4d body = rigid(R, s.r - origin);
  const Mat4d ccs = body * translation(g.chest);
  const Vec3d sun = settings_.sun.normalized();
  const Vec3f sun_f = sun.cast<float>();
  const Vec3f zenith_f(1, 0, 0);

  // Poses of the moving parts.
  const world::JointVector* hand_q[2] = {&s.left, &s.right};
  if (settings_.hands)
    for (int h = 0; h < 2; ++h) {
      g.posed[h].q = *hand_q[h];
      world::forward_kinematics(g.hands[h], g.posed[h]);
      bone_matrices(g.hands[h], g.posed[h], g.bind[h], g.bones[h]);
    }
  const world::PanelParameters& panel = world::safer_hand_controller();
  const world::PanelPose pose = world::panel_pose(panel, world::panel_coordinates(panel, s.panel));

  // Draws everything that casts or receives light, with program p (lit or depth).
  auto scene = [&](const Program& p, const Program& skinned, const Vec3d& eye,
                   double pixels_per_radian, const auto& visible) {
    // Nearest first, so that llvmpipe's early depth test rejects what they hide (the
    // renderer is fill-bound on a CPU).
    if (settings_.hands) {
      glUseProgram(skinned.id);
      glBindVertexArray(g.skinned_vao);
      set_model(skinned, ccs);
      for (int h = 0; h < 2; ++h) {
        glProgramUniformMatrix4fv(skinned.id, skinned.bones, 16, GL_FALSE, g.bones[h][0].data());
        draw(g.glove[h], triangles_drawn_);
      }
    }
    glUseProgram(p.id);
    glBindVertexArray(g.static_vao);
    auto capsule_shape = [&](const world::Capsule& c, const Vec3f& color) {
      if (p.tint >= 0) glProgramUniform4f(p.id, p.tint, color.x(), color.y(), color.z(), 1);
      const Eigen::Affine3d a = along(c.a.cast<float>(), c.b.cast<float>()).cast<double>();
      Mat4d m = a.matrix();
      m.topLeftCorner<3, 3>() *= Vec3d(c.radius, c.radius, (c.b - c.a).norm()).asDiagonal();
      set_model(p, ccs * m);
      draw(g.unit_cylinder, triangles_drawn_);
      for (const Vec3d& end : {c.a, c.b}) {
        Mat4d s4 = translation(end);
        s4.topLeftCorner<3, 3>() *= c.radius;
        set_model(p, ccs * s4);
        draw(g.unit_sphere, triangles_drawn_);
      }
    };
    if (settings_.cosmonaut && settings_.hands) {
      // The suit's arms, to the gloves (cosmonaut.h).
      for (int h = 0; h < 2; ++h) {
        const ArmPose arm = arm_pose(h == 1, hand_q[h]->head<3>());
        capsule_shape({arm.shoulder, arm.elbow, kUpperArmRadius}, kSuitColor);
        capsule_shape({arm.elbow, arm.cuff, kForearmRadius}, kSuitColor);
      }
      if (p.tint >= 0) glProgramUniform4f(p.id, p.tint, 1, 1, 1, 1);
    }
    if (settings_.panel) {
      auto box_shape = [&](const world::Box& b, const Vec3f& color) {
        Mat4d m = Mat4d::Identity();
        m.topLeftCorner<3, 3>() = b.rotation * b.half.asDiagonal();
        m.topRightCorner<3, 1>() = b.center;
        set_model(p, ccs * m);
        if (p.tint >= 0) glProgramUniform4f(p.id, p.tint, color.x(), color.y(), color.z(), 1);
        draw(g.unit_box, triangles_drawn_);
      };
      box_shape(pose.box[world::kHousing], Vec3f(0.35, 0.36, 0.38));
      capsule_shape(pose.capsule[world::kPwrLever], Vec3f(0.85, 0.15, 0.1));
      capsule_shape(pose.capsule[world::kModeLever], Vec3f(0.15, 0.35, 0.85));
      box_shape(pose.box[world::kRtrnCap], Vec3f(0.95, 0.8, 0.1));
      capsule_shape(pose.capsule[world::kGrip], Vec3f(0.12, 0.12, 0.12));
      box_shape(pose.box[world::kAahCap], Vec3f(0.1, 0.8, 0.2));
      if (p.tint >= 0) glProgramUniform4f(p.id, p.tint, 1, 1, 1, 1);
    }
    if (settings_.cosmonaut) {
      set_model(p, body);
      draw(g.suit, triangles_drawn_);
    }
    if (!g.station.empty()) {
      set_model(p, translation(-origin));
      const bool full = detail_ == Detail::full;
      const int finest = full ? 0 : 1;
      // Front to back (the order vector is sized at set-up; sorting it allocates nothing).
      for (std::size_t i = 0; i < g.order.size(); ++i)
        g.distance[i] = (g.station[i].center - eye).squaredNorm();
      std::sort(g.order.begin(), g.order.end(),
                [&](int a, int b) { return g.distance[a] < g.distance[b]; });
      for (const int index : g.order) {
        const StationPart& part = g.station[index];
        const Vec3d c = part.center - origin;
        if (!visible(c, part.radius)) continue;
        const double distance = std::max((part.center - eye).norm(), 1e-3);
        const double size = part.radius / distance * pixels_per_radian;  // projected radius, px
        // Light detail keeps the middle level for what is close and big in view.
        int lod = full ? (size > 400 ? 0 : size > 60 ? 1 : 2) : (size > 250 ? 1 : 2);
        lod = std::clamp(lod, finest, static_cast<int>(part.lods.size()) - 1);
        draw(part.lods[lod], triangles_drawn_);
      }
    }
  };

  // The near shadow map: a 3 m box around the body, everything in it, from the sun.
  const Mat4d near_unit = sun_projection(sun, Vec3d::Zero(), kNearShadowHalf, 20.0);
  const Mat4d far_unit = g.far_shadow_unit * translation(origin);  // render world -> far map
  {
    const int shadow_size = shadow_size_;
    glBindFramebuffer(GL_FRAMEBUFFER, g.shadow_fbo[0]);
    glViewport(0, 0, shadow_size, shadow_size);
    glDisable(GL_BLEND);
    glDepthMask(GL_TRUE);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glClearDepth(1.0);
    glClear(GL_DEPTH_BUFFER_BIT);
    const Mat4f clip = to_float(shadow_clip(near_unit));
    for (const Program* p : {&g.depth, &g.depth_skinned})
      glProgramUniformMatrix4fv(p->id, p->view_projection, 1, GL_FALSE, clip.data());
    auto near_box = [&](const Vec3d& c, double r) {
      return (c.cwiseAbs() - Vec3d::Constant(r)).maxCoeff() < 2.0 * kNearShadowHalf;
    };
    scene(g.depth, g.depth_skinned, s.r, 100.0, near_box);
  }

  // Both eyes.
  glBindFramebuffer(GL_FRAMEBUFFER, g.frame_fbo);
  glViewport(0, 0, frame_width(), frame_height());
  glClearColor(0, 0, 0, 1);
  glClearDepth(0.0);  // reverse-Z: 0 is infinitely far
  glDepthMask(GL_TRUE);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glDepthFunc(GL_GREATER);
  glBindTextureUnit(0, g.shadow_map[0]);
  glBindTextureUnit(1, g.shadow_map[1]);
  const Mat4f shadows[2] = {to_float(near_unit), to_float(far_unit)};
  for (const Program* p : {&g.lit, &g.lit_skinned}) {
    glProgramUniformMatrix4fv(p->id, p->shadow, 2, GL_FALSE, shadows[0].data());
    glProgramUniform3fv(p->id, p->sun, 1, sun_f.data());
    glProgramUniform3fv(p->id, p->zenith, 1, zenith_f.data());
    glProgramUniform1i(p->id, p->mode, 0);
    glProgramUniform4f(p->id, p->tint, 1, 1, 1, 1);
  }
  const Mat3d head = head_rotation(s.yaw, s.pitch, s.roll);
  const std::array<float, 24> plumes = thruster_levels(
      s.force.cast<float>(), s.torque.cast<float>(), static_cast<float>(settings_.thrust),
      static_cast<float>(settings_.torque_max));
  for (const Eye which : {Eye::left, Eye::right}) {
    const EyePose e = eye_pose(s.r, R, g.eye_point, head, settings_.ipd, which);
    const Frustum f = eye_frustum(settings_.fov, which);
    const Mat4d view = view_matrix(e, origin);
    const Mat4f view_projection = to_float(projection(f, settings_.near) * view);
    const int x0 = which == Eye::left ? 0 : settings_.width;
    glViewport(x0, 0, settings_.width, settings_.height);
    const Vec3f eye_f = (e.position - origin).cast<float>();
    for (const Program* p : {&g.lit, &g.lit_skinned}) {
      glProgramUniformMatrix4fv(p->id, p->view_projection, 1, GL_FALSE, view_projection.data());
      glProgramUniform3fv(p->id, p->eye, 1, eye_f.data());
    }
    // A bounding sphere (render world) against the frustum's four sides and the near plane.
    const double sides[4][3] = {
        {1, 0, -f.left}, {-1, 0, -f.right}, {0, 1, -f.down}, {0, -1, -f.up}};
    auto in_frustum = [&](const Vec3d& c, double r) {
      const Vec3d v = (view * c.homogeneous()).head<3>();
      if (-v.z() < settings_.near - r) return false;
      for (const auto& n : sides)
        if ((n[0] * v.x() + n[1] * v.y() + n[2] * v.z()) / std::sqrt(1 + n[2] * n[2] + 0.0) < -r)
          return false;
      return true;
    };
    const double pixels_per_radian = settings_.height / (std::atan(f.down) + std::atan(f.up));
    scene(g.lit, g.lit_skinned, e.position, pixels_per_radian, in_frustum);
    // The Earth behind everything (a far depth: most of its hidden fragments fail early).
    if (settings_.earth) {
      glUseProgram(g.lit.id);
      glBindVertexArray(g.static_vao);
      glProgramUniform1i(g.lit.id, g.lit.mode, 2);
      set_model(g.lit, translation(-origin));
      draw(g.earth, triangles_drawn_);
      glProgramUniform1i(g.lit.id, g.lit.mode, 0);
    }

    glUseProgram(g.lit.id);
    glBindVertexArray(g.static_vao);
    glProgramUniform1i(g.lit.id, g.lit.mode, 1);
    for (const Gpu::Marker& m : g.markers) {
      Mat4d t = translation(m.position - origin);
      t.topLeftCorner<3, 3>() *= m.radius;
      set_model(g.lit, t);
      glProgramUniform4f(g.lit.id, g.lit.tint, m.color.x(), m.color.y(), m.color.z(), 1);
      draw(g.unit_sphere, triangles_drawn_);
    }
    // Plumes last: additive, tested against depth but not writing it.
    if (settings_.cosmonaut) {
      glEnable(GL_BLEND);
      glBlendFunc(GL_ONE, GL_ONE);
      glDepthMask(GL_FALSE);
      glDisable(GL_CULL_FACE);
      const auto& thrusters = safer_thrusters();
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
        set_model(g.lit, body * m);
        const float level = 0.8f * plumes[i];
        glProgramUniform4f(g.lit.id, g.lit.tint, 0.55f * level, 0.7f * level, level, 1);
        draw(g.plume, triangles_drawn_);
      }
      glEnable(GL_CULL_FACE);
      glDepthMask(GL_TRUE);
      glDisable(GL_BLEND);
    }
    glProgramUniform1i(g.lit.id, g.lit.mode, 0);
    glProgramUniform4f(g.lit.id, g.lit.tint, 1, 1, 1, 1);
  }
  glReadPixels(0, 0, frame_width(), frame_height(), GL_RGBA, GL_UNSIGNED_BYTE, pixels_.data());
  g.context.present(g.frame_fbo, frame_width(), frame_height());
  check_gl("drawing a frame");  // cheap: glGetError does not wait for the GPU
  return pixels_;
}

}  // namespace lifeline::stereo_render
