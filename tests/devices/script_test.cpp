// devices: the plain-text drill script, its error messages and its evaluation in time: panel
// readings, and hand targets moved linearly (checked against the closed form).
#include "script.h"

#include <gtest/gtest.h>

#include "allocation_counter.h"
#include "thrown.h"

#include <unistd.h>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

namespace dv = lifeline::devices;

namespace {

using dv::Reading;

double at(const dv::PanelReadings& r, Reading which) {
  return r[static_cast<std::size_t>(which)];
}

// The message of the ScriptError that parsing text throws, or "parsed".
std::string error_of(const std::string& text, const std::string& source = "drill.txt") {
  return lifeline::testing::message_of<dv::ScriptError>([&] { dv::parse_script(text, source); },
                                                        "parsed");
}

constexpr const char* kValidNames =
    "(valid: pwr_switch, mode_switch, joy.x, joy.y, joy.z, joy.rot, aah_button, rtrn_button)";

// ---- Names ------------------------------------------------------------------------------------

TEST(ReadingNames, RoundTripIcdNames) {
  const char* names[] = {"pwr_switch", "mode_switch", "joy.x",      "joy.y",
                         "joy.z",      "joy.rot",     "aah_button", "rtrn_button"};
  for (int i = 0; i < dv::reading_count; ++i) {
    const auto r = static_cast<Reading>(i);
    EXPECT_EQ(dv::reading_name(r), names[i]);
    Reading back{};
    ASSERT_TRUE(dv::parse_reading(names[i], back));
    EXPECT_EQ(back, r);
  }
  Reading out = Reading::rtrn_button;
  EXPECT_FALSE(dv::parse_reading("joy_x", out));
  EXPECT_FALSE(dv::parse_reading("", out));
  EXPECT_FALSE(dv::parse_reading("PWR_SWITCH", out));
  EXPECT_EQ(out, Reading::rtrn_button);  // untouched on failure
}

// ---- Parsing ----------------------------------------------------------------------------------

TEST(Parse, EventsCommentsBlankLinesAndDurations) {
  const std::string text =
      "# a drill\n"
      "\n"
      "1.0   pwr_switch  1\n"
      "   \t  \n"
      "2     aah_button  1   for 0.3   # press and release\n"
      "2.5\tjoy.x\t-0.75\n"
      "3e0 joy.rot +1 for 2.5e-1\n"
      "4 mode_switch 0.5#comment right after\n";
  const dv::Script s = dv::parse_script(text, "drill.txt");
  ASSERT_EQ(s.events.size(), 5u);
  EXPECT_EQ(s.events[0].time, 1.0);
  EXPECT_EQ(s.events[0].reading, Reading::pwr_switch);
  EXPECT_EQ(s.events[0].value, 1.0);
  EXPECT_EQ(s.events[0].duration, 0.0);
  EXPECT_EQ(s.events[0].line, 3);
  EXPECT_EQ(s.events[1].reading, Reading::aah_button);
  EXPECT_EQ(s.events[1].duration, 0.3);
  EXPECT_EQ(s.events[1].line, 5);
  EXPECT_EQ(s.events[2].reading, Reading::joy_x);
  EXPECT_EQ(s.events[2].value, -0.75);
  EXPECT_EQ(s.events[2].line, 6);
  EXPECT_EQ(s.events[3].time, 3.0);
  EXPECT_EQ(s.events[3].value, 1.0);
  EXPECT_EQ(s.events[3].duration, 0.25);
  EXPECT_EQ(s.events[4].reading, Reading::mode_switch);
  EXPECT_EQ(s.events[4].value, 0.5);
  EXPECT_EQ(s.events[4].line, 8);
}

TEST(Parse, EmptyAndCommentOnlyScripts) {
  EXPECT_TRUE(dv::parse_script("", "x").events.empty());
  EXPECT_TRUE(dv::parse_script("# nothing\n\n   # at all\n", "x").events.empty());
  EXPECT_EQ(dv::evaluate(dv::parse_script("", "x"), 10.0), dv::PanelReadings{});
}

TEST(Parse, CrLfAndNoFinalNewline) {
  const dv::Script s = dv::parse_script("0 pwr_switch 1\r\n1 joy.y -1 for 2\r\n3 joy.z 1", "x");
  ASSERT_EQ(s.events.size(), 3u);
  EXPECT_EQ(s.events[1].duration, 2.0);
  EXPECT_EQ(s.events[2].line, 3);
  EXPECT_EQ(s.events[2].value, 1.0);
}

TEST(Parse, SortsStablyByTime) {
  const dv::Script s = dv::parse_script(
      "5 joy.x 1\n"
      "1 joy.x -1\n"
      "3 joy.y 1\n"
      "1 joy.x 0.5\n"
      "0 pwr_switch 1\n",
      "x");
  ASSERT_EQ(s.events.size(), 5u);
  const int lines[] = {5, 2, 4, 3, 1};  // equal times (line 2, line 4) keep their order
  for (int i = 0; i < 5; ++i) EXPECT_EQ(s.events[i].line, lines[i]) << i;
  // The later line wins at equal times.
  EXPECT_EQ(at(dv::evaluate(s, 1.0), Reading::joy_x), 0.5);
}

TEST(Parse, RangeLimitsAreInclusive) {
  EXPECT_EQ(error_of("0 joy.x -1\n0 joy.rot 1\n0 aah_button 0\n0 rtrn_button 1\n0 joy.z -0\n"),
            "parsed");
  EXPECT_EQ(error_of("0 pwr_switch 0\n0 mode_switch 1\n0 joy.y 0.999\n"), "parsed");
}

// ---- Errors: "SOURCE:LINE: message" -----------------------------------------------------------

TEST(Errors, UnknownReadingListsTheValidNames) {
  EXPECT_EQ(error_of("# header\n1 xyz 1\n"),
            std::string("drill.txt:2: unknown reading 'xyz' ") + kValidNames);
  EXPECT_EQ(error_of("1 joy_x 1\n", "drills/a.txt"),
            std::string("drills/a.txt:1: unknown reading 'joy_x' ") + kValidNames);
}

TEST(Errors, BadNumbers) {
  EXPECT_EQ(error_of("abc pwr_switch 1\n"), "drill.txt:1: bad number 'abc' for time");
  EXPECT_EQ(error_of("0 pwr_switch 1\n1.0s pwr_switch 1\n"),
            "drill.txt:2: bad number '1.0s' for time");
  EXPECT_EQ(error_of("inf pwr_switch 1\n"), "drill.txt:1: bad number 'inf' for time");
  EXPECT_EQ(error_of("nan pwr_switch 1\n"), "drill.txt:1: bad number 'nan' for time");
  EXPECT_EQ(error_of("1e999 pwr_switch 1\n"), "drill.txt:1: bad number '1e999' for time");
  EXPECT_EQ(error_of("0x10 pwr_switch 1\n"), "drill.txt:1: bad number '0x10' for time");
  EXPECT_EQ(error_of("++1 pwr_switch 1\n"), "drill.txt:1: bad number '++1' for time");
  EXPECT_EQ(error_of("+-1 pwr_switch 1\n"), "drill.txt:1: bad number '+-1' for time");
  EXPECT_EQ(error_of("1 joy.x on\n"), "drill.txt:1: bad number 'on' for value of joy.x");
  EXPECT_EQ(error_of("1 joy.x 1 for soon\n"), "drill.txt:1: bad number 'soon' for duration");
  EXPECT_EQ(error_of("1 joy.x 1 for nan\n"), "drill.txt:1: bad number 'nan' for duration");
}

TEST(Errors, NegativeTime) {
  EXPECT_EQ(error_of("-1 pwr_switch 1\n"), "drill.txt:1: time must be non-negative, got -1");
  EXPECT_EQ(error_of("-0 pwr_switch 1\n"), "parsed");  // -0 is not negative
}

TEST(Errors, ValueOutOfRange) {
  EXPECT_EQ(error_of("1 aah_button 1.5\n"),
            "drill.txt:1: value 1.5 for aah_button out of range [0, 1]");
  EXPECT_EQ(error_of("1 pwr_switch -1\n"),
            "drill.txt:1: value -1 for pwr_switch out of range [0, 1]");
  EXPECT_EQ(error_of("1 mode_switch 2\n"),
            "drill.txt:1: value 2 for mode_switch out of range [0, 1]");
  EXPECT_EQ(error_of("1 rtrn_button -0.1\n"),
            "drill.txt:1: value -0.1 for rtrn_button out of range [0, 1]");
  EXPECT_EQ(error_of("1 joy.x -1.25\n"), "drill.txt:1: value -1.25 for joy.x out of range [-1, 1]");
  EXPECT_EQ(error_of("1 joy.rot 1.01\n"),
            "drill.txt:1: value 1.01 for joy.rot out of range [-1, 1]");
}

TEST(Errors, Durations) {
  EXPECT_EQ(error_of("1 aah_button 1 for 0\n"), "drill.txt:1: duration must be positive, got 0");
  EXPECT_EQ(error_of("1 aah_button 1 for -0.5\n"),
            "drill.txt:1: duration must be positive, got -0.5");
  EXPECT_EQ(error_of("1 aah_button 1 for\n"), "drill.txt:1: missing duration after 'for'");
}

TEST(Errors, TrailingGarbage) {
  EXPECT_EQ(error_of("1 aah_button 1 now\n"), "drill.txt:1: trailing garbage 'now'");
  EXPECT_EQ(error_of("1 aah_button 1 for 0.3 please\n"), "drill.txt:1: trailing garbage 'please'");
  EXPECT_EQ(error_of("1 aah_button 1 for 0.3 for 2\n"), "drill.txt:1: trailing garbage 'for'");
  EXPECT_EQ(error_of("1 aah_button 1 For 0.3\n"), "drill.txt:1: trailing garbage 'For'");
}

TEST(Errors, MissingFields) {
  EXPECT_EQ(error_of("0 pwr_switch 1\n\n7\n"),
            "drill.txt:3: missing reading and value (expected TIME READING VALUE [for DURATION])");
  EXPECT_EQ(error_of("7 joy.z   # value forgotten\n"),
            "drill.txt:1: missing value for joy.z (expected TIME READING VALUE [for DURATION])");
}

TEST(Errors, FirstErrorWinsAndLineNumbersCountCommentsAndBlanks) {
  EXPECT_EQ(error_of("# 1\n\n# 3\n4 pwr_switch 1\n5 pwr_switch 9\n6 bogus 1\n"),
            "drill.txt:5: value 9 for pwr_switch out of range [0, 1]");
  // A '#' inside what would be a field ends the line there.
  EXPECT_EQ(error_of("1 joy.x#1\n"),
            "drill.txt:1: missing value for joy.x (expected TIME READING VALUE [for DURATION])");
}

// ---- load_script ----------------------------------------------------------------------------

TEST(Load, ReadsAFileAndNamesItInErrors) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      ("lifeline_script_test_" + std::to_string(static_cast<long>(::getpid())));
  std::filesystem::create_directories(dir);
  const std::string good = (dir / "good.txt").string();
  const std::string bad = (dir / "bad.txt").string();
  {
    std::ofstream(good) << "0 pwr_switch 1\n2 aah_button 1 for 0.3\n";
    std::ofstream(bad) << "0 pwr_switch 1\n\n3 jetpack 1\n";
  }
  const dv::Script s = dv::load_script(good);
  ASSERT_EQ(s.events.size(), 2u);
  EXPECT_EQ(at(dv::evaluate(s, 2.1), Reading::aah_button), 1.0);
  try {
    dv::load_script(bad);
    ADD_FAILURE() << "no error";
  } catch (const dv::ScriptError& e) {
    EXPECT_EQ(std::string(e.what()), bad + ":3: unknown reading 'jetpack' " + kValidNames);
  }
  const std::string missing = (dir / "missing.txt").string();
  try {
    dv::load_script(missing);
    ADD_FAILURE() << "no error";
  } catch (const dv::ScriptError& e) {
    EXPECT_EQ(std::string(e.what()), missing + ": cannot read: " + std::strerror(ENOENT));
  }
  try {
    dv::load_script(dir.string());  // a directory opens but does not read
    ADD_FAILURE() << "no error";
  } catch (const dv::ScriptError& e) {
    EXPECT_EQ(std::string(e.what()), dir.string() + ": cannot read: " + std::strerror(EISDIR));
  }
  std::filesystem::remove_all(dir);
}

