// Importing an FMI 2.0 co-simulation FMU: unpack (safely), parse, dlopen, resolve all 34
// functions, and wrap an instance so that every call's status is checked and every failure
// names the instance, the call and what the FMU logged about it.
#include "fmu.h"

#include <dlfcn.h>
#include <fcntl.h>
#include <unistd.h>
#include <zip.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>

#include "number_text.h"

namespace fs = std::filesystem;

namespace lifeline::master {

namespace {

std::string status_name(fmi2Status s) {
  if (const std::string_view name = fmi::status_name(s); !name.empty()) return std::string(name);
  return "an invalid status (" + std::to_string(static_cast<int>(s)) + ")";
}

// ---- archives -------------------------------------------------------------------------------

struct ZipCloser {
  void operator()(zip_t* z) const { zip_discard(z); }
};
using Zip = std::unique_ptr<zip_t, ZipCloser>;

Zip open_zip(const fs::path& file, const std::string& display) {
  int err = 0;
  zip_t* z = zip_open(file.c_str(), ZIP_RDONLY, &err);
  if (!z) {
    zip_error_t e;
    zip_error_init_with_code(&e, err);
    std::string why = zip_error_strerror(&e);
    zip_error_fini(&e);
    throw ImportError(display + ": not a readable FMU (zip) archive: " + why);
  }
  return Zip(z);
}

// The entry's path relative to the unpack folder, or nullopt if it would land outside it.
// Backslashes count as separators too (archives made on Windows sometimes use them).
std::optional<fs::path> safe_entry_path(std::string name) {
  std::replace(name.begin(), name.end(), '\\', '/');
  if (name.empty() || name.front() == '/') return std::nullopt;
  if (name.size() >= 2 && name[1] == ':') return std::nullopt;  // C:...
  fs::path out;
  std::size_t begin = 0;
  while (begin <= name.size()) {
    std::size_t end = name.find('/', begin);
    if (end == std::string::npos) end = name.size();
    std::string_view part(name.data() + begin, end - begin);
    if (part == "..") return std::nullopt;
    if (!part.empty() && part != ".") out /= std::string(part);
    begin = end + 1;
  }
  return out;
}

void extract_entry(zip_t* z, zip_uint64_t index, const fs::path& target, const std::string& display,
                   const std::string& name) {
  zip_file_t* f = zip_fopen_index(z, index, 0);
  if (!f) throw ImportError(display + ": cannot read \"" + name + "\": " + zip_strerror(z));
  int fd = ::open(target.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) {
    int e = errno;
    zip_fclose(f);
    throw ImportError(display + ": cannot unpack \"" + name + "\": " +
                      (e == EEXIST ? std::string("the archive holds it twice") : std::strerror(e)));
  }
  std::string error;
  char buf[1 << 16];
  for (;;) {
    zip_int64_t got = zip_fread(f, buf, sizeof buf);
    if (got < 0) {
      error = zip_file_strerror(f);
      break;
    }
    if (got == 0) break;
    for (zip_int64_t done = 0; done < got;) {
      ssize_t w = ::write(fd, buf + done, static_cast<std::size_t>(got - done));
      if (w < 0) {
        if (errno == EINTR) continue;
        error = std::strerror(errno);
        break;
      }
      done += w;
    }
    if (!error.empty()) break;
  }
  if (::close(fd) != 0 && error.empty()) error = std::strerror(errno);
  if (zip_fclose(f) != 0 && error.empty()) error = "corrupt data (checksum)";
  if (!error.empty()) throw ImportError(display + ": cannot unpack \"" + name + "\": " + error);
}

void unpack(zip_t* z, const fs::path& dir, const std::string& display) {
  zip_int64_t n = zip_get_num_entries(z, 0);
  for (zip_int64_t i = 0; i < n; ++i) {
    zip_stat_t st;
    zip_stat_init(&st);
    if (zip_stat_index(z, static_cast<zip_uint64_t>(i), 0, &st) != 0 || !(st.valid & ZIP_STAT_NAME))
      throw ImportError(display + ": cannot read entry " + std::to_string(i) + ": " +
                        zip_strerror(z));
    std::string name = st.name;
    auto rel = safe_entry_path(name);
    if (!rel)
      throw ImportError(display + ": refusing the archive entry \"" + name +
                        "\": an absolute path or one with '..' would unpack outside the FMU");
    if (rel->empty()) continue;  // "./"
    fs::path target = dir / *rel;
    try {
      if (name.back() == '/' || name.back() == '\\') {
        fs::create_directories(target);
        continue;
      }
      fs::create_directories(target.parent_path());
    } catch (const fs::filesystem_error& e) {
      throw ImportError(display + ": cannot unpack \"" + name + "\": " + e.code().message());
    }
    extract_entry(z, static_cast<zip_uint64_t>(i), target, display, name);
  }
}

std::string read_text_file(const fs::path& file, const std::string& display) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ImportError(display + ": cannot be read");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw ImportError(display + ": read error");
  return text;
}

bool is_folder(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

void require_exists(const fs::path& p) {
  std::error_code ec;
  if (!fs::exists(p, ec)) throw ImportError(p.string() + ": no such file or folder");
}

// ---- log messages ---------------------------------------------------------------------------

// FMI 2.0, 2.1.5: a message may name variables as #<type><vr># (r, i, b, s); ## is a '#'.
std::string expand_value_references(const ModelDescription& md, std::string_view text) {
  if (text.find('#') == std::string_view::npos) return std::string(text);
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '#') {
      out += text[i];
      continue;
    }
    if (i + 1 < text.size() && text[i + 1] == '#') {
      out += '#';
      ++i;
      continue;
    }
    std::size_t close = text.find('#', i + 1);
    if (close != std::string_view::npos && close > i + 2) {
      char t = text[i + 1];
      std::string_view digits = text.substr(i + 2, close - i - 2);
      fmi2ValueReference vr = 0;
      auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), vr);
      if (ec == std::errc() && end == digits.data() + digits.size()) {
        auto matches = [&](const ScalarVariable& v) {
          if (v.vr != vr) return false;
          switch (t) {
            case 'r':
              return v.type == VarType::real;
            case 'i':
              return v.type == VarType::integer || v.type == VarType::enumeration;
            case 'b':
              return v.type == VarType::boolean;
            case 's':
              return v.type == VarType::string;
          }
          return false;
        };
        auto it = std::find_if(md.variables.begin(), md.variables.end(), matches);
        if (it != md.variables.end()) {
          out += it->name;
          i = close;
          continue;
        }
      }
    }
    out += '#';
  }
  return out;
}

