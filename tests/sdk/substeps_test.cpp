// The sub-stepping rules of sdk/substeps.h: equal sub-steps of at most max_step (body_dynamics,
// camera_rig) and sub-steps of exactly dt that must divide the step (hand_dynamics).
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <vector>

#include "substeps.h"

namespace sdk = lifeline::sdk;

namespace {

TEST(Substeps, EqualSubstepsCoverTheStepWithinMaxStep) {
  const sdk::Substeps ten = sdk::equal_substeps(0.01, 1e-3);
  EXPECT_EQ(ten.count, 10);
  EXPECT_EQ(ten.size, 0.01 / 10);
  const sdk::Substeps eleven = sdk::equal_substeps(0.0105, 1e-3);  // 10.5: one more
  EXPECT_EQ(eleven.count, 11);
  EXPECT_EQ(eleven.size, 0.0105 / 11);
  EXPECT_LE(eleven.size, 1e-3);
  EXPECT_EQ(sdk::equal_substeps(0.1 * 3.0, 0.1).count, 3);  // 3.0000000000000004 is 3
  EXPECT_EQ(sdk::equal_substeps(4e-4, 1e-3).count, 1);
  EXPECT_EQ(sdk::equal_substeps(0.0, 1e-3).count, 0);
  EXPECT_EQ(sdk::equal_substeps(std::numeric_limits<double>::quiet_NaN(), 1e-3).count, 0);
}

TEST(Substeps, WholeSubstepsAreExactlyDtAndMustDivideTheStep) {
  const sdk::Substeps ten = sdk::whole_substeps(0.01, 1e-3);
  EXPECT_EQ(ten.count, 10);
  EXPECT_EQ(ten.size, 1e-3);                          // dt itself, not h / count
  EXPECT_EQ(sdk::whole_substeps(0.3, 0.1).count, 3);  // within rounding
  EXPECT_EQ(sdk::whole_substeps(0.0105, 1e-3).count, 0);
  EXPECT_EQ(sdk::whole_substeps(4e-4, 1e-3).count, 0);
  EXPECT_EQ(sdk::whole_substeps(-0.01, 1e-3).count, 0);
  EXPECT_EQ(sdk::whole_substeps(std::numeric_limits<double>::infinity(), 1e-3).count, 0);
}

TEST(Substeps, ForEachSubstepVisitsThemInOrder) {
  std::vector<std::int64_t> seen;
  double total = 0.0;
  sdk::for_each_substep(sdk::Substeps{4, 0.25}, [&](std::int64_t k, double size) {
    seen.push_back(k);
    total += size;
  });
  EXPECT_EQ(seen, (std::vector<std::int64_t>{0, 1, 2, 3}));
  EXPECT_EQ(total, 1.0);
  sdk::for_each_substep(sdk::Substeps{}, [&](std::int64_t, double) { FAIL(); });
}

}  // namespace
