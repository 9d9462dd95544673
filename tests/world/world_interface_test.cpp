// The shared variables (components/world_interface): the panel's readings and the hands'
// coordinate blocks are declared with world's names, order, units and descriptions, and every
// FMU that has them carries the same ones.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include <pugixml.hpp>

#include "world/hand.h"
#include "world/panel.h"
#include "world_interface.h"

namespace sdk = lifeline::sdk;
namespace wi = lifeline::world_interface;
namespace world = lifeline::world;

namespace {

TEST(WorldInterface, ThePanelReadingsInWorldsOrderBoundToTheirFields) {
  sdk::Ports p;
  world::PanelReadings r;
  wi::declare_panel_readings(p, sdk::Causality::input, world::reading_refs(r));
  const char* names[] = {"pwr_switch", "mode_switch", "joy.x",      "joy.y",
                         "joy.z",      "joy.rot",     "aah_button", "rtrn_button"};
  ASSERT_EQ(p.variables().size(), 8u);
  for (int i = 0; i < 8; ++i) {
    const sdk::Variable& v = p.variables()[static_cast<std::size_t>(i)];
    EXPECT_EQ(v.name, names[i]);
    EXPECT_EQ(v.causality, sdk::Causality::input);
    EXPECT_EQ(std::get<double>(v.start), 0.0);
    *std::get<double*>(v.value) = 1.0 + i;
  }
  EXPECT_EQ(r.pwr_switch, 1.0);
  EXPECT_EQ(r.joy_y, 4.0);
  EXPECT_EQ(r.rtrn_button, 8.0);

  sdk::Ports out;
  wi::declare_panel_readings(out, sdk::Causality::output, world::reading_refs(r));
  EXPECT_EQ(out.variables()[2].causality, sdk::Causality::output);
  EXPECT_EQ(out.variables()[2].feedthrough, sdk::Feedthrough::none);
  EXPECT_EQ(out.variables()[2].description, p.variables()[2].description);
}

TEST(WorldInterface, HandCoordinatesAreNamedOneBasedWithTheirUnits) {
  sdk::Ports p;
  double x = 0;
  wi::declare_hand_input(p, world::Side::left, wi::HandBlock::qd, 6, x, 0.1);
  wi::declare_hand_output(p, world::Side::right, wi::HandBlock::q_dot, 0, x);
  wi::declare_hand_input(p, world::Side::right, wi::HandBlock::q, 20, x, 0.0);
  const auto& v = p.variables();
  EXPECT_EQ(v[0].name, "left.qd[7]");
  EXPECT_EQ(v[0].unit, "rad");
  EXPECT_EQ(std::get<double>(v[0].start), 0.1);
  EXPECT_NE(v[0].description.find("thumb_metacarpal"), std::string::npos) << v[0].description;
  EXPECT_EQ(v[1].name, "right.q_dot[1]");
  EXPECT_EQ(v[1].unit, "m/s");
  EXPECT_EQ(v[1].causality, sdk::Causality::output);
  EXPECT_EQ(v[2].name, "right.q[21]");
  EXPECT_NE(v[2].description.find("little_distal"), std::string::npos) << v[2].description;
}

// name -> description of every variable of an FMU's modelDescription.xml.
std::map<std::string, std::string> descriptions(const std::string& id) {
  pugi::xml_document doc;
  const std::string path = std::string(LIFELINE_FMU_STAGING) + "/" + id + "/modelDescription.xml";
  EXPECT_TRUE(doc.load_file(path.c_str())) << path;
  std::map<std::string, std::string> out;
  for (const pugi::xpath_node& n : doc.select_nodes("//ModelVariables/ScalarVariable"))
    out[n.node().attribute("name").value()] = n.node().attribute("description").value();
  return out;
}

TEST(WorldInterface, EveryFmuDescribesTheSharedVariablesAlike) {
  const auto hands = descriptions("hand_dynamics"), devices = descriptions("devices"),
             logic = descriptions("panel_logic"), view = descriptions("stereo_render");
  for (const world::ReadingDescription& r : world::kReadings) {
    const std::string name(r.name);
    for (const auto* fmu : {&hands, &devices, &logic, &view}) {
      ASSERT_EQ(fmu->count(name), 1u) << name;
      EXPECT_EQ(fmu->at(name), r.description) << name;
    }
  }
  for (const char* name : {"left.q[10]", "right.q[2]"}) EXPECT_EQ(hands.at(name), view.at(name));
  for (const char* name : {"left.qd[10]", "right.qd_dot[2]"})
    EXPECT_EQ(hands.at(name), devices.at(name));
}

}  // namespace
