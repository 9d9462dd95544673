// body_dynamics, body_reference, panel_logic, devices and hand_dynamics used only through the
// FMI 2.0 C API, the way any importer would: dlopen the library from the FMU layout, resolve the 34
// functions, read value references from modelDescription.xml, and check the standard's rules.
#include <dlfcn.h>
#include <gtest/gtest.h>
#include <pugixml.hpp>

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "fmi2.h"

namespace {

struct Api {
#define LIFELINE_FMI2_POINTER(name) name##TYPE* name = nullptr;
  LIFELINE_FMI2_CS_FUNCTIONS(LIFELINE_FMI2_POINTER)
#undef LIFELINE_FMI2_POINTER
};

// Everything the FMU logged, for asserting on messages.
std::vector<std::string> g_log;

void logger(fmi2ComponentEnvironment, fmi2String instance, fmi2Status status, fmi2String category,
            fmi2String message, ...) {
  char buf[4096];
  va_list args;
  va_start(args, message);
  std::vsnprintf(buf, sizeof buf, message, args);
  va_end(args);
  g_log.push_back(std::string(instance ? instance : "") + "|" + std::to_string(status) + "|" +
                  (category ? category : "") + "|" + buf);
}

const fmi2CallbackFunctions kCallbacks = {logger, calloc, free, nullptr, nullptr};

bool logged(const std::string& needle) {
  for (const auto& l : g_log)
    if (l.find(needle) != std::string::npos) return true;
  return false;
}

class Fmu {
 public:
  explicit Fmu(const std::string& id) : id_(id) {
    const std::string dir = std::string(LIFELINE_FMU_STAGING) + "/" + id;
    const std::string so = dir + "/binaries/linux64/" + id + ".so";
    lib_ = dlopen(so.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!lib_) throw std::runtime_error(dlerror());
#define LIFELINE_RESOLVE(name)                                  \
  api.name = reinterpret_cast<name##TYPE*>(dlsym(lib_, #name)); \
  if (!api.name) throw std::runtime_error(id + ": missing " + #name);
    LIFELINE_FMI2_CS_FUNCTIONS(LIFELINE_RESOLVE)
#undef LIFELINE_RESOLVE
    if (!doc_.load_file((dir + "/modelDescription.xml").c_str()))
      throw std::runtime_error("cannot read modelDescription.xml of " + id);
    auto root = doc_.child("fmiModelDescription");
    guid = root.attribute("guid").value();
    for (auto v : root.child("ModelVariables").children("ScalarVariable")) {
      Var var;
      var.vr = v.attribute("valueReference").as_uint();
      var.causality = v.attribute("causality").value();
      var.variability = v.attribute("variability").value();
      var.type = v.first_child().name();
      vars[v.attribute("name").value()] = var;
    }
    resources = "file://" + dir + "/resources";
  }
  ~Fmu() {
    if (lib_) dlclose(lib_);
  }
  struct Var {
    fmi2ValueReference vr;
    std::string causality, variability, type;
  };
  fmi2ValueReference vr(const std::string& name) const {
    return vars.at(name).vr;
  }
  fmi2Component instantiate(const char* name = "inst") const {
    return api.fmi2Instantiate(name, fmi2CoSimulation, guid.c_str(), resources.c_str(), &kCallbacks,
                               fmi2False, fmi2False);
  }
  Api api;
  std::string guid, resources;
  std::map<std::string, Var> vars;

 private:
  std::string id_;
  void* lib_ = nullptr;
  pugi::xml_document doc_;
};

std::unique_ptr<Fmu> open(const std::string& id) {
  return std::make_unique<Fmu>(id);
}

// Drives a fresh instance into a named state of the co-simulation state machine.
enum class State { instantiated, initialization, step_complete, terminated, error };

fmi2Component into(const Fmu& f, State s) {
  fmi2Component c = f.instantiate();
  if (!c) return nullptr;
  if (s == State::instantiated) return c;
  f.api.fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0);
  f.api.fmi2EnterInitializationMode(c);
  if (s == State::initialization) return c;
  f.api.fmi2ExitInitializationMode(c);
  if (s == State::step_complete) return c;
  if (s == State::terminated) {
    f.api.fmi2Terminate(c);
    return c;
  }
  // error: a doStep with a communication point that is not the FMU's time.
  f.api.fmi2DoStep(c, 123.0, 0.01, fmi2True);
  return c;
}

TEST(FmiApi, LibrariesExportOnlyTheFmi2Functions) {
  for (const char* id : {"body_dynamics", "panel_logic", "devices", "body_reference",
                         "hand_dynamics", "camera_rig", "stereo_render"}) {
    const std::string cmd = std::string("nm -D --defined-only ") + LIFELINE_FMU_STAGING + "/" + id +
                            "/binaries/linux64/" + id + ".so";
    FILE* p = popen(cmd.c_str(), "r");
    ASSERT_NE(p, nullptr);
    char line[512];
    std::set<std::string> exported;
    while (std::fgets(line, sizeof line, p)) {
      char addr[64], kind[8], name[400];
      if (std::sscanf(line, "%63s %7s %399s", addr, kind, name) == 3 &&
          std::strchr("TtWwDdBbVvRr", kind[0]))
        exported.insert(name);
    }
    pclose(p);
    EXPECT_EQ(exported.size(), 34u) << id;
    for (const auto& name : exported) EXPECT_EQ(name.rfind("fmi2", 0), 0u) << id << ": " << name;
  }
}

TEST(FmiApi, VersionAndPlatform) {
  auto f = open("body_dynamics");
  EXPECT_STREQ(f->api.fmi2GetVersion(), "2.0");
  EXPECT_STREQ(f->api.fmi2GetTypesPlatform(), "default");
}

TEST(FmiApi, InstantiateRejectsWrongGuidAndModelExchange) {
  auto f = open("body_dynamics");
  g_log.clear();
  EXPECT_EQ(f->api.fmi2Instantiate("x", fmi2CoSimulation, "{not-the-guid}", "", &kCallbacks, 0, 0),
            nullptr);
  EXPECT_TRUE(logged("does not match")) << "a wrong GUID must be explained";
  g_log.clear();
  EXPECT_EQ(f->api.fmi2Instantiate("x", fmi2ModelExchange, f->guid.c_str(), "", &kCallbacks, 0, 0),
            nullptr);
  EXPECT_TRUE(logged("co-simulation only"));
  EXPECT_EQ(f->api.fmi2Instantiate("", fmi2CoSimulation, f->guid.c_str(), "", &kCallbacks, 0, 0),
            nullptr);
  // A NULL component is an error, never a crash.
  EXPECT_EQ(f->api.fmi2DoStep(nullptr, 0, 0.01, fmi2True), fmi2Error);
  EXPECT_EQ(f->api.fmi2GetReal(nullptr, nullptr, 0, nullptr), fmi2Error);
  f->api.fmi2FreeInstance(nullptr);
}

// The legal calls per state, from the FMI 2.0 co-simulation state machine; every other call
// in that state must return fmi2Error and say why.
TEST(FmiApi, EveryIllegalTransitionIsAnErrorWithAReason) {
  auto f = open("body_dynamics");
  const fmi2ValueReference out = f->vr("r.x"), in = f->vr("force.x");
  struct Call {
    const char* name;
    std::function<fmi2Status(const Fmu&, fmi2Component)> call;
    std::set<State> legal;
  };
  const std::vector<Call> calls = {
      {"fmi2SetupExperiment",
       [](const Fmu& m, fmi2Component c) {
         return m.api.fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0);
       },
       {State::instantiated}},
      {"fmi2EnterInitializationMode",
       [](const Fmu& m, fmi2Component c) { return m.api.fmi2EnterInitializationMode(c); },
       {State::instantiated}},
      {"fmi2ExitInitializationMode",
       [](const Fmu& m, fmi2Component c) { return m.api.fmi2ExitInitializationMode(c); },
       {State::initialization}},
      {"fmi2DoStep",
       [](const Fmu& m, fmi2Component c) { return m.api.fmi2DoStep(c, 0.0, 0.01, fmi2True); },
       {State::step_complete}},
      {"fmi2Terminate",
       [](const Fmu& m, fmi2Component c) { return m.api.fmi2Terminate(c); },
       {State::step_complete}},
      {"fmi2GetReal",
       [out](const Fmu& m, fmi2Component c) {
         double v;
         return m.api.fmi2GetReal(c, &out, 1, &v);
       },
       {State::initialization, State::step_complete, State::terminated, State::error}},
      {"fmi2SetReal",
       [in](const Fmu& m, fmi2Component c) {
         const double v = 1.0;
         return m.api.fmi2SetReal(c, &in, 1, &v);
       },
       {State::instantiated, State::initialization, State::step_complete}},
      {"fmi2GetFMUstate",
       [](const Fmu& m, fmi2Component c) {
         fmi2FMUstate s = nullptr;
         const fmi2Status st = m.api.fmi2GetFMUstate(c, &s);
         if (s) m.api.fmi2FreeFMUstate(c, &s);
         return st;
       },
       {State::instantiated, State::initialization, State::step_complete, State::terminated,
        State::error}},
      {"fmi2Reset",
       [](const Fmu& m, fmi2Component c) { return m.api.fmi2Reset(c); },
       {State::instantiated, State::initialization, State::step_complete, State::terminated,
        State::error}},
  };
  const std::map<State, const char*> state_names = {{State::instantiated, "instantiated"},
                                                    {State::initialization, "initializationMode"},
                                                    {State::step_complete, "stepComplete"},
                                                    {State::terminated, "terminated"},
                                                    {State::error, "error"}};
  int illegal = 0;
  for (const auto& call : calls) {
    for (const auto& [state, state_name] : state_names) {
      fmi2Component c = into(*f, state);
      ASSERT_NE(c, nullptr);
      g_log.clear();
      const fmi2Status st = call.call(*f, c);
      if (call.legal.count(state)) {
        EXPECT_LE(st, fmi2Warning) << call.name << " in " << state_name;
      } else {
        ++illegal;
        EXPECT_EQ(st, fmi2Error) << call.name << " in " << state_name;
        EXPECT_TRUE(logged(std::string(call.name) + ": not allowed in state " + state_name))
            << call.name << " in " << state_name;
      }
      f->api.fmi2FreeInstance(c);
    }
  }
  EXPECT_GT(illegal, 15);
}

