// modelDescription.xml, generated from a component's declaration (FMI 2.0.4 section 2.2).
#include <cstdint>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include "component.h"
#include "number_text.h"
#include "xml_text.h"

namespace lifeline::sdk {

namespace {

using common::number_text;
using common::xml_escape;

// SI base-unit exponents of the units the components use, for <UnitDefinitions>.
struct BaseUnit {
  int kg = 0, m = 0, s = 0, rad = 0;
};
const std::map<std::string, BaseUnit>& known_units() {
  static const std::map<std::string, BaseUnit> units{
      {"m", {0, 1, 0, 0}},   {"m/s", {0, 1, -1, 0}}, {"m/s2", {0, 1, -2, 0}},
      {"s", {0, 0, 1, 0}},   {"kg", {1, 0, 0, 0}},   {"kg.m2", {1, 2, 0, 0}},
      {"N", {1, 1, -2, 0}},  {"N.m", {1, 2, -2, 0}}, {"N.m.s", {1, 2, -1, 0}},
      {"J", {1, 2, -2, 0}},  {"rad", {0, 0, 0, 1}},  {"rad/s", {0, 0, -1, 1}},
      {"Hz", {0, 0, -1, 0}}, {"1/s", {0, 0, -1, 0}}, {"rad/s2", {0, 0, -2, 1}},
  };
  return units;
}

std::string start_text(const Value& v) {
  return std::visit(
      [](const auto& x) -> std::string {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, double>)
          return number_text(x);
        else if constexpr (std::is_same_v<T, int>)
          return std::to_string(x);
        else if constexpr (std::is_same_v<T, bool>)
          return x ? "true" : "false";
        else
          return xml_escape(x);
      },
      v);
}

}  // namespace

std::string guid_of(const Identity& id, const std::vector<Variable>& vars) {
  // Two FNV-1a hashes with different offsets over everything an importer relies on.
  std::uint64_t a = 1469598103934665603ull, b = 0x84222325cbf29ce4ull;
  auto feed = [&](std::string_view s) {
    for (unsigned char c : s) {
      a = (a ^ c) * 1099511628211ull;
      b = (b ^ c) * 0x100000001b3ull + 0x9e3779b97f4a7c15ull;
    }
    a = (a ^ 0xff) * 1099511628211ull;
  };
  feed(id.model_identifier);
  for (const auto& v : vars) {
    feed(v.name);
    feed(to_string(v.type));
    feed(to_string(v.causality));
    feed(to_string(v.variability));
    feed(v.unit);
    feed(v.feedthrough == Feedthrough::inputs ? "ft" : "");
  }
  char buf[40];
  std::snprintf(buf, sizeof buf, "{%08x-%04x-%04x-%04x-%012llx}", static_cast<unsigned>(a >> 32),
                static_cast<unsigned>((a >> 16) & 0xffff), static_cast<unsigned>(a & 0xffff),
                static_cast<unsigned>(b >> 48),
                static_cast<unsigned long long>(b & 0xffffffffffffull));
  return buf;
}

