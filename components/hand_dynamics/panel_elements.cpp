#include "panel_elements.h"

namespace lifeline::hand_dynamics {
namespace {

bool is_button(int i) {
  return i == world::kRtrn || i == world::kAah;
}

}  // namespace

PanelVector panel_forces(const PanelParameters& p, const PanelVector& q, const PanelVector& qd) {
  PanelVector f;
  for (int i = 0; i < world::kPanelCoordinates; ++i) {
    const ElementParameters& e = p.elements[i];
    double spring;
    if (e.detent)  // toward a point 20 % past the nearer stop: held there, snaps over centre
      spring = -e.stiffness * (q[i] - 1.2 * (q[i] >= 0.0 ? e.upper : e.lower));
    else if (is_button(i))
      spring = -(e.preload + e.stiffness * q[i]);
    else
      spring = -e.stiffness * q[i];
    f[i] = spring - e.damping * qd[i];
  }
  return f;
}

PanelVector panel_stiffness(const PanelParameters& p, const PanelVector& /*q*/) {
  PanelVector k;
  for (int i = 0; i < world::kPanelCoordinates; ++i) k[i] = p.elements[i].stiffness;
  return k;
}

}  // namespace lifeline::hand_dynamics
