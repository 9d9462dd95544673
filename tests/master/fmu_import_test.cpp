// Importing FMI 2.0 co-simulation FMUs: modelDescription.xml rules and messages, unpacking and
// loading (tests/fmus stand in for third-party FMUs), and FmuInstance against known answers.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <stdlib.h>
#include <zip.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "fmu.h"
#include "scratch_dir.h"
#include "thrown.h"

namespace fs = std::filesystem;
using lifeline::testing::TempDir;
using namespace lifeline::master;
using ::testing::HasSubstr;
using ::testing::StartsWith;

namespace {

fs::path fmu_file(const std::string& id) {
  return fs::path(LIFELINE_FMU_DIR) / (id + ".fmu");
}

// TMPDIR pointed at a private folder, so a test can see everything the importer unpacks.
struct PrivateTmpdir {
  TempDir dir;
  std::string saved;
  bool had = false;
  PrivateTmpdir() {
    if (const char* t = std::getenv("TMPDIR")) {
      had = true;
      saved = t;
    }
    ::setenv("TMPDIR", dir.path.c_str(), 1);
  }
  ~PrivateTmpdir() {
    if (had)
      ::setenv("TMPDIR", saved.c_str(), 1);
    else
      ::unsetenv("TMPDIR");
  }
  std::size_t entries() const {
    return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir.path), {}));
  }
};

using Entries = std::vector<std::pair<std::string, std::string>>;  // name, content

Entries read_zip(const fs::path& file) {
  int err = 0;
  zip_t* z = zip_open(file.c_str(), ZIP_RDONLY, &err);
  if (!z) throw std::runtime_error("cannot open " + file.string());
  Entries out;
  for (zip_int64_t i = 0; i < zip_get_num_entries(z, 0); ++i) {
    zip_stat_t st;
    zip_stat_index(z, static_cast<zip_uint64_t>(i), 0, &st);
    std::string content(st.size, '\0');
    zip_file_t* f = zip_fopen_index(z, static_cast<zip_uint64_t>(i), 0);
    if (st.size > 0) zip_fread(f, content.data(), st.size);
    zip_fclose(f);
    out.emplace_back(st.name, std::move(content));
  }
  zip_discard(z);
  return out;
}

void write_zip(const fs::path& file, const Entries& entries) {
  int err = 0;
  zip_t* z = zip_open(file.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &err);
  ASSERT_NE(z, nullptr);
  for (const auto& [name, content] : entries) {
    if (!name.empty() && name.back() == '/') {
      ASSERT_GE(zip_dir_add(z, name.c_str(), ZIP_FL_ENC_UTF_8), 0);
      continue;
    }
    zip_source_t* src = zip_source_buffer(z, content.data(), content.size(), 0);
    ASSERT_NE(src, nullptr);
    ASSERT_GE(zip_file_add(z, name.c_str(), src, ZIP_FL_ENC_UTF_8 | ZIP_FL_OVERWRITE), 0)
        << zip_strerror(z);
  }
  ASSERT_EQ(zip_close(z), 0);
}

std::string& xml_of(Entries& entries) {
  for (auto& [name, content] : entries)
    if (name == "modelDescription.xml") return content;
  throw std::runtime_error("no modelDescription.xml");
}

void replace(std::string& s, const std::string& from, const std::string& to) {
  auto at = s.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  s.replace(at, from.size(), to);
}

int line_of(const std::string& text, const std::string& needle) {
  auto at = text.find(needle);
  if (at == std::string::npos) return -1;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
}

std::string message_of(const std::function<void()>& f) {
  return lifeline::testing::message_of<std::exception>(f, "(no exception)");
}

// A small, valid description to vary.
const std::string kValid = R"(<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="m" guid="{g}" generationTool="t">
  <CoSimulation modelIdentifier="m" canGetAndSetFMUstate="true" maxOutputDerivativeOrder="1"/>
  <TypeDefinitions>
    <SimpleType name="Force"><Real quantity="Force" unit="N"/></SimpleType>
  </TypeDefinitions>
  <DefaultExperiment startTime="0.5" stopTime="2" tolerance="1e-6" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="0" causality="input"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="n" valueReference="0" causality="input"><Integer start="1"/></ScalarVariable>
    <ScalarVariable name="p" valueReference="1" causality="parameter" variability="tunable">
      <Real declaredType="Force" start="2"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="2" causality="output"><Real/></ScalarVariable>
    <ScalarVariable name="z" valueReference="3" causality="output"><Real/></ScalarVariable>
    <ScalarVariable name="w" valueReference="4" causality="output"><Real/></ScalarVariable>
    <ScalarVariable name="v" valueReference="5" causality="output"><Real/></ScalarVariable>
    <ScalarVariable name="y_alias" valueReference="2"><Real/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="4" dependencies="1 3"/>
      <Unknown index="5"/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies="3"/>
    </Outputs>
  </ModelStructure>
