#include "instance.h"

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <exception>
#include <type_traits>

namespace lifeline::sdk {

namespace {

constexpr unsigned bit(FmiState s) {
  return 1u << static_cast<unsigned>(s);
}

// The states in which each group of calls is legal (FMI 2.0.4 section 4.2.4, the table of
// the co-simulation state machine).
constexpr unsigned kInstantiated = bit(FmiState::instantiated);
constexpr unsigned kInit = bit(FmiState::initialization_mode);
constexpr unsigned kStepComplete = bit(FmiState::step_complete);
constexpr unsigned kStepFailed = bit(FmiState::step_failed);
constexpr unsigned kTerminated = bit(FmiState::terminated);
constexpr unsigned kError = bit(FmiState::error);

constexpr unsigned kGetStates = kInit | kStepComplete | kStepFailed | kTerminated | kError;
constexpr unsigned kSetStates = kInstantiated | kInit | kStepComplete;
constexpr unsigned kStateFnStates =
    kInstantiated | kInit | kStepComplete | kStepFailed | kTerminated | kError;
constexpr unsigned kStatusStates = kStepComplete | kStepFailed | kTerminated;
constexpr unsigned kLoggingStates =
    kInstantiated | kInit | kStepComplete | kStepFailed | kTerminated | kError;
constexpr unsigned kResetStates =
    kInstantiated | kInit | kStepComplete | kStepFailed | kTerminated | kError;

constexpr char kMagic[8] = {'L', 'I', 'F', 'E', 'S', 'T', '0', '1'};

void put_bytes(std::vector<fmi2Byte>& out, const void* p, size_t n) {
  const size_t at = out.size();
  out.resize(at + n);
  if (n) std::memcpy(out.data() + at, p, n);
}

template <class T>
void put(std::vector<fmi2Byte>& out, const T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  put_bytes(out, &v, sizeof(T));
}

struct Reader {
  const fmi2Byte* p;
  size_t left;
  template <class T>
  bool get(T& v) {
    if (left < sizeof(T)) return false;
    std::memcpy(&v, p, sizeof(T));
    p += sizeof(T);
    left -= sizeof(T);
    return true;
  }
};

std::uint64_t hash_text(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

}  // namespace

const char* to_string(FmiState s) {
  switch (s) {
    case FmiState::instantiated:
      return "instantiated";
    case FmiState::initialization_mode:
      return "initializationMode";
    case FmiState::step_complete:
      return "stepComplete";
    case FmiState::step_failed:
      return "stepFailed";
    case FmiState::terminated:
      return "terminated";
    case FmiState::error:
      return "error";
    case FmiState::fatal:
      return "fatal";
  }
  return "?";
}

Instance::Instance(std::unique_ptr<Component> component, std::string instance_name,
                   const fmi2CallbackFunctions* callbacks, bool logging_on)
    : component_(std::move(component)),
      name_(std::move(instance_name)),
      callbacks_(callbacks),
      logging_on_(logging_on) {
  component_->declare(ports_);
  for (const auto& v : ports_.variables())
    if (v.causality == Causality::output && v.feedthrough == Feedthrough::inputs)
      has_feedthrough_ = true;
  guid_hash_ = hash_text(guid_of(component_->identity(), ports_.variables()));
  write_start_values();
}

Instance* Instance::instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                                fmi2String fmuResourceLocation,
                                const fmi2CallbackFunctions* functions, fmi2Boolean loggingOn) {
  // Without a logger there is nobody to tell why instantiation failed; the standard makes
  // the callback struct mandatory, so refuse.
  if (!functions || !functions->logger) return nullptr;
  const char* name = instanceName ? instanceName : "";
  auto say = [&](const char* message) {
    functions->logger(functions->componentEnvironment, name, fmi2Error, "logStatusError",
                      "fmi2Instantiate: %s", message);
  };
  if (!instanceName || !*instanceName) {
    say("instanceName must be a non-empty string");
    return nullptr;
  }
  if (fmuType != fmi2CoSimulation) {
    say("this FMU supports co-simulation only (fmuType must be fmi2CoSimulation)");
    return nullptr;
  }
  try {
    auto component = make_component();
    Instance* self = new Instance(std::move(component), name, functions, loggingOn != 0);
    self->component_->set_logger([self](const std::string& text, bool warning) {
      self->log(warning ? fmi2Warning : fmi2OK, "logEvents", "%s", text.c_str());
    });
    const std::string guid = guid_of(self->component_->identity(), self->ports_.variables());
    if (!fmuGUID || guid != fmuGUID) {
      self->log(fmi2Error, "logStatusError",
                "fmi2Instantiate: GUID '%s' does not match this FMU's GUID '%s' (a "
                "modelDescription.xml from another build?)",
                fmuGUID ? fmuGUID : "(null)", guid.c_str());
      delete self;
      return nullptr;
    }
    if (fmuResourceLocation && std::strncmp(fmuResourceLocation, "file://", 7) == 0) {
      std::string path = fmuResourceLocation + 7;
      // file:///abs/path or file://localhost/abs/path
      if (path.rfind("localhost/", 0) == 0) path.erase(0, 9);
      std::string decoded;
      for (size_t i = 0; i < path.size(); ++i) {
        if (path[i] == '%' && i + 2 < path.size()) {
          decoded += static_cast<char>(std::stoi(path.substr(i + 1, 2), nullptr, 16));
          i += 2;
        } else {
          decoded += path[i];
        }
      }
      self->component_->set_resource_dir(decoded);
    }
    return self;
  } catch (const std::exception& e) {
    say(e.what());
    return nullptr;
  }
}

void Instance::log(fmi2Status status, const char* category, const char* format, ...) {
  if (!callbacks_ || !callbacks_->logger) return;
  if (status < fmi2Warning && !logging_on_) return;
  char buffer[2048];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buffer, sizeof buffer, format, args);
  va_end(args);
  // Pass the text as an argument, never as the format: it may contain '%'.
  callbacks_->logger(callbacks_->componentEnvironment, name_.c_str(), status, category, "%s",
                     buffer);
}

