// The scripted operator: a timeline of panel readings, so a drill runs with no person and no
// hands. A script is plain text, one event a line:
//
//   # time [s]   reading       value   [for DURATION [s]]
//   1.0          pwr_switch    1
//   2.0          aah_button    1       for 0.3
//
// A reading holds its value from its time on; "for D" returns it to 0 at time + D (a press).
// Readings are the panel names of ICD.md: pwr_switch, mode_switch, joy.x, joy.y, joy.z,
// joy.rot, aah_button, rtrn_button. Plain text rather than YAML keeps the FMU free of a
// YAML library, and line numbers make errors precise.
#pragma once

#include <array>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace lifeline::devices {

enum class Reading : int {
  pwr_switch, mode_switch, joy_x, joy_y, joy_z, joy_rot, aah_button, rtrn_button, count
};
constexpr int reading_count = static_cast<int>(Reading::count);

// The ICD name of a reading ("joy.x"), and the reverse lookup (false if unknown).
std::string_view reading_name(Reading r);
bool parse_reading(std::string_view name, Reading& out);

struct ScriptEvent {
  double time = 0;      // s
  Reading reading{};
  double value = 0;
  double duration = 0;  // s; 0 = hold, > 0 = back to 0 at time + duration
  int line = 0;         // 1-based line in the source text
};

struct Script {
  std::vector<ScriptEvent> events;  // in time order (stable for equal times)
};

// Thrown with "SOURCE:LINE: message" (SOURCE is the file name or label given).
struct ScriptError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

Script parse_script(std::string_view text, std::string_view source_name);
Script load_script(const std::string& path);  // ScriptError also for an unreadable file

using PanelReadings = std::array<double, reading_count>;

// The readings at time t: a pure function of t, so state save/restore needs no cursor.
PanelReadings evaluate(const Script& script, double t);

}  // namespace lifeline::devices
