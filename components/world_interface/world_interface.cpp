#include "world_interface.h"

#include "world/hand.h"

namespace lifeline::world_interface {
namespace {

constexpr const char* kBlockNames[] = {"q", "q_dot", "qd", "qd_dot"};
constexpr const char* kBlockDescriptions[] = {"hand coordinate q", "hand rate",
                                              "desired hand coordinate q_d of (7)",
                                              "desired hand rate of (7)"};

bool is_rate(HandBlock block) {
  return block == HandBlock::q_dot || block == HandBlock::qd_dot;
}

const char* unit(HandBlock block, int k) {
  return is_rate(block) ? world::rate_unit(k) : world::coordinate_unit(k);
}

std::string description(HandBlock block, int k) {
  return std::string(kBlockDescriptions[static_cast<int>(block)]) + ": " +
         world::coordinate_meaning(k);
}

}  // namespace

void declare_panel_readings(sdk::Ports& p, sdk::Causality causality, const world::ReadingRefs& at) {
  for (int i = 0; i < world::kReadingCount; ++i) {
    const world::ReadingDescription& r = world::kReadings[static_cast<std::size_t>(i)];
    double& v = *at[static_cast<std::size_t>(i)];
    if (causality == sdk::Causality::input)
      p.input(std::string(r.name), v, 0.0, "", std::string(r.description));
    else
      p.output(std::string(r.name), v, "", std::string(r.description), sdk::Feedthrough::none);
  }
}

std::string hand_variable(world::Side side, HandBlock block, int k) {
  return std::string(side == world::Side::left ? "left." : "right.") +
         kBlockNames[static_cast<int>(block)] + "[" + std::to_string(k + 1) + "]";
}

void declare_hand_input(sdk::Ports& p, world::Side side, HandBlock block, int k, double& v,
                        double start) {
  p.input(hand_variable(side, block, k), v, start, unit(block, k), description(block, k));
}

void declare_hand_output(sdk::Ports& p, world::Side side, HandBlock block, int k, double& v) {
  p.output(hand_variable(side, block, k), v, unit(block, k), description(block, k),
           sdk::Feedthrough::none);
}

}  // namespace lifeline::world_interface