bool Instance::allowed(const char* call, unsigned state_mask) {
  if (state_mask & bit(state_)) return true;
  log(fmi2Error, "logStatusError", "%s: not allowed in state %s", call, to_string(state_));
  // A call in the wrong state is the environment's error; the instance is not damaged, so it
  // stays where it is (as the Reference FMUs do) except that the status says Error.
  return false;
}

fmi2Status Instance::fail(fmi2Status status) {
  if (status == fmi2Fatal)
    state_ = FmiState::fatal;
  else if (status == fmi2Error)
    state_ = FmiState::error;
  return status;
}

fmi2Status Instance::guarded(const char* call, auto&& body) {
  try {
    return body();
  } catch (const std::exception& e) {
    log(fmi2Error, "logStatusError", "%s: %s", call, e.what());
    return fail(fmi2Error);
  } catch (...) {
    log(fmi2Error, "logStatusError", "%s: unknown failure in the model", call);
    return fail(fmi2Error);
  }
}

void Instance::write_start_values() {
  for (auto& v : ports_.variables()) {
    std::visit(
        [&](auto* target) {
          using T = std::remove_pointer_t<decltype(target)>;
          *target = std::get<T>(v.start);
        },
        v.value);
  }
  needs_initialize_ = true;
  needs_outputs_ = true;
}

fmi2Status Instance::set_debug_logging(fmi2Boolean on, size_t n, const fmi2String categories[]) {
  if (!allowed("fmi2SetDebugLogging", kLoggingStates)) return fmi2Error;
  for (size_t i = 0; i < n; ++i) {
    bool known = false;
    for (const std::string_view c : fmi::kLogCategories)
      if (categories[i] && categories[i] == c) known = true;
    if (!known) {
      log(fmi2Error, "logStatusError", "fmi2SetDebugLogging: unknown log category '%s'",
          categories[i] ? categories[i] : "(null)");
      return fmi2Error;
    }
  }
  logging_on_ = on != 0;
  return fmi2OK;
}

