// Building blocks of the station's meshes that primitives.h lacks: surfaces of revolution with
// sharp profile edges, rings (flat and saddle-shaped), lattice trusses and masts, solar-cell
// grids, ribbed radiator panels and handrails. Each returns a mesh in its own frame, outward
// normals, counter-clockwise front faces.
#pragma once

#include <vector>

#include "mesh.h"

namespace lifeline::stereo_render {

// dst.append(src), or dst.append(transformed(src, pose)) without the temporary. Growth is
// geometric: BasicMesh::append reserves exactly, so thousands of small appends to one big mesh
// would copy it thousands of times.
void append_mesh(Mesh& dst, const Mesh& src);
void append_mesh(Mesh& dst, const Mesh& src, const Eigen::Affine3f& pose);

// Surface of revolution about +z through the profile points (r, z), from the z = 0 end to the
// far end. Each profile segment is a band with its own normal, so corners stay sharp; ends with
// r > 0 are capped. With `jitter` > 0 the bands are split every `row_length` along the profile
// and into `panels` around (a divisor of `segments`), each panel a slightly different shade of
// `color` (deterministic): the debris-shield blankets of a module.
Mesh lathe(const std::vector<Eigen::Vector2f>& profile, int segments, const Vec3f& color,
           float row_length = 0.0f, int panels = 1, float jitter = 0.0f);
// Truncated cone along +z: radius r0 at z = 0, r1 at z = length, capped.
Mesh frustum(float r0, float r1, float length, int segments, const Vec3f& color);
// Torus about +z in the plane z = 0: centre-line radius `major`, tube radius `minor`.
Mesh torus(float major, float minor, int major_segments, int minor_segments, const Vec3f& color);
// A berthing-port ring lying on the cylinder of `hull_radius` about z: the ring of
// `ring_radius` centred where the cylinder meets +x at z = 0, bent to the hull, its tube of
// `minor` half sunk in it (a flat ring would stand off the curved hull at its sides).
Mesh saddle_ring(float hull_radius, float ring_radius, float minor, int major_segments,
                 int minor_segments, const Vec3f& color);

// A straight member from a to b: a cylinder with `segments` sides or, with segments < 3, a
// square beam of the same width (cheap, for coarse levels).
Mesh strut(const Vec3f& a, const Vec3f& b, float radius, int segments, const Vec3f& color);
// A handrail along +z from 0 to `length` on standoffs rising from x = 0 to x = `height` (the
// rail's top); `segments` as for strut. Coarse ones (segments < 3) keep only the end standoffs.
Mesh handrail(float length, float height, int segments, const Vec3f& color);

// A lattice truss along +z from 0 to `length`, `width` (x) by `height` (y), centred on the z
// axis: four longerons of `radius`, a frame at every bay station and, if `braced`, zig-zag
// face diagonals and a cross diagonal in each frame (thinner members).
Mesh lattice_truss(float length, float width, float height, int bays, float radius, int segments,
                   bool braced, const Vec3f& color);
// A triangular lattice mast (a solar wing's FASTMast) along +z from 0 to `length`, `side`
// wide, built the same way.
Mesh lattice_mast(float length, float side, int bays, float radius, int segments, bool braced,
                  const Vec3f& color);

// A solar-array blanket: `width` across x (centred), `length` along +y from 0, `thickness` in
// z, both faces covered by `across` x `along` cells of `cell` colour framed by strips of
// `gap` in `frame` colour. With across or along < 1 it is a plain box of cell colour.
Mesh cell_grid(float width, float length, float thickness, int across, int along, float gap,
               const Vec3f& cell, const Vec3f& frame);
// A radiator panel laid out like cell_grid, with `ribs` flow tubes across x on each face.
Mesh ribbed_panel(float width, float length, float thickness, int ribs, float rib_radius,
                  int rib_segments, const Vec3f& color, const Vec3f& rib_color);

}  // namespace lifeline::stereo_render
