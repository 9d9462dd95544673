// results.csv, written row by row with one buffer sized up front: time in exact decimal seconds,
// values in the shortest text that reads back to the same double, each row handed to the OS
// before write_row returns.
#include "result_writer.h"

#include <cerrno>
#include <charconv>
#include <cstring>
#include <stdexcept>

#include "seconds.h"

namespace lifeline::master {

namespace {

// Longest texts: a double is at most 24 characters ("-2.2250738585072014e-308"), a time
// 21 ("-9223372036.854775808"); a separator or newline follows each.
constexpr std::size_t kMaxNumber = 32;

// A CSV field, quoted (with doubled quotes) only if it needs to be.
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos && !s.empty() && s.front() != ' ' &&
      s.back() != ' ')
    return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

}  // namespace

ResultWriter::ResultWriter(const std::filesystem::path& file,
                           const std::vector<std::string>& columns)
    : file_(file), columns_(columns.size()) {
  line_.resize((columns_ + 1) * kMaxNumber + 16);
  out_ = std::fopen(file.c_str(), "wb");
  if (!out_)
    throw std::runtime_error(file.string() + ": cannot open for writing: " + std::strerror(errno));
  std::string header = "time";
  for (const auto& c : columns) header += "," + csv_field(c);
  header += '\n';
  if (std::fwrite(header.data(), 1, header.size(), out_) != header.size() ||
      std::fflush(out_) != 0) {
    int e = errno;
    std::fclose(out_);
    out_ = nullptr;
    throw std::runtime_error(file.string() + ": cannot write: " + std::strerror(e));
  }
}

ResultWriter::~ResultWriter() {
  if (out_) std::fclose(out_);
}

void ResultWriter::write_row(std::int64_t time_ns, const double* values, std::size_t n) {
  if (n != columns_)
    throw std::invalid_argument(file_.string() + ": write_row with " + std::to_string(n) +
                                " values for " + std::to_string(columns_) + " columns");
  char* out = line_.data();
  char* const end = out + line_.size() - 1;  // room for the newline
  out = common::write_seconds(out, end, time_ns);
  for (std::size_t i = 0; i < n && out; ++i) {
    if (out == end) {
      out = nullptr;
      break;
    }
    *out++ = ',';
    auto r = std::to_chars(out, end, values[i]);
    out = r.ec == std::errc() ? r.ptr : nullptr;
  }
  if (!out) throw std::length_error(file_.string() + ": row does not fit the line buffer");
  *out++ = '\n';
  const auto size = static_cast<std::size_t>(out - line_.data());
  if (std::fwrite(line_.data(), 1, size, out_) != size || std::fflush(out_) != 0)
    throw std::runtime_error(file_.string() + ": cannot write: " + std::strerror(errno));
  ++rows_;
}

}  // namespace lifeline::master