</fmiModelDescription>
)";

ModelDescription parse(const std::string& xml) {
  return parse_model_description_text(xml, "modelDescription.xml");
}

}  // namespace

// ---- modelDescription.xml -------------------------------------------------------------------

TEST(ModelDescription, ReadsWhatAnImporterNeeds) {
  auto md = parse(kValid);
  EXPECT_EQ(md.fmi_version, "2.0");
  EXPECT_EQ(md.model_name, "m");
  EXPECT_EQ(md.guid, "{g}");
  EXPECT_EQ(md.generation_tool, "t");
  EXPECT_EQ(md.model_identifier, "m");
  EXPECT_TRUE(md.can_get_and_set_state);
  EXPECT_FALSE(md.can_handle_variable_step);
  EXPECT_EQ(md.max_output_derivative_order, 1);
  EXPECT_EQ(md.start_time, 0.5);
  EXPECT_EQ(md.stop_time, 2.0);
  EXPECT_EQ(md.tolerance, 1e-6);
  EXPECT_EQ(md.step_size, 0.001);
  ASSERT_EQ(md.variables.size(), 8u);

  const auto* n = md.find("n");
  ASSERT_NE(n, nullptr);
  EXPECT_EQ(n->type, VarType::integer);
  EXPECT_EQ(n->vr, 0u);  // the same number as u: fine, another base type
  EXPECT_EQ(n->variability, Variability::discrete);  // the default applies to Real only
  EXPECT_EQ(n->initial, Initial::none);
  EXPECT_EQ(n->index, 2);
  const auto* p = md.find("p");
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->unit, "N");  // from its declared type
  EXPECT_EQ(p->start, "2");
  EXPECT_EQ(p->initial, Initial::exact);
  EXPECT_EQ(p->causality, Causality::parameter);
  EXPECT_EQ(p->variability, Variability::tunable);
  const auto* alias = md.find("y_alias");
  ASSERT_NE(alias, nullptr);
  EXPECT_EQ(alias->causality, Causality::local);
  EXPECT_EQ(alias->variability, Variability::continuous);
  EXPECT_EQ(alias->initial, Initial::calculated);
  EXPECT_EQ(md.find("nope"), nullptr);

  ASSERT_EQ(md.outputs.size(), 4u);
  EXPECT_FALSE(md.outputs[0].all);
  EXPECT_EQ(md.outputs[0].depends_on, (std::vector<int>{1, 3}));
  EXPECT_TRUE(md.outputs[1].all);
  EXPECT_FALSE(md.outputs[2].all);
  EXPECT_TRUE(md.outputs[2].depends_on.empty());
}

TEST(ModelDescription, FeedthroughFollowsModelStructure) {
  auto md = parse(kValid);
  EXPECT_TRUE(md.has_feedthrough(*md.find("y")));   // depends on input u (and parameter p)
  EXPECT_TRUE(md.has_feedthrough(*md.find("z")));   // no dependencies attribute: all
  EXPECT_FALSE(md.has_feedthrough(*md.find("w")));  // dependencies="": none
  EXPECT_FALSE(md.has_feedthrough(*md.find("v")));  // only on a parameter

  // Without inputs, "depends on everything" is no feedthrough.
  std::string xml = R"(<fmiModelDescription fmiVersion="2.0" modelName="m" guid="g">
  <CoSimulation modelIdentifier="m"/>
  <ModelVariables>
    <ScalarVariable name="y" valueReference="0" causality="output"><Real/></ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="1"/></Outputs></ModelStructure>
</fmiModelDescription>)";
  auto md2 = parse(xml);
  EXPECT_FALSE(md2.has_feedthrough(md2.variables[0]));
}

TEST(ModelDescription, ToString) {
  EXPECT_EQ(to_string(VarType::boolean), "Boolean");
  EXPECT_EQ(to_string(VarType::enumeration), "Enumeration");
  EXPECT_EQ(to_string(Causality::calculated_parameter), "calculatedParameter");
  EXPECT_EQ(to_string(Causality::independent), "independent");
  EXPECT_EQ(to_string(Variability::tunable), "tunable");
  EXPECT_EQ(to_string(Initial::approx), "approx");
  EXPECT_EQ(to_string(Initial::none), "");
}