std::string model_description_xml(Component& c) {
  Ports ports;
  c.declare(ports);
  const Identity id = c.identity();
  const auto& vars = ports.variables();

  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  x << "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"" << xml_escape(id.model_identifier)
    << "\" guid=\"" << guid_of(id, vars) << "\" description=\"" << xml_escape(id.description)
    << "\" generationTool=\"Lifeline component SDK\" variableNamingConvention=\"structured\" "
       "numberOfEventIndicators=\"0\">\n";
  x << "  <CoSimulation modelIdentifier=\"" << xml_escape(id.model_identifier)
    << "\" canHandleVariableCommunicationStepSize=\"true\" canGetAndSetFMUstate=\"true\" "
       "canSerializeFMUstate=\"true\" canNotUseMemoryManagementFunctions=\"true\" "
       "canInterpolateInputs=\"false\" maxOutputDerivativeOrder=\"0\" "
       "providesDirectionalDerivative=\"false\"/>\n";

  std::set<std::string> units;
  for (const auto& v : vars)
    if (!v.unit.empty()) units.insert(v.unit);
  if (!units.empty()) {
    x << "  <UnitDefinitions>\n";
    for (const auto& u : units) {
      x << "    <Unit name=\"" << xml_escape(u) << "\">";
      auto it = known_units().find(u);
      if (it != known_units().end()) {
        const BaseUnit& b = it->second;
        x << "<BaseUnit";
        if (b.kg) x << " kg=\"" << b.kg << "\"";
        if (b.m) x << " m=\"" << b.m << "\"";
        if (b.s) x << " s=\"" << b.s << "\"";
        if (b.rad) x << " rad=\"" << b.rad << "\"";
        x << "/>";
      }
      x << "</Unit>\n";
    }
    x << "  </UnitDefinitions>\n";
  }

  x << "  <LogCategories>\n";
  for (const std::string_view category : fmi::kLogCategories)
    x << "    <Category name=\"" << category << "\"/>\n";
  x << "  </LogCategories>\n";
  const DefaultExperiment& de = id.default_experiment;
  x << "  <DefaultExperiment startTime=\"" << number_text(de.start_time) << "\" stopTime=\""
    << number_text(de.stop_time) << "\" tolerance=\"" << number_text(de.tolerance)
    << "\" stepSize=\"" << number_text(de.step_size) << "\"/>\n";

  x << "  <ModelVariables>\n";
  for (size_t i = 0; i < vars.size(); ++i) {
    const Variable& v = vars[i];
    x << "    <!-- index " << i + 1 << " -->\n";
    x << "    <ScalarVariable name=\"" << xml_escape(v.name) << "\" valueReference=\"" << i
      << "\" causality=\"" << to_string(v.causality) << "\" variability=\""
      << to_string(v.variability) << "\"";
    // Parameters are initial="exact" with a start; inputs have a start and no initial;
    // outputs and locals are calculated from the state, so they carry no start.
    const bool has_start = v.causality == Causality::parameter || v.causality == Causality::input;
    if (const fmi::Initial initial = fmi::default_initial(v.causality, v.variability);
        initial != fmi::Initial::none)
      x << " initial=\"" << to_string(initial) << "\"";
    if (!v.description.empty()) x << " description=\"" << xml_escape(v.description) << "\"";
    x << ">\n      <" << to_string(v.type);
    if (v.type == Type::real && !v.unit.empty()) x << " unit=\"" << xml_escape(v.unit) << "\"";
    if (v.min) x << " min=\"" << number_text(*v.min) << "\"";
    if (v.max) x << " max=\"" << number_text(*v.max) << "\"";
    if (has_start) x << " start=\"" << start_text(v.start) << "\"";
    x << "/>\n    </ScalarVariable>\n";
  }
  x << "  </ModelVariables>\n";

  std::string inputs;
  for (size_t i = 0; i < vars.size(); ++i)
    if (vars[i].causality == Causality::input) {
      if (!inputs.empty()) inputs += ' ';
      inputs += std::to_string(i + 1);
    }
  x << "  <ModelStructure>\n    <Outputs>\n";
  for (size_t i = 0; i < vars.size(); ++i) {
    if (vars[i].causality != Causality::output) continue;
    x << "      <Unknown index=\"" << i + 1 << "\" dependencies=\""
      << (vars[i].feedthrough == Feedthrough::inputs ? inputs : "") << "\"/>\n";
  }
  x << "    </Outputs>\n    <InitialUnknowns>\n";
  for (size_t i = 0; i < vars.size(); ++i)
    if (vars[i].causality == Causality::output) x << "      <Unknown index=\"" << i + 1 << "\"/>\n";
  x << "    </InitialUnknowns>\n  </ModelStructure>\n";
  x << "</fmiModelDescription>\n";
  return x.str();
}

}  // namespace lifeline::sdk