// ---- evaluate ---------------------------------------------------------------------------------

TEST(Evaluate, EverythingStartsAtZero) {
  const dv::Script s = dv::parse_script("5 pwr_switch 1\n", "x");
  EXPECT_EQ(dv::evaluate(s, 0.0), dv::PanelReadings{});
  EXPECT_EQ(dv::evaluate(s, -1.0), dv::PanelReadings{});
}

TEST(Evaluate, HoldBoundaries) {
  const dv::Script s = dv::parse_script("2 joy.y -0.5\n", "x");
  EXPECT_EQ(at(dv::evaluate(s, std::nextafter(2.0, 0.0)), Reading::joy_y), 0.0);  // just before
  EXPECT_EQ(at(dv::evaluate(s, 2.0), Reading::joy_y), -0.5);  // exactly at the event time
  EXPECT_EQ(at(dv::evaluate(s, 1e9), Reading::joy_y), -0.5);  // held
  for (int i = 0; i < dv::reading_count; ++i) {
    if (i != static_cast<int>(Reading::joy_y)) {
      EXPECT_EQ(dv::evaluate(s, 3.0)[static_cast<std::size_t>(i)], 0.0);
    }
  }
}

TEST(Evaluate, PressBoundaries) {
  const dv::Script s = dv::parse_script("2 aah_button 1 for 0.5\n", "x");
  const double end = 2.0 + 0.5;
  EXPECT_EQ(at(dv::evaluate(s, std::nextafter(2.0, 0.0)), Reading::aah_button), 0.0);
  EXPECT_EQ(at(dv::evaluate(s, 2.0), Reading::aah_button), 1.0);
  EXPECT_EQ(at(dv::evaluate(s, 2.25), Reading::aah_button), 1.0);
  EXPECT_EQ(at(dv::evaluate(s, std::nextafter(end, 0.0)), Reading::aah_button), 1.0);
  EXPECT_EQ(at(dv::evaluate(s, end), Reading::aah_button), 0.0);  // released at time + duration
  EXPECT_EQ(at(dv::evaluate(s, 100.0), Reading::aah_button), 0.0);
}

