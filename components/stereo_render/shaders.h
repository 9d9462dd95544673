// The renderer's GLSL, compiled once at set-up. One vertex stage serves every pass; SKINNED
// adds linear-blend skinning (the seed's skin modifier) for the gloves, and the depth-only
// program of the shadow maps reuses it with an empty fragment stage.
#pragma once

namespace lifeline::stereo_render::shaders {

inline constexpr const char* kVertex = R"(
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_color;
#ifdef SKINNED
layout(location = 3) in uvec4 a_bones;
layout(location = 4) in vec4 a_weights;
uniform mat4 u_bones[16];
#endif
uniform mat4 u_model;            // model -> render world (WCS axes, origin near the body)
uniform mat4 u_view_projection;  // render world -> clip
uniform mat4 u_shadow[2];        // render world -> shadow map [0, 1]^3: near, far
uniform float u_shadow_offset[2];  // m: about 1.5 texels of each map, along the normal
out vec3 v_world;
out vec3 v_normal;
out vec3 v_color;
out vec3 v_shadow0;
out vec3 v_shadow1;
void main() {
  vec4 p = vec4(a_position, 1.0);
  vec3 n = a_normal;
#ifdef SKINNED
  mat4 skin = a_weights.x * u_bones[a_bones.x] + a_weights.y * u_bones[a_bones.y] +
              a_weights.z * u_bones[a_bones.z] + a_weights.w * u_bones[a_bones.w];
  p = skin * p;
  n = mat3(skin) * n;
#endif
  vec4 w = u_model * p;
  v_world = w.xyz;
  v_normal = mat3(u_model) * n;
  v_color = a_color;
  // Looking the shadow up a little off the surface (normal offset) keeps a surface from
  // shadowing itself (acne) where a map's texels are coarse.
  vec3 un = normalize(v_normal);
  v_shadow0 = (u_shadow[0] * vec4(w.xyz + un * u_shadow_offset[0], 1.0)).xyz;
  v_shadow1 = (u_shadow[1] * vec4(w.xyz + un * u_shadow_offset[1], 1.0)).xyz;
  gl_Position = u_view_projection * w;
}
)";

inline constexpr const char* kFragment = R"(
in vec3 v_world;
in vec3 v_normal;
in vec3 v_color;
in vec3 v_shadow0;
in vec3 v_shadow1;
uniform int u_mode;        // 0 lit with shadows, 1 emissive, 2 the Earth (lit, no shadows)
uniform vec4 u_tint;       // multiplies the vertex colour; alpha for blended plumes
uniform vec3 u_sun;        // unit, toward the sun
uniform vec3 u_zenith;     // unit, away from the Earth: earthshine comes from -u_zenith
uniform vec3 u_eye;        // the eye, render world
uniform sampler2DShadow u_shadow_near;
uniform sampler2DShadow u_shadow_far;
out vec4 o_color;

bool inside(vec3 c) { return all(greaterThan(c, vec3(0.0))) && all(lessThan(c, vec3(1.0))); }

float sunlit() {
  // The hardware compare does 2x2 PCF.
  if (inside(v_shadow0)) return texture(u_shadow_near, vec3(v_shadow0.xy, v_shadow0.z - 0.0005));
  if (inside(v_shadow1)) return texture(u_shadow_far, vec3(v_shadow1.xy, v_shadow1.z - 0.0005));
  return 1.0;
}

void main() {
  vec3 albedo = v_color * u_tint.rgb;
  if (u_mode == 1) {
    o_color = vec4(albedo, u_tint.a);
    return;
  }
  vec3 n = normalize(v_normal);
  if (!gl_FrontFacing) n = -n;
  float ndl = max(dot(n, u_sun), 0.0);
  vec3 c;
  if (u_mode == 2) {
    c = albedo * (ndl + 0.015);
  } else {
    float lit = ndl > 0.0 ? ndl * sunlit() : 0.0;
    float earthshine = 0.22 * max(dot(n, -u_zenith), 0.0) + 0.05;  // and a little fill
    vec3 h = normalize(u_sun + normalize(u_eye - v_world));
    float specular = lit > 0.0 ? 0.2 * pow(max(dot(n, h), 0.0), 32.0) : 0.0;
    c = albedo * (lit + earthshine) + vec3(specular);
  }
  o_color = vec4(pow(clamp(c, 0.0, 1.0), vec3(1.0 / 2.2)), 1.0);
}
)";

inline constexpr const char* kDepthFragment = R"(
void main() {}
)";

}  // namespace lifeline::stereo_render::shaders
