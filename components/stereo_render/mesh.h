// Triangle meshes as the renderer uploads them: interleaved float vertices with a colour per
// vertex (the procedural scene has no textures), 32-bit indices, counter-clockwise front faces
// seen from outside. Coordinates in metres, in the frame the mesh's owner says (WCS for the
// station and the Earth, LCS for the suit and jetpack, CCS for the gloves and the panel).
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

namespace lifeline::stereo_render {

using Vec3f = Eigen::Vector3f;
using Mat4f = Eigen::Matrix4f;

struct Vertex {
  float position[3];
  float normal[3];  // unit
  float color[3];   // linear RGB in [0, 1], the diffuse albedo
};

// A vertex of a skinned mesh (linear-blend skinning): up to four bones, weights summing to 1.
struct SkinnedVertex {
  float position[3];  // in the bind pose
  float normal[3];
  float color[3];
  std::uint8_t bones[4];  // indices into the skeleton's bone matrices
  float weights[4];
};

template <class V>
struct BasicMesh {
  std::vector<V> vertices;
  std::vector<std::uint32_t> indices;  // three per triangle

  std::size_t triangles() const { return indices.size() / 3; }
  // Appends another mesh of the same kind (indices shifted).
  void append(const BasicMesh& other) {
    const auto base = static_cast<std::uint32_t>(vertices.size());
    vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
    for (std::uint32_t i : other.indices) indices.push_back(base + i);
  }
};

using Mesh = BasicMesh<Vertex>;
using SkinnedMesh = BasicMesh<SkinnedVertex>;

// One part of a large model drawn at one of several levels of detail: lods[0] is the finest,
// each next one coarser; the renderer picks by the part's projected size and a cap.
struct LodPart {
  const char* name = "";
  Vec3f center = Vec3f::Zero();  // bounding sphere, in the mesh's frame
  float radius = 0.0f;
  std::vector<Mesh> lods;
};

}  // namespace lifeline::stereo_render
