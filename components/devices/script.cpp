// The scripted operator: parser and evaluation of the plain-text drill timeline (script.h).
#include "script.h"
#include "messages.h"
#include "text_file.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <numbers>

#include "gestures.h"
#include "world/hand.h"
#include "world/panel.h"

namespace lifeline::devices {

// The text helpers the trace reader uses too, so that both word their errors alike.
using tracker::number_text;
using tracker::quoted;
using tracker::read_text_file;

namespace {

// The panel's names (world/panel.h), in the order of Reading.
constexpr const auto& kReadingNames = world::kReadingNames;
static_assert(kReadingNames.size() == reading_count);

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

[[noreturn]] void fail(std::string_view source, int line, const std::string& message) {
  throw ScriptError(source, line, message);
}

constexpr const char* kCoordinates = "(valid: left.qd[K], right.qd[K], K = 1..21)";

// Hand coordinates are told from readings by their shape: a side's prefix or an index.
bool looks_like_coordinate(std::string_view name) {
  return name.find('[') != std::string_view::npos || name.starts_with("left.") ||
         name.starts_with("right.");
}

constexpr std::array<std::string_view, kHeadAngles> kHeadAngleNames{"head.yaw", "head.pitch",
                                                                    "head.roll"};

enum class CoordinateParse { ok, unknown, out_of_range, rate };

// "right.qd[7]" -> right, 6. K is written as the ICD writes it: digits, no sign, no leading 0.
CoordinateParse parse_coordinate(std::string_view name, Hand& hand, int& coordinate) {
  Hand side = Hand::left;
  std::string_view rest = name;
  if (rest.starts_with("left.")) {
    rest.remove_prefix(5);
  } else if (rest.starts_with("right.")) {
    side = Hand::right;
    rest.remove_prefix(6);
  } else {
    return CoordinateParse::unknown;
  }
  bool is_rate = false;
  if (rest.starts_with("qd_dot[")) {
    is_rate = true;
    rest.remove_prefix(7);
  } else if (rest.starts_with("qd[")) {
    rest.remove_prefix(3);
  } else {
    return CoordinateParse::unknown;
  }
  if (rest.size() < 2 || rest.back() != ']') return CoordinateParse::unknown;
  rest.remove_suffix(1);
  if ((rest.front() == '0' && rest.size() > 1) || rest.size() > 9) return CoordinateParse::unknown;
  int k = 0;
  for (const char c : rest) {
    if (c < '0' || c > '9') return CoordinateParse::unknown;
    k = 10 * k + (c - '0');
  }
  if (is_rate) return CoordinateParse::rate;
  if (k < 1 || k > kHandCoordinates) return CoordinateParse::out_of_range;
  hand = side;
  coordinate = k - 1;
  return CoordinateParse::ok;
}

// The rules an event obeys however it was written (a line of text or a drill's event).

void check_time(double time, std::string_view source_name, int line_no) {
  if (time < 0) {
    fail(source_name, line_no, "time must be non-negative, got " + number_text(time));
  }
}

Reading reading_named(std::string_view name, std::string_view source_name, int line_no) {
  Reading reading{};
  if (!parse_reading(name, reading)) {
    fail(source_name, line_no,
         "unknown reading " + quoted(name) + " (valid: " + valid_names() + ")");
  }
  return reading;
}

// Toggles and buttons read [0, 1], joystick axes [-1, 1] (docs/interfaces.md).
void check_reading_value(Reading reading, double value, std::string_view source_name, int line_no) {
  const double lo = is_joystick(reading) ? -1.0 : 0.0;
  if (value < lo || value > 1.0) {
    fail(source_name, line_no,
         "value " + number_text(value) + " for " + std::string(reading_name(reading)) +
             " out of range [" + number_text(lo) + ", 1]");
  }
}

void check_hold(double duration, std::string_view source_name, int line_no) {
  if (!(duration > 0)) {
    fail(source_name, line_no, "duration must be positive, got " + number_text(duration));
  }
}

void check_move_duration(double duration, std::string_view source_name, int line_no) {
  if (duration < 0) {
    fail(source_name, line_no,
         "duration must be non-negative (0 jumps), got " + number_text(duration));
  }
}

// A panel event: TIME READING VALUE [for DURATION].
ScriptEvent parse_event(const std::vector<std::string_view>& fields, double time,
                        std::string_view source_name, int line_no) {
  ScriptEvent ev;
  ev.line = line_no;
  ev.time = time;
  ev.reading = reading_named(fields[1], source_name, line_no);
  const std::string name(reading_name(ev.reading));
  if (fields.size() < 3) {
    fail(source_name, line_no,
         "missing value for " + name + " (expected TIME READING VALUE [for DURATION])");
  }
  if (!parse_number(fields[2], ev.value)) {
    fail(source_name, line_no, "bad number " + quoted(fields[2]) + " for value of " + name);
  }
  check_reading_value(ev.reading, ev.value, source_name, line_no);
  std::size_t used = 3;
  if (fields.size() > 3 && fields[3] == "for") {
    if (fields.size() < 5) fail(source_name, line_no, "missing duration after 'for'");
    if (!parse_number(fields[4], ev.duration)) {
      fail(source_name, line_no, "bad number " + quoted(fields[4]) + " for duration");
    }
    check_hold(ev.duration, source_name, line_no);
    used = 5;
  } else if (fields.size() > 3 && fields[3] == "over") {
    fail(source_name, line_no,
         "'over' goes with a hand coordinate (left.qd[K], right.qd[K]) or a head angle; " + name +
             " takes 'for DURATION'");
  }
  if (fields.size() > used) {
    fail(source_name, line_no, "trailing garbage " + quoted(fields[used]));
  }
  return ev;
}

// The rest of a move's line: VALUE [over DURATION].
void parse_value_over(const std::vector<std::string_view>& fields, std::string_view written,
                      std::string_view source_name, int line_no, double& to, double& duration) {
  const std::string name(written);
  if (fields.size() < 3) {
    fail(source_name, line_no,
         "missing value for " + name + " (expected TIME " + name + " VALUE [over DURATION])");
  }
  if (!parse_number(fields[2], to)) {
    fail(source_name, line_no, "bad number " + quoted(fields[2]) + " for value of " + name);
  }
  std::size_t used = 3;
  if (fields.size() > 3 && fields[3] == "over") {
    if (fields.size() < 5) fail(source_name, line_no, "missing duration after 'over'");
    if (!parse_number(fields[4], duration)) {
      fail(source_name, line_no, "bad number " + quoted(fields[4]) + " for duration");
    }
    check_move_duration(duration, source_name, line_no);
    used = 5;
  } else if (fields.size() > 3 && fields[3] == "for") {
    fail(source_name, line_no,
         "'for' goes with a panel reading; " + name + " moves with 'over DURATION'");
  }
  if (fields.size() > used) {
    fail(source_name, line_no, "trailing garbage " + quoted(fields[used]));
  }
}

// A hand move's target, SIDE.qd[K], into m.hand and m.coordinate.
void hand_target(std::string_view written, HandMove& m, std::string_view source_name, int line_no) {
  switch (parse_coordinate(written, m.hand, m.coordinate)) {
    case CoordinateParse::ok:
      break;
    case CoordinateParse::out_of_range:
      fail(source_name, line_no,
           "coordinate " + quoted(written) + " out of range (K = 1.." +
               std::to_string(kHandCoordinates) + ")");
    case CoordinateParse::rate: {
      std::string target(written);
      target.replace(target.find("qd_dot["), 7, "qd[");
      fail(source_name, line_no,
           quoted(written) + " is the rate of a move and follows from it: move " + target +
               " instead");
    }
    case CoordinateParse::unknown:
      fail(source_name, line_no, "unknown coordinate " + quoted(written) + " " + kCoordinates);
  }
}

// A hand move: TIME SIDE.qd[K] VALUE [over DURATION].
HandMove parse_move(const std::vector<std::string_view>& fields, double time,
                    std::string_view source_name, int line_no) {
  HandMove m;
  m.line = line_no;
  m.time = time;
  hand_target(fields[1], m, source_name, line_no);
  parse_value_over(fields, fields[1], source_name, line_no, m.to, m.duration);
  return m;
}

int head_axis(std::string_view written, std::string_view source_name, int line_no) {
  int axis = 0;
  if (!parse_head_angle(written, axis)) {
    fail(source_name, line_no,
         "unknown head angle " + quoted(written) + " (valid: head.yaw, head.pitch, head.roll)");
  }
  return axis;
}

void check_head_angle(std::string_view written, double to, std::string_view source_name,
                      int line_no) {
  if (std::abs(to) > std::numbers::pi) {
    fail(source_name, line_no,
         "value " + number_text(to) + " for " + std::string(written) +
             " out of range [-pi, pi] rad");
  }
}

// A head move: TIME head.ANGLE VALUE [over DURATION].
HeadMove parse_head_move(const std::vector<std::string_view>& fields, double time,
                         std::string_view source_name, int line_no) {
  HeadMove m;
  m.line = line_no;
  m.time = time;
  m.axis = head_axis(fields[1], source_name, line_no);
  parse_value_over(fields, fields[1], source_name, line_no, m.to, m.duration);
  check_head_angle(fields[1], m.to, source_name, line_no);
  return m;
}

// How far along a move is at t: 0 before it, 1 from its end on (at once for a jump).
template <class Move>
double progress(const Move& m, double t) {
  if (t < m.time) return 0.0;
  if (!(m.duration > 0) || t >= m.time + m.duration) return 1.0;
  return (t - m.time) / m.duration;
}

// The fraction of the way covered at progress u, and its derivative d/du.
double shape(HandProfile profile, double u) {
  if (profile == HandProfile::linear) return u;
  return u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
}
double shape_rate(HandProfile profile, double u) {
  if (profile == HandProfile::linear) return 1.0;
  return 30.0 * u * u * (1.0 + u * (-2.0 + u));
}

template <class Move>
double position_at(const Move& m, double t) {
  const double s = progress(m, t);
  // The end exactly, not from + (to - from), which may miss it by a rounding.
  return s >= 1.0 ? m.to : m.from + shape(m.profile, s) * (m.to - m.from);
}

// A gesture line: TIME SIDE GESTURE ARGUMENTS (script.h).
bool is_side(std::string_view field) {
  return field == "left" || field == "right";
}

Gesture parse_gesture(const std::vector<std::string_view>& fields, double time,
                      std::string_view source_name, int line_no) {
  Gesture g;
  g.time = time;
  g.line = line_no;
  g.hand = fields[1] == "left" ? Hand::left : Hand::right;
  if (fields.size() < 3) {
    fail(source_name, line_no,
         "missing gesture after " + quoted(fields[1]) +
             " (reach, press, flip, grasp, deflect, release, push)");
  }
  const std::string_view kind = fields[2];
  std::size_t used = 3;
  const auto element = [&](const char* what) -> std::string_view {
    if (fields.size() <= used) fail(source_name, line_no, std::string("missing ") + what);
    return fields[used++];
  };
  const auto seconds_after = [&](std::string_view word, double& out) {
    if (fields.size() > used && fields[used] == word) {
      if (fields.size() <= used + 1) {
        fail(source_name, line_no, "missing duration after " + quoted(word));
      }
      if (!parse_number(fields[used + 1], out)) {
        fail(source_name, line_no, "bad number " + quoted(fields[used + 1]) + " for duration");
      }
      if (!(out > 0)) {
        fail(source_name, line_no, "duration must be positive, got " + number_text(out));
      }
      used += 2;
    }
  };
  if (kind == "reach") {
    g.kind = GestureKind::reach;
    const std::string_view e = element("element to reach");
    if (e == "joystick") {
      g.joystick = true;
    } else if (!parse_reading(e, g.element) || is_joystick(g.element)) {
      fail(source_name, line_no,
           "cannot reach " + quoted(e) +
               " (valid: pwr_switch, mode_switch, rtrn_button, aah_button, joystick)");
    }
  } else if (kind == "press") {
    g.kind = GestureKind::press;
    const std::string_view e = element("button to press");
    if (!parse_reading(e, g.element) ||
        (g.element != Reading::rtrn_button && g.element != Reading::aah_button)) {
      fail(source_name, line_no, "cannot press " + quoted(e) + " (valid: rtrn_button, aah_button)");
    }
    g.duration = kHoldSeconds;
    seconds_after("for", g.duration);
  } else if (kind == "flip") {
    g.kind = GestureKind::flip;
    const std::string_view e = element("switch to flip");
    if (!parse_reading(e, g.element) ||
        (g.element != Reading::pwr_switch && g.element != Reading::mode_switch)) {
      fail(source_name, line_no, "cannot flip " + quoted(e) + " (valid: pwr_switch, mode_switch)");
    }
    const std::string_view to = element("'on' or 'off' after the switch");
    if (to != "on" && to != "off") {
      fail(source_name, line_no, "expected 'on' or 'off', got " + quoted(to));
    }
    g.value = to == "on" ? 1.0 : 0.0;
  } else if (kind == "grasp") {
    g.kind = GestureKind::grasp;
    const std::string_view e = element("'joystick' after grasp");
    if (e != "joystick") {
      fail(source_name, line_no, "cannot grasp " + quoted(e) + " (valid: joystick)");
    }
    g.joystick = true;
  } else if (kind == "deflect") {
    g.kind = GestureKind::deflect;
    const std::string_view e = element("axis to deflect");
    if (!parse_reading(e, g.element) || !is_joystick(g.element)) {
      fail(source_name, line_no,
           "cannot deflect " + quoted(e) + " (valid: joy.x, joy.y, joy.z, joy.rot)");
    }
    const std::string_view v = element("value after the axis");
    if (!parse_number(v, g.value)) {
      fail(source_name, line_no, "bad number " + quoted(v) + " for value of " + std::string(e));
    }
    if (g.value < -1.0 || g.value > 1.0) {
      fail(source_name, line_no,
           "value " + number_text(g.value) + " for " + std::string(e) + " out of range [-1, 1]");
    }
    g.duration = kDeflectSeconds;
    seconds_after("over", g.duration);
  } else if (kind == "push") {
    g.kind = GestureKind::push;
    const std::string_view e = element("'joystick' after push");
    if (e != "joystick") {
      fail(source_name, line_no, "cannot push " + quoted(e) + " (valid: joystick)");
    }
    g.joystick = true;
    const std::string_view a = element("axis to push");
    if (!parse_reading(a, g.element) ||
        (g.element != Reading::joy_x && g.element != Reading::joy_y)) {
      fail(source_name, line_no,
           "cannot push the joystick along " + quoted(a) + " (valid: joy.x, joy.y)");
    }
    const std::string_view sign = element("'+' or '-' after the axis");
    if (sign != "+" && sign != "-") {
      fail(source_name, line_no, "expected '+' or '-', got " + quoted(sign));
    }
    g.value = sign == "+" ? 1.0 : -1.0;
    g.duration = kHoldSeconds;
    seconds_after("for", g.duration);
  } else if (kind == "release") {
    g.kind = GestureKind::release;
  } else {
    fail(source_name, line_no,
         "unknown gesture " + quoted(kind) +
             " (valid: reach, press, flip, grasp, deflect, release, push)");
  }
  if (fields.size() > used) {
    fail(source_name, line_no, "trailing garbage " + quoted(fields[used]));
  }
  return g;
}

// Sorts moves by time (stably) and starts each where its target is at its time: at rest, at
// the end of the previous move of the same target, or part way along it when that move has
// not ended yet. `slot` numbers a move's target (below N), `rest` gives where it starts.
template <std::size_t N, class Move, class Slot, class Rest>
void chain(std::vector<Move>& moves, Slot slot, Rest rest) {
  std::stable_sort(moves.begin(), moves.end(),
                   [](const Move& a, const Move& b) { return a.time < b.time; });
  std::array<const Move*, N> previous{};
  for (Move& m : moves) {
    const Move*& before = previous[slot(m)];
    m.from = before != nullptr ? position_at(*before, m.time) : rest(m);
    before = &m;
  }
}

void sort_and_chain(Script& script) {
  chain<kHands * kHandCoordinates>(
      script.moves,
      [](const HandMove& m) {
        return static_cast<std::size_t>(m.hand) * kHandCoordinates +
               static_cast<std::size_t>(m.coordinate);
      },
      [](const HandMove& m) { return hand_rest(m.hand, m.coordinate); });
  chain<kHeadAngles>(
      script.head_moves, [](const HeadMove& m) { return static_cast<std::size_t>(m.axis); },
      [](const HeadMove&) { return 0.0; });  // the head starts looking straight ahead
}

// Expands the gestures, in time order, into moves: each from the hand's targets at its time
// (the coordinate moves and the earlier gestures), what the hand holds carried along.
// `place` names where a gesture was written inside a message ("line" of a text, "drill event").
void expand_gestures(Script& script, std::vector<Gesture>& gestures, std::string_view source_name,
                     std::string_view place) {
  std::stable_sort(gestures.begin(), gestures.end(),
                   [](const Gesture& a, const Gesture& b) { return a.time < b.time; });
  std::array<HandState, kHands> state{rest_state(Hand::left), rest_state(Hand::right)};
  std::array<double, kHands> busy_until{-1.0, -1.0};
  std::array<int, kHands> busy_line{0, 0};
  for (const Gesture& g : gestures) {
    const auto h = static_cast<std::size_t>(g.hand);
    // A nanosecond's grace: the end is a sum of decimal durations, which may round up past
    // the time a user wrote as their sum (14 + 0.8 + 0.3 + 0.3 > 15.4).
    if (g.time < busy_until[h] - 1e-9) {
      fail(source_name, g.line,
           "gesture starts at " + number_text(g.time) + " s, before the " +
               std::string(g.hand == Hand::left ? "left" : "right") + " hand's gesture of " +
               std::string(place) + " " + std::to_string(busy_line[h]) + " ends at " +
               number_text(std::round(busy_until[h] * 1e9) / 1e9) + " s");
    }
    sort_and_chain(script);
    const HandTargets now = evaluate_hands(script, g.time);
    for (int k = 0; k < kHandCoordinates; ++k)
      state[h].q[k] = now.qd[h][static_cast<std::size_t>(k)];
    try {
      busy_until[h] = plan_gesture(g, state[h], script.moves);
    } catch (const GestureError& e) {
      fail(source_name, g.line, e.what());
    }
    busy_line[h] = g.line;
  }
}

// Events may be given out of order; evaluate() wants them by time, and equal times keep the
// order given so the later one wins. Then the gestures are played out and every move chained.
void finish(Script& script, std::vector<Gesture>& gestures, std::string_view source_name,
            std::string_view place) {
  std::stable_sort(script.events.begin(), script.events.end(),
                   [](const ScriptEvent& a, const ScriptEvent& b) { return a.time < b.time; });
  if (!gestures.empty()) expand_gestures(script, gestures, source_name, place);
  sort_and_chain(script);
}

// A drill's events are placed by their index in it ("drill event 3").
constexpr std::string_view kDrill = "drill";

// A drill's set (a value held) or press (1 for a while), checked as a script line is.
ScriptEvent drill_reading(const DrillEvent& e, int index) {
  ScriptEvent ev{.time = e.at, .value = e.value, .line = index};
  ev.reading = reading_named(e.target, kDrill, index);
  check_reading_value(ev.reading, ev.value, kDrill, index);
  if (e.action == DrillAction::press) {
    ev.duration = e.duration;
    check_hold(ev.duration, kDrill, index);
  }
  return ev;
}

HeadMove drill_head_move(const DrillEvent& e, int index) {
  HeadMove m{.time = e.at, .to = e.value, .duration = e.duration, .line = index};
  m.axis = head_axis(e.target, kDrill, index);
  check_move_duration(m.duration, kDrill, index);
  check_head_angle(e.target, m.to, kDrill, index);
  return m;
}

}  // namespace

ScriptError::ScriptError(std::string_view source, int line_no, const std::string& text)
    : std::runtime_error(std::string(source) + (line_no > 0 ? ":" + std::to_string(line_no) : "") +
                         ": " + text),
      line(line_no),
      message(text) {}

DrillError::DrillError(int index, const std::string& text)
    : std::runtime_error((index >= 0 ? "drill event " + std::to_string(index) : "drill") + ": " +
                         text),
      event(index),
      message(text) {}

bool parse_reading(std::string_view name, Reading& out) {
  for (int i = 0; i < reading_count; ++i) {
    if (kReadingNames[static_cast<std::size_t>(i)] == name) {
      out = static_cast<Reading>(i);
      return true;
    }
  }
  return false;
}

std::string_view hand_prefix(Hand hand) {
  return hand == Hand::left ? "left.qd" : "right.qd";
}

bool parse_hand_coordinate(std::string_view name, Hand& hand, int& coordinate) {
  return parse_coordinate(name, hand, coordinate) == CoordinateParse::ok;
}

double hand_rest(Hand hand, int coordinate) {
  return world::neutral_pose(hand == Hand::left ? world::Side::left
                                                : world::Side::right)[coordinate];
}

Script parse_script(std::string_view text, std::string_view source_name) {
  Script script;
  std::vector<Gesture> gestures;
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

    double time = 0;
    if (!parse_number(fields[0], time)) {
      fail(source_name, line_no, "bad number " + quoted(fields[0]) + " for time");
    }
    check_time(time, source_name, line_no);
    if (fields.size() < 2) {
      fail(source_name, line_no,
           "missing reading and value (expected TIME READING VALUE [for DURATION])");
    }
    if (is_side(fields[1])) {
      gestures.push_back(parse_gesture(fields, time, source_name, line_no));
    } else if (fields[1].starts_with("head.")) {
      script.head_moves.push_back(parse_head_move(fields, time, source_name, line_no));
    } else if (looks_like_coordinate(fields[1])) {
      script.moves.push_back(parse_move(fields, time, source_name, line_no));
    } else {
      script.events.push_back(parse_event(fields, time, source_name, line_no));
    }
  }
  finish(script, gestures, source_name, "line");
  return script;
}