TEST(Evaluate, LaterEventsOverride) {
  const dv::Script s = dv::parse_script(
      "0   pwr_switch 1\n"
      "1   joy.x 1 for 5\n"   // pushed from 1 to 6 ...
      "2   joy.x -1 for 1\n"  // ... overridden from 2 to 3, then released to 0
      "4   joy.z 0.8\n"       // held ...
      "4.5 joy.z 1 for 1\n"   // ... a press on top, released to 0 at 5.5
      "5   joy.z -0.6\n"      // a later hold overrides the press and its release
      "7   pwr_switch 0\n",
      "x");
  const auto x = [&](double t) { return at(dv::evaluate(s, t), Reading::joy_x); };
  const auto z = [&](double t) { return at(dv::evaluate(s, t), Reading::joy_z); };
  EXPECT_EQ(x(0.5), 0.0);
  EXPECT_EQ(x(1.0), 1.0);
  EXPECT_EQ(x(1.999), 1.0);
  EXPECT_EQ(x(2.0), -1.0);
  EXPECT_EQ(x(2.999), -1.0);
  // The last event to touch joy.x was released at 3: 0, not the earlier push's value.
  EXPECT_EQ(x(3.0), 0.0);
  EXPECT_EQ(x(5.0), 0.0);
  EXPECT_EQ(x(6.0), 0.0);
  EXPECT_EQ(z(4.0), 0.8);
  EXPECT_EQ(z(4.5), 1.0);
  EXPECT_EQ(z(4.999), 1.0);
  EXPECT_EQ(z(5.0), -0.6);
  EXPECT_EQ(z(5.5), -0.6);
  EXPECT_EQ(z(100), -0.6);
  EXPECT_EQ(at(dv::evaluate(s, 6.9), Reading::pwr_switch), 1.0);
  EXPECT_EQ(at(dv::evaluate(s, 7.0), Reading::pwr_switch), 0.0);
}