const ScalarVariable* find_by_vr(const ModelDescription& md, char type, fmi2ValueReference vr) {
  for (const auto& v : md.variables) {
    if (v.vr != vr) continue;
    bool same = false;
    switch (type) {
      case 'r':
        same = v.type == VarType::real;
        break;
      case 'i':
        same = v.type == VarType::integer || v.type == VarType::enumeration;
        break;
      case 'b':
        same = v.type == VarType::boolean;
        break;
      case 's':
        same = v.type == VarType::string;
        break;
    }
    if (same) return &v;
  }
  return nullptr;
}

}  // namespace

// ---- Fmu ------------------------------------------------------------------------------------

ModelDescription read_model_description(const fs::path& fmu_file) {
  require_exists(fmu_file);
  if (is_folder(fmu_file)) {
    auto xml = fmu_file / "modelDescription.xml";
    return parse_model_description_text(read_text_file(xml, xml.string()), xml.string());
  }
  const std::string display = fmu_file.string();
  Zip z = open_zip(fmu_file, display);
  zip_int64_t index = zip_name_locate(z.get(), "modelDescription.xml", 0);
  if (index < 0) throw ImportError(display + ": no modelDescription.xml at the archive's root");
  zip_stat_t st;
  zip_stat_init(&st);
  if (zip_stat_index(z.get(), static_cast<zip_uint64_t>(index), 0, &st) != 0)
    throw ImportError(display + ": cannot read modelDescription.xml: " + zip_strerror(z.get()));
  zip_file_t* f = zip_fopen_index(z.get(), static_cast<zip_uint64_t>(index), 0);
  if (!f)
    throw ImportError(display + ": cannot read modelDescription.xml: " + zip_strerror(z.get()));
  std::string text;
  char buf[1 << 16];
  zip_int64_t got = 0;
  while ((got = zip_fread(f, buf, sizeof buf)) > 0) text.append(buf, static_cast<std::size_t>(got));
  std::string error = got < 0 ? zip_file_strerror(f) : "";
  if (zip_fclose(f) != 0 && error.empty()) error = "corrupt data (checksum)";
  if (!error.empty()) throw ImportError(display + ": cannot read modelDescription.xml: " + error);
  return parse_model_description_text(text, display + ": modelDescription.xml");
}

