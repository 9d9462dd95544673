// tracker: recorded traces (trace.h): both column sets in any order, interpolation against the
// formula, the writer-reader round trip bit for bit, every malformed-file message with its
// line, and no allocation on the per-step paths.
#include "trace.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "allocation_counter.h"
#include "scratch_dir.h"
#include "thrown.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

namespace tk = lifeline::tracker;
using ::testing::HasSubstr;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kLeft = 0, kRight = 1;
using Rates = std::array<std::array<double, 21>, 2>;

std::string text_of(double v) {
  std::array<char, 32> buf{};
  return std::string(buf.data(), std::to_chars(buf.data(), buf.data() + buf.size(), v).ptr);
}

std::string join(const std::vector<std::string>& cells) {
  std::string out;
  for (std::size_t i = 0; i < cells.size(); ++i) out += (i ? "," : "") + cells[i];
  return out + "\n";
}

// A coordinates-set value for sample k, column slot s (canonical order, slot 0 the time).
double value(int k, int s) {
  return 0.01 * s + 0.1 * k * k - 0.003 * k * s;
}

// Rows of the coordinates set with times `times`, in the column order `order` (indices into
// the canonical names).
std::string coordinates_csv(const std::vector<double>& times, const std::vector<int>& order) {
  const auto& names = tk::trace_column_names(tk::TraceColumns::coordinates);
  std::vector<std::string> header;
  for (int s : order) header.push_back(names[s]);
  std::string text = join(header);
  for (std::size_t k = 0; k < times.size(); ++k) {
    std::vector<std::string> row;
    for (int s : order) row.push_back(text_of(s == 0 ? times[k] : value(static_cast<int>(k), s)));
    text += join(row);
  }
  return text;
}