struct BadXml {
  std::string from, to;  // a change to kValid
  std::string message;   // expected in the error
  std::string at;        // text on the line the error points at
};

class ModelDescriptionErrors : public ::testing::TestWithParam<BadXml> {};

TEST_P(ModelDescriptionErrors, NameTheLineAndTheProblem) {
  const auto& bad = GetParam();
  std::string xml = kValid;
  replace(xml, bad.from, bad.to);
  std::string what = message_of([&] { parse(xml); });
  EXPECT_THAT(what, HasSubstr(bad.message));
  int line = line_of(xml, bad.at);
  ASSERT_GT(line, 0);
  EXPECT_THAT(what, StartsWith("modelDescription.xml:" + std::to_string(line) + ": ")) << what;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, ModelDescriptionErrors,
    ::testing::Values(
        BadXml{R"(name="p" valueReference="1")", R"(name="p")",
               "ScalarVariable 'p' has no valueReference", R"(name="p")"},
        BadXml{R"(name="z" valueReference="3")", R"(name="z" valueReference="-3")",
               "not a valid unsigned integer", R"(name="z")"},
        BadXml{R"(name="u" valueReference="0" causality="input")",
               R"(name="u" valueReference="0" causality="inpt")", "unknown causality \"inpt\"",
               R"(name="u")"},
        BadXml{R"(variability="tunable")", R"(variability="sometimes")",
               "unknown variability \"sometimes\"", R"(name="p")"},
        BadXml{R"(name="y" valueReference="2" causality="output")",
               R"(name="y" valueReference="2" causality="output" initial="early")",
               "unknown initial \"early\"", R"(name="y")"},
        BadXml{R"(name="w")", R"(name="y")", "duplicate variable name 'y' (first declared at line",
               R"(valueReference="4")"},
        BadXml{
            R"(<CoSimulation modelIdentifier="m" canGetAndSetFMUstate="true" maxOutputDerivativeOrder="1"/>)",
            R"(<ModelExchange modelIdentifier="m"/>)",
            "not a co-simulation FMU: it has <ModelExchange> but no <CoSimulation>",
            "<fmiModelDescription"},
        BadXml{R"(fmiVersion="2.0")", R"(fmiVersion="3.0")", "only FMI 2.0 is supported",
               "<fmiModelDescription"},
        BadXml{R"( guid="{g}")", "", "<fmiModelDescription> has no guid attribute",
               "<fmiModelDescription"},
        BadXml{R"(<CoSimulation modelIdentifier="m")", R"(<CoSimulation modelIdentifier="../m")",
               "modelIdentifier \"../m\" is not a valid C identifier", "<CoSimulation"},
        BadXml{R"(canGetAndSetFMUstate="true")", R"(canGetAndSetFMUstate="yes")",
               "is not a boolean", "<CoSimulation"},
        BadXml{R"(stepSize="0.001")", R"(stepSize="1ms")", "stepSize=\"1ms\" is not a number",
               "<DefaultExperiment"},
        BadXml{R"(<Real start="0"/>)", R"(<Real/>)", "ScalarVariable 'u' (input) has no start",
               R"(name="u")"},
        BadXml{R"(<Unknown index="6" dependencies=""/>)", "",
               "output 'w' (index 6) is missing from <ModelStructure><Outputs>",
               "<ModelStructure>"},
        BadXml{R"(<Unknown index="5"/>)", R"(<Unknown index="3"/>)",
               "lists index 3 ('p'), which is not an output", R"(<Unknown index="3"/>)"},
        BadXml{R"(dependencies="1 3")", R"(dependencies="1 30")",
               "index 30 is outside ModelVariables (1..8)", R"(dependencies="1 30")"},
        BadXml{R"(<Real/></ScalarVariable>
    <ScalarVariable name="z")",
               R"(</ScalarVariable>
    <ScalarVariable name="z")",
               "ScalarVariable 'y' has no type element", R"(name="y")"},
        BadXml{"</ModelVariables>", "</ModelVariable>", "not well-formed XML",
               "</ModelVariable>"}));

TEST(ModelDescription, ReadsAFileAndNamesIt) {
  TempDir dir;
  auto file = dir.path / "modelDescription.xml";
  std::string xml = kValid;
  replace(xml, R"(name="p" valueReference="1")", R"(name="p")");
  std::ofstream(file) << xml;
  EXPECT_THAT(message_of([&] { parse_model_description(file); }),
              StartsWith(file.string() + ":" + std::to_string(line_of(xml, R"(name="p")")) +
                         ": ScalarVariable 'p' has no valueReference"));
  EXPECT_THAT(message_of([&] { parse_model_description(dir.path / "none.xml"); }),
              HasSubstr("cannot be read"));
}

