// A recorded operator: a trace of hand and head targets in time, replayed by linear
// interpolation, and the writer that records one. The file format: docs/operator.md, "The
// trace format". Errors are TraceError, "FILE:LINE: message".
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
