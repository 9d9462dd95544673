// Recorded traces (trace.h): the CSV reader with its line-precise errors, interpolation in
// time, and the writer.
#include "trace.h"
#include "messages.h"
#include "text_file.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <memory>
#include <utility>

namespace lifeline::tracker {

namespace {

constexpr int kCoordinates = 21;
constexpr double kQuaternionNormTolerance = 0.01;

// Slots of the canonical orders (trace_column_names): coordinates 46 columns, devices 49.
constexpr int kCoordinateColumns = 1 + 2 * kCoordinates + 3;
constexpr int kHeadQuaternion = 1;                 // devices: head.qw at slot 1
constexpr int kDeviceHand = 3 + 4 + kGloveJoints;  // pos, rot, flex per hand
constexpr int kDeviceColumns = 1 + 4 + 2 * kDeviceHand;
constexpr int kMaxColumns = std::max(kCoordinateColumns, kDeviceColumns);
constexpr const char* kSides[2] = {"left", "right"};

int device_hand_slot(int side) {
  return 1 + 4 + side * kDeviceHand;
}

std::vector<std::string> make_coordinate_names() {
  std::vector<std::string> names{"time"};
  for (const char* side : kSides) {
    for (int i = 1; i <= kCoordinates; ++i) {
      names.push_back(std::string(side) + ".qd[" + std::to_string(i) + "]");
    }
  }
  for (const char* angle : {"head.yaw", "head.pitch", "head.roll"}) names.emplace_back(angle);
  return names;
}

std::vector<std::string> make_device_names() {
  std::vector<std::string> names{"time", "head.qw", "head.qx", "head.qy", "head.qz"};
  for (const char* side : kSides) {
    const std::string s(side);
    for (const char* c : {".pos.x", ".pos.y", ".pos.z"}) names.push_back(s + c);
    for (const char* c : {".rot.w", ".rot.x", ".rot.y", ".rot.z"}) names.push_back(s + c);
    for (int j = 1; j <= kGloveJoints; ++j) {
      names.push_back(s + ".flex[" + std::to_string(j) + "]");
    }
  }
  return names;
}

bool is_blank(char c) {
  return c == ' ' || c == '\t' || c == '\r';
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  return s;
}

enum class Cell { number, not_a_number, not_finite };

// The whole cell as a C-locale decimal. from_chars alone would take "nan", stop at the first
// bad character of "1.0s" and not take a leading '+'.
Cell parse_number(std::string_view cell, double& out) {
  std::string_view digits = cell;
  if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
  if (digits.size() != cell.size() && (digits.empty() || digits.front() == '-')) {
    return Cell::not_a_number;
  }
  double value = 0;
  const auto res = std::from_chars(digits.data(), digits.data() + digits.size(), value,
                                   std::chars_format::general);
  if (res.ptr != digits.data() + digits.size() || digits.empty()) return Cell::not_a_number;
  if (res.ec == std::errc::result_out_of_range) return Cell::not_finite;
  if (res.ec != std::errc()) return Cell::not_a_number;
  if (!std::isfinite(value)) return Cell::not_finite;
  out = value;
  return Cell::number;
}

// Splits at ',' into `cells` (reused), each trimmed.
void split_cells(std::string_view line, std::vector<std::string_view>& cells) {
  cells.clear();
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      cells.push_back(trim(line.substr(start)));
      return;
    }
    cells.push_back(trim(line.substr(start, comma - start)));
    start = comma + 1;
  }
}