// ---- loading the test FMUs -------------------------------------------------------------------

TEST(FmuLoad, EachTestFmuImports) {
  for (std::string id : {"exp_decay", "feedthrough", "discard_at", "error_at"}) {
    SCOPED_TRACE(id);
    auto fmu = Fmu::load(fmu_file(id));
    EXPECT_EQ(fmu->description().model_identifier, id);
    EXPECT_EQ(fmu->description().model_name, id);
    EXPECT_EQ(fmu->file(), fmu_file(id));
#define LIFELINE_EXPECT_RESOLVED(name) EXPECT_NE(fmu->api().name, nullptr) << #name;
    LIFELINE_FMI2_CS_FUNCTIONS(LIFELINE_EXPECT_RESOLVED)
#undef LIFELINE_EXPECT_RESOLVED
    EXPECT_STREQ(fmu->api().fmi2GetVersion(), "2.0");
    // read_model_description gives the same without loading anything.
    auto md = read_model_description(fmu_file(id));
    EXPECT_EQ(md.guid, fmu->description().guid);
    EXPECT_EQ(md.variables.size(), fmu->description().variables.size());
  }
}

TEST(FmuLoad, DescribesExpDecay) {
  auto fmu = Fmu::load(fmu_file("exp_decay"));
  const auto& md = fmu->description();
  EXPECT_EQ(md.guid, "{6f0ac2d4-51b4-4c8e-9a57-0d1c2e3f4a01}");
  EXPECT_TRUE(md.can_get_and_set_state);
  EXPECT_TRUE(md.can_handle_variable_step);
  EXPECT_EQ(md.stop_time, 1.0);
  EXPECT_EQ(md.step_size, 0.1);
  ASSERT_NE(md.find("k"), nullptr);
  EXPECT_EQ(md.find("k")->unit, "1/s");
  EXPECT_EQ(md.find("k")->start, "1");
  EXPECT_EQ(md.find("x")->causality, Causality::output);
  EXPECT_FALSE(md.has_feedthrough(*md.find("x")));
}

TEST(FmuLoad, UnpacksIntoAFreshFolderAndRemovesIt) {
  PrivateTmpdir tmp;
  fs::path dir1, dir2;
  {
    auto a = Fmu::load(fmu_file("exp_decay"));
    auto b = Fmu::load(fmu_file("exp_decay"));
    dir1 = a->directory();
    dir2 = b->directory();
    EXPECT_NE(dir1, dir2);
    EXPECT_EQ(dir1.parent_path(), tmp.dir.path);
    EXPECT_TRUE(fs::exists(dir1 / "modelDescription.xml"));
    EXPECT_TRUE(fs::exists(dir1 / "binaries/linux64/exp_decay.so"));
    EXPECT_EQ(a->resource_uri(), "file://" + (dir1 / "resources").string());
  }
  EXPECT_FALSE(fs::exists(dir1));
  EXPECT_FALSE(fs::exists(dir2));
  EXPECT_EQ(tmp.entries(), 0u);
}

TEST(FmuLoad, AcceptsAnUnpackedFolderAndLeavesItAlone) {
  TempDir dir;
  auto folder = dir.path / "my fmu #1";  // the resource URI must be percent-encoded
  {
    auto packed = Fmu::load(fmu_file("feedthrough"));
    fs::copy(packed->directory(), folder, fs::copy_options::recursive);
  }
  {
    auto fmu = Fmu::load(folder);
    EXPECT_EQ(fmu->description().model_identifier, "feedthrough");
    EXPECT_EQ(fmu->resource_uri(), "file://" + dir.path.string() + "/my%20fmu%20%231/resources");
    FmuInstance instance(fmu, "ft", nullptr);
    instance.setup_experiment(0, std::nullopt, std::nullopt);
    instance.enter_initialization_mode();
    instance.exit_initialization_mode();
  }
  EXPECT_TRUE(fs::exists(folder / "modelDescription.xml"));
}

// ---- instances ----------------------------------------------------------------------------

