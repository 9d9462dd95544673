// Procedural geometry of the International Space Station in the WCS (metres): the origin is the
// handrail on top of Harmony where the cosmonaut came loose, x radial (away from the Earth), y
// along-track (the flight direction), z cross-track (x × y, the port side). The pressurised
// modules run along y, the integrated truss along z above Destiny, the solar wings along ±y
// from the truss ends. Plain C++: the renderer uploads the meshes.
#pragma once

#include <cstddef>
#include <vector>

#include "mesh.h"

namespace lifeline::stereo_render {

// The station as named parts ("Harmony", "Destiny", "S1 truss", "Solar wing 2A", ...), each
// with three levels of detail (lods[0] finest, about 1 M triangles in all; lods[2] at most
// 40 k in all) and a bounding sphere that holds all of them.
std::vector<LodPart> build_station();

// Sum over the parts of lods[min(lod, size - 1)].triangles().
std::size_t triangle_count(const std::vector<LodPart>& parts, int lod);

}  // namespace lifeline::stereo_render
