#include "world/hand.h"

namespace lifeline::world {
namespace {

// Sources and estimates.
// - Segment lengths: fractions of hand length (Buchholz, Armstrong and Goldstein, Ergonomics
//   35(3), 1992, 261-273) for a hand length of 0.19 m (about a 50th-percentile male):
//   thumb 0.251, 0.196, 0.158; index 0.245, 0.143, 0.097; middle 0.266, 0.170, 0.108; ring
//   0.244, 0.165, 0.107; little 0.204, 0.117, 0.093. The thumb's three are the metacarpal and
//   its two phalanges (CMC, MCP, IP joints); the fingers' are the phalanges (MCP, PIP, DIP).
// - Radii: bare finger radii (7-11 mm) plus 4 mm of pressurised glove (bladder, restraint,
//   thermal-micrometeoroid layers): an estimate.
// - Masses: bare tissue as a cylinder of the bare radius at 1100 kg/m^3, plus a glove shell of
//   1.5 kg/m^2 over the gloved cylinder, plus 2 g for each fingertip cap: estimates. That puts a
//   distal phalanx near 7-8 g and about 1e-6 kg m^2 about its joint, and a hand near 0.78 kg.
// - Palm: a bare hand is about 0.6 % of body mass (Dempster 1955, via Winter, Biomechanics and
//   Motor Control of Human Movement): 0.48 kg at 80 kg, of which about 0.1 kg are fingers; plus
//   0.2 kg of glove palm, back and restraint that move with the hand (estimate). Box 95 x 95 x
//   45 mm gloved (bare hand breadth about 87 mm).
// - Limits: bare active ranges (MCP -20..90 deg, PIP 0..100, DIP 0..80, thumb CMC flexion
//   -20..50, MCP 0..60, IP -10..80; AAOS) narrowed about 10-20 % for a pressurised glove
//   (estimate).
// - Wrist armature 1e-4 kg m^2, about 5 % of the palm's inertia about the wrist. At the gimbal
//   lock the motion theta_dot = -+psi_dot moves no mass, so its inertia is 2 armature and its
//   damping 2 kd: the explicit PD step (7) stays stable while dt kd / armature < 2, for wrist
//   gains kd up to about 0.2 N m s/rad at dt = 1 ms.
constexpr double kMcpLower = -0.35, kMcpUpper = 1.40;
constexpr double kPipLower = 0.0, kPipUpper = 1.57;
constexpr double kDipLower = 0.0, kDipUpper = 1.22;

const HandParameters kEvaGloveHand{
    .palm_length = 0.095,
    .palm_width = 0.095,
    .palm_thickness = 0.045,
    .palm_mass = 0.58,
    .palm_com = Vec3(0.048, 0.0, 0.0),
    .wrist_armature = 1e-4,
    .fingers = {{
        {"thumb",
         Vec3(0.020, -0.022, 0.012),
         -0.60,
         -1.00,
         {{{"thumb_metacarpal", 0.0477, 0.0150, 0.0267, -0.30, 0.75},
           {"thumb_proximal", 0.0372, 0.0135, 0.0164, 0.0, 0.90},
           {"thumb_distal", 0.0300, 0.0125, 0.0130, -0.15, 1.20}}}},
        {"index",
         Vec3(0.092, -0.033, 0.0),
         -0.06,
         0.0,
         {{{"index_proximal", 0.0466, 0.0135, 0.0204, kMcpLower, kMcpUpper},
           {"index_middle", 0.0272, 0.0125, 0.0100, kPipLower, kPipUpper},
           {"index_distal", 0.0184, 0.0115, 0.0076, kDipLower, kDipUpper}}}},
        {"middle",
         Vec3(0.095, -0.011, 0.0),
         0.0,
         0.0,
         {{{"middle_proximal", 0.0505, 0.0135, 0.0222, kMcpLower, kMcpUpper},
           {"middle_middle", 0.0323, 0.0125, 0.0119, kPipLower, kPipUpper},
           {"middle_distal", 0.0205, 0.0115, 0.0082, kDipLower, kDipUpper}}}},
        {"ring",
         Vec3(0.090, 0.011, 0.0),
         0.06,
         0.0,
         {{{"ring_proximal", 0.0464, 0.0130, 0.0187, kMcpLower, kMcpUpper},
           {"ring_middle", 0.0314, 0.0120, 0.0105, kPipLower, kPipUpper},
           {"ring_distal", 0.0203, 0.0110, 0.0076, kDipLower, kDipUpper}}}},
        {"little",
         Vec3(0.083, 0.031, 0.0),
         0.14,
         0.0,
         {{{"little_proximal", 0.0388, 0.0120, 0.0130, kMcpLower, kMcpUpper},
           {"little_middle", 0.0222, 0.0110, 0.0061, kPipLower, kPipUpper},
           {"little_distal", 0.0177, 0.0105, 0.0063, kDipLower, kDipUpper}}}},
    }},
};

// The mirror in the x-z plane, M = diag(1, -1, 1). A mirrored body keeps a right-handed frame
// by mirroring its local coordinates too: points p -> M p, frame rotations R -> M R M, inertia
// I -> M I M, and a rotation by alpha about a maps to a rotation by alpha about -M a (an axial
// vector), so a bend keeps its sign.
const Mat3 kMirror = Vec3(1.0, -1.0, 1.0).asDiagonal();

// The base chain's coordinates: r_h in CCS, then the paper's angles.
constexpr const char* kBaseNames[kBaseDof] = {"r_h.x", "r_h.y", "r_h.z", "theta", "phi", "psi"};
constexpr const char* kBaseMeanings[kBaseDof] = {"r_h.x in CCS",  "r_h.y in CCS", "r_h.z in CCS",
                                                 "theta about z", "phi about x",  "psi about y"};

Body base_joint(const char* name, int parent, JointType joint, const Vec3& axis, double armature) {
  Body b;
  b.name = name;
  b.parent = parent;
  b.joint = joint;
  b.axis = axis;
  b.armature = armature;
  return b;
}

Mat3 cylinder_inertia(double mass, double radius, double length) {
  const double transverse = mass * (3.0 * radius * radius + length * length) / 12.0;
  return Vec3(0.5 * mass * radius * radius, transverse, transverse).asDiagonal();
}

Mat3 box_inertia(double mass, double lx, double ly, double lz) {
  return (mass / 12.0 * Vec3(ly * ly + lz * lz, lx * lx + lz * lz, lx * lx + ly * ly)).asDiagonal();
}

}  // namespace

const HandParameters& eva_glove_hand() {
  return kEvaGloveHand;
}

HandModel build_hand(const HandParameters& p, Side side) {
  const bool left = side == Side::left;
  // Right-hand numbers to this side's: positions, rotations, inertias and axes.
  const auto point = [&](const Vec3& v) -> Vec3 { return left ? Vec3(kMirror * v) : v; };
  const auto frame = [&](const Mat3& r) -> Mat3 { return left ? Mat3(kMirror * r * kMirror) : r; };
  const auto axis = [&](const Vec3& a) -> Vec3 { return left ? Vec3(-(kMirror * a)) : a; };

  std::array<Body, kDof> bodies;
  // The base chain is the same for both hands: its coordinates are r_h in CCS and the angles
  // of the paper, whichever hand.
  bodies[0] = base_joint(kBaseNames[0], kTorso, JointType::prismatic, Vec3::UnitX(), 0.0);
  bodies[1] = base_joint(kBaseNames[1], 0, JointType::prismatic, Vec3::UnitY(), 0.0);
  bodies[2] = base_joint(kBaseNames[2], 1, JointType::prismatic, Vec3::UnitZ(), 0.0);
  bodies[3] = base_joint(kBaseNames[3], 2, JointType::revolute, Vec3::UnitZ(), p.wrist_armature);
  bodies[4] = base_joint(kBaseNames[4], 3, JointType::revolute, Vec3::UnitX(), p.wrist_armature);
  bodies[kPalm] =
      base_joint(kBaseNames[kPalm], 4, JointType::revolute, Vec3::UnitY(), p.wrist_armature);
  bodies[kPalm].mass = p.palm_mass;
  bodies[kPalm].com = point(p.palm_com);
  bodies[kPalm].inertia_about_com =
      frame(box_inertia(p.palm_mass, p.palm_length, p.palm_width, p.palm_thickness));

  // A positive bend turns a phalanx's x toward its z (toward the palm): rotation about -y.
  const Vec3 bend_axis = axis(-Vec3::UnitY());
  for (int f = 0; f < kFingerCount; ++f) {
    const FingerParameters& finger = p.fingers[f];
    for (int k = 0; k < kPhalangesPerFinger; ++k) {
      const PhalanxParameters& ph = finger.phalanges[k];
      Body& b = bodies[finger_body(f, k)];
      b.name = ph.name;
      b.joint = JointType::revolute;
      b.axis = bend_axis;
      if (k == 0) {
        b.parent = kPalm;
        const Mat3 orientation = rotation_about(Vec3::UnitZ(), finger.splay) *
                                 rotation_about(Vec3::UnitX(), finger.roll);
        b.placement.rotation = frame(orientation).transpose();  // palm -> phalanx coordinates
        b.placement.origin = point(finger.base);
      } else {
        b.parent = finger_body(f, k - 1);
        b.placement.origin = point(Vec3(finger.phalanges[k - 1].length, 0.0, 0.0));
      }
      b.mass = ph.mass;
      b.com = point(Vec3(0.5 * ph.length, 0.0, 0.0));
      b.inertia_about_com = frame(cylinder_inertia(ph.mass, ph.radius, ph.length));
      b.lower_limit = ph.lower_limit;
      b.upper_limit = ph.upper_limit;
    }
  }
  return HandModel(side, bodies);
}

HandModel make_hand(Side side) {
  return build_hand(eva_glove_hand(), side);
}

JointVector neutral_pose(Side side) {
  JointVector q = JointVector::Zero();
  q[0] = 0.15;
  q[1] = side == Side::left ? -0.20 : 0.20;
  q[2] = 0.05;
  for (int i = kBaseDof; i < kDof; ++i) q[i] = 0.1;
  return q;
}

std::array<HandCapsule, kHandCapsules> hand_capsules(const HandParameters& p) {
  std::array<HandCapsule, kHandCapsules> c{};
  const double r = 0.5 * p.palm_thickness;
  const double y = 0.25 * p.palm_width;
  // Two capsules along the palm from the wrist to the knuckles, side by side.
  c[0] = {kPalm, Vec3(r, -y, 0.0), Vec3(p.palm_length - r, -y, 0.0), r};
  c[1] = {kPalm, Vec3(r, y, 0.0), Vec3(p.palm_length - r, y, 0.0), r};
  int k = 2;
  for (int f = 0; f < kFingerCount; ++f)
    for (int j = 0; j < kPhalangesPerFinger; ++j) {
      const PhalanxParameters& ph = p.fingers[f].phalanges[j];
      c[k++] = {finger_body(f, j), Vec3::Zero(), Vec3(ph.length, 0.0, 0.0), ph.radius};
    }
  return c;
}

JointVector tracking_stiffness() {
  JointVector kp;
  for (int i = 0; i < kDof; ++i) {
    if (i < 3)
      kp[i] = 3000.0;  // N/m
    else if (i < kBaseDof)
      kp[i] = 20.0;  // N m/rad, the wrist
    else
      kp[i] = (i - kBaseDof) % kPhalangesPerFinger == 0 ? 3.0 : 1.5;  // knuckle; middle, distal
  }
  return kp;
}

std::string coordinate_meaning(int i) {
  if (i < kBaseDof) return kBaseMeanings[i];
  const int f = (i - kBaseDof) / kPhalangesPerFinger, k = (i - kBaseDof) % kPhalangesPerFinger;
  return std::string(eva_glove_hand().fingers[f].phalanges[k].name) + " bend";
}

}  // namespace lifeline::world