std::shared_ptr<Fmu> Fmu::load(const fs::path& fmu_file) {
  require_exists(fmu_file);
  const std::string display = fmu_file.string();
  std::shared_ptr<Fmu> fmu(new Fmu());  // from here on, its destructor cleans up
  fmu->file_ = fmu_file;

  std::string xml_display;
  if (is_folder(fmu_file)) {
    fmu->unpack_dir_ = fs::absolute(fmu_file).lexically_normal();
    xml_display = (fmu_file / "modelDescription.xml").string();
    if (!fs::exists(fmu->unpack_dir_ / "modelDescription.xml"))
      throw ImportError(display + ": the folder has no modelDescription.xml");
  } else {
    Zip z = open_zip(fmu_file, display);
    std::string tmpl;
    try {
      tmpl = (fs::temp_directory_path() / "lifeline-fmu-XXXXXX").string();
    } catch (const fs::filesystem_error& e) {
      throw ImportError(display + ": no folder to unpack into: " + e.what());
    }
    if (!::mkdtemp(tmpl.data()))
      throw ImportError(display + ": cannot create a folder to unpack into (" + tmpl +
                        "): " + std::strerror(errno));
    fmu->unpack_dir_ = tmpl;
    fmu->owns_unpack_dir_ = true;
    unpack(z.get(), fmu->unpack_dir_, display);
    xml_display = display + ": modelDescription.xml";
    if (!fs::exists(fmu->unpack_dir_ / "modelDescription.xml"))
      throw ImportError(display + ": no modelDescription.xml at the archive's root");
  }
  fmu->description_ = parse_model_description_text(
      read_text_file(fmu->unpack_dir_ / "modelDescription.xml", xml_display), xml_display);
  const auto& md = fmu->description_;

  const std::string rel = "binaries/linux64/" + md.model_identifier + ".so";
  const fs::path library = fmu->unpack_dir_ / rel;
  if (!fs::exists(library)) {
    std::string platforms;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(fmu->unpack_dir_ / "binaries", ec))
      if (e.is_directory())
        platforms += (platforms.empty() ? "" : ", ") + e.path().filename().string();
    throw ImportError(display + ": no binary for this platform: " + rel + " is missing (" +
                      (platforms.empty() ? std::string("the FMU has no binaries at all")
                                         : "the FMU has binaries for " + platforms) +
                      ")");
  }
  ::dlerror();
  fmu->library_ = ::dlopen(library.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!fmu->library_) {
    const char* why = ::dlerror();
    throw ImportError(display + ": cannot load " + rel + ": " + (why ? why : "dlopen failed"));
  }

  std::string missing;
  int n_missing = 0;
#define LIFELINE_FMI2_RESOLVE(name)                                              \
  fmu->api_.name = reinterpret_cast<name##TYPE*>(::dlsym(fmu->library_, #name)); \
  if (!fmu->api_.name) {                                                         \
    missing += (missing.empty() ? "" : ", ") + std::string(#name);               \
    ++n_missing;                                                                 \
  }
  LIFELINE_FMI2_CS_FUNCTIONS(LIFELINE_FMI2_RESOLVE)
#undef LIFELINE_FMI2_RESOLVE
  if (n_missing > 0)
    throw ImportError(
        display + ": " + rel + " does not export " +
        (n_missing == 1 ? "the function " : std::to_string(n_missing) + " required functions: ") +
        missing);

  const char* version = fmu->api_.fmi2GetVersion();
  if (!version || std::string_view(version) != fmi2Version)
    throw ImportError(display + ": fmi2GetVersion() returned \"" + (version ? version : "(null)") +
                      "\", not \"" fmi2Version "\"");
  const char* platform = fmu->api_.fmi2GetTypesPlatform();
  if (!platform || std::string_view(platform) != fmi2TypesPlatform)
    throw ImportError(display + ": fmi2GetTypesPlatform() returned \"" +
                      (platform ? platform : "(null)") + "\", not \"" fmi2TypesPlatform "\"");
  return fmu;
}