int index_of(const std::vector<std::string>& names, std::string_view name) {
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

// Lines of a text, numbered from 1, with the '\n' removed.
class Lines {
 public:
  explicit Lines(std::string_view text) : text_(text) {}
  bool next(std::string_view& line) {
    if (pos_ > text_.size()) return false;
    const std::size_t nl = text_.find('\n', pos_);
    const std::size_t stop = nl == std::string_view::npos ? text_.size() : nl;
    line = text_.substr(pos_, stop - pos_);
    pos_ = stop + 1;
    ++number_;
    // A final '\n' ends the last line rather than starting an empty one.
    if (nl == std::string_view::npos && line.empty() && number_ > 1) return false;
    return true;
  }
  int number() const { return number_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  int number_ = 0;
};

}  // namespace

TraceError::TraceError(std::string file_name, int line_number, const std::string& message)
    : std::runtime_error(file_name + (line_number > 0 ? ":" + std::to_string(line_number) : "") +
                         ": " + message),
      file(std::move(file_name)),
      line(line_number) {}

const std::vector<std::string>& trace_column_names(TraceColumns set) {
  static const std::vector<std::string> coordinates = make_coordinate_names();
  static const std::vector<std::string> devices = make_device_names();
  return set == TraceColumns::coordinates ? coordinates : devices;
}

Trace Trace::load(const std::string& path, const MappingParameters& m) {
  const auto fail_read = [&path](int err) {
    throw TraceError(path, 0, std::string("cannot read: ") + std::strerror(err));
  };
  std::string text;
  if (const int err = read_text_file(path, text)) fail_read(err);
  return parse(text, path, m);
}

namespace {

// The column set: the one that knows every name, else the one that knows most (whose first
// stranger is then the unknown column).
TraceColumns column_set_of(const std::vector<std::string_view>& cells) {
  const auto& coordinate_names = trace_column_names(TraceColumns::coordinates);
  const auto& device_names = trace_column_names(TraceColumns::devices);
  int known_coordinates = 0, known_devices = 0;
  for (const auto cell : cells) {
    known_coordinates += index_of(coordinate_names, cell) >= 0;
    known_devices += index_of(device_names, cell) >= 0;
  }
  return known_devices > known_coordinates ? TraceColumns::devices : TraceColumns::coordinates;
}

// slot_of_cell[i]: where cell i of a row goes in the canonical order; every column once.
std::array<int, kMaxColumns> slots_of_header(const std::vector<std::string_view>& cells,
                                             const std::vector<std::string>& names,
                                             const std::string& source, int header_line) {
  const int columns = static_cast<int>(names.size());
  std::array<int, kMaxColumns> slot_of_cell{};
  std::array<int, kMaxColumns> cell_of_slot{};
  cell_of_slot.fill(-1);
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const int slot = index_of(names, cells[i]);
    if (slot < 0) throw TraceError(source, header_line, "unknown column " + quoted(cells[i]));
    if (cell_of_slot[slot] >= 0) {
      throw TraceError(source, header_line,
                       "duplicate column " + quoted(cells[i]) + " (cells " +
                           std::to_string(cell_of_slot[slot] + 1) + " and " +
                           std::to_string(i + 1) + ")");
    }
    cell_of_slot[slot] = static_cast<int>(i);
    slot_of_cell[i] = slot;
  }
  if (static_cast<int>(cells.size()) < columns) {
    const int missing = columns - static_cast<int>(cells.size());
    for (int slot = 0; slot < columns; ++slot) {
      if (cell_of_slot[slot] >= 0) continue;
      throw TraceError(source, header_line,
                       "missing column " + quoted(names[slot]) +
                           (missing > 1 ? " (and " + std::to_string(missing - 1) + " more)" : ""));
    }
  }
  return slot_of_cell;
}

// A data row's cells, as numbers in the canonical order.
void read_row_numbers(const std::vector<std::string_view>& cells,
                      const std::vector<std::string>& names,
                      const std::array<int, kMaxColumns>& slot_of_cell, const std::string& source,
                      int n, std::array<double, kMaxColumns>& v) {
  const int columns = static_cast<int>(names.size());
  for (int i = 0; i < columns; ++i) {
    const int slot = slot_of_cell[i];
    switch (parse_number(cells[i], v[slot])) {
      case Cell::number:
        break;
      case Cell::not_a_number:
        throw TraceError(source, n,
                         "column " + names[slot] + ": expected a number, got " + quoted(cells[i]));
      case Cell::not_finite:
        throw TraceError(
            source, n,
            "column " + names[slot] + ": expected a finite number, got " + quoted(cells[i]));
    }
  }
}

OperatorPose pose_from_coordinates(const std::array<double, kMaxColumns>& v) {
  OperatorPose pose;
  for (int side = 0; side < 2; ++side) {
    for (int i = 0; i < kCoordinates; ++i) pose.qd[side][i] = v[1 + side * kCoordinates + i];
  }
  for (int i = 0; i < 3; ++i) pose.head[i] = v[1 + 2 * kCoordinates + i];
  return pose;
}

// The device readings of a row, mapped to a pose (from the previous one, for continuity).
OperatorPose pose_from_devices(const std::array<double, kMaxColumns>& v, const MappingParameters& m,
                               const OperatorPose* previous, const std::string& source, int n) {
  const auto check_norm = [&](int slot, const char* label) {
    const double norm = std::sqrt(v[slot] * v[slot] + v[slot + 1] * v[slot + 1] +
                                  v[slot + 2] * v[slot + 2] + v[slot + 3] * v[slot + 3]);
    if (std::abs(norm - 1.0) > kQuaternionNormTolerance) {
      throw TraceError(source, n,
                       std::string("quaternion ") + label + " has norm " + number_text(norm) +
                           ", expected 1 (within 0.01)");
    }
  };
  DeviceReadings d;
  check_norm(kHeadQuaternion, "head.qw..qz");
  for (int i = 0; i < 4; ++i) d.headset[i] = v[kHeadQuaternion + i];
  for (int side = 0; side < 2; ++side) {
    const int base = device_hand_slot(side);
    check_norm(base + 3, side == 0 ? "left.rot.w..z" : "right.rot.w..z");
    ControllerPose& c = d.controller[side];
    for (int i = 0; i < 3; ++i) c.position[i] = v[base + i];
    for (int i = 0; i < 4; ++i) c.orientation[i] = v[base + 3 + i];
    for (int j = 0; j < kGloveJoints; ++j) d.flex[side][j] = v[base + 7 + j];
  }
  return to_operator_pose(d, m, previous);
}

}  // namespace