TEST(FmiApi, MisuseIsAnErrorNamingTheVariableAndCall) {
  auto f = open("body_dynamics");
  fmi2Component c = into(*f, State::step_complete);
  ASSERT_NE(c, nullptr);
  const fmi2ValueReference force = f->vr("force.x"), r = f->vr("r.x"), mass = f->vr("mass");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  g_log.clear();
  EXPECT_EQ(f->api.fmi2SetReal(c, &force, 1, &nan), fmi2Error);
  EXPECT_TRUE(logged("fmi2SetReal: 'force.x' = nan is not a finite number"));
  EXPECT_EQ(f->api.fmi2SetReal(c, &force, 1, &inf), fmi2Error);
  g_log.clear();
  const double one = 1.0;
  EXPECT_EQ(f->api.fmi2SetReal(c, &r, 1, &one), fmi2Error);
  EXPECT_TRUE(logged("fmi2SetReal: 'r.x' is an output variable and cannot be set"));
  g_log.clear();
  EXPECT_EQ(f->api.fmi2SetReal(c, &mass, 1, &one), fmi2Error);
  EXPECT_TRUE(logged("parameter 'mass' is fixed"));
  g_log.clear();
  const fmi2ValueReference unknown = 100000;
  double v = 0;
  EXPECT_EQ(f->api.fmi2GetReal(c, &unknown, 1, &v), fmi2Error);
  EXPECT_TRUE(logged("fmi2GetReal: unknown value reference 100000"));
  g_log.clear();
  int i = 0;
  EXPECT_EQ(f->api.fmi2GetInteger(c, &r, 1, &i), fmi2Error);
  EXPECT_TRUE(logged("is 'r.x', a Real variable"));
  // None of this damaged the instance: it still steps.
  EXPECT_EQ(f->api.fmi2DoStep(c, 0.0, 0.01, fmi2True), fmi2OK);
  // Unsupported functions say why.
  g_log.clear();
  EXPECT_EQ(f->api.fmi2CancelStep(c), fmi2Error);
  EXPECT_TRUE(logged("fmi2CancelStep"));
  fmi2Integer order = 1;
  EXPECT_EQ(f->api.fmi2SetRealInputDerivatives(c, &force, 1, &order, &one), fmi2Error);
  f->api.fmi2FreeInstance(c);
}