fmi2Status Instance::setup_experiment(fmi2Boolean, fmi2Real, fmi2Real start,
                                      fmi2Boolean stop_defined, fmi2Real stop) {
  if (!allowed("fmi2SetupExperiment", kInstantiated)) return fmi2Error;
  if (!std::isfinite(start) || (stop_defined && (!std::isfinite(stop) || stop < start))) {
    log(fmi2Error, "logStatusError",
        "fmi2SetupExperiment: startTime %g and stopTime %g must be finite with stop >= start",
        start, stop);
    return fmi2Error;
  }
  start_time_ = time_ = start;
  stop_defined_ = stop_defined != 0;
  stop_time_ = stop;
  return fmi2OK;
}

fmi2Status Instance::enter_initialization_mode() {
  if (!allowed("fmi2EnterInitializationMode", kInstantiated)) return fmi2Error;
  state_ = FmiState::initialization_mode;
  time_ = start_time_;
  return fmi2OK;
}

fmi2Status Instance::exit_initialization_mode() {
  if (!allowed("fmi2ExitInitializationMode", kInit)) return fmi2Error;
  return guarded("fmi2ExitInitializationMode", [&] {
    component_->initialize();
    component_->update_outputs();
    needs_initialize_ = needs_outputs_ = false;
    state_ = FmiState::step_complete;
    return fmi2OK;
  });
}

fmi2Status Instance::terminate() {
  if (!allowed("fmi2Terminate", kStepComplete | kStepFailed)) return fmi2Error;
  return guarded("fmi2Terminate", [&] {
    state_ = FmiState::terminated;
    component_->terminate();
    return fmi2OK;
  });
}

fmi2Status Instance::reset() {
  if (!allowed("fmi2Reset", kResetStates)) return fmi2Error;
  write_start_values();
  state_ = FmiState::instantiated;
  start_time_ = time_ = 0;
  stop_defined_ = false;
  terminated_by_model_ = false;
  return fmi2OK;
}

// Outputs must be consistent with the parameters and inputs set so far: in initialization
// mode the initial state is derived again; afterwards only feedthrough outputs can change.
void Instance::refresh_outputs() {
  if (state_ == FmiState::initialization_mode && needs_initialize_) {
    component_->initialize();
    needs_initialize_ = false;
    needs_outputs_ = true;
  }
  if (needs_outputs_) {
    component_->update_outputs();
    needs_outputs_ = false;
  }
}

const Variable* Instance::lookup(const char* call, fmi2ValueReference vr, Type type) {
  const auto& vars = ports_.variables();
  if (vr >= vars.size()) {
    log(fmi2Error, "logStatusError", "%s: unknown value reference %u (this FMU has 0..%zu)", call,
        vr, vars.size() - 1);
    return nullptr;
  }
  const Variable& v = vars[vr];
  if (v.type != type) {
    const std::string_view type_name = to_string(v.type);
    log(fmi2Error, "logStatusError", "%s: value reference %u is '%s', a %.*s variable", call, vr,
        v.name.c_str(), static_cast<int>(type_name.size()), type_name.data());
    return nullptr;
  }
  return &v;
}

const Variable* Instance::settable(const char* call, fmi2ValueReference vr, Type type) {
  const Variable* v = lookup(call, vr, type);
  if (!v) return nullptr;
  const bool running = state_ == FmiState::step_complete;
  bool ok = false;
  switch (v->causality) {
    case Causality::input:
      ok = true;
      break;
    case Causality::parameter:
      ok = v->variability == Variability::tunable || !running;
      if (!ok) {
        log(fmi2Error, "logStatusError",
            "%s: parameter '%s' is fixed: it can be set only before initialization ends", call,
            v->name.c_str());
        return nullptr;
      }
      break;
    default:
      break;
  }
  if (!ok || v->variability == Variability::constant) {
    const std::string_view causality = to_string(v->causality);
    log(fmi2Error, "logStatusError", "%s: '%s' is %s %.*s variable and cannot be set", call,
        v->name.c_str(), v->variability == Variability::constant ? "a constant" : "an",
        static_cast<int>(causality.size()), causality.data());
    return nullptr;
  }
  return v;
}

