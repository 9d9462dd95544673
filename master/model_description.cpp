// Reading modelDescription.xml (FMI 2.0, section 2.2): the attributes an importer needs, checked
// strictly where a mistake would make the FMU unusable or ambiguous, and reported with the line
// of the offending element ("x.fmu: modelDescription.xml:14: ...").
#include <pugixml.hpp>

#include <algorithm>
#include <charconv>
#include <fstream>
#include <iterator>
#include <sstream>
#include <unordered_map>

#include "fmu.h"

namespace lifeline::master {

const ScalarVariable* ModelDescription::find(std::string_view name) const {
  for (const auto& v : variables)
    if (v.name == name) return &v;
  return nullptr;
}

bool ModelDescription::has_feedthrough(const ScalarVariable& output) const {
  auto is_input = [&](int index) {
    return index >= 1 && index <= static_cast<int>(variables.size()) &&
           variables[index - 1].causality == Causality::input;
  };
  bool any_input = std::any_of(variables.begin(), variables.end(),
                               [](const auto& v) { return v.causality == Causality::input; });
  for (const auto& o : outputs) {
    if (o.index != output.index) continue;
    if (o.all) return any_input;
    return std::any_of(o.depends_on.begin(), o.depends_on.end(), is_input);
  }
  return any_input;  // not listed: assume the worst
}

namespace {

// Where we are, for messages: the name to print and the text for line numbers.
class Reader {
 public:
  Reader(std::string_view text, std::string display) : text_(text), display_(std::move(display)) {}

  [[noreturn]] void fail_at(std::ptrdiff_t offset, const std::string& message) const {
    std::string where = display_;
    if (offset >= 0 && static_cast<std::size_t>(offset) <= text_.size()) {
      auto line = 1 + std::count(text_.begin(), text_.begin() + offset, '\n');
      where += ":" + std::to_string(line);
    }
    throw ImportError(where + ": " + message);
  }
  [[noreturn]] void fail(const pugi::xml_node& node, const std::string& message) const {
    fail_at(node.offset_debug(), message);
  }

  std::string required(const pugi::xml_node& node, const char* attribute,
                       const std::string& what) const {
    auto a = node.attribute(attribute);
    if (!a) fail(node, what + " has no " + attribute + " attribute");
    return a.value();
  }

  bool boolean(const pugi::xml_node& node, const char* attribute, bool fallback) const {
    auto a = node.attribute(attribute);
    if (!a) return fallback;
    std::string_view v = trim(a.value());
    if (v == "true" || v == "1") return true;
    if (v == "false" || v == "0") return false;
    fail(node, std::string("<") + node.name() + "> " + attribute + "=\"" + a.value() +
                   "\" is not a boolean (true or false)");
  }

  std::optional<double> real(const pugi::xml_node& node, const char* attribute) const {
    auto a = node.attribute(attribute);
    if (!a) return std::nullopt;
    std::string_view v = trim(a.value());
    if (!v.empty() && v.front() == '+') v.remove_prefix(1);
    double d = 0;
    auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), d);
    if (v.empty() || ec != std::errc() || end != v.data() + v.size())
      fail(node, std::string("<") + node.name() + "> " + attribute + "=\"" + a.value() +
                     "\" is not a number");
    return d;
  }

  template <typename Int>
  std::optional<Int> integer(const pugi::xml_node& node, const char* attribute,
                             const std::string& what) const {
    auto a = node.attribute(attribute);
    if (!a) return std::nullopt;
    std::string_view v = trim(a.value());
    Int i = 0;
    auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), i);
    if (v.empty() || ec != std::errc() || end != v.data() + v.size())
      fail(node, what + ": " + attribute + "=\"" + a.value() + "\" is not a valid " +
                     (std::is_signed_v<Int> ? "integer" : "unsigned integer"));
    return i;
  }

  static std::string_view trim(std::string_view s) {
    while (!s.empty() &&
           (s.front() == ' ' || s.front() == '\t' || s.front() == '\n' || s.front() == '\r'))
      s.remove_prefix(1);
    while (!s.empty() &&
           (s.back() == ' ' || s.back() == '\t' || s.back() == '\n' || s.back() == '\r'))
      s.remove_suffix(1);
    return s;
  }

 private:
  std::string_view text_;
  std::string display_;
};