std::vector<int> canonical_order(tk::TraceColumns set) {
  std::vector<int> order(tk::trace_column_names(set).size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  return order;
}

// Coordinate slot s of a pose (1..42 the hands, 43..45 the head).
double slot_of(const tk::OperatorPose& p, int s) {
  if (s <= 21) return p.qd[kLeft][s - 1];
  if (s <= 42) return p.qd[kRight][s - 22];
  return p.head[s - 43];
}

std::string error_of(const std::string& text, const std::string& source = "trace.csv") {
  return lifeline::testing::message_of<tk::TraceError>(
      [&] { tk::Trace::parse(text, source, tk::figure2_mapping()); }, "parsed");
}

// ---- Column sets -----------------------------------------------------------------------------

TEST(TraceColumns, TheTwoSets) {
  const auto& c = tk::trace_column_names(tk::TraceColumns::coordinates);
  ASSERT_EQ(c.size(), 46u);
  EXPECT_EQ(c[0], "time");
  EXPECT_EQ(c[1], "left.qd[1]");
  EXPECT_EQ(c[21], "left.qd[21]");
  EXPECT_EQ(c[22], "right.qd[1]");
  EXPECT_EQ(c[43], "head.yaw");
  EXPECT_EQ(c[45], "head.roll");
  const auto& d = tk::trace_column_names(tk::TraceColumns::devices);
  ASSERT_EQ(d.size(), 49u);
  EXPECT_EQ(d[1], "head.qw");
  EXPECT_EQ(d[5], "left.pos.x");
  EXPECT_EQ(d[8], "left.rot.w");
  EXPECT_EQ(d[12], "left.flex[1]");
  EXPECT_EQ(d[26], "left.flex[15]");
  EXPECT_EQ(d[27], "right.pos.x");
  EXPECT_EQ(d[48], "right.flex[15]");
}

TEST(TraceParse, CoordinatesInAnyColumnOrder) {
  const std::vector<double> times{0.0, 0.5, 1.5};
  std::vector<int> order = canonical_order(tk::TraceColumns::coordinates);
  std::mt19937 rng(3);
  std::shuffle(order.begin(), order.end(), rng);
  const tk::Trace trace =
      tk::Trace::parse(coordinates_csv(times, order), "t", tk::figure2_mapping());
  EXPECT_EQ(trace.columns(), tk::TraceColumns::coordinates);
  ASSERT_EQ(trace.size(), 3u);
  EXPECT_EQ(trace.start(), 0.0);
  EXPECT_EQ(trace.end(), 1.5);
  EXPECT_EQ(trace.times(), times);
  for (int k = 0; k < 3; ++k) {
    for (int s = 1; s < 46; ++s) EXPECT_EQ(slot_of(trace.poses()[k], s), value(k, s)) << k << s;
  }
}

TEST(TraceParse, CommentsBlankLinesSpacesAndCrlf) {
  std::string text = coordinates_csv({0.0, 1.0}, canonical_order(tk::TraceColumns::coordinates));
  std::string decorated = "# recorded by hand\n\n   \n";
  std::size_t start = 0;
  for (std::size_t nl; (nl = text.find('\n', start)) != std::string::npos; start = nl + 1) {
    std::string line;
    for (const char c : text.substr(start, nl - start))
      line += c == ',' ? std::string(" ,\t") : std::string(1, c);
    decorated += "  " + line + " \r\n  # between rows\r\n\r\n";
  }
  const tk::Trace trace = tk::Trace::parse(decorated, "t", tk::figure2_mapping());
  ASSERT_EQ(trace.size(), 2u);
  EXPECT_EQ(slot_of(trace.poses()[1], 7), value(1, 7));
  // No final newline.
  EXPECT_EQ(tk::Trace::parse(text.substr(0, text.size() - 1), "t", tk::figure2_mapping()).size(),
            2u);
}

// Device readings of a pose, as one row of the devices set in column order `order`.
std::string devices_row(double t, const tk::DeviceReadings& d, const std::vector<int>& order) {
  std::vector<double> slots{t};
  for (double v : d.headset) slots.push_back(v);
  for (int side : {kLeft, kRight}) {
    for (double v : d.controller[side].position) slots.push_back(v);
    for (double v : d.controller[side].orientation) slots.push_back(v);
    for (double v : d.flex[side]) slots.push_back(v);
  }
  std::vector<std::string> row;
  for (int s : order) row.push_back(text_of(slots[s]));
  return join(row);
}

std::string devices_header(const std::vector<int>& order) {
  std::vector<std::string> header;
  for (int s : order) header.push_back(tk::trace_column_names(tk::TraceColumns::devices)[s]);
  return join(header);
}

TEST(TraceParse, DevicesAreMappedToCoordinatesWithContinuity) {
  // The right hand turns steadily about z through theta = pi and on; the head yaws the other
  // way. The devices' quaternions wrap, the trace's angles must not.
  const auto& m = tk::figure2_mapping();
  std::vector<int> order = canonical_order(tk::TraceColumns::devices);
  std::reverse(order.begin(), order.end());
  std::string text = "# a devices trace\n" + devices_header(order);
  std::vector<tk::OperatorPose> expected;
  for (int k = 0; k < 80; ++k) {
    tk::OperatorPose p;
    p.qd[kLeft] = {0.2, -0.2, 0.05, 0.1, 0.2, 0.3};
    p.qd[kRight] = {0.3, 0.2, 0.0, 2.0 + 0.1 * k, -0.3, 0.2};
    for (int side : {kLeft, kRight}) {
      for (int j = 0; j < tk::kGloveJoints; ++j) {
        p.qd[side][6 + j] =
            m.flex_lower[j] + 0.01 * (j + k % 10) * (m.flex_upper[j] - m.flex_lower[j]);
      }
    }
    p.head = {-0.08 * k, 0.2, -0.1};
    expected.push_back(p);
    text += devices_row(0.01 * k, tk::to_device_readings(p, m), order);
  }
  const tk::Trace trace = tk::Trace::parse(text, "devices.csv", m);
  EXPECT_EQ(trace.columns(), tk::TraceColumns::devices);
  ASSERT_EQ(trace.size(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) {
    EXPECT_DOUBLE_EQ(trace.times()[k], 0.01 * static_cast<double>(k));
    for (int s = 1; s < 46; ++s) {
      ASSERT_NEAR(slot_of(trace.poses()[k], s), slot_of(expected[k], s), 1e-12)
          << "sample " << k << " slot " << s;
    }
  }
}

// ---- Interpolation ---------------------------------------------------------------------------

class TraceEvaluate : public ::testing::Test {
 protected:
  const std::vector<double> times_{0.0, 0.5, 1.5, 1.75};
  const tk::Trace trace_ =
      tk::Trace::parse(coordinates_csv(times_, canonical_order(tk::TraceColumns::coordinates)), "t",
                       tk::figure2_mapping());
  tk::OperatorPose pose_;
  Rates rates_;

  void expect_sample(int k, double rate_scale) const {
    for (int s = 1; s < 46; ++s) EXPECT_EQ(slot_of(pose_, s), value(k, s)) << s;
    for (int s = 1; s <= 42; ++s) {
      const double rate = s <= 21 ? rates_[kLeft][s - 1] : rates_[kRight][s - 22];
      const double backward =
          k == 0 ? 0.0 : (value(k, s) - value(k - 1, s)) / (times_[k] - times_[k - 1]);
      EXPECT_NEAR(rate, rate_scale * backward, 1e-13) << s;
    }
  }
};

TEST_F(TraceEvaluate, MidSegmentIsTheLinearInterpolant) {
  for (const double t : {1.0, 0.2, 1.6}) {
    trace_.evaluate(t, pose_, rates_);
    const int k = t < 0.5 ? 1 : t < 1.5 ? 2 : 3;
    const double t0 = times_[k - 1], t1 = times_[k];
    for (int s = 1; s < 46; ++s) {
      const double a = value(k - 1, s), b = value(k, s);
      EXPECT_NEAR(slot_of(pose_, s), a + (t - t0) / (t1 - t0) * (b - a), 1e-15) << t << " " << s;
      if (s <= 42) {
        const double rate = s <= 21 ? rates_[kLeft][s - 1] : rates_[kRight][s - 22];
        EXPECT_NEAR(rate, (b - a) / (t1 - t0), 1e-13) << t << " " << s;
      }
    }
  }
}

TEST_F(TraceEvaluate, AtASampleTheSegmentEndingThere) {
  trace_.evaluate(0.5, pose_, rates_);
  expect_sample(1, 1.0);
  trace_.evaluate(1.5, pose_, rates_);
  expect_sample(2, 1.0);
  trace_.evaluate(1.75, pose_, rates_);  // the last sample: still inside, backward slope
  expect_sample(3, 1.0);
}

TEST_F(TraceEvaluate, OutsideHoldsTheEndsAtRest) {
  for (const double t : {-3.0, 0.0, std::nan("")}) {
    trace_.evaluate(t, pose_, rates_);
    expect_sample(0, 0.0);
  }
  for (const double t : {1.75 + 1e-12, 100.0, std::numeric_limits<double>::infinity()}) {
    rates_[kRight][4] = 99.0;  // every rate is written
    trace_.evaluate(t, pose_, rates_);
    expect_sample(3, 0.0);
  }
}

TEST_F(TraceEvaluate, AllocatesNothing) {
  const long before = lifeline::testing::allocation_count();
  double sum = 0;
  for (int i = 0; i < 1000; ++i) {
    trace_.evaluate(-0.1 + 0.002 * i, pose_, rates_);
    sum += pose_.qd[kLeft][0] + rates_[kRight][20];
  }
  EXPECT_EQ(lifeline::testing::allocation_count(), before);
  EXPECT_TRUE(std::isfinite(sum));
}

TEST(TraceEvaluateOne, ASingleSampleIsConstant) {
  const tk::Trace trace =
      tk::Trace::parse(coordinates_csv({2.0}, canonical_order(tk::TraceColumns::coordinates)), "t",
                       tk::figure2_mapping());
  tk::OperatorPose pose;
  Rates rates;
  for (const double t : {0.0, 2.0, 5.0}) {
    trace.evaluate(t, pose, rates);
    EXPECT_EQ(pose.qd[kRight][3], value(0, 25));
    EXPECT_EQ(rates[kRight][3], 0.0);
  }
}

// ---- Writer ----------------------------------------------------------------------------------

class TraceWriterTest : public lifeline::testing::ScratchDirTest {};

tk::OperatorPose random_pose(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-4.0, 4.0);
  tk::OperatorPose p;
  for (auto& q : p.qd) {
    for (double& v : q) v = u(rng);
  }
  for (double& v : p.head) v = u(rng);
  return p;
}

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

TEST_F(TraceWriterTest, ReadsBackBitForBit) {
  std::mt19937_64 rng(11);
  std::vector<double> times;
  std::vector<tk::OperatorPose> poses;
  double t = -0.3;
  for (int k = 0; k < 200; ++k) {
    t += 1.0 / 90.0 + 1e-9 * static_cast<double>(rng() % 1000);
    times.push_back(t);
    poses.push_back(random_pose(rng));
  }
  // Awkward numbers too: thirds, tiny, huge, subnormal, negative zero.
  poses[3].qd[kLeft][0] = 1.0 / 3.0;
  poses[3].qd[kLeft][1] = 1e-300;
  poses[3].qd[kLeft][2] = -1.7976931348623157e308;
  poses[3].qd[kLeft][3] = 5e-324;
  poses[3].qd[kLeft][4] = -0.0;
  const std::string path = (dir_ / "recorded.csv").string();
  {
    tk::TraceWriter writer(path);
    for (std::size_t k = 0; k < times.size(); ++k) writer.write(times[k], poses[k]);
    EXPECT_EQ(writer.rows(), times.size());
  }
  const tk::Trace trace = tk::Trace::load(path, tk::figure2_mapping());
  ASSERT_EQ(trace.size(), times.size());
  for (std::size_t k = 0; k < times.size(); ++k) {
    ASSERT_TRUE(same_bits(trace.times()[k], times[k])) << k;
    for (int s = 1; s < 46; ++s) {
      ASSERT_TRUE(same_bits(slot_of(trace.poses()[k], s), slot_of(poses[k], s)))
          << "row " << k << " slot " << s << ": " << slot_of(trace.poses()[k], s) << " vs "
          << slot_of(poses[k], s);
    }
  }
}

TEST_F(TraceWriterTest, EveryRowIsOnDiskAtOnce) {
  const std::string path = (dir_ / "live.csv").string();
  tk::TraceWriter writer(path);
  std::mt19937_64 rng(5);
  writer.write(0.0, random_pose(rng));
  writer.write(0.1, random_pose(rng));
  // Read while the writer is still open, as after a crash.
  EXPECT_EQ(tk::Trace::load(path, tk::figure2_mapping()).size(), 2u);
}

TEST_F(TraceWriterTest, WriteAllocatesNothing) {
  tk::TraceWriter writer((dir_ / "a.csv").string());
  std::mt19937_64 rng(9);
  const tk::OperatorPose p = random_pose(rng);
  writer.write(0.0, p);
  const long before = lifeline::testing::allocation_count();
  for (int k = 1; k <= 200; ++k) writer.write(0.01 * k, p);
  EXPECT_EQ(lifeline::testing::allocation_count(), before);
}

TEST_F(TraceWriterTest, RefusesWhatCouldNotBeReadBack) {
  tk::TraceWriter writer((dir_ / "b.csv").string());
  const tk::OperatorPose p;
  writer.write(1.0, p);
  EXPECT_THROW(writer.write(1.0, p), std::invalid_argument);
  EXPECT_THROW(writer.write(0.5, p), std::invalid_argument);
  EXPECT_THROW(writer.write(std::nan(""), p), std::invalid_argument);
  tk::OperatorPose bad;
  bad.head[1] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(writer.write(2.0, bad), std::invalid_argument);
  writer.write(2.0, p);
  EXPECT_EQ(writer.rows(), 2u);
}

TEST_F(TraceWriterTest, UnopenableFileIsNamed) {
  const std::string path = (dir_ / "no" / "such" / "dir.csv").string();
  try {
    tk::TraceWriter writer(path);
    FAIL() << "opened " << path;
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr(path));
    EXPECT_THAT(e.what(), HasSubstr("No such file or directory"));
  }
}