TEST(Evaluate, PureFunctionOfTime) {
  const dv::Script s = dv::parse_script(
      "0 pwr_switch 1\n1 mode_switch 1\n2 rtrn_button 1 for 0.25\n3 joy.rot -1 for 1\n", "x");
  // Any order of queries, repeated or backwards, gives the same readings.
  const double times[] = {3.5, 0.0, 2.1, 10.0, 2.1, 1.0, 3.5, 2.25, 0.5};
  for (const double t : times) {
    const dv::PanelReadings a = dv::evaluate(s, t);
    const dv::PanelReadings b = dv::evaluate(s, t);
    EXPECT_EQ(a, b) << t;
  }
  const dv::PanelReadings r = dv::evaluate(s, 2.1);
  EXPECT_EQ(at(r, Reading::pwr_switch), 1.0);
  EXPECT_EQ(at(r, Reading::mode_switch), 1.0);
  EXPECT_EQ(at(r, Reading::rtrn_button), 1.0);
  EXPECT_EQ(at(r, Reading::joy_rot), 0.0);
  EXPECT_EQ(at(dv::evaluate(s, 2.25), Reading::rtrn_button), 0.0);
  EXPECT_EQ(at(dv::evaluate(s, 3.5), Reading::joy_rot), -1.0);
  EXPECT_EQ(at(dv::evaluate(s, 4.0), Reading::joy_rot), 0.0);
}

TEST(Evaluate, UnsortedHandBuiltScriptStillUsesTime) {
  dv::Script s;
  s.events.push_back({5.0, Reading::joy_x, 1.0, 0.0, 1});
  s.events.push_back({1.0, Reading::joy_y, -1.0, 0.0, 2});
  EXPECT_EQ(at(dv::evaluate(s, 2.0), Reading::joy_y), -1.0);
  EXPECT_EQ(at(dv::evaluate(s, 2.0), Reading::joy_x), 0.0);
  EXPECT_EQ(at(dv::evaluate(s, 5.0), Reading::joy_x), 1.0);
}

// ---- Hand targets ---------------------------------------------------------------------------

using dv::Hand;

double qd(const dv::HandTargets& t, Hand h, int k1) {  // k1 1-based, as docs/interfaces.md
  return t.qd[static_cast<std::size_t>(h)][static_cast<std::size_t>(k1 - 1)];
}
double rate(const dv::HandTargets& t, Hand h, int k1) {
  return t.qd_dot[static_cast<std::size_t>(h)][static_cast<std::size_t>(k1 - 1)];
}

constexpr const char* kValidCoordinates = "(valid: left.qd[K], right.qd[K], K = 1..21)";

