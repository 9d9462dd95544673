// The Earth under the station: a sphere in the WCS (x radial, so the Earth lies straight down in
// -x) coloured by a procedural, deterministic map of oceans, continents and polar ice.
#pragma once

#include "mesh.h"

namespace lifeline::stereo_render {

inline constexpr double kEarthRadius = 6371.0e3;   // m, mean radius
inline constexpr double kOrbitAltitude = 410.0e3;  // m, the station's altitude

// The Earth's centre in the WCS: (-(kEarthRadius + kOrbitAltitude), 0, 0).
Vec3f earth_center();

// A UV sphere of kEarthRadius about earth_center() with `segments` around (rounded up to a
// multiple of 4, so that a vertex lies straight under the station), per-vertex colours, in the
// WCS. Computed relative to the centre in double precision, stored as floats.
Mesh build_earth(int segments);

}  // namespace lifeline::stereo_render