TEST(FmiApi, BadParameterFailsInitializationWithItsName) {
  auto f = open("body_dynamics");
  fmi2Component c = f->instantiate();
  const fmi2ValueReference mass = f->vr("mass");
  const double negative = -5;
  ASSERT_EQ(f->api.fmi2SetReal(c, &mass, 1, &negative), fmi2OK);
  f->api.fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0);
  f->api.fmi2EnterInitializationMode(c);
  g_log.clear();
  EXPECT_EQ(f->api.fmi2ExitInitializationMode(c), fmi2Error);
  EXPECT_TRUE(logged("mass")) << (g_log.empty() ? "" : g_log.back());
  f->api.fmi2FreeInstance(c);

  c = f->instantiate();
  const fmi2ValueReference integrator = f->vr("integrator");
  const char* bad = "euler";
  ASSERT_EQ(f->api.fmi2SetString(c, &integrator, 1, &bad), fmi2OK);
  f->api.fmi2EnterInitializationMode(c);
  g_log.clear();
  EXPECT_EQ(f->api.fmi2ExitInitializationMode(c), fmi2Error);
  EXPECT_TRUE(logged("integrator"));
  f->api.fmi2FreeInstance(c);
}

// Runs `steps` steps of 10 ms from the instance's current state with a thrust pattern that
// depends on the step, returning every output bit for bit.
std::vector<double> continue_run(const Fmu& f, fmi2Component c, double t0, int steps) {
  std::vector<fmi2ValueReference> outs, ins;
  for (const auto& [name, v] : f.vars) {
    if (v.causality == "output" && v.type == "Real") outs.push_back(v.vr);
    if (v.causality == "input" && v.type == "Real") ins.push_back(v.vr);
  }
  std::vector<double> trace, in(ins.size()), out(outs.size());
  for (int k = 0; k < steps; ++k) {
    for (size_t i = 0; i < ins.size(); ++i) in[i] = ((k + static_cast<int>(i)) % 7 == 0) ? 1 : 0;
    EXPECT_EQ(f.api.fmi2SetReal(c, ins.data(), ins.size(), in.data()), fmi2OK);
    EXPECT_EQ(f.api.fmi2DoStep(c, t0 + 0.01 * k, 0.01, fmi2False), fmi2OK);
    EXPECT_EQ(f.api.fmi2GetReal(c, outs.data(), outs.size(), out.data()), fmi2OK);
    trace.insert(trace.end(), out.begin(), out.end());
  }
  return trace;
}