TEST(HandCoordinates, NamesAndRest) {
  EXPECT_EQ(dv::hand_prefix(Hand::left), "left.qd");
  EXPECT_EQ(dv::hand_prefix(Hand::right), "right.qd");
  Hand h = Hand::left;
  int k = -1;
  ASSERT_TRUE(dv::parse_hand_coordinate("right.qd[1]", h, k));
  EXPECT_EQ(h, Hand::right);
  EXPECT_EQ(k, 0);
  ASSERT_TRUE(dv::parse_hand_coordinate("left.qd[21]", h, k));
  EXPECT_EQ(h, Hand::left);
  EXPECT_EQ(k, 20);
  for (const char* bad : {"left.qd[0]", "left.qd[22]", "left.qd[01]", "left.qd[]", "left.qd[1",
                          "left.qd1", "right.q[1]", "right.qd_dot[1]", "middle.qd[1]",
                          "right.qd[+1]", "right.qd[1]x", "pwr_switch"}) {
    EXPECT_FALSE(dv::parse_hand_coordinate(bad, h, k)) << bad;
  }
  EXPECT_EQ(h, Hand::left);  // untouched on failure
  EXPECT_EQ(k, 20);
  // hand_dynamics' neutral pose (its fmu.cpp): x 0.15, y -+0.20, z 0.05, angles 0, fingers 0.1.
  for (int i = 0; i < dv::kHandCoordinates; ++i) {
    const double finger = i < 6 ? 0.0 : 0.1;
    const double left[] = {0.15, -0.20, 0.05};
    const double right[] = {0.15, 0.20, 0.05};
    EXPECT_EQ(dv::hand_rest(Hand::left, i), i < 3 ? left[i] : finger) << i;
    EXPECT_EQ(dv::hand_rest(Hand::right, i), i < 3 ? right[i] : finger) << i;
  }
}

TEST(HandMoves, ParseBesideReadingsWithLinesAndStartPoints) {
  const dv::Script s = dv::parse_script(
      "# reach, then press\n"
      "0.5 right.qd[6] -1.5708 over 0.6   # psi: point the fingers down\n"
      "0.5 right.qd[1] 0.21 over 0.6\n"
      "1   pwr_switch 1\n"
      "2   left.qd[21] 0.4\n"  // no 'over': a jump
      "0.2 left.qd[3] +0.1 over 0\n",
      "drill.txt");
  ASSERT_EQ(s.events.size(), 1u);
  EXPECT_EQ(s.events[0].line, 4);
  ASSERT_EQ(s.moves.size(), 4u);
  // In time order, stably: line 6 first, then lines 2 and 3 as written, then line 5.
  const int lines[] = {6, 2, 3, 5};
  for (int i = 0; i < 4; ++i) EXPECT_EQ(s.moves[i].line, lines[i]) << i;
  EXPECT_EQ(s.moves[0].hand, Hand::left);
  EXPECT_EQ(s.moves[0].coordinate, 2);
  EXPECT_EQ(s.moves[0].to, 0.1);
  EXPECT_EQ(s.moves[0].duration, 0.0);
  EXPECT_EQ(s.moves[0].from, 0.05);  // from rest
  EXPECT_EQ(s.moves[1].hand, Hand::right);
  EXPECT_EQ(s.moves[1].coordinate, 5);
  EXPECT_EQ(s.moves[1].time, 0.5);
  EXPECT_EQ(s.moves[1].to, -1.5708);
  EXPECT_EQ(s.moves[1].duration, 0.6);
  EXPECT_EQ(s.moves[1].from, 0.0);
  EXPECT_EQ(s.moves[2].coordinate, 0);
  EXPECT_EQ(s.moves[2].from, 0.15);
  EXPECT_EQ(s.moves[3].coordinate, 20);
  EXPECT_EQ(s.moves[3].from, 0.1);
  EXPECT_EQ(s.moves[3].duration, 0.0);
  // Moves leave the panel readings alone, and readings the hands.
  EXPECT_EQ(at(dv::evaluate(s, 3.0), Reading::pwr_switch), 1.0);
  EXPECT_EQ(at(dv::evaluate(s, 3.0), Reading::joy_x), 0.0);
}