// ---- Malformed files -------------------------------------------------------------------------

class TraceLoadTest : public lifeline::testing::ScratchDirTest {};

std::string load_error(const std::string& path) {
  try {
    tk::Trace::load(path, tk::figure2_mapping());
  } catch (const tk::TraceError& e) {
    return e.what();
  }
  return "loaded";
}

TEST_F(TraceLoadTest, UnreadableFiles) {
  const std::string missing = (dir_ / "missing.csv").string();
  EXPECT_EQ(load_error(missing), missing + ": cannot read: No such file or directory");
  EXPECT_THAT(load_error(dir_.string()), HasSubstr(dir_.string() + ": cannot read: "));
  const std::string empty = write("empty.csv", "").string();
  EXPECT_EQ(load_error(empty), empty + ": empty file");
}

const std::string& header() {
  static const std::string h = join(tk::trace_column_names(tk::TraceColumns::coordinates));
  return h;
}

// A data row of the coordinates set: time t, every other cell `fill`.
std::string row(double t, const std::string& fill = "0") {
  std::vector<std::string> cells{text_of(t)};
  for (int i = 1; i < 46; ++i) cells.push_back(fill);
  return join(cells);
}

TEST(TraceErrors, EmptyAndHeaderless) {
  EXPECT_EQ(error_of(""), "trace.csv: empty file");
  EXPECT_EQ(error_of("\n  \n\t\r\n"), "trace.csv: empty file");
  EXPECT_EQ(error_of("# only\n\n# comments\n"),
            "trace.csv: no header row (only comments and blank lines)");
  EXPECT_THAT(error_of("# no header\n\n" + row(0.0) + row(1.0)),
              HasSubstr("trace.csv:3: expected a header row naming the columns"));
}