TEST(FmuInstance, ExpDecayMatchesTheClosedForm) {
  auto fmu = Fmu::load(fmu_file("exp_decay"));
  std::vector<FmuLogMessage> log;
  FmuInstance inst(
      fmu, "decay", [&](const FmuLogMessage& m) { log.push_back(m); }, true);
  EXPECT_EQ(inst.name(), "decay");
  const auto& md = inst.description();
  const double k = 0.7, x0 = 2.5;
  inst.setup_experiment(0.0, 2.0, std::nullopt);
  inst.set_from_text(*md.find("k"), "0.7");
  inst.set_from_text(*md.find("x0"), "+2.5");
  inst.enter_initialization_mode();
  inst.exit_initialization_mode();
  const fmi2ValueReference vr_x = md.find("x")->vr;
  double x = 0;
  inst.get_real(&vr_x, 1, &x);
  EXPECT_EQ(x, x0);
  const std::int64_t h_ns = 10'000'000;  // 0.01 s
  for (int n = 0; n < 200; ++n) {
    ASSERT_EQ(inst.do_step(n * h_ns / 1e9, h_ns / 1e9), fmi2OK);
    inst.get_real(&vr_x, 1, &x);
    const double t = (n + 1) * h_ns / 1e9;
    ASSERT_NEAR(x, x0 * std::exp(-k * t), 1e-13 * x0) << "t=" << t;
  }
  // With logging on, the FMU said hello through the logger, under its instance name.
  ASSERT_FALSE(log.empty());
  EXPECT_EQ(log[0].instance, "decay");
  EXPECT_EQ(log[0].status, fmi2OK);
  EXPECT_EQ(log[0].category, "logEvents");
  EXPECT_THAT(log[0].text, HasSubstr("file://"));
}

void quiet_logger(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...) {}

// The raw API is there for the master too: FMU states save and restore exp_decay.
TEST(FmuInstance, ExpDecayStateRoundTripThroughTheRawApi) {
  auto fmu = Fmu::load(fmu_file("exp_decay"));
  const auto& api = fmu->api();
  fmi2CallbackFunctions callbacks{quiet_logger, std::calloc, std::free, nullptr, nullptr};
  fmi2Component c =
      api.fmi2Instantiate("raw", fmi2CoSimulation, fmu->description().guid.c_str(),
                          fmu->resource_uri().c_str(), &callbacks, fmi2False, fmi2False);
  ASSERT_NE(c, nullptr);
  ASSERT_EQ(api.fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0), fmi2OK);
  ASSERT_EQ(api.fmi2EnterInitializationMode(c), fmi2OK);
  ASSERT_EQ(api.fmi2ExitInitializationMode(c), fmi2OK);
  ASSERT_EQ(api.fmi2DoStep(c, 0.0, 0.5, fmi2False), fmi2OK);
  fmi2FMUstate state = nullptr;
  ASSERT_EQ(api.fmi2GetFMUstate(c, &state), fmi2OK);
  const fmi2ValueReference vr = 0;
  double first = 0, again = 0;
  ASSERT_EQ(api.fmi2DoStep(c, 0.5, 0.5, fmi2False), fmi2OK);
  ASSERT_EQ(api.fmi2GetReal(c, &vr, 1, &first), fmi2OK);
  ASSERT_EQ(api.fmi2SetFMUstate(c, state), fmi2OK);
  ASSERT_EQ(api.fmi2DoStep(c, 0.5, 0.5, fmi2False), fmi2OK);
  ASSERT_EQ(api.fmi2GetReal(c, &vr, 1, &again), fmi2OK);
  EXPECT_EQ(first, again);
  EXPECT_DOUBLE_EQ(first, std::exp(-1.0));
  ASSERT_EQ(api.fmi2FreeFMUstate(c, &state), fmi2OK);
  EXPECT_EQ(state, nullptr);
  ASSERT_EQ(api.fmi2Terminate(c), fmi2OK);
  api.fmi2FreeInstance(c);
}