namespace {

template <class T>
constexpr Type type_of() {
  if constexpr (std::is_same_v<T, double>)
    return Type::real;
  else if constexpr (std::is_same_v<T, int>)
    return Type::integer;
  else if constexpr (std::is_same_v<T, bool>)
    return Type::boolean;
  else
    return Type::string;
}

// The FMI representation of a stored value, and back.
template <class Fmi, class T>
Fmi to_fmi(const T& v) {
  if constexpr (std::is_same_v<T, bool>)
    return v ? fmi2True : fmi2False;
  else if constexpr (std::is_same_v<T, std::string>)
    return v.c_str();  // valid until changed
  else
    return v;
}

}  // namespace

template <class T, class Fmi>
fmi2Status Instance::get_values(const char* call, const fmi2ValueReference vr[], size_t n,
                                Fmi out[]) {
  if (!allowed(call, kGetStates)) return fmi2Error;
  if (n > 0 && (!vr || !out)) return unsupported(call, "null array argument");
  return guarded(call, [&] {
    if (state_ != FmiState::error) refresh_outputs();
    for (size_t i = 0; i < n; ++i) {
      const Variable* v = lookup(call, vr[i], type_of<T>());
      if (!v) return fmi2Error;
      out[i] = to_fmi<Fmi>(*std::get<T*>(v->value));
    }
    return fmi2OK;
  });
}

// A value the variable may take: finite Reals, within declared bounds, no NULL strings.
template <class T, class Fmi>
bool Instance::acceptable(const char* call, const Variable& v, Fmi x) {
  if constexpr (std::is_same_v<T, double>) {
    if (!std::isfinite(x)) {
      log(fmi2Error, "logStatusError", "%s: '%s' = %g is not a finite number", call, v.name.c_str(),
          x);
      return false;
    }
  }
  if constexpr (std::is_same_v<T, double> || std::is_same_v<T, int>) {
    if ((v.min && x < *v.min) || (v.max && x > *v.max)) {
      log(fmi2Error, "logStatusError", "%s: '%s' = %g is outside [%g, %g]", call, v.name.c_str(),
          static_cast<double>(x), v.min.value_or(-HUGE_VAL), v.max.value_or(HUGE_VAL));
      return false;
    }
  }
  if constexpr (std::is_same_v<T, std::string>) {
    if (!x) {
      log(fmi2Error, "logStatusError", "%s: '%s' = NULL is not a string", call, v.name.c_str());
      return false;
    }
  }
  return true;
}

template <class T, class Fmi>
fmi2Status Instance::set_values(const char* call, const fmi2ValueReference vr[], size_t n,
                                const Fmi in[]) {
  if (!allowed(call, kSetStates)) return fmi2Error;
  if (n > 0 && (!vr || !in)) return unsupported(call, "null array argument");
  // Check everything first, so a rejected call changes nothing.
  for (size_t i = 0; i < n; ++i) {
    const Variable* v = settable(call, vr[i], type_of<T>());
    if (!v || !acceptable<T>(call, *v, in[i])) return fmi2Error;
  }
  return guarded(call, [&] {
    for (size_t i = 0; i < n; ++i) {
      const Variable& v = ports_.variables()[vr[i]];
      if constexpr (std::is_same_v<T, bool>)
        *std::get<bool*>(v.value) = in[i] != fmi2False;
      else
        *std::get<T*>(v.value) = in[i];  // strings are copied, as the standard requires
      if (v.causality == Causality::parameter) needs_initialize_ = true;
    }
    needs_outputs_ = true;
    return fmi2OK;
  });
}