TEST(TraceErrors, HeaderColumns) {
  const auto& names = tk::trace_column_names(tk::TraceColumns::coordinates);
  std::vector<std::string> cells = names;
  cells[5] = "left.qd[22]";
  EXPECT_EQ(error_of("# c\n" + join(cells) + row(0)), "trace.csv:2: unknown column 'left.qd[22]'");

  cells = names;
  cells.push_back("time");
  EXPECT_EQ(error_of(join(cells) + row(0)),
            "trace.csv:1: duplicate column 'time' (cells 1 and 47)");

  cells = names;
  cells.erase(cells.begin() + 45);
  EXPECT_EQ(error_of(join(cells) + row(0)), "trace.csv:1: missing column 'head.roll'");
  cells.erase(cells.begin() + 2);
  EXPECT_EQ(error_of(join(cells) + row(0)),
            "trace.csv:1: missing column 'left.qd[2]' (and 1 more)");
  EXPECT_THAT(error_of("time\n0\n"), HasSubstr("trace.csv:1: missing column 'left.qd[1]'"));

  // A device column in a coordinates header is not of its set.
  cells = names;
  cells[44] = "head.qw";
  EXPECT_EQ(error_of(join(cells) + row(0)), "trace.csv:1: unknown column 'head.qw'");
  // Nor the other way round.
  std::vector<std::string> devices = tk::trace_column_names(tk::TraceColumns::devices);
  devices[3] = "head.yaw";
  EXPECT_EQ(error_of(join(devices)), "trace.csv:1: unknown column 'head.yaw'");
  // A trailing comma makes an empty name.
  EXPECT_EQ(error_of(header().substr(0, header().size() - 1) + ",\n" + row(0)),
            "trace.csv:1: unknown column ''");
}