Script drill_script(const std::vector<DrillEvent>& drill) {
  Script script;
  std::vector<Gesture> gestures;
  try {
    for (std::size_t i = 0; i < drill.size(); ++i) {
      const DrillEvent& e = drill[i];
      const int index = static_cast<int>(i);
      check_time(e.at, kDrill, index);
      switch (e.action) {
        case DrillAction::set:
        case DrillAction::press:
          script.events.push_back(drill_reading(e, index));
          break;
        case DrillAction::move:
          if (e.target.starts_with("head.")) {
            script.head_moves.push_back(drill_head_move(e, index));
          } else {
            HandMove m{.time = e.at, .to = e.value, .duration = e.duration, .line = index};
            hand_target(e.target, m, kDrill, index);
            check_move_duration(m.duration, kDrill, index);
            script.moves.push_back(m);
          }
          break;
        case DrillAction::gesture: {
          // The words a script line has after its hand: the gesture's grammar is the same.
          std::vector<std::string_view> fields{"", e.hand == Hand::left ? "left" : "right"};
          for (const std::string_view word : split_fields(e.gesture)) fields.push_back(word);
          gestures.push_back(parse_gesture(fields, e.at, kDrill, index));
          break;
        }
      }
    }
    finish(script, gestures, kDrill, "drill event");
  } catch (const ScriptError& e) {
    throw DrillError(e.line, e.message);
  }
  return script;
}