fmi2Status Instance::get_real(const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
  return get_values<double>("fmi2GetReal", vr, n, v);
}
fmi2Status Instance::get_integer(const fmi2ValueReference vr[], size_t n, fmi2Integer v[]) {
  return get_values<int>("fmi2GetInteger", vr, n, v);
}
fmi2Status Instance::get_boolean(const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) {
  return get_values<bool>("fmi2GetBoolean", vr, n, v);
}
fmi2Status Instance::get_string(const fmi2ValueReference vr[], size_t n, fmi2String v[]) {
  return get_values<std::string>("fmi2GetString", vr, n, v);
}
fmi2Status Instance::set_real(const fmi2ValueReference vr[], size_t n, const fmi2Real v[]) {
  return set_values<double>("fmi2SetReal", vr, n, v);
}
fmi2Status Instance::set_integer(const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) {
  return set_values<int>("fmi2SetInteger", vr, n, v);
}
fmi2Status Instance::set_boolean(const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) {
  return set_values<bool>("fmi2SetBoolean", vr, n, v);
}
fmi2Status Instance::set_string(const fmi2ValueReference vr[], size_t n, const fmi2String v[]) {
  return set_values<std::string>("fmi2SetString", vr, n, v);
}

// The state is every variable's value, plus time and the FMI state. Because a component
// keeps all its mutable state in declared variables, this is an exact continuation point.
void Instance::save(Snapshot& s) const {
  s.bytes.clear();
  put_bytes(s.bytes, kMagic, sizeof kMagic);
  put(s.bytes, guid_hash_);
  put(s.bytes, static_cast<std::uint8_t>(state_));
  put(s.bytes, time_);
  put(s.bytes, start_time_);
  put(s.bytes, static_cast<std::uint8_t>(terminated_by_model_));
  put(s.bytes, static_cast<std::uint8_t>(needs_initialize_));
  put(s.bytes, static_cast<std::uint64_t>(ports_.variables().size()));
  for (const auto& v : ports_.variables()) {
    std::visit(
        [&](auto* p) {
          using T = std::remove_pointer_t<decltype(p)>;
          if constexpr (std::is_same_v<T, std::string>) {
            put(s.bytes, static_cast<std::uint64_t>(p->size()));
            put_bytes(s.bytes, p->data(), p->size());
          } else if constexpr (std::is_same_v<T, bool>) {
            put(s.bytes, static_cast<std::uint8_t>(*p));
          } else {
            put(s.bytes, *p);
          }
        },
        v.value);
  }
}

bool Instance::load(const fmi2Byte* bytes, size_t size, const char* call) {
  auto bad = [&](const char* why) {
    log(fmi2Error, "logStatusError", "%s: %s", call, why);
    return false;
  };
  Reader r{bytes, size};
  char magic[8];
  if (!r.get(magic) || std::memcmp(magic, kMagic, 8) != 0)
    return bad("not a state saved by a Lifeline FMU");
  std::uint64_t guid = 0, count = 0;
  std::uint8_t st = 0, term = 0, init = 0;
  double t = 0, t0 = 0;
  if (!r.get(guid) || guid != guid_hash_) return bad("the state was saved by a different FMU");
  if (!r.get(st) || !r.get(t) || !r.get(t0) || !r.get(term) || !r.get(init) || !r.get(count) ||
      st > static_cast<std::uint8_t>(FmiState::fatal) || count != ports_.variables().size())
    return bad("the state is truncated or corrupt");
  // Decode into a scratch copy first so that a corrupt state changes nothing.
  std::vector<Value> values;
  values.reserve(count);
  for (const auto& v : ports_.variables()) {
    bool ok = std::visit(
        [&](auto* p) {
          using T = std::remove_pointer_t<decltype(p)>;
          if constexpr (std::is_same_v<T, std::string>) {
            std::uint64_t n = 0;
            if (!r.get(n) || n > r.left) return false;
            values.emplace_back(std::string(r.p, r.p + n));
            r.p += n;
            r.left -= n;
          } else if constexpr (std::is_same_v<T, bool>) {
            std::uint8_t b = 0;
            if (!r.get(b)) return false;
            values.emplace_back(b != 0);
          } else {
            T x{};
            if (!r.get(x)) return false;
            values.emplace_back(x);
          }
          return true;
        },
        v.value);
    if (!ok) return bad("the state is truncated or corrupt");
  }
  if (r.left != 0) return bad("the state has trailing bytes");
  for (size_t i = 0; i < values.size(); ++i) {
    std::visit(
        [&](auto* p) {
          using T = std::remove_pointer_t<decltype(p)>;
          *p = std::get<T>(values[i]);
        },
        ports_.variables()[i].value);
  }
  state_ = static_cast<FmiState>(st);
  time_ = t;
  start_time_ = t0;
  terminated_by_model_ = term != 0;
  needs_initialize_ = init != 0;
  needs_outputs_ = true;
  return true;
}