TEST(TraceErrors, CellCountAndNumbers) {
  const std::string r = row(0.5);
  const std::string short_row = r.substr(0, r.rfind(',')) + "\n";
  EXPECT_EQ(error_of(header() + row(0) + short_row), "trace.csv:3: expected 46 cells, got 45");
  EXPECT_EQ(error_of(header() + row(0) + "0.5," + r), "trace.csv:3: expected 46 cells, got 47");

  // left.qd[3] is cell 4.
  const auto with_cell = [](const std::string& cell) {
    std::vector<std::string> cells{"0.5"};
    for (int i = 1; i < 46; ++i) cells.push_back(i == 3 ? cell : "1");
    return join(cells);
  };
  const std::string lead = "# a\n" + header() + "\n" + row(0) + "# b\n";  // data at line 6
  EXPECT_EQ(error_of(lead + row(0.25) + with_cell("abc")),
            "trace.csv:7: column left.qd[3]: expected a number, got 'abc'");
  EXPECT_EQ(error_of(lead + with_cell("1.0s")),
            "trace.csv:6: column left.qd[3]: expected a number, got '1.0s'");
  EXPECT_EQ(error_of(lead + with_cell("")),
            "trace.csv:6: column left.qd[3]: expected a number, got ''");
  EXPECT_EQ(error_of(lead + with_cell("1,5")), "trace.csv:6: expected 46 cells, got 47");
  EXPECT_EQ(error_of(lead + with_cell("0x10")),
            "trace.csv:6: column left.qd[3]: expected a number, got '0x10'");
  EXPECT_EQ(error_of(lead + with_cell("+-1")),
            "trace.csv:6: column left.qd[3]: expected a number, got '+-1'");
  for (const char* bad : {"inf", "-inf", "nan", "1e999"}) {
    EXPECT_EQ(
        error_of(lead + with_cell(bad)),
        std::string("trace.csv:6: column left.qd[3]: expected a finite number, got '") + bad + "'");
  }
  // What is fine: a '+', exponents, spaces around.
  EXPECT_EQ(error_of(lead + with_cell(" +2.5e-3 ")), "parsed");
  EXPECT_THAT(error_of(header() + "abc" + row(0).substr(1)),
              HasSubstr("trace.csv:2: column time: expected a number, got 'abc'"));
}