Trace Trace::parse(std::string_view text, std::string_view source_name,
                   const MappingParameters& m) {
  const std::string source(source_name);
  if (text.find_first_not_of("\n\r\t ") == std::string_view::npos) {
    throw TraceError(source, 0, "empty file");
  }
  Lines lines(text);
  std::string_view line;
  std::vector<std::string_view> cells;

  // The header: the first line that is not blank or a comment.
  int header_line = 0;
  while (lines.next(line)) {
    const std::string_view t = trim(line);
    if (t.empty() || t.front() == '#') continue;
    header_line = lines.number();
    break;
  }
  if (header_line == 0) {
    throw TraceError(source, 0, "no header row (only comments and blank lines)");
  }
  split_cells(line, cells);
  if (double first = 0; parse_number(cells.front(), first) == Cell::number) {
    throw TraceError(source, header_line,
                     "expected a header row naming the columns (time,...), got a data row");
  }

  const TraceColumns set = column_set_of(cells);
  const auto& names = trace_column_names(set);
  const int columns = static_cast<int>(names.size());

  const std::array<int, kMaxColumns> slot_of_cell =
      slots_of_header(cells, names, source, header_line);

  Trace trace;
  trace.columns_ = set;
  int previous_line = 0;
  std::array<double, kMaxColumns> v{};
  while (lines.next(line)) {
    const std::string_view t = trim(line);
    if (t.empty() || t.front() == '#') continue;
    const int n = lines.number();
    split_cells(line, cells);
    if (static_cast<int>(cells.size()) != columns) {
      throw TraceError(
          source, n,
          "expected " + std::to_string(columns) + " cells, got " + std::to_string(cells.size()));
    }
    read_row_numbers(cells, names, slot_of_cell, source, n, v);
    if (!trace.times_.empty() && !(v[0] > trace.times_.back())) {
      throw TraceError(source, n,
                       "column time: " + number_text(v[0]) + " is not after " +
                           number_text(trace.times_.back()) + " of line " +
                           std::to_string(previous_line) + " (times must increase strictly)");
    }

    const OperatorPose pose =
        set == TraceColumns::coordinates
            ? pose_from_coordinates(v)
            : pose_from_devices(v, m, trace.poses_.empty() ? nullptr : &trace.poses_.back(), source,
                                n);
    trace.times_.push_back(v[0]);
    trace.poses_.push_back(pose);
    previous_line = n;
  }
  if (trace.times_.empty()) throw TraceError(source, header_line, "no data rows after the header");
  return trace;
}