TEST(FmuInstance, FeedthroughOfEveryType) {
  auto fmu = Fmu::load(fmu_file("feedthrough"));
  FmuInstance inst(fmu, "ft", nullptr);
  const auto& md = inst.description();
  for (const char* y : {"y_real", "y_integer", "y_boolean", "y_string"})
    EXPECT_TRUE(md.has_feedthrough(*md.find(y))) << y;
  auto vr = [&](const char* name) { return md.find(name)->vr; };
  inst.setup_experiment(0.0, std::nullopt, std::nullopt);
  inst.enter_initialization_mode();
  inst.exit_initialization_mode();

  const fmi2ValueReference u[4] = {vr("u_real"), vr("u_integer"), vr("u_boolean"), vr("u_string")};
  const fmi2ValueReference y[4] = {vr("y_real"), vr("y_integer"), vr("y_boolean"), vr("y_string")};
  for (int round = 0; round < 3; ++round) {
    const double r = -1.25 + round;
    const int i = -7 + 1000 * round;
    const int b = round % 2 ? fmi2True : fmi2False;
    const std::string s = "text " + std::to_string(round);
    const char* sp = s.c_str();
    inst.set_real(&u[0], 1, &r);
    inst.set_integer(&u[1], 1, &i);
    inst.set_boolean(&u[2], 1, &b);
    inst.set_string(&u[3], 1, &sp);
    // Direct feedthrough: the outputs follow before any step.
    double yr = 0;
    int yi = 0, yb = 0;
    const char* ys = nullptr;
    inst.get_real(&y[0], 1, &yr);
    inst.get_integer(&y[1], 1, &yi);
    inst.get_boolean(&y[2], 1, &yb);
    inst.get_string(&y[3], 1, &ys);
    EXPECT_EQ(yr, r);
    EXPECT_EQ(yi, i);
    EXPECT_EQ(yb, b);
    EXPECT_STREQ(ys, s.c_str());
    ASSERT_EQ(inst.do_step(round * 0.5, 0.5), fmi2OK);
    inst.get_real(&y[0], 1, &yr);
    EXPECT_EQ(yr, r);
  }
  // set_from_text by type.
  inst.set_from_text(*md.find("u_real"), "1e-3");
  inst.set_from_text(*md.find("u_integer"), "-2147483648");
  inst.set_from_text(*md.find("u_boolean"), "true");
  inst.set_from_text(*md.find("u_string"), "with spaces, and \"quotes\"");
  double yr = 0;
  int yi = 0, yb = 0;
  const char* ys = nullptr;
  inst.get_real(&y[0], 1, &yr);
  inst.get_integer(&y[1], 1, &yi);
  inst.get_boolean(&y[2], 1, &yb);
  inst.get_string(&y[3], 1, &ys);
  EXPECT_EQ(yr, 1e-3);
  EXPECT_EQ(yi, -2147483647 - 1);
  EXPECT_EQ(yb, fmi2True);
  EXPECT_STREQ(ys, "with spaces, and \"quotes\"");
  inst.set_from_text(*md.find("u_boolean"), "0");
  inst.get_boolean(&y[2], 1, &yb);
  EXPECT_EQ(yb, fmi2False);
}

TEST(FmuInstance, SetFromTextRejectsTextThatDoesNotFit) {
  auto fmu = Fmu::load(fmu_file("feedthrough"));
  FmuInstance inst(fmu, "ft", nullptr);
  const auto& md = inst.description();
  struct Case {
    const char* var;
    const char* text;
    const char* why;
  };
  for (const Case& c :
       {Case{"u_real", "abc", "is not a number"}, Case{"u_real", "1.5x", "is not a number"},
        Case{"u_real", "", "is not a number"}, Case{"u_real", "inf", "is not a finite number"},
        Case{"u_real", "nan", "is not a finite number"}, Case{"u_real", "1e999", "is out of range"},
        Case{"u_integer", "1.5", "is not an integer"},
        Case{"u_integer", "3000000000", "is out of range for a 32-bit Integer"},
        Case{"u_integer", "0x10", "is not an integer"},
        Case{"u_boolean", "yes", "is not a Boolean"}}) {
    std::string what = message_of([&] { inst.set_from_text(*md.find(c.var), c.text); });
    EXPECT_THAT(what, HasSubstr(std::string("variable '") + c.var + "'"));
    EXPECT_THAT(what, HasSubstr(std::string("\"") + c.text + "\" " + c.why));
  }
}

TEST(FmuInstance, AFailedCallNamesInstanceCallAndTheFmusMessage) {
  auto fmu = Fmu::load(fmu_file("feedthrough"));
  std::vector<FmuLogMessage> log;
  FmuInstance inst(fmu, "ft", [&](const FmuLogMessage& m) { log.push_back(m); });
  const fmi2ValueReference y_real = inst.description().find("y_real")->vr;
  const double one = 1;
  try {
    inst.set_real(&y_real, 1, &one);
    FAIL() << "setting an output must fail";
  } catch (const FmiError& e) {
    EXPECT_EQ(e.status, fmi2Error);
    // The FMU wrote "#r4#"; the importer names the variable (FMI 2.0, 2.1.5).
    EXPECT_STREQ(e.what(),
                 "instance 'ft': fmi2SetReal(y_real=1) returned fmi2Error: variable y_real is an "
                 "output and cannot be set");
  }
  ASSERT_EQ(log.size(), 1u);
  EXPECT_EQ(log[0].status, fmi2Error);
  EXPECT_EQ(log[0].instance, "ft");
  EXPECT_EQ(log[0].category, "logStatusError");
  EXPECT_EQ(inst.last_error(), "variable y_real is an output and cannot be set");
}