bool is_c_identifier(std::string_view s) {
  if (s.empty() || (s[0] >= '0' && s[0] <= '9')) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
  });
}

Causality parse_causality(const Reader& r, const pugi::xml_node& n, const std::string& what) {
  auto a = n.attribute("causality");
  if (!a) return Causality::local;
  if (auto c = fmi::parse<Causality>(a.value())) return *c;
  r.fail(n, what + ": unknown causality \"" + a.value() +
                "\" (parameter, calculatedParameter, input, output, local or independent)");
}

std::optional<Variability> parse_variability(const Reader& r, const pugi::xml_node& n,
                                             const std::string& what) {
  auto a = n.attribute("variability");
  if (!a) return std::nullopt;
  if (auto v = fmi::parse<Variability>(a.value())) return v;
  r.fail(n, what + ": unknown variability \"" + a.value() +
                "\" (constant, fixed, tunable, discrete or continuous)");
}

std::optional<Initial> parse_initial(const Reader& r, const pugi::xml_node& n,
                                     const std::string& what) {
  auto a = n.attribute("initial");
  if (!a) return std::nullopt;
  if (auto i = fmi::parse<Initial>(a.value())) return i;
  r.fail(n, what + ": unknown initial \"" + a.value() + "\" (exact, approx or calculated)");
}

std::vector<int> parse_indices(const Reader& r, const pugi::xml_node& n, const char* attribute,
                               int count) {
  std::vector<int> out;
  std::istringstream in(n.attribute(attribute).value());
  std::string token;
  while (in >> token) {
    int i = 0;
    auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), i);
    if (ec != std::errc() || end != token.data() + token.size())
      r.fail(n, std::string("<Unknown> ") + attribute + ": \"" + token + "\" is not an index");
    if (i < 1 || i > count)
      r.fail(n, std::string("<Unknown> ") + attribute + ": index " + token +
                    " is outside ModelVariables (1.." + std::to_string(count) + ")");
    out.push_back(i);
  }
  return out;
}

// The root's attributes, what <CoSimulation> declares and the <DefaultExperiment>.
void read_co_simulation(const Reader& r, const pugi::xml_node& root, ModelDescription& md) {
  md.fmi_version = r.required(root, "fmiVersion", "<fmiModelDescription>");
  if (md.fmi_version != "2.0")
    r.fail(root, "fmiVersion is \"" + md.fmi_version + "\": only FMI 2.0 is supported");
  md.model_name = r.required(root, "modelName", "<fmiModelDescription>");
  md.guid = r.required(root, "guid", "<fmiModelDescription>");
  md.description = root.attribute("description").value();
  md.generation_tool = root.attribute("generationTool").value();

  auto cs = root.child("CoSimulation");
  if (!cs)
    r.fail(root, root.child("ModelExchange")
                     ? "not a co-simulation FMU: it has <ModelExchange> but no <CoSimulation>"
                     : "not a co-simulation FMU: no <CoSimulation> element");
  md.model_identifier = r.required(cs, "modelIdentifier", "<CoSimulation>");
  if (!is_c_identifier(md.model_identifier))
    r.fail(cs, "modelIdentifier \"" + md.model_identifier + "\" is not a valid C identifier");
  md.needs_execution_tool = r.boolean(cs, "needsExecutionTool", false);
  md.can_handle_variable_step = r.boolean(cs, "canHandleVariableCommunicationStepSize", false);
  md.can_interpolate_inputs = r.boolean(cs, "canInterpolateInputs", false);
  md.max_output_derivative_order =
      r.integer<int>(cs, "maxOutputDerivativeOrder", "<CoSimulation>").value_or(0);
  md.can_run_asynchronously = r.boolean(cs, "canRunAsynchronuously", false);
  md.can_be_instantiated_only_once = r.boolean(cs, "canBeInstantiatedOnlyOncePerProcess", false);
  md.can_not_use_memory_management = r.boolean(cs, "canNotUseMemoryManagementFunctions", false);
  md.can_get_and_set_state = r.boolean(cs, "canGetAndSetFMUstate", false);
  md.can_serialize_state = r.boolean(cs, "canSerializeFMUstate", false);
  md.provides_directional_derivative = r.boolean(cs, "providesDirectionalDerivative", false);

  if (auto de = root.child("DefaultExperiment")) {
    md.start_time = r.real(de, "startTime");
    md.stop_time = r.real(de, "stopTime");
    md.tolerance = r.real(de, "tolerance");
    md.step_size = r.real(de, "stepSize");
    if (md.step_size && !(*md.step_size > 0))
      r.fail(de, "<DefaultExperiment> stepSize must be positive");
  }
}