void Trace::evaluate(double t, OperatorPose& pose,
                     std::array<std::array<double, 21>, 2>& qd_dot) const {
  for (auto& rates : qd_dot) rates.fill(0.0);
  if (!(t > times_.front())) {
    pose = poses_.front();
    return;
  }
  if (t > times_.back()) {
    pose = poses_.back();
    return;
  }
  // The first sample at or after t: the segment [k - 1, k] ends there (the backward one).
  const std::size_t k =
      static_cast<std::size_t>(std::lower_bound(times_.begin(), times_.end(), t) - times_.begin());
  const double t0 = times_[k - 1], t1 = times_[k];
  const OperatorPose& a = poses_[k - 1];
  const OperatorPose& b = poses_[k];
  const double w = (t - t0) / (t1 - t0);  // (1 - w) a + w b is exactly b at w = 1
  const double inv_dt = 1.0 / (t1 - t0);
  for (int side = 0; side < 2; ++side) {
    for (int i = 0; i < kCoordinates; ++i) {
      pose.qd[side][i] = (1.0 - w) * a.qd[side][i] + w * b.qd[side][i];
      qd_dot[side][i] = (b.qd[side][i] - a.qd[side][i]) * inv_dt;
    }
  }
  for (int i = 0; i < 3; ++i) pose.head[i] = (1.0 - w) * a.head[i] + w * b.head[i];
}

TraceWriter::TraceWriter(const std::string& path) : path_(path) {
  errno = 0;
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) {
    throw std::runtime_error("cannot open trace file '" + path +
                             "' for writing: " + std::strerror(errno != 0 ? errno : EIO));
  }
  std::string header = "# Lifeline trace, coordinates set (tracker/trace.h)\n";
  const auto& names = trace_column_names(TraceColumns::coordinates);
  for (std::size_t i = 0; i < names.size(); ++i) header += (i ? "," : "") + names[i];
  header += '\n';
  if (std::fwrite(header.data(), 1, header.size(), file_) != header.size() ||
      std::fflush(file_) != 0) {
    const int err = errno != 0 ? errno : EIO;
    std::fclose(file_);
    file_ = nullptr;
    throw std::runtime_error("cannot write trace file '" + path + "': " + std::strerror(err));
  }
  // The longest shortest-round-trip double is 24 characters ("-2.2250738585072014e-308").
  buffer_.resize(static_cast<std::size_t>(kCoordinateColumns) * 25 + 1);
}

TraceWriter::~TraceWriter() {
  if (file_) std::fclose(file_);
}

TraceWriter::TraceWriter(TraceWriter&& other) noexcept
    : path_(std::move(other.path_)),
      file_(std::exchange(other.file_, nullptr)),
      buffer_(std::move(other.buffer_)),
      rows_(other.rows_),
      last_time_(other.last_time_) {}

TraceWriter& TraceWriter::operator=(TraceWriter&& other) noexcept {
  if (this != &other) {
    if (file_) std::fclose(file_);
    path_ = std::move(other.path_);
    file_ = std::exchange(other.file_, nullptr);
    buffer_ = std::move(other.buffer_);
    rows_ = other.rows_;
    last_time_ = other.last_time_;
  }
  return *this;
}

void TraceWriter::write(double t, const OperatorPose& p) {
  if (!file_) throw std::runtime_error("trace file '" + path_ + "' is not open");
  if (!std::isfinite(t) || (rows_ > 0 && !(t > last_time_))) {
    throw std::invalid_argument("trace file '" + path_ + "': time " + number_text(t) +
                                " is not after the last row's " + number_text(last_time_));
  }
  char* out = buffer_.data();
  char* const stop = buffer_.data() + buffer_.size();
  bool finite = true;
  const auto put = [&](double v, char separator) {
    finite = finite && std::isfinite(v);
    out = std::to_chars(out, stop, v).ptr;
    *out++ = separator;
  };
  put(t, ',');
  for (const auto& q : p.qd) {
    for (const double v : q) put(v, ',');
  }
  put(p.head[0], ',');
  put(p.head[1], ',');
  put(p.head[2], '\n');
  if (!finite) {
    throw std::invalid_argument("trace file '" + path_ + "': a non-finite value at time " +
                                number_text(t));
  }
  const std::size_t n = static_cast<std::size_t>(out - buffer_.data());
  if (std::fwrite(buffer_.data(), 1, n, file_) != n || std::fflush(file_) != 0) {
    throw std::runtime_error("cannot write trace file '" + path_ + "': " + std::strerror(errno));
  }
  ++rows_;
  last_time_ = t;
}

}  // namespace lifeline::tracker