TEST(HandMoves, Errors) {
  EXPECT_EQ(error_of("0 pwr_switch 1\n1 right.qd[22] 0.3 over 1\n"),
            "drill.txt:2: coordinate 'right.qd[22]' out of range (K = 1..21)");
  EXPECT_EQ(error_of("1 left.qd[0] 0.3\n"),
            "drill.txt:1: coordinate 'left.qd[0]' out of range (K = 1..21)");
  EXPECT_EQ(error_of("# c\n1 right.q[1] 0.3\n"),
            std::string("drill.txt:2: unknown coordinate 'right.q[1]' ") + kValidCoordinates);
  EXPECT_EQ(error_of("1 middle.qd[1] 0.3\n"),
            std::string("drill.txt:1: unknown coordinate 'middle.qd[1]' ") + kValidCoordinates);
  EXPECT_EQ(error_of("1 right.qd[x] 0.3\n"),
            std::string("drill.txt:1: unknown coordinate 'right.qd[x]' ") + kValidCoordinates);
  EXPECT_EQ(error_of("1 right.qd[03] 0.3\n"),
            std::string("drill.txt:1: unknown coordinate 'right.qd[03]' ") + kValidCoordinates);
  EXPECT_EQ(error_of("1 right.qd_dot[3] 0.3\n"),
            "drill.txt:1: 'right.qd_dot[3]' is the rate of a move and follows from it: move "
            "right.qd[3] instead");
  EXPECT_EQ(error_of("1 right.qd[3] 0.3 over -0.5\n"),
            "drill.txt:1: duration must be non-negative (0 jumps), got -0.5");
  EXPECT_EQ(error_of("1 right.qd[3] 0.3 over\n"), "drill.txt:1: missing duration after 'over'");
  EXPECT_EQ(error_of("1 right.qd[3] 0.3 over soon\n"),
            "drill.txt:1: bad number 'soon' for duration");
  EXPECT_EQ(error_of("1 right.qd[3] far\n"),
            "drill.txt:1: bad number 'far' for value of right.qd[3]");
  EXPECT_EQ(error_of("1 right.qd[3] inf over 1\n"),
            "drill.txt:1: bad number 'inf' for value of right.qd[3]");
  EXPECT_EQ(error_of("\n1 left.qd[7]\n"),
            "drill.txt:2: missing value for left.qd[7] (expected TIME left.qd[7] VALUE [over "
            "DURATION])");
  EXPECT_EQ(error_of("1 right.qd[3] 0.3 for 1\n"),
            "drill.txt:1: 'for' goes with a panel reading; right.qd[3] moves with 'over DURATION'");
  EXPECT_EQ(error_of("1 aah_button 1 over 1\n"),
            "drill.txt:1: 'over' goes with a hand coordinate (left.qd[K], right.qd[K]) or a head "
            "angle; "
            "aah_button takes 'for DURATION'");
  EXPECT_EQ(error_of("1 right.qd[3] 0.3 over 1 now\n"), "drill.txt:1: trailing garbage 'now'");
  EXPECT_EQ(error_of("1 right.qd[3] 0.3 slowly\n"), "drill.txt:1: trailing garbage 'slowly'");
  EXPECT_EQ(error_of("-1 right.qd[3] 0.3\n"), "drill.txt:1: time must be non-negative, got -1");
  // Any finite value: metres and radians have no range of their own (the joints' limits do).
  EXPECT_EQ(error_of("1 right.qd[3] -12.5\n1 right.qd[4] 7 over 0\n"), "parsed");
}

TEST(HandMoves, EverythingStartsAtRest) {
  const dv::Script s = dv::parse_script("5 right.qd[1] 0.3 over 1\n", "x");
  for (const double t : {-1.0, 0.0, 4.999}) {
    const dv::HandTargets h = dv::evaluate_hands(s, t);
    for (int i = 0; i < dv::kHands; ++i) {
      for (int k = 1; k <= dv::kHandCoordinates; ++k) {
        EXPECT_EQ(qd(h, static_cast<Hand>(i), k), dv::hand_rest(static_cast<Hand>(i), k - 1));
        EXPECT_EQ(rate(h, static_cast<Hand>(i), k), 0.0);
      }
    }
  }
  EXPECT_EQ(dv::evaluate_hands(dv::Script{}, 1.0).qd, dv::evaluate_hands(s, 0.0).qd);
}

// The ramp against its closed form: q(t) = q0 + (q1 - q0) (t - t0) / T on [t0, t0 + T],
// rate (q1 - q0) / T there and 0 outside.
TEST(HandMoves, LinearRampAndItsRateMatchTheClosedForm) {
  const double t0 = 1.25, duration = 0.5, q0 = 0.20, q1 = -0.05;
  const dv::Script s = dv::parse_script("1.25 right.qd[2] -0.05 over 0.5\n", "x");
  const double slope = (q1 - q0) / duration;
  for (int i = -10; i <= 60; ++i) {
    const double t = t0 + 0.01 * i;
    const dv::HandTargets h = dv::evaluate_hands(s, t);
    const double u = std::clamp((t - t0) / duration, 0.0, 1.0);
    EXPECT_NEAR(qd(h, Hand::right, 2), q0 + (q1 - q0) * u, 1e-15) << t;
    const bool during = t >= t0 && t < t0 + duration;
    EXPECT_EQ(rate(h, Hand::right, 2), during ? slope : 0.0) << t;
    EXPECT_EQ(qd(h, Hand::left, 2), -0.20);  // the other hand stays
  }
  // The boundaries exactly: the start value at t0, the end value (not a rounding of it) from
  // t0 + T on, where the rate drops to 0.
  EXPECT_EQ(qd(dv::evaluate_hands(s, t0), Hand::right, 2), q0);
  EXPECT_EQ(rate(dv::evaluate_hands(s, t0), Hand::right, 2), slope);
  EXPECT_EQ(rate(dv::evaluate_hands(s, std::nextafter(t0, 0.0)), Hand::right, 2), 0.0);
  EXPECT_EQ(qd(dv::evaluate_hands(s, t0 + duration), Hand::right, 2), q1);
  EXPECT_EQ(rate(dv::evaluate_hands(s, t0 + duration), Hand::right, 2), 0.0);
  EXPECT_EQ(qd(dv::evaluate_hands(s, 100.0), Hand::right, 2), q1);
  // The rate integrates to the displacement: a left Riemann sum is exact for a rate that is
  // constant between the sampling instants, as here (the move starts and ends on the grid).
  double integral = 0;
  const double dt = 1e-3;
  for (int k = 0; k < 2000; ++k)
    integral += dt * rate(dv::evaluate_hands(s, k * dt), Hand::right, 2);
  EXPECT_NEAR(integral, q1 - q0, 1e-12);
}

