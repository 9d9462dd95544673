// The scripted operator: parser and evaluation of the plain-text drill timeline (script.h).
#include "script.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>

namespace lifeline::devices {

namespace {

// ICD.md panel names, in the order of Reading.
constexpr std::array<std::string_view, reading_count> kReadingNames{
    "pwr_switch", "mode_switch", "joy.x", "joy.y", "joy.z", "joy.rot", "aah_button", "rtrn_button"};

bool is_joystick(Reading r) {
  return r == Reading::joy_x || r == Reading::joy_y || r == Reading::joy_z || r == Reading::joy_rot;
}

std::string valid_names() {
  std::string out;
  for (const auto name : kReadingNames) {
    if (!out.empty()) out += ", ";
    out += name;
  }
  return out;
}

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

// Splits a line (comment already removed) at whitespace.
std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_space(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !is_space(line[i])) ++i;
    if (i > start) fields.push_back(line.substr(start, i - start));
  }
  return fields;
}

// A finite decimal number, the whole field ("1", "0.25", "+1", "-0.5", "2e-3"). from_chars
// alone would take "inf" and "nan" and stop at the first bad character of "1.0s".
bool parse_number(std::string_view field, double& out) {
  std::string_view digits = field;
  // from_chars does not take a leading '+', which is natural for a joystick deflection.
  if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
  if (digits.size() != field.size() && (digits.empty() || digits.front() == '-')) return false;
  double value = 0;
  const auto res = std::from_chars(digits.data(), digits.data() + digits.size(), value,
                                   std::chars_format::general);
  if (res.ec != std::errc() || res.ptr != digits.data() + digits.size()) return false;
  if (!std::isfinite(value)) return false;
  out = value;
  return true;
}

std::string quoted(std::string_view s) {
  return "'" + std::string(s) + "'";
}

// Shortest round-trip form of a number for messages.
std::string number_text(double v) {
  std::array<char, 32> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), res.ptr);
}

[[noreturn]] void fail(std::string_view source, int line, const std::string& message) {
  throw ScriptError(std::string(source) + ":" + std::to_string(line) + ": " + message);
}

}  // namespace

std::string_view reading_name(Reading r) {
  const int i = static_cast<int>(r);
  if (i < 0 || i >= reading_count) return "?";
  return kReadingNames[static_cast<std::size_t>(i)];
}

bool parse_reading(std::string_view name, Reading& out) {
  for (int i = 0; i < reading_count; ++i) {
    if (kReadingNames[static_cast<std::size_t>(i)] == name) {
      out = static_cast<Reading>(i);
      return true;
    }
  }
  return false;
}

Script parse_script(std::string_view text, std::string_view source_name) {
  Script script;
  int line_no = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    ++line_no;
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    if (const std::size_t hash = line.find('#'); hash != std::string_view::npos) {
      line = line.substr(0, hash);
    }
    const auto fields = split_fields(line);
    if (fields.empty()) continue;

    ScriptEvent ev;
    ev.line = line_no;
    if (!parse_number(fields[0], ev.time)) {
      fail(source_name, line_no, "bad number " + quoted(fields[0]) + " for time");
    }
    if (ev.time < 0) {
      fail(source_name, line_no, "time must be non-negative, got " + number_text(ev.time));
    }
    if (fields.size() < 2) {
      fail(source_name, line_no,
           "missing reading and value (expected TIME READING VALUE [for DURATION])");
    }
    if (!parse_reading(fields[1], ev.reading)) {
      fail(source_name, line_no,
           "unknown reading " + quoted(fields[1]) + " (valid: " + valid_names() + ")");
    }
    const std::string name(reading_name(ev.reading));
    if (fields.size() < 3) {
      fail(source_name, line_no,
           "missing value for " + name + " (expected TIME READING VALUE [for DURATION])");
    }
    if (!parse_number(fields[2], ev.value)) {
      fail(source_name, line_no, "bad number " + quoted(fields[2]) + " for value of " + name);
    }
    // Toggles and buttons read [0, 1], joystick axes [-1, 1] (ICD.md).
    const double lo = is_joystick(ev.reading) ? -1.0 : 0.0;
    if (ev.value < lo || ev.value > 1.0) {
      fail(source_name, line_no,
           "value " + number_text(ev.value) + " for " + name + " out of range [" + number_text(lo) +
               ", 1]");
    }
    std::size_t used = 3;
    if (fields.size() > 3 && fields[3] == "for") {
      if (fields.size() < 5) fail(source_name, line_no, "missing duration after 'for'");
      if (!parse_number(fields[4], ev.duration)) {
        fail(source_name, line_no, "bad number " + quoted(fields[4]) + " for duration");
      }
      if (!(ev.duration > 0)) {
        fail(source_name, line_no, "duration must be positive, got " + number_text(ev.duration));
      }
      used = 5;
    }
    if (fields.size() > used) {
      fail(source_name, line_no, "trailing garbage " + quoted(fields[used]));
    }
    script.events.push_back(ev);
  }
  // Events may be written out of order; evaluate() wants them by time, and equal times keep
  // the order of the text so the later line wins.
  std::stable_sort(script.events.begin(), script.events.end(),
                   [](const ScriptEvent& a, const ScriptEvent& b) { return a.time < b.time; });
  return script;
}

Script load_script(const std::string& path) {
  const auto fail_read = [&path](int err) {
    throw ScriptError(path + ": cannot read: " + std::strerror(err));
  };
  errno = 0;
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"),
                                                          &std::fclose);
  if (!f) fail_read(errno);
  std::string text;
  std::array<char, 4096> buf{};
  for (;;) {
    const std::size_t n = std::fread(buf.data(), 1, buf.size(), f.get());
    text.append(buf.data(), n);
    if (n < buf.size()) break;
  }
  // fopen succeeds on a directory on Linux; the read then fails with EISDIR.
  if (std::ferror(f.get())) fail_read(errno != 0 ? errno : EIO);
  return parse_script(text, path);
}

PanelReadings evaluate(const Script& script, double t) {
  PanelReadings out{};  // every reading starts at 0
  for (const ScriptEvent& ev : script.events) {
    if (ev.time > t) continue;  // not yet (events are sorted, but a hand-built script may not be)
    // A press (duration > 0) reads its value until time + duration and 0 from then on; the
    // latest event touching a reading decides, so a later event overrides a release too.
    const bool released = ev.duration > 0 && t >= ev.time + ev.duration;
    out[static_cast<std::size_t>(ev.reading)] = released ? 0.0 : ev.value;
  }
  return out;
}

}  // namespace lifeline::devices