void expect_bit_identical(const std::vector<double>& a, const std::vector<double>& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
}

TEST(FmiApi, SavedStateGivesIdenticalContinuations) {
  for (const char* id :
       {"body_dynamics", "panel_logic", "body_reference", "hand_dynamics", "camera_rig"}) {
    SCOPED_TRACE(id);
    auto f = open(id);
    fmi2Component c = into(*f, State::step_complete);
    ASSERT_NE(c, nullptr);
    continue_run(*f, c, 0.0, 50);
    fmi2FMUstate saved = nullptr;
    ASSERT_EQ(f->api.fmi2GetFMUstate(c, &saved), fmi2OK);
    const auto first = continue_run(*f, c, 0.5, 80);
    ASSERT_EQ(f->api.fmi2SetFMUstate(c, saved), fmi2OK);
    const auto again = continue_run(*f, c, 0.5, 80);
    expect_bit_identical(first, again);

    // Serialised, then restored into a second instance of the same FMU.
    size_t size = 0;
    ASSERT_EQ(f->api.fmi2SerializedFMUstateSize(c, saved, &size), fmi2OK);
    std::vector<fmi2Byte> bytes(size);
    ASSERT_EQ(f->api.fmi2SerializeFMUstate(c, saved, bytes.data(), size), fmi2OK);
    fmi2Component other = into(*f, State::step_complete);
    fmi2FMUstate restored = nullptr;
    ASSERT_EQ(f->api.fmi2DeSerializeFMUstate(other, bytes.data(), size, &restored), fmi2OK);
    ASSERT_EQ(f->api.fmi2SetFMUstate(other, restored), fmi2OK);
    const auto elsewhere = continue_run(*f, other, 0.5, 80);
    expect_bit_identical(first, elsewhere);

    // A truncated or foreign state is refused, and the instance is unharmed.
    g_log.clear();
    fmi2FMUstate junk = nullptr;
    EXPECT_EQ(f->api.fmi2DeSerializeFMUstate(other, bytes.data(), size / 2, &junk), fmi2Error);
    EXPECT_TRUE(logged("fmi2DeSerializeFMUstate"));
    EXPECT_EQ(f->api.fmi2DoStep(other, 1.3, 0.01, fmi2False), fmi2OK);

    f->api.fmi2FreeFMUstate(c, &saved);
    f->api.fmi2FreeFMUstate(other, &restored);
    EXPECT_EQ(saved, nullptr);
    f->api.fmi2FreeInstance(c);
    f->api.fmi2FreeInstance(other);
  }
}