Fmu::~Fmu() {
  if (library_) ::dlclose(library_);
  if (owns_unpack_dir_ && !unpack_dir_.empty()) {
    std::error_code ec;
    fs::remove_all(unpack_dir_, ec);
  }
}

std::string Fmu::resource_uri() const {
  static constexpr char hex[] = "0123456789ABCDEF";
  const std::string path = (unpack_dir_ / "resources").string();
  std::string uri = "file://";
  for (unsigned char c : path) {
    bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                 c == '-' || c == '.' || c == '_' || c == '~' || c == '/';
    if (plain) {
      uri += static_cast<char>(c);
    } else {
      uri += '%';
      uri += hex[c >> 4];
      uri += hex[c & 15];
    }
  }
  return uri;
}

// ---- FmuInstance ----------------------------------------------------------------------------

FmuInstance::FmuInstance(std::shared_ptr<Fmu> fmu, std::string instance_name, FmuLogSink sink,
                         bool logging_on)
    : fmu_(std::move(fmu)), name_(std::move(instance_name)), sink_(std::move(sink)) {
  if (!fmu_) throw std::invalid_argument("FmuInstance: no FMU");
  const auto& md = fmu_->description();
  if (md.can_be_instantiated_only_once && fmu_->live_instances_ > 0)
    throw FmiError("instance '" + name_ + "': " + fmu_->file().string() +
                       " can be instantiated only once per process "
                       "(canBeInstantiatedOnlyOncePerProcess) and already is",
                   fmi2Error);
  callbacks_.reset(
      new fmi2CallbackFunctions{&FmuInstance::logger, &std::calloc, &std::free, nullptr, this});
  const std::string uri = fmu_->resource_uri();
  component_ =
      fmu_->api().fmi2Instantiate(name_.c_str(), fmi2CoSimulation, md.guid.c_str(), uri.c_str(),
                                  callbacks_.get(), fmi2False, logging_on ? fmi2True : fmi2False);
  if (!component_) {
    std::string why = !last_error_.empty()     ? last_error_
                      : !last_message_.empty() ? last_message_
                                               : "(the FMU logged no reason)";
    throw FmiError(
        "instance '" + name_ + "': fmi2Instantiate(guid=" + md.guid + ") returned NULL: " + why,
        fmi2Error);
  }
  ++fmu_->live_instances_;
}

FmuInstance::~FmuInstance() {
  if (!component_) return;
  --fmu_->live_instances_;
  // After fmi2Fatal the standard allows no further call into the FMU; leak the instance.
  if (worst_ == fmi2Fatal) return;
  const auto& api = fmu_->api();
  if (initialized_ && !terminated_ && !failed_) api.fmi2Terminate(component_);
  api.fmi2FreeInstance(component_);
}

void FmuInstance::logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status,
                         fmi2String category, fmi2String message, ...) {
  char stack[1024];
  std::string heap;
  const char* text = "";
  if (message) {
    va_list args, again;
    va_start(args, message);
    va_copy(again, args);
    int n = std::vsnprintf(stack, sizeof stack, message, args);
    va_end(args);
    if (n < 0) {
      text = message;  // not a valid format: show it as it is
    } else if (static_cast<std::size_t>(n) < sizeof stack) {
      text = stack;
    } else {
      try {
        heap.resize(static_cast<std::size_t>(n));
        std::vsnprintf(heap.data(), heap.size() + 1, message, again);
        text = heap.c_str();
      } catch (...) {
        text = stack;  // truncated, but something
      }
    }
    va_end(again);
  }
  auto* self = static_cast<FmuInstance*>(env);
  if (!self) {  // the FMU did not pass back the environment it was given
    std::fprintf(stderr, "[%s] %s\n", instance ? instance : "?", text);
    return;
  }
  try {
    std::string msg = expand_value_references(self->fmu_->description(), text);
    ++self->messages_logged_;
    self->last_message_ = msg;
    if (status == fmi2Error || status == fmi2Fatal) {
      self->last_error_ = msg;
      self->last_error_seq_ = self->messages_logged_;
    }
    if (self->sink_)
      self->sink_(FmuLogMessage{instance ? instance : self->name_, status, category ? category : "",
                                std::move(msg)});
  } catch (...) {
    // Never let an exception cross the FMU's C frames.
  }
}

