// FMI 2.0 variables are scalars, so a vector is declared one variable per member, named the
// same way by every component: a 3-vector prefix.x, .y, .z; a quaternion prefix.w, .x, .y, .z
// (the scalar first); a coordinate vector prefix[1] ... prefix[n] (1-based, as Modelica).
#pragma once

#include <string>

namespace lifeline::sdk {

inline constexpr const char* kXyz[] = {"x", "y", "z"};
inline constexpr const char* kWxyz[] = {"w", "x", "y", "z"};

// A quaternion's member i in the order w, x, y, z (Eigen stores x, y, z, w).
template <class Quaternion>
double& wxyz_part(Quaternion& q, int i) {
  return i == 0 ? q.w() : q.vec()[i - 1];
}

// "[1]" for i = 0: the name suffix of a coordinate vector's member i.
inline std::string index_suffix(int i) {
  return "[" + std::to_string(i + 1) + "]";
}

}  // namespace lifeline::sdk