TEST(HandMoves, JumpsAndSeveralCoordinatesAtOnce) {
  const dv::Script s = dv::parse_script(
      "1 right.qd[1] 0.25 over 0.4\n"
      "1 right.qd[6] -1.5 over 0.8\n"
      "1 left.qd[10] 1.1 over 0.2\n"
      "2 right.qd[1] 0.3\n",  // a jump
      "x");
  const dv::HandTargets h = dv::evaluate_hands(s, 1.1);
  EXPECT_NEAR(qd(h, Hand::right, 1), 0.15 + 0.1 * 0.25, 1e-15);
  EXPECT_NEAR(rate(h, Hand::right, 1), 0.25, 1e-12);
  EXPECT_NEAR(qd(h, Hand::right, 6), -1.5 * 0.125, 1e-15);
  EXPECT_NEAR(rate(h, Hand::right, 6), -1.875, 1e-12);
  EXPECT_NEAR(qd(h, Hand::left, 10), 0.1 + 0.5, 1e-15);
  EXPECT_NEAR(rate(h, Hand::left, 10), 5.0, 1e-12);
  const dv::HandTargets later = dv::evaluate_hands(s, 1.5);
  EXPECT_EQ(qd(later, Hand::right, 1), 0.25);
  EXPECT_EQ(rate(later, Hand::right, 1), 0.0);  // ended at 1.4
  EXPECT_EQ(qd(later, Hand::left, 10), 1.1);
  EXPECT_NE(rate(later, Hand::right, 6), 0.0);  // until 1.8
  EXPECT_EQ(qd(dv::evaluate_hands(s, std::nextafter(2.0, 0.0)), Hand::right, 1), 0.25);
  EXPECT_EQ(qd(dv::evaluate_hands(s, 2.0), Hand::right, 1), 0.3);
  EXPECT_EQ(rate(dv::evaluate_hands(s, 2.0), Hand::right, 1), 0.0);  // a jump has no rate
}

// A move that begins before the previous move of the same coordinate has ended takes over from
// wherever the target is at its time; at equal times the later line wins, starting where the
// earlier one puts the target at that instant.
TEST(HandMoves, OverlappingMovesStartFromWhereTheTargetIs) {
  const dv::Script s = dv::parse_script(
      "1   right.qd[3] 0.25 over 1\n"   // 0.05 -> 0.25 over [1, 2] ...
      "1.5 right.qd[3] 0.0 over 0.5\n"  // ... overtaken half way, at 0.15: 0.15 -> 0 over [1.5, 2]
      "3   right.qd[3] 0.4\n"           // a jump ...
      "3   right.qd[3] 0.1 over 1\n"    // ... and at the same time a move: 0.4 -> 0.1
      "5   right.qd[3] 0.3 over 2\n"    // two moves at one time:
      "5   right.qd[3] 0.2 over 1\n",   //   the later one wins, from 0.1
      "x");
  ASSERT_EQ(s.moves.size(), 6u);
  EXPECT_NEAR(s.moves[1].from, 0.15, 1e-15);
  EXPECT_EQ(s.moves[3].from, 0.4);
  EXPECT_EQ(s.moves[4].from, 0.1);
  EXPECT_EQ(s.moves[5].from, 0.1);
  const auto z = [&](double t) { return qd(dv::evaluate_hands(s, t), Hand::right, 3); };
  const auto zd = [&](double t) { return rate(dv::evaluate_hands(s, t), Hand::right, 3); };
  EXPECT_NEAR(z(1.25), 0.10, 1e-15);
  EXPECT_NEAR(zd(1.25), 0.2, 1e-12);
  EXPECT_NEAR(z(1.5), 0.15, 1e-15);  // continuous where the second move takes over
  EXPECT_NEAR(zd(1.5), -0.3, 1e-12);
  EXPECT_NEAR(z(1.75), 0.075, 1e-15);
  EXPECT_EQ(z(2.0), 0.0);  // where the second move ends, not the first
  EXPECT_EQ(zd(2.0), 0.0);
  EXPECT_EQ(z(2.9), 0.0);
  EXPECT_EQ(z(3.0), 0.4);
  EXPECT_NEAR(z(3.5), 0.25, 1e-15);
  EXPECT_NEAR(zd(3.5), -0.3, 1e-12);
  EXPECT_EQ(z(4.5), 0.1);
  EXPECT_NEAR(z(5.5), 0.15, 1e-15);
  EXPECT_NEAR(zd(5.5), 0.1, 1e-12);
  EXPECT_EQ(z(6.0), 0.2);
  EXPECT_EQ(z(9.0), 0.2);  // the overridden 2-second move does not come back
  EXPECT_EQ(zd(6.5), 0.0);
}