// Units of declared types, for variables that take theirs from a <SimpleType>.
std::unordered_map<std::string, std::string> read_type_units(const pugi::xml_node& root) {
  std::unordered_map<std::string, std::string> type_units;
  for (auto t : root.child("TypeDefinitions").children("SimpleType"))
    if (auto real = t.child("Real"); real && real.attribute("unit"))
      type_units[t.attribute("name").value()] = real.attribute("unit").value();
  return type_units;
}

// A variable's type element and what depends on it: variability, initial, start and unit.
void read_type(const Reader& r, const pugi::xml_node& n, const std::string& what,
               const std::unordered_map<std::string, std::string>& type_units, ScalarVariable& v) {
  pugi::xml_node type;
  for (auto c : n.children()) {
    const auto t = fmi::parse<VarType>(c.name());
    if (!t) continue;
    v.type = *t;
    type = c;
    break;
  }
  if (!type)
    r.fail(n, what + " has no type element (Real, Integer, Boolean, String or Enumeration)");

  // Only Real variables can be continuous; the default applies to Real only, so a
  // non-Real variable without a variability is read as discrete rather than rejected.
  auto variability = parse_variability(r, n, what);
  v.variability = variability.value_or(v.type == VarType::real ? Variability::continuous
                                                               : Variability::discrete);
  v.initial = parse_initial(r, n, what).value_or(fmi::default_initial(v.causality, v.variability));
  if (auto s = type.attribute("start")) v.start = s.value();
  if (v.type == VarType::real) {
    if (auto u = type.attribute("unit")) {
      v.unit = u.value();
    } else if (auto d = type.attribute("declaredType")) {
      if (auto it = type_units.find(d.value()); it != type_units.end()) v.unit = it->second;
    }
  }
}

void read_model_variables(const Reader& r, const pugi::xml_node& root, std::string_view xml,
                          ModelDescription& md) {
  const auto type_units = read_type_units(root);
  auto vars = root.child("ModelVariables");
  if (!vars) r.fail(root, "no <ModelVariables> element");
  std::unordered_map<std::string, const pugi::xml_node> names;
  int independents = 0;
  for (auto n : vars.children("ScalarVariable")) {
    ScalarVariable v;
    v.index = static_cast<int>(md.variables.size()) + 1;
    auto name = n.attribute("name");
    if (!name)
      r.fail(n, "ScalarVariable number " + std::to_string(v.index) + " has no name attribute");
    v.name = name.value();
    if (v.name.empty())
      r.fail(n, "ScalarVariable number " + std::to_string(v.index) + " has an empty name");
    std::string what = "ScalarVariable '" + v.name + "'";
    if (auto [it, fresh] = names.emplace(v.name, n); !fresh) {
      std::ptrdiff_t first = it->second.offset_debug();
      auto line =
          1 + std::count(xml.begin(), xml.begin() + std::max<std::ptrdiff_t>(first, 0), '\n');
      r.fail(n, "duplicate variable name '" + v.name + "' (first declared at line " +
                    std::to_string(line) + ")");
    }
    auto vr = r.integer<fmi2ValueReference>(n, "valueReference", what);
    if (!vr) r.fail(n, what + " has no valueReference");
    v.vr = *vr;
    v.description = n.attribute("description").value();
    v.causality = parse_causality(r, n, what);

    read_type(r, n, what, type_units, v);

    if (v.causality == Causality::independent) {
      if (++independents > 1) r.fail(n, what + ": a second variable with causality independent");
      if (v.type != VarType::real) r.fail(n, what + ": the independent variable must be Real");
    }
    if (!v.start && (v.causality == Causality::input || v.initial == Initial::exact ||
                     v.initial == Initial::approx))
      r.fail(n, what + " (" + std::string(to_string(v.causality)) +
                    (v.initial != Initial::none ? ", initial " + std::string(to_string(v.initial))
                                                : std::string()) +
                    ") has no start value");
    // Value references need only be unique per base type (FMI 2.0, 2.2.7): variables of one
    // type sharing a reference are aliases, and different types may reuse numbers
    // (OpenModelica numbers each type from 0). Nothing to reject here.
    md.variables.push_back(std::move(v));
  }
}