fmi2Status Instance::get_fmu_state(fmi2FMUstate* state) {
  if (!allowed("fmi2GetFMUstate", kStateFnStates)) return fmi2Error;
  if (!state) return unsupported("fmi2GetFMUstate", "FMUstate pointer is NULL");
  return guarded("fmi2GetFMUstate", [&] {
    auto* s = static_cast<Snapshot*>(*state);
    if (!s) s = new Snapshot;  // else overwrite the one given, as the standard says
    save(*s);
    *state = s;
    component_->state_saved();
    return fmi2OK;
  });
}

fmi2Status Instance::set_fmu_state(fmi2FMUstate state) {
  if (!allowed("fmi2SetFMUstate", kStateFnStates)) return fmi2Error;
  if (!state) return unsupported("fmi2SetFMUstate", "FMUstate is NULL");
  return guarded("fmi2SetFMUstate", [&] {
    const auto* s = static_cast<const Snapshot*>(state);
    if (!load(s->bytes.data(), s->bytes.size(), "fmi2SetFMUstate")) return fmi2Error;
    component_->restored();
    return fmi2OK;
  });
}

fmi2Status Instance::free_fmu_state(fmi2FMUstate* state) {
  if (!state) return unsupported("fmi2FreeFMUstate", "FMUstate pointer is NULL");
  delete static_cast<Snapshot*>(*state);
  *state = nullptr;
  return fmi2OK;
}

fmi2Status Instance::serialized_size(fmi2FMUstate state, size_t* size) {
  if (!allowed("fmi2SerializedFMUstateSize", kStateFnStates)) return fmi2Error;
  if (!state || !size) return unsupported("fmi2SerializedFMUstateSize", "NULL argument");
  *size = static_cast<const Snapshot*>(state)->bytes.size();
  return fmi2OK;
}

fmi2Status Instance::serialize(fmi2FMUstate state, fmi2Byte out[], size_t size) {
  if (!allowed("fmi2SerializeFMUstate", kStateFnStates)) return fmi2Error;
  if (!state || !out) return unsupported("fmi2SerializeFMUstate", "NULL argument");
  const auto& bytes = static_cast<const Snapshot*>(state)->bytes;
  if (size < bytes.size()) {
    log(fmi2Error, "logStatusError",
        "fmi2SerializeFMUstate: buffer of %zu bytes is smaller than the state (%zu bytes)", size,
        bytes.size());
    return fmi2Error;
  }
  std::memcpy(out, bytes.data(), bytes.size());
  return fmi2OK;
}

fmi2Status Instance::deserialize(const fmi2Byte in[], size_t size, fmi2FMUstate* state) {
  if (!allowed("fmi2DeSerializeFMUstate", kStateFnStates)) return fmi2Error;
  if (!in || !state) return unsupported("fmi2DeSerializeFMUstate", "NULL argument");
  return guarded("fmi2DeSerializeFMUstate", [&] {
    // Validate by decoding into a throw-away snapshot of this instance, then keep the bytes.
    Snapshot current;
    save(current);
    if (!load(in, size, "fmi2DeSerializeFMUstate")) return fmi2Error;
    load(current.bytes.data(), current.bytes.size(), "fmi2DeSerializeFMUstate");
    auto* s = static_cast<Snapshot*>(*state);
    if (!s) s = new Snapshot;
    s->bytes.assign(in, in + size);
    *state = s;
    return fmi2OK;
  });
}

