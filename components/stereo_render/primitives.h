// Procedural building blocks for the scene's meshes: each returns a closed mesh of one colour,
// in its own frame, with `segments` around any round axis (the level of detail).
#pragma once

#include "mesh.h"

namespace lifeline::stereo_render {

// Box centred at the origin with the given half sizes.
Mesh box(const Vec3f& half, const Vec3f& color);
// Cylinder along +z from z = 0 to z = length, capped at both ends.
Mesh cylinder(float radius, float length, int segments, const Vec3f& color);
// Cone along +z: base of `radius` at z = 0, apex at z = length, base capped.
Mesh cone(float radius, float length, int segments, const Vec3f& color);
// UV sphere: `segments` around z, segments / 2 from pole to pole.
Mesh sphere(float radius, int segments, const Vec3f& color);
// Capsule along +z from z = 0 to z = length (the axis), hemispherical ends of `radius`.
Mesh capsule(float radius, float length, int segments, const Vec3f& color);

// Appends a flat disc of `radius` at height z, facing +z (up > 0) or -z, centred on the axis.
void disc(Mesh& m, float radius, float z, int segments, float up, const Vec3f& color);

// The mesh with every vertex mapped by the rigid (or uniformly scaled) transform `pose`.
Mesh transformed(Mesh mesh, const Eigen::Affine3f& pose);
// The pose that takes +z to the segment from a to b, origin at a (for cylinders, capsules).
Eigen::Affine3f along(const Vec3f& a, const Vec3f& b);

// Bounding sphere of a mesh's vertices (centre of the box, largest distance).
void bounding_sphere(const Mesh& mesh, Vec3f& center, float& radius);

}  // namespace lifeline::stereo_render