TEST(FmuInstance, DiscardWithTerminate) {
  auto fmu = Fmu::load(fmu_file("discard_at"));
  std::vector<FmuLogMessage> log;
  FmuInstance inst(fmu, "d", [&](const FmuLogMessage& m) { log.push_back(m); });
  inst.setup_experiment(0.0, 1.0, std::nullopt);
  inst.set_from_text(*inst.description().find("t_discard"), "0.3");
  inst.enter_initialization_mode();
  inst.exit_initialization_mode();
  int n = 0;
  fmi2Status s = fmi2OK;
  for (; n < 10 && s == fmi2OK; ++n) s = inst.do_step(n / 10.0, 0.1);
  EXPECT_EQ(s, fmi2Discard);
  EXPECT_EQ(n, 4);  // the step from 0.3 was discarded
  EXPECT_EQ(inst.terminated_status(), std::optional<bool>(true));
  auto last = inst.last_successful_time();  // the FMU's own sum 0.2 + 0.1
  ASSERT_TRUE(last.has_value());
  EXPECT_NEAR(*last, 0.3, 1e-15);
  ASSERT_FALSE(log.empty());
  EXPECT_EQ(log.back().status, fmi2Discard);
  inst.terminate();  // legal after a discard
}

TEST(FmuInstance, ErrorFromDoStep) {
  auto fmu = Fmu::load(fmu_file("error_at"));
  FmuInstance inst(fmu, "e", nullptr);
  inst.setup_experiment(0.0, 1.0, std::nullopt);
  inst.set_from_text(*inst.description().find("t_warning"), "0.3");
  inst.enter_initialization_mode();
  inst.exit_initialization_mode();
  // Steps from t_warning = 0.3 on return fmi2Warning, which is no failure.
  for (int n = 0; n < 5; ++n) ASSERT_EQ(inst.do_step(n / 10.0, 0.1), n < 3 ? fmi2OK : fmi2Warning);
  try {
    inst.do_step(0.5, 0.1);
    FAIL() << "expected an FmiError";
  } catch (const FmiError& e) {
    EXPECT_EQ(e.status, fmi2Error);
    EXPECT_STREQ(e.what(),
                 "instance 'e': fmi2DoStep(t=0.5, h=0.1) returned fmi2Error: the model broke: "
                 "t=0.5 reached t_error=0.5");
  }
  EXPECT_EQ(inst.last_error(), "the model broke: t=0.5 reached t_error=0.5");
  // The destructor only frees the instance now (no fmi2Terminate in the error state).
}

TEST(FmuInstance, IllegalCallSequenceIsReported) {
  auto fmu = Fmu::load(fmu_file("exp_decay"));
  FmuInstance inst(fmu, "seq", nullptr);
  std::string what = message_of([&] { inst.do_step(0, 0.1); });
  EXPECT_EQ(what,
            "instance 'seq': fmi2DoStep(t=0, h=0.1) returned fmi2Error: fmi2DoStep must not be "
            "called in state instantiated");
}

// ---- broken FMUs ---------------------------------------------------------------------------

TEST(FmuLoadErrors, NonExistentFile) {
  EXPECT_EQ(message_of([] { Fmu::load("/no/such/file.fmu"); }),
            "/no/such/file.fmu: no such file or folder");
  EXPECT_EQ(message_of([] { read_model_description("/no/such/file.fmu"); }),
            "/no/such/file.fmu: no such file or folder");
}

TEST(FmuLoadErrors, NotAZip) {
  TempDir dir;
  auto file = dir.path / "junk.fmu";
  std::ofstream(file) << "this is not a zip archive";
  EXPECT_THAT(message_of([&] { Fmu::load(file); }),
              StartsWith(file.string() + ": not a readable FMU (zip) archive"));
}

TEST(FmuLoadErrors, ZipWithoutModelDescription) {
  TempDir dir;  // before the private TMPDIR, so it is not counted in it
  PrivateTmpdir tmp;
  auto file = dir.path / "empty.fmu";
  write_zip(file, {{"binaries/linux64/x.so", "not really"}, {"readme.txt", "hello"}});
  EXPECT_EQ(message_of([&] { Fmu::load(file); }),
            file.string() + ": no modelDescription.xml at the archive's root");
  EXPECT_EQ(message_of([&] { read_model_description(file); }),
            file.string() + ": no modelDescription.xml at the archive's root");
  EXPECT_EQ(tmp.entries(), 0u);  // the unpacked copy is gone again
}