void FmuInstance::fail(const std::string& call, fmi2Status status) {
  if (status != fmi2Discard && status != fmi2Pending) failed_ = true;
  if (status == fmi2Fatal || static_cast<int>(status) > static_cast<int>(fmi2Pending))
    worst_ = fmi2Fatal;
  else if (status > worst_)
    worst_ = status;
  std::string why;
  if (last_error_seq_ > call_mark_)
    why = last_error_;
  else if (messages_logged_ > call_mark_)
    why = last_message_;
  else
    why = "(the FMU logged no message)";
  if (status == fmi2Pending) why = "asynchronous steps are not supported; " + why;
  throw FmiError(
      "instance '" + name_ + "': " + call + " returned " + status_name(status) + ": " + why,
      status);
}

void FmuInstance::fail_values(const char* call, char type, const fmi2ValueReference* vr,
                              std::size_t n, const void* values, fmi2Status status) {
  std::string args;
  const std::size_t shown = std::min<std::size_t>(n, 4);
  for (std::size_t i = 0; i < shown; ++i) {
    if (i) args += ", ";
    const ScalarVariable* v = find_by_vr(description(), type, vr[i]);
    args += v ? v->name : "vr " + std::to_string(vr[i]);
    if (!values) continue;
    args += '=';
    switch (type) {
      case 'r':
        args += common::number_text(static_cast<const double*>(values)[i]);
        break;
      case 'i':
        args += std::to_string(static_cast<const int*>(values)[i]);
        break;
      case 'b':
        args += static_cast<const int*>(values)[i] ? "true" : "false";
        break;
      case 's': {
        const char* s = static_cast<const char* const*>(values)[i];
        args += s ? "\"" + std::string(s) + "\"" : "NULL";
        break;
      }
    }
  }
  if (n > shown) args += ", ... (" + std::to_string(n) + " values)";
  fail(std::string(call) + "(" + args + ")", status);
}

namespace {
inline bool ok(fmi2Status s) {
  return s == fmi2OK || s == fmi2Warning;
}
}  // namespace

void FmuInstance::setup_experiment(double start, std::optional<double> stop,
                                   std::optional<double> tol) {
  call_mark_ = messages_logged_;
  fmi2Status s =
      fmu_->api().fmi2SetupExperiment(component_, tol ? fmi2True : fmi2False, tol.value_or(0.0),
                                      start, stop ? fmi2True : fmi2False, stop.value_or(0.0));
  if (!ok(s))
    fail("fmi2SetupExperiment(start=" + common::number_text(start) +
             (stop ? ", stop=" + common::number_text(*stop) : std::string()) +
             (tol ? ", tolerance=" + common::number_text(*tol) : std::string()) + ")",
         s);
}

void FmuInstance::enter_initialization_mode() {
  call_mark_ = messages_logged_;
  fmi2Status s = fmu_->api().fmi2EnterInitializationMode(component_);
  if (!ok(s)) fail("fmi2EnterInitializationMode()", s);
}

void FmuInstance::exit_initialization_mode() {
  call_mark_ = messages_logged_;
  fmi2Status s = fmu_->api().fmi2ExitInitializationMode(component_);
  if (!ok(s)) fail("fmi2ExitInitializationMode()", s);
  initialized_ = true;
}

fmi2Status FmuInstance::do_step(double t, double h) {
  call_mark_ = messages_logged_;
  fmi2Status s = fmu_->api().fmi2DoStep(component_, t, h, fmi2True);
  if (s == fmi2OK || s == fmi2Warning || s == fmi2Discard) {
    if (s > worst_) worst_ = s;
    return s;
  }
  fail("fmi2DoStep(t=" + common::number_text(t) + ", h=" + common::number_text(h) + ")", s);
}

