// scenarios/hand_flips_pwr.yaml: its hand poses put the index fingertip where the scenario's
// comments say (the panel's geometry, by hand_dynamics' forward kinematics), and the drill run
// by `lifeline run` switches PWR on and engages AAH with the finger really touching the panel.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "drill.h"
#include "scenario.h"
#include "scene.h"
#include "scratch_dir.h"
#include "test_files.h"
#include "wiring.h"

namespace hd = lifeline::hand_dynamics;
namespace dv = lifeline::devices;
namespace m = lifeline::master;
using hd::JointVector;
using hd::Vec3;

namespace {

const std::string kScenario = std::string(LIFELINE_SOURCE_DIR) + "/scenarios/hand_flips_pwr.yaml";
constexpr int kRight = 1;
const int kIndexTip = hd::finger_body(1, 2);

// The operator's script as the scenario hands it over, and its right-hand targets at time t.
dv::Script drill_script() {
  const m::Scenario s = m::load_scenario(kScenario);
  return dv::parse_drill(m::drill_json(*s.drill));
}

JointVector right_targets(const dv::Script& script, double t) {
  const dv::HandTargets h = dv::evaluate_hands(script, t);
  JointVector q;
  for (int k = 0; k < hd::kDof; ++k) q[k] = h.qd[kRight][static_cast<std::size_t>(k)];
  return q;
}

Vec3 fingertip(const hd::HandModel& hand, const JointVector& q) {
  hd::HandData d;
  d.q = q;
  hd::forward_kinematics(hand, d);
  return hd::body_point(d, kIndexTip,
                        Vec3(hd::eva_glove_hand().fingers[1].phalanges[2].length, 0, 0));
}

// Where the scenario means the fingertip to be when each move has ended (its comments say the
// same): points of the SAFER hand controller's geometry.
struct Waypoint {
  double t;  // s, the end of the move
  const char* what;
  Vec3 tip;
};

std::vector<Waypoint> waypoints() {
  const hd::PanelParameters& p = hd::safer_hand_controller();
  const double r = hd::eva_glove_hand().fingers[1].phalanges[2].radius;
  const Vec3 lever = p.pwr_pivot - Vec3(0, 0, 0.8 * p.lever_length * std::cos(0.35));
  const Vec3 cap = p.joy_pivot + p.aah_rest - Vec3(0, 0, p.aah_half.z());  // grip at rest
  return {
      {0.8, "beside the panel", Vec3(0.28, 0.17, 0.08)},
      {1.4, "above and behind PWR", lever - Vec3(0.03 + r, 0, 0.07)},
      {1.8, "behind PWR", lever - Vec3(0.03 + r, 0, 0)},
      {2.4, "through PWR", lever + Vec3(0.02, 0, 0)},
      {2.8, "up from PWR", lever + Vec3(0.02, 0, -0.04)},
      {3.6, "above AAH", cap - Vec3(0, 0, r + 0.02)},
      {4.0, "pressing AAH", cap + Vec3(0, 0, 0.015 - r)},
      {4.3, "holding AAH", cap + Vec3(0, 0, 0.015 - r)},
      {4.7, "off AAH", cap - Vec3(0, 0, r + 0.02)},
  };
}

// Each waypoint's r_h (q[1..3]) is the forward kinematics' answer rounded to 0.1 mm; the pose
// points down with the index straight and the rest curled. Printed, so that a change of the
// hand or the panel can be carried into the scenario.
TEST(HandFlipsPwrScenario, PosesPutTheFingertipWhereIntended) {
  const hd::HandModel hand = hd::make_hand(hd::Side::right);
  const dv::Script script = drill_script();
  for (const Waypoint& w : waypoints()) {
    const JointVector q = right_targets(script, w.t);
    EXPECT_NEAR(q[5], -std::numbers::pi / 2, 1e-4) << w.what;  // psi: the fingers down
    EXPECT_EQ(q[3], 0.0) << w.what;
    EXPECT_EQ(q[4], 0.0) << w.what;
    for (int k = 0; k < 3; ++k) EXPECT_EQ(q[hd::finger_body(1, k)], 0.0) << w.what;  // index
    for (int f : {2, 3, 4}) EXPECT_GT(q[hd::finger_body(f, 1)], 1.0) << w.what;      // curled
    JointVector at_origin = q;
    at_origin.head<3>().setZero();
    const Vec3 exact = w.tip - fingertip(hand, at_origin);
    std::printf("%-22s t = %.1f s: r_h = (%.5f, %.5f, %.5f)\n", w.what, w.t, exact.x(), exact.y(),
                exact.z());
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(q[k], exact[k], 0.5e-4 + 1e-12) << w.what << " " << k;
    EXPECT_LT((fingertip(hand, q) - w.tip).norm(), 1e-4) << w.what;
  }
  // The left hand stays at rest, and the right one ends there.
  for (const double t : {0.0, 2.0, 4.0, 6.0}) {
    const dv::HandTargets h = dv::evaluate_hands(script, t);
    for (int k = 0; k < hd::kDof; ++k) EXPECT_EQ(h.qd[0][k], dv::hand_rest(dv::Hand::left, k));
  }
  const JointVector end = right_targets(script, 6.0);
  for (int k = 0; k < hd::kDof; ++k) EXPECT_EQ(end[k], dv::hand_rest(dv::Hand::right, k)) << k;
}

class HandFlipsPwrRun : public lifeline::testing::ScratchDirTest {};

// The column of `name` in results.csv.
std::size_t column(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i;
  ADD_FAILURE() << "no column " << name;
  return 0;
}

TEST_F(HandFlipsPwrRun, TheFingerSwitchesPwrOnAndEngagesAah) {
  const auto r = lifeline::testing::run_lifeline("run " + kScenario + " --no-progress -o " +
                                                 (dir_ / "out").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("Drill hand_flips_pwr: PASS"), std::string::npos) << r.output;

  std::vector<std::string> header;
  const auto rows = lifeline::testing::read_csv(dir_ / "out" / "results.csv", &header);
  ASSERT_EQ(rows.size(), 6001u);  // t = 0 and 6000 steps of 1 ms
  const std::size_t time = column(header, "time");
  const std::size_t pwr = column(header, "hands.pwr_switch");
  const std::size_t aah = column(header, "hands.aah_button");
  const std::size_t contacts = column(header, "hands.contacts");
  const std::size_t residual = column(header, "hands.solver.residual");
  const std::size_t powered = column(header, "panel.powered");
  const std::size_t aah_active = column(header, "panel.aah_active");

  EXPECT_EQ(rows.back()[powered], 1.0);
  EXPECT_EQ(rows.back()[aah_active], 1.0);
  EXPECT_EQ(rows.back()[contacts], 0.0);  // the hand has let go
  EXPECT_LT(rows.back()[pwr], 1.0 + 1e-12);
  EXPECT_GT(rows.back()[pwr], 0.95);  // held on by the detent

  // PWR goes over once, while the finger touches the panel, and the panel logic follows it;
  // the AAH cap goes down and up once (one press edge), also under the finger.
  std::vector<double> pwr_up, pwr_down, aah_up, aah_down;
  double peak_residual = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto& before = rows[i - 1];
    const auto& now = rows[i];
    peak_residual = std::max(peak_residual, now[residual]);
    if (before[pwr] <= 0.5 && now[pwr] > 0.5) {
      pwr_up.push_back(now[time]);
      EXPECT_GT(now[contacts], 0) << "PWR went on at t = " << now[time] << " with no contact";
    }
    if (before[pwr] > 0.5 && now[pwr] <= 0.5) pwr_down.push_back(now[time]);
    if (before[aah] <= 0.5 && now[aah] > 0.5) {
      aah_up.push_back(now[time]);
      EXPECT_GT(now[contacts], 0) << "AAH pressed at t = " << now[time] << " with no contact";
    }
    if (before[aah] > 0.5 && now[aah] <= 0.5) aah_down.push_back(now[time]);
    EXPECT_EQ(now[powered], now[pwr] > 0.5 ? 1.0 : 0.0) << now[time];
  }
  ASSERT_EQ(pwr_up.size(), 1u);
  EXPECT_TRUE(pwr_down.empty());
  ASSERT_EQ(aah_up.size(), 1u);
  ASSERT_EQ(aah_down.size(), 1u);
  EXPECT_GT(aah_up[0], pwr_up[0]);           // pressed with the power on, so it counts
  EXPECT_GT(aah_down[0] - aah_up[0], 0.25);  // held about 0.3 s
  for (const auto& row : rows)
    EXPECT_EQ(row[aah_active], row[time] >= aah_up[0] ? 1.0 : 0.0) << row[time];
  EXPECT_LT(peak_residual, 1e-5);
  std::printf("PWR on at %.3f s, AAH pressed %.3f-%.3f s, peak residual %.2e\n", pwr_up[0],
              aah_up[0], aah_down[0], peak_residual);
}

}  // namespace