TEST(HandMoves, EvaluationAllocatesNothing) {
  std::string text;
  for (int k = 1; k <= dv::kHandCoordinates; ++k) {
    text += "0.1 right.qd[" + std::to_string(k) + "] 0.3 over 0.5\n";
    text += "0.4 left.qd[" + std::to_string(k) + "] -0.3 over 0.5\n";
  }
  text += "0.2 aah_button 1 for 0.3\n";
  const dv::Script s = dv::parse_script(text, "x");
  double sum = 0;
  const long before = lifeline::testing::allocation_count();
  for (int k = 0; k < 1000; ++k) {
    const double t = 1e-3 * k;
    const dv::HandTargets h = dv::evaluate_hands(s, t);
    const dv::PanelReadings r = dv::evaluate(s, t);
    sum += h.qd[1][0] + h.qd_dot[0][20] + r[6];
  }
  EXPECT_EQ(lifeline::testing::allocation_count(), before);
  EXPECT_TRUE(std::isfinite(sum));
}

// ---- Head moves ---------------------------------------------------------------------------

TEST(HeadMoves, MinimumJerkTurnMatchesTheClosedFormAndChains) {
  const dv::Script s = dv::parse_script(
      "# look down at the controller, then back up part way through\n"
      "1.0 head.pitch -0.9 over 0.8\n"
      "0.5 head.yaw 0.2\n"
      "2.0 head.pitch 0 over 1.0\n"
      "2.5 head.pitch 0.1 over 0.5\n",
      "h.txt");
  ASSERT_EQ(s.head_moves.size(), 4u);
  EXPECT_EQ(s.head_moves[0].line, 3);  // sorted by time: the yaw first
  const auto head = [&](double t) { return dv::evaluate_head(s, t); };
  EXPECT_EQ(head(0.49)[0], 0.0);  // the head starts straight ahead
  EXPECT_EQ(head(0.5)[0], 0.2);   // no "over": a jump
  EXPECT_EQ(head(0.99)[1], 0.0);
  // s(u) = 10 u^3 - 15 u^4 + 6 u^5 of the elapsed fraction u.
  for (const double u : {0.1, 0.25, 0.5, 0.8}) {
    const double shape = u * u * u * (10 - 15 * u + 6 * u * u);
    EXPECT_NEAR(head(1.0 + 0.8 * u)[1], -0.9 * shape, 1e-15) << u;
  }
  EXPECT_EQ(head(1.8)[1], -0.9);
  // The third move starts where the second left off, the fourth part way along the third.
  EXPECT_EQ(s.head_moves[2].from, -0.9);
  const double u = 0.5;
  const double halfway = -0.9 + (0.0 + 0.9) * (u * u * u * (10 - 15 * u + 6 * u * u));
  EXPECT_NEAR(s.head_moves[3].from, halfway, 1e-15);
  EXPECT_EQ(head(3.0)[1], 0.1);
  EXPECT_EQ(head(9.0)[2], 0.0);  // roll never moved
}

TEST(HeadMoves, Errors) {
  EXPECT_EQ(error_of("1 head.tilt 0.1\n"),
            "drill.txt:1: unknown head angle 'head.tilt' (valid: head.yaw, head.pitch, head.roll)");
  EXPECT_EQ(error_of("1 head.yaw 4 over 1\n"),
            "drill.txt:1: value 4 for head.yaw out of range [-pi, pi] rad");
  EXPECT_EQ(error_of("1 head.pitch -0.5 for 1\n"),
            "drill.txt:1: 'for' goes with a panel reading; head.pitch moves with 'over DURATION'");
  EXPECT_EQ(error_of("\n1 head.roll\n"),
            "drill.txt:2: missing value for head.roll (expected TIME head.roll VALUE [over "
            "DURATION])");
  EXPECT_EQ(error_of("1 head.roll 0.1 over -1\n"),
            "drill.txt:1: duration must be non-negative (0 jumps), got -1");
}

TEST(HeadMoves, EvaluationAllocatesNothing) {
  const dv::Script s = dv::parse_script("0.1 head.pitch -0.9 over 0.5\n0.3 head.yaw 1\n", "x");
  double sum = 0;
  const long before = lifeline::testing::allocation_count();
  for (int k = 0; k < 1000; ++k) sum += dv::evaluate_head(s, 1e-3 * k)[1];
  EXPECT_EQ(lifeline::testing::allocation_count(), before);
  EXPECT_TRUE(std::isfinite(sum));
}

}  // namespace
