// results.csv: a `time` column and one column per recorded variable, written row by row and
// flushed as it goes, so a run that dies keeps every completed step. Numbers are written in
// the shortest form that reads back to the same double (std::to_chars), so two runs can be
// compared byte for byte. write_row allocates nothing.
#pragma once

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "seconds.h"

namespace lifeline::master {

class ResultWriter {
 public:
  ResultWriter(const std::filesystem::path& file, const std::vector<std::string>& columns);
  ~ResultWriter();
  ResultWriter(const ResultWriter&) = delete;
  ResultWriter& operator=(const ResultWriter&) = delete;

  // values.size() == columns.size(); time in ns is written as seconds, exactly.
  void write_row(std::int64_t time_ns, const double* values, std::size_t n);
  std::size_t rows() const { return rows_; }
  const std::filesystem::path& file() const { return file_; }

 private:
  std::filesystem::path file_;
  std::FILE* out_ = nullptr;
  std::size_t columns_ = 0, rows_ = 0;
  std::vector<char> line_;  // reused buffer
};

// Exact decimal text of a time in ns, as seconds: 1250000000 -> "1.25" (seconds.h).
using common::format_time_ns;

}  // namespace lifeline::master
