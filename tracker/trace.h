// A recorded operator: a trace of hand and head targets in time, replayed by linear
// interpolation, and the writer that records one.
//
// File format. CSV, comma-separated, one sample a row, the first row that is not blank or a
// comment the header. Lines whose first non-blank character is '#' are comments; blank lines
// are skipped; spaces and tabs around a cell and a trailing '\r' (CRLF files) are ignored.
// Numbers are C-locale decimals ("0.25", "-1e-3", "+2"); inf and nan are rejected. The header
// names the columns, in any order; it is one of two column sets, every column of the set
// required, no other and none twice:
//
//   coordinates (ICD.md's names; what TraceWriter writes):
//     time                               s, strictly increasing
//     left.qd[1] ... left.qd[21]         ICD.md q_d of the left hand: r_h in CCS (m, 1-3),
//                                        theta, phi, psi (rad, 4-6), finger bends (rad, 7-21)
//     right.qd[1] ... right.qd[21]       the same for the right hand
//     head.yaw, head.pitch, head.roll    rad, R_head = Rz(yaw) Ry(pitch) Rx(roll) in CCS
//
//   devices (the raw readings of device_readings.h, mapped at load by mapping.h):
//     time                                       s, strictly increasing
//     head.qw, head.qx, head.qy, head.qz         headset orientation, head -> CCS
//     left.pos.x, left.pos.y, left.pos.z         left Touch controller position, m, CCS
//     left.rot.w, left.rot.x, left.rot.y, left.rot.z   its orientation, controller -> CCS
//     left.flex[1] ... left.flex[15]             left Manus glove, ICD order (q[7..21]),
//                                                0 = straight, 1 = fully bent
//     right.pos.*, right.rot.*, right.flex[1..15]     the same for the right hand
//
//   Quaternions are Hamilton, scalar first; each within 0.01 of unit norm (they are
//   normalised when mapped). A devices trace becomes coordinates at load, every sample mapped
//   with the previous one's angles as reference, so wrist and head angles are continuous.
//
//   # recorded 2024-05-01, right hand reaching for PWR
//   time,left.qd[1],...,head.roll
//   0,0.15,-0.2,0.05,...,0
//   0.011111111111111112,0.15,-0.2,0.05,...,0
//
// Errors are TraceError, "FILE:LINE: message" with LINE 1-based ("FILE: message" for the file
// as a whole), e.g. "trace.csv:7: column left.qd[3]: expected a number, got 'abc'".
#pragma once

#include <array>
#include <cstddef>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "device_readings.h"
#include "mapping.h"

namespace lifeline::tracker {

struct TraceError : std::runtime_error {
  TraceError(std::string file, int line, const std::string& message);
  std::string file;
  int line = 0;  // 1-based; 0 when the error is about the file as a whole
};

enum class TraceColumns { coordinates, devices };

class Trace {
 public:
  // Throws TraceError, also for a file that cannot be read.
  static Trace load(const std::string& path, const MappingParameters& m);
  static Trace parse(std::string_view text, std::string_view source_name,
                     const MappingParameters& m);

  // The pose at time t and its rate: linear interpolation between samples. Before the first
  // sample (and at it) the first pose, after the last the last one, rates 0 there. Inside, at
  // a sample time t_k, the segment ending at t_k: pose q_k and rate (q_k - q_{k-1}) / (t_k -
  // t_{k-1}), the backward difference a live run computes. A pure function of t (no cursor,
  // so state save/restore needs nothing) that allocates nothing. A NaN t reads as the start.
  void evaluate(double t, OperatorPose& pose, std::array<std::array<double, 21>, 2>& qd_dot) const;

  double start() const { return times_.front(); }  // s, the first sample's time
  double end() const { return times_.back(); }     // s, the last sample's time
  std::size_t size() const { return times_.size(); }
  const std::vector<double>& times() const { return times_; }        // s
  const std::vector<OperatorPose>& poses() const { return poses_; }  // one per time
  TraceColumns columns() const { return columns_; }                  // what the file held

 private:
  Trace() = default;
  std::vector<double> times_;
  std::vector<OperatorPose> poses_;
  TraceColumns columns_ = TraceColumns::coordinates;
};

// The names of a column set in their canonical order (the order TraceWriter writes).
const std::vector<std::string>& trace_column_names(TraceColumns set);

// Records a trace in the coordinates set. Every number is written in the shortest form that
// reads back as the same double (std::to_chars), so a replay sees exactly what was recorded;
// every row is flushed, so a run that dies keeps what it recorded.
class TraceWriter {
 public:
  // Creates (truncates) the file and writes the header; std::runtime_error naming the file.
  explicit TraceWriter(const std::string& path);
  ~TraceWriter();
  TraceWriter(TraceWriter&& other) noexcept;
  TraceWriter& operator=(TraceWriter&& other) noexcept;
  TraceWriter(const TraceWriter&) = delete;
  TraceWriter& operator=(const TraceWriter&) = delete;

  // One row. Allocates nothing. std::invalid_argument for a time not after the last row's or
  // a non-finite number (the file would not load); std::runtime_error if the write fails.
  void write(double t, const OperatorPose& p);

  const std::string& path() const { return path_; }
  std::size_t rows() const { return rows_; }

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  std::vector<char> buffer_;  // one row, sized at construction
  std::size_t rows_ = 0;
  double last_time_ = 0;
};

}  // namespace lifeline::tracker