TEST(TraceErrors, TimeMustIncreaseStrictly) {
  EXPECT_EQ(error_of(header() + row(0) + row(0.5) + "\n" + row(0.5)),
            "trace.csv:5: column time: 0.5 is not after 0.5 of line 3 (times must increase "
            "strictly)");
  EXPECT_THAT(error_of(header() + row(1) + row(0.25)),
              HasSubstr("trace.csv:3: column time: 0.25 is not after 1 of line 2"));
}

TEST(TraceErrors, NoDataRows) {
  EXPECT_EQ(error_of(header()), "trace.csv:1: no data rows after the header");
  EXPECT_EQ(error_of("# x\n" + header() + "\n# only a comment\n\n"),
            "trace.csv:2: no data rows after the header");
}

TEST(TraceErrors, QuaternionNorm) {
  const auto& m = tk::figure2_mapping();
  const std::vector<int> order = canonical_order(tk::TraceColumns::devices);
  const tk::DeviceReadings good = tk::to_device_readings(tk::OperatorPose{}, m);
  const auto scaled = [&](int which, double factor) {  // 0 head, 1 left, 2 right
    tk::DeviceReadings d = good;
    auto& q = which == 0 ? d.headset : d.controller[which - 1].orientation;
    for (double& c : q) c *= factor;
    return devices_row(1.0, d, order);
  };
  const std::string lead = devices_header(order) + devices_row(0.0, good, order);
  const std::string left = error_of(lead + scaled(1, 1.02));
  EXPECT_THAT(left, HasSubstr("trace.csv:3: quaternion left.rot.w..z has norm 1.02"));
  EXPECT_THAT(left, HasSubstr(", expected 1 (within 0.01)"));
  EXPECT_THAT(error_of(lead + scaled(2, 0.5)),
              HasSubstr("trace.csv:3: quaternion right.rot.w..z has norm 0.5"));
  EXPECT_THAT(error_of(lead + scaled(0, 0.98)),
              HasSubstr("trace.csv:3: quaternion head.qw..qz has norm 0.98"));
  EXPECT_EQ(error_of(lead + scaled(1, 1.005)), "parsed");  // drift within tolerance
}

TEST(TraceErrors, DevicesCellsNameTheirColumn) {
  const std::vector<int> order = canonical_order(tk::TraceColumns::devices);
  std::string r = devices_row(0.0, tk::DeviceReadings{}, order);
  // Cell 13 (0-based 12) is left.flex[1].
  std::size_t pos = 0;
  for (int i = 0; i < 12; ++i) pos = r.find(',', pos) + 1;
  r.replace(pos, r.find(',', pos) - pos, "x");
  EXPECT_EQ(error_of(devices_header(order) + r),
            "trace.csv:2: column left.flex[1]: expected a number, got 'x'");
}

TEST(TraceErrors, ErrorCarriesFileAndLine) {
  try {
    tk::Trace::parse(header() + row(0) + row(0), "drill/trace.csv", tk::figure2_mapping());
    FAIL();
  } catch (const tk::TraceError& e) {
    EXPECT_EQ(e.file, "drill/trace.csv");
    EXPECT_EQ(e.line, 3);
    EXPECT_THAT(e.what(), HasSubstr("drill/trace.csv:3: "));
  }
}

}  // namespace