TEST(FmuLoadErrors, MissingValueReferenceNamesFileAndLine) {
  TempDir dir;  // before the private TMPDIR, so it is not counted in it
  PrivateTmpdir tmp;
  auto entries = read_zip(fmu_file("exp_decay"));
  auto& xml = xml_of(entries);
  replace(xml, R"(name="k" valueReference="1")", R"(name="k")");
  const int line = line_of(xml, R"(name="k")");
  auto file = dir.path / "bad.fmu";
  write_zip(file, entries);
  const std::string expected = file.string() + ": modelDescription.xml:" + std::to_string(line) +
                               ": ScalarVariable 'k' has no valueReference";
  EXPECT_EQ(message_of([&] { Fmu::load(file); }), expected);
  EXPECT_EQ(message_of([&] { read_model_description(file); }), expected);
  EXPECT_EQ(tmp.entries(), 0u);
}

TEST(FmuLoadErrors, LibraryMissingFunctions) {
  PrivateTmpdir tmp;
  EXPECT_EQ(message_of([] { Fmu::load(fmu_file("missing_functions")); }),
            fmu_file("missing_functions").string() +
                ": binaries/linux64/missing_functions.so does not export 2 required functions: "
                "fmi2SetRealInputDerivatives, fmi2GetRealOutputDerivatives");
  EXPECT_EQ(tmp.entries(), 0u);
  // The XML alone is fine.
  EXPECT_EQ(read_model_description(fmu_file("missing_functions")).model_name, "missing_functions");
}

TEST(FmuLoadErrors, ModelIdentifierWithoutBinary) {
  TempDir dir;
  auto entries = read_zip(fmu_file("exp_decay"));
  replace(xml_of(entries), R"(modelIdentifier="exp_decay")", R"(modelIdentifier="other")");
  auto file = dir.path / "other.fmu";
  write_zip(file, entries);
  EXPECT_EQ(message_of([&] { Fmu::load(file); }),
            file.string() +
                ": no binary for this platform: binaries/linux64/other.so is missing (the FMU "
                "has binaries for linux64)");
}

TEST(FmuLoadErrors, EntriesOutsideTheFolderAreRefused) {
  auto good = read_zip(fmu_file("exp_decay"));
  for (std::string evil : {"../evil.txt", "binaries/../../evil.txt", "/tmp/lifeline-evil.txt",
                           "..\\evil.txt", "C:/evil.txt"}) {
    SCOPED_TRACE(evil);
    TempDir dir;
    PrivateTmpdir tmp;
    auto entries = good;
    entries.emplace_back(evil, "gotcha");
    auto file = dir.path / "evil.fmu";
    write_zip(file, entries);
    EXPECT_THAT(message_of([&] { Fmu::load(file); }),
                HasSubstr(": refusing the archive entry \"" + evil + "\""));
    EXPECT_EQ(tmp.entries(), 0u);
    EXPECT_FALSE(fs::exists(tmp.dir.path.parent_path() / "evil.txt"));
  }
  EXPECT_FALSE(fs::exists("/tmp/lifeline-evil.txt"));
}

TEST(FmuLoadErrors, WrongGuidIsRefusedByTheFmu) {
  TempDir dir;
  auto entries = read_zip(fmu_file("exp_decay"));
  replace(xml_of(entries), "{6f0ac2d4-51b4-4c8e-9a57-0d1c2e3f4a01}", "{another}");
  auto file = dir.path / "guid.fmu";
  write_zip(file, entries);
  auto fmu = Fmu::load(file);
  EXPECT_EQ(message_of([&] { FmuInstance inst(fmu, "g", nullptr); }),
            "instance 'g': fmi2Instantiate(guid={another}) returned NULL: fmi2Instantiate: wrong "
            "GUID {another} (expected {6f0ac2d4-51b4-4c8e-9a57-0d1c2e3f4a01})");
}

TEST(FmuLoadErrors, InstantiatedOnlyOncePerProcess) {
  TempDir dir;
  auto entries = read_zip(fmu_file("exp_decay"));
  replace(xml_of(entries), R"(canGetAndSetFMUstate="true")",
          R"(canGetAndSetFMUstate="true" canBeInstantiatedOnlyOncePerProcess="true")");
  auto file = dir.path / "once.fmu";
  write_zip(file, entries);
  auto fmu = Fmu::load(file);
  {
    FmuInstance first(fmu, "first", nullptr);
    EXPECT_THAT(message_of([&] { FmuInstance second(fmu, "second", nullptr); }),
                HasSubstr("can be instantiated only once per process"));
  }
  FmuInstance again(fmu, "again", nullptr);  // fine once the first is gone
}