void read_model_structure(const Reader& r, const pugi::xml_node& root, ModelDescription& md) {
  auto structure = root.child("ModelStructure");
  if (!structure) r.fail(root, "no <ModelStructure> element");
  const int count = static_cast<int>(md.variables.size());
  for (auto u : structure.child("Outputs").children("Unknown")) {
    OutputDependencies d;
    auto index = r.integer<int>(u, "index", "<Unknown>");
    if (!index) r.fail(u, "<Unknown> in <Outputs> has no index attribute");
    if (*index < 1 || *index > count)
      r.fail(u, "<Outputs> index " + std::to_string(*index) + " is outside ModelVariables (1.." +
                    std::to_string(count) + ")");
    const auto& var = md.variables[*index - 1];
    if (var.causality != Causality::output)
      r.fail(u, "<Outputs> lists index " + std::to_string(*index) + " ('" + var.name +
                    "'), which is not an output");
    for (const auto& other : md.outputs)
      if (other.index == *index) r.fail(u, "<Outputs> lists '" + var.name + "' twice");
    d.index = *index;
    d.all = !u.attribute("dependencies");
    if (!d.all) d.depends_on = parse_indices(r, u, "dependencies", count);
    md.outputs.push_back(std::move(d));
  }
  for (const auto& v : md.variables) {
    if (v.causality != Causality::output) continue;
    bool listed = std::any_of(md.outputs.begin(), md.outputs.end(),
                              [&](const auto& o) { return o.index == v.index; });
    if (!listed)
      r.fail(structure, "output '" + v.name + "' (index " + std::to_string(v.index) +
                            ") is missing from <ModelStructure><Outputs>");
  }
}

}  // namespace

ModelDescription parse_model_description_text(std::string_view xml,
                                              const std::string& display_name) {
  Reader r(xml, display_name);
  pugi::xml_document doc;
  auto result = doc.load_buffer(xml.data(), xml.size(), pugi::parse_default, pugi::encoding_auto);
  if (!result)
    r.fail_at(result.offset, std::string("not well-formed XML: ") + result.description());

  auto root = doc.document_element();
  if (std::string_view(root.name()) != "fmiModelDescription")
    r.fail(root,
           std::string("the root element is <") + root.name() + ">, not <fmiModelDescription>");

  ModelDescription md;
  read_co_simulation(r, root, md);
  read_model_variables(r, root, xml, md);
  read_model_structure(r, root, md);
  return md;
}

ModelDescription parse_model_description(const std::filesystem::path& xml_file) {
  std::ifstream in(xml_file, std::ios::binary);
  if (!in) throw ImportError(xml_file.string() + ": cannot be read");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw ImportError(xml_file.string() + ": read error");
  return parse_model_description_text(text, xml_file.string());
}

}  // namespace lifeline::master