Script load_script(const std::string& path) {
  const auto fail_read = [&path](int err) {
    throw ScriptError(path, 0, std::string("cannot read: ") + std::strerror(err));
  };
  std::string text;
  if (const int err = read_text_file(path, text)) fail_read(err);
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

HandTargets evaluate_hands(const Script& script, double t) {
  HandTargets out;
  for (int h = 0; h < kHands; ++h)
    for (int k = 0; k < kHandCoordinates; ++k)
      out.qd[static_cast<std::size_t>(h)][static_cast<std::size_t>(k)] =
          hand_rest(static_cast<Hand>(h), k);
  // The last move begun by t decides; it already started from where the ones before left off.
  for (const HandMove& m : script.moves) {
    if (m.time > t) break;
    const auto h = static_cast<std::size_t>(m.hand);
    const auto k = static_cast<std::size_t>(m.coordinate);
    out.qd[h][k] = position_at(m, t);
    const bool moving = m.duration > 0 && t < m.time + m.duration;
    out.qd_dot[h][k] =
        moving ? shape_rate(m.profile, (t - m.time) / m.duration) * (m.to - m.from) / m.duration
               : 0.0;
  }
  return out;
}

std::array<double, kHeadAngles> evaluate_head(const Script& script, double t) {
  std::array<double, kHeadAngles> out{};
  for (const HeadMove& m : script.head_moves) {
    if (m.time > t) break;
    out[static_cast<std::size_t>(m.axis)] = position_at(m, t);
  }
  return out;
}

std::string_view head_angle_name(int axis) {
  if (axis < 0 || axis >= kHeadAngles) return "?";
  return kHeadAngleNames[static_cast<std::size_t>(axis)];
}

bool parse_head_angle(std::string_view name, int& axis) {
  for (int i = 0; i < kHeadAngles; ++i)
    if (kHeadAngleNames[static_cast<std::size_t>(i)] == name) {
      axis = i;
      return true;
    }
  return false;
}

}  // namespace lifeline::devices