// The CVODE reference declares the body's interface (docs/interfaces.md) exactly, so a scenario
// swaps one for the other without touching a connection; driven the same way, it follows the same
// path.
TEST(FmiApi, BodyReferenceIsADropInForBodyDynamics) {
  auto fast = open("body_dynamics");
  auto ref = open("body_reference");
  for (const auto& [name, v] : fast->vars) {
    if (name == "integrator" || name == "max_step") continue;  // the fast body's own
    ASSERT_TRUE(ref->vars.count(name)) << name;
    const Fmu::Var& w = ref->vars.at(name);
    EXPECT_EQ(w.causality, v.causality) << name;
    EXPECT_EQ(w.variability, v.variability) << name;
    EXPECT_EQ(w.type, v.type) << name;
  }
  fmi2Component a = into(*fast, State::step_complete);
  fmi2Component b = into(*ref, State::step_complete);
  const auto ta = continue_run(*fast, a, 0.0, 100);
  const auto tb = continue_run(*ref, b, 0.0, 100);
  // Both traces list the Real outputs in name order; the reference has none of its own.
  ASSERT_EQ(ta.size(), tb.size());
  double worst = 0;
  for (size_t i = 0; i < ta.size(); ++i) worst = std::fmax(worst, std::fabs(ta[i] - tb[i]));
  EXPECT_LT(worst, 1e-6);
  const fmi2ValueReference counters[] = {ref->vr("cvode.steps"), ref->vr("cvode.rhs_evals")};
  fmi2Integer n[2] = {0, 0};
  ASSERT_EQ(ref->api.fmi2GetInteger(b, counters, 2, n), fmi2OK);
  EXPECT_GE(n[0], 100);   // at least a CVODE step per macro-step
  EXPECT_GE(n[1], n[0]);  // at least a right-hand side per step
  fast->api.fmi2FreeInstance(a);
  ref->api.fmi2FreeInstance(b);
}