fmi2Status Instance::do_step(fmi2Real t, fmi2Real h, fmi2Boolean) {
  if (!allowed("fmi2DoStep", kStepComplete)) return fmi2Error;
  if (!std::isfinite(t) || !std::isfinite(h) || h <= 0) {
    log(fmi2Error, "logStatusError",
        "fmi2DoStep: communication point %g and step size %g must be finite, step > 0", t, h);
    return fail(fmi2Error);
  }
  // The master's time is authoritative (it may count in integer nanoseconds); a point that
  // is not where the last step ended means a lost or repeated step.
  if (std::fabs(t - time_) > 1e-9 * std::fmax(1.0, std::fabs(t))) {
    log(fmi2Error, "logStatusError",
        "fmi2DoStep: currentCommunicationPoint %.17g is not the FMU's time %.17g", t, time_);
    return fail(fmi2Error);
  }
  return guarded("fmi2DoStep", [&] {
    component_->step(t, h);
    component_->update_outputs();
    needs_outputs_ = false;
    time_ = t + h;
    return fmi2OK;
  });
}

fmi2Status Instance::get_status(fmi2StatusKind kind, fmi2Status* value) {
  if (!allowed("fmi2GetStatus", kStatusStates)) return fmi2Error;
  if (!value) return unsupported("fmi2GetStatus", "NULL value pointer");
  if (kind == fmi2DoStepStatus) {
    // doStep is synchronous here: it never returns Pending, so its status is final.
    log(fmi2Warning, "logStatusWarning",
        "fmi2GetStatus(fmi2DoStepStatus): doStep is synchronous in this FMU");
    return fmi2Discard;
  }
  log(fmi2Warning, "logStatusWarning", "fmi2GetStatus: status kind %d is not provided",
      static_cast<int>(kind));
  return fmi2Discard;
}

fmi2Status Instance::get_real_status(fmi2StatusKind kind, fmi2Real* value) {
  if (!allowed("fmi2GetRealStatus", kStatusStates)) return fmi2Error;
  if (!value) return unsupported("fmi2GetRealStatus", "NULL value pointer");
  if (kind != fmi2LastSuccessfulTime) {
    log(fmi2Warning, "logStatusWarning", "fmi2GetRealStatus: status kind %d is not provided",
        static_cast<int>(kind));
    return fmi2Discard;
  }
  *value = time_;
  return fmi2OK;
}

fmi2Status Instance::get_integer_status(fmi2StatusKind kind, fmi2Integer*) {
  if (!allowed("fmi2GetIntegerStatus", kStatusStates)) return fmi2Error;
  log(fmi2Warning, "logStatusWarning", "fmi2GetIntegerStatus: status kind %d is not provided",
      static_cast<int>(kind));
  return fmi2Discard;
}

fmi2Status Instance::get_boolean_status(fmi2StatusKind kind, fmi2Boolean* value) {
  if (!allowed("fmi2GetBooleanStatus", kStatusStates)) return fmi2Error;
  if (!value) return unsupported("fmi2GetBooleanStatus", "NULL value pointer");
  if (kind != fmi2Terminated) {
    log(fmi2Warning, "logStatusWarning", "fmi2GetBooleanStatus: status kind %d is not provided",
        static_cast<int>(kind));
    return fmi2Discard;
  }
  *value = terminated_by_model_ ? fmi2True : fmi2False;
  return fmi2OK;
}

fmi2Status Instance::get_string_status(fmi2StatusKind kind, fmi2String*) {
  if (!allowed("fmi2GetStringStatus", kStatusStates)) return fmi2Error;
  log(fmi2Warning, "logStatusWarning", "fmi2GetStringStatus: status kind %d is not provided",
      static_cast<int>(kind));
  return fmi2Discard;
}

fmi2Status Instance::unsupported(const char* call, const char* reason) {
  log(fmi2Error, "logStatusError", "%s: %s", call, reason);
  return fmi2Error;
}

}  // namespace lifeline::sdk