void FmuInstance::terminate() {
  call_mark_ = messages_logged_;
  fmi2Status s = fmu_->api().fmi2Terminate(component_);
  terminated_ = true;
  if (!ok(s)) fail("fmi2Terminate()", s);
}

#define LIFELINE_SET_GET(method, fn, type_char, value_type, show_values)                \
  void FmuInstance::method(const fmi2ValueReference* vr, std::size_t n, value_type v) { \
    if (n == 0) return;                                                                 \
    call_mark_ = messages_logged_;                                                      \
    fmi2Status s = fmu_->api().fn(component_, vr, n, v);                                \
    if (!ok(s)) fail_values(#fn, type_char, vr, n, show_values ? v : nullptr, s);       \
  }
LIFELINE_SET_GET(set_real, fmi2SetReal, 'r', const double*, true)
LIFELINE_SET_GET(set_integer, fmi2SetInteger, 'i', const int*, true)
LIFELINE_SET_GET(set_boolean, fmi2SetBoolean, 'b', const int*, true)
LIFELINE_SET_GET(set_string, fmi2SetString, 's', const char* const*, true)
LIFELINE_SET_GET(get_real, fmi2GetReal, 'r', double*, false)
LIFELINE_SET_GET(get_integer, fmi2GetInteger, 'i', int*, false)
LIFELINE_SET_GET(get_boolean, fmi2GetBoolean, 'b', int*, false)
LIFELINE_SET_GET(get_string, fmi2GetString, 's', const char**, false)
#undef LIFELINE_SET_GET

void FmuInstance::set_from_text(const ScalarVariable& var, const std::string& text) {
  auto bad = [&](const std::string& why) {
    throw ImportError("variable '" + var.name + "' (" + std::string(to_string(var.type)) + "): \"" +
                      text + "\" " + why);
  };
  std::string_view s = text;
  switch (var.type) {
    case VarType::real: {
      if (!s.empty() && s.front() == '+') s.remove_prefix(1);
      double d = 0;
      auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), d);
      if (ec == std::errc::result_out_of_range) bad("is out of range for a Real");
      if (s.empty() || ec != std::errc() || end != s.data() + s.size()) bad("is not a number");
      if (!std::isfinite(d)) bad("is not a finite number");
      set_real(&var.vr, 1, &d);
      return;
    }
    case VarType::integer:
    case VarType::enumeration: {
      if (!s.empty() && s.front() == '+') s.remove_prefix(1);
      int i = 0;
      auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), i);
      if (ec == std::errc::result_out_of_range && end == s.data() + s.size())
        bad("is out of range for a 32-bit Integer");
      if (s.empty() || ec != std::errc() || end != s.data() + s.size()) bad("is not an integer");
      set_integer(&var.vr, 1, &i);
      return;
    }
    case VarType::boolean: {
      int b = 0;
      if (s == "true" || s == "1")
        b = fmi2True;
      else if (s == "false" || s == "0")
        b = fmi2False;
      else
        bad("is not a Boolean (true, false, 1 or 0)");
      set_boolean(&var.vr, 1, &b);
      return;
    }
    case VarType::string: {
      const char* p = text.c_str();
      set_string(&var.vr, 1, &p);
      return;
    }
  }
}

std::optional<bool> FmuInstance::terminated_status() {
  fmi2Boolean b = fmi2False;
  call_mark_ = messages_logged_;
  fmi2Status s = fmu_->api().fmi2GetBooleanStatus(component_, fmi2Terminated, &b);
  if (ok(s)) return b != fmi2False;
  if (s >= fmi2Error) failed_ = true;
  if (s == fmi2Fatal) worst_ = fmi2Fatal;
  return std::nullopt;
}

std::optional<double> FmuInstance::last_successful_time() {
  fmi2Real t = 0;
  call_mark_ = messages_logged_;
  fmi2Status s = fmu_->api().fmi2GetRealStatus(component_, fmi2LastSuccessfulTime, &t);
  if (ok(s)) return t;
  if (s >= fmi2Error) failed_ = true;
  if (s == fmi2Fatal) worst_ = fmi2Fatal;
  return std::nullopt;
}

}  // namespace lifeline::master