TEST(FmiApi, BodyReferenceReportsBadTolerancesAndCvodeFailures) {
  auto f = open("body_reference");
  fmi2Component c = f->instantiate();
  const fmi2ValueReference rtol = f->vr("rtol");
  const double bad = 2.0;
  ASSERT_EQ(f->api.fmi2SetReal(c, &rtol, 1, &bad), fmi2OK);
  f->api.fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0);
  f->api.fmi2EnterInitializationMode(c);
  g_log.clear();
  EXPECT_EQ(f->api.fmi2ExitInitializationMode(c), fmi2Error);
  EXPECT_TRUE(logged("rtol must be in (0, 1), got 2"));
  f->api.fmi2FreeInstance(c);

  c = f->instantiate();
  const fmi2ValueReference steps = f->vr("max_num_steps");
  const fmi2Integer few = 3;
  ASSERT_EQ(f->api.fmi2SetInteger(c, &steps, 1, &few), fmi2OK);
  const fmi2ValueReference rates[] = {f->vr("omega0.x"), f->vr("omega0.z")};
  const double tumble[] = {0.5, 0.5};  // a body at rest would cross 10 s in a few steps
  ASSERT_EQ(f->api.fmi2SetReal(c, rates, 2, tumble), fmi2OK);
  f->api.fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0);
  f->api.fmi2EnterInitializationMode(c);
  ASSERT_EQ(f->api.fmi2ExitInitializationMode(c), fmi2OK);
  g_log.clear();
  EXPECT_EQ(f->api.fmi2DoStep(c, 0.0, 10.0, fmi2True), fmi2Error);
  EXPECT_TRUE(logged("fmi2DoStep: CVODE: CVode failed with CV_TOO_MUCH_WORK"))
      << (g_log.empty() ? "" : g_log.back());
  f->api.fmi2FreeInstance(c);
}

TEST(FmiApi, ResetReturnsToStartValues) {
  auto f = open("body_dynamics");
  fmi2Component c = into(*f, State::step_complete);
  const auto first = continue_run(*f, c, 0.0, 30);
  ASSERT_EQ(f->api.fmi2Reset(c), fmi2OK);
  f->api.fmi2SetupExperiment(c, fmi2False, 0, 0, fmi2False, 0);
  f->api.fmi2EnterInitializationMode(c);
  f->api.fmi2ExitInitializationMode(c);
  expect_bit_identical(first, continue_run(*f, c, 0.0, 30));
  f->api.fmi2FreeInstance(c);
}

TEST(FmiApi, PanelOutputsFollowInputsWithinACommunicationPoint) {
  // panel_logic declares direct feedthrough: after setting inputs, a get reflects them.
  auto f = open("panel_logic");
  fmi2Component c = into(*f, State::step_complete);
  const fmi2ValueReference pwr = f->vr("pwr_switch"), mode = f->vr("mode_switch"),
                           joy = f->vr("joy.x"), fx = f->vr("force.x"), on = f->vr("powered");
  const double one = 1.0, full = 1.0;
  ASSERT_EQ(f->api.fmi2SetReal(c, &pwr, 1, &one), fmi2OK);
  ASSERT_EQ(f->api.fmi2SetReal(c, &mode, 1, &one), fmi2OK);
  ASSERT_EQ(f->api.fmi2SetReal(c, &joy, 1, &full), fmi2OK);
  double force = 0;
  fmi2Boolean powered = fmi2False;
  ASSERT_EQ(f->api.fmi2GetReal(c, &fx, 1, &force), fmi2OK);
  ASSERT_EQ(f->api.fmi2GetBoolean(c, &on, 1, &powered), fmi2OK);
  EXPECT_EQ(powered, fmi2True);
  EXPECT_GT(force, 0.0);  // TRAN, X+ -> F_X = +F (Table 1)
  f->api.fmi2FreeInstance(c);
}

TEST(FmiApi, DebugLoggingCategories) {
  auto f = open("panel_logic");
  fmi2Component c = f->instantiate();
  const fmi2String good[] = {"logStatusError", "logAll"};
  EXPECT_EQ(f->api.fmi2SetDebugLogging(c, fmi2True, 2, good), fmi2OK);
  const fmi2String bad[] = {"logEverything"};
  g_log.clear();
  EXPECT_EQ(f->api.fmi2SetDebugLogging(c, fmi2True, 1, bad), fmi2Error);
  EXPECT_TRUE(logged("unknown log category 'logEverything'"));
  f->api.fmi2FreeInstance(c);
}

}  // namespace
