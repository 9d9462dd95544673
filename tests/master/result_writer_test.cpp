// results.csv: exact times, doubles that read back bit for bit, quoted column names, no
// allocation per row, and rows that survive a process killed without closing the file.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <new>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "allocation_counter.h"
#include "result_writer.h"
#include "scratch_dir.h"
#include "seconds.h"

using lifeline::testing::allocation_count;

namespace fs = std::filesystem;
using lifeline::common::format_time_ns;
using lifeline::master::ResultWriter;
using lifeline::testing::TempDir;

namespace {

std::vector<std::string> lines_of(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, ',');) out.push_back(cell);
  return out;
}

std::uint64_t bits(double d) {
  std::uint64_t b;
  std::memcpy(&b, &d, sizeof b);
  return b;
}

}  // namespace

TEST(ResultWriter, HeaderAndRows) {
  TempDir dir;
  const auto file = dir.path / "r.csv";
  {
    ResultWriter w(file, {"x", "a,b", "say \"hi\"", "plain.name[1]"});
    EXPECT_EQ(w.file(), file);
    const double v1[] = {1.5, -2, 0.1, 1e300};
    const double v2[] = {0, -0.0, 1.0 / 3, 5e-324};
    w.write_row(0, v1, 4);
    w.write_row(10'000'000, v2, 4);
    EXPECT_EQ(w.rows(), 2u);
    EXPECT_THROW(w.write_row(0, v1, 3), std::invalid_argument);
    EXPECT_EQ(w.rows(), 2u);
  }
  EXPECT_EQ(lines_of(file), (std::vector<std::string>{
                                "time,x,\"a,b\",\"say \"\"hi\"\"\",plain.name[1]",
                                "0,1.5,-2,0.1,1e+300", "0.01,0,-0,0.3333333333333333,5e-324"}));
}

TEST(ResultWriter, NoColumnsButTime) {
  TempDir dir;
  const auto file = dir.path / "r.csv";
  {
    ResultWriter w(file, {});
    w.write_row(-1'500'000'000, nullptr, 0);
  }
  EXPECT_EQ(lines_of(file), (std::vector<std::string>{"time", "-1.5"}));
}

TEST(ResultWriter, DoublesRoundTripBitForBit) {
  TempDir dir;
  const auto file = dir.path / "r.csv";
  std::mt19937_64 rng(42);
  std::vector<std::vector<double>> rows;
  const std::vector<double> special = {0.0,
                                       -0.0,
                                       std::numeric_limits<double>::max(),
                                       std::numeric_limits<double>::lowest(),
                                       std::numeric_limits<double>::min(),
                                       std::numeric_limits<double>::denorm_min(),
                                       -std::numeric_limits<double>::denorm_min(),
                                       std::numeric_limits<double>::epsilon(),
                                       0.1,
                                       1.0 / 3,
                                       -2.2250738585072014e-308,
                                       123456789012345680.0};
  rows.push_back(special);
  for (int r = 0; r < 500; ++r) {
    std::vector<double> row;
    while (row.size() < special.size()) {
      double d;
      std::uint64_t b = rng();
      std::memcpy(&d, &b, sizeof d);
      if (std::isfinite(d)) row.push_back(d);
    }
    rows.push_back(row);
  }
  {
    ResultWriter w(file, std::vector<std::string>(special.size(), "v"));
    for (std::size_t r = 0; r < rows.size(); ++r)
      w.write_row(static_cast<std::int64_t>(r), rows[r].data(), rows[r].size());
  }
  auto lines = lines_of(file);
  ASSERT_EQ(lines.size(), rows.size() + 1);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    auto cells = split(lines[r + 1]);
    ASSERT_EQ(cells.size(), special.size() + 1);
    EXPECT_EQ(cells[0], format_time_ns(static_cast<std::int64_t>(r)));
    for (std::size_t c = 0; c < special.size(); ++c)
      ASSERT_EQ(bits(std::strtod(cells[c + 1].c_str(), nullptr)), bits(rows[r][c])) << cells[c + 1];
  }
}

TEST(ResultWriter, NonFiniteValuesAreWrittenToo) {
  TempDir dir;
  const auto file = dir.path / "r.csv";
  {
    ResultWriter w(file, {"a", "b", "c"});
    const double v[] = {std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity(),
                        std::numeric_limits<double>::quiet_NaN()};
    w.write_row(0, v, 3);
  }
  EXPECT_EQ(lines_of(file)[1], "0,inf,-inf,nan");
}

TEST(ResultWriter, WriteRowAllocatesNothing) {
  TempDir dir;
  const std::size_t n = 200;
  ResultWriter w(dir.path / "r.csv", std::vector<std::string>(n, "column"));
  std::vector<double> v(n, -2.2250738585072014e-308);  // the longest text a double can have
  w.write_row(std::numeric_limits<std::int64_t>::min(), v.data(), n);  // and the longest time
  const long before = allocation_count();
  for (int r = 0; r < 1000; ++r) w.write_row(r * 1'000'000, v.data(), n);
  EXPECT_EQ(allocation_count(), before);
  EXPECT_EQ(w.rows(), 1001u);
}

TEST(ResultWriter, UnwritableFileThrows) {
  TempDir dir;
  EXPECT_THROW(ResultWriter(dir.path / "no" / "such" / "dir.csv", {"x"}), std::runtime_error);
}

// Each row reaches the OS before write_row returns: a process killed without closing the file
// (SIGKILL, or _exit skipping every destructor and stdio flush) leaves all its rows.
TEST(ResultWriter, RowsSurviveAKilledProcess) {
  for (bool use_sigkill : {true, false}) {
    SCOPED_TRACE(use_sigkill ? "SIGKILL" : "_exit");
    TempDir dir;
    const auto file = dir.path / "r.csv";
    const int rows = 250;
    pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      auto* w = new ResultWriter(file, {"n", "sqrt"});  // never destroyed, never closed
      for (int r = 0; r < rows; ++r) {
        const double v[] = {static_cast<double>(r), std::sqrt(r)};
        w->write_row(r * 10'000'000LL, v, 2);
      }
      if (use_sigkill) ::kill(::getpid(), SIGKILL);
      ::_exit(0);
    }
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    if (use_sigkill) {
      ASSERT_TRUE(WIFSIGNALED(status));
      EXPECT_EQ(WTERMSIG(status), SIGKILL);
    } else {
      ASSERT_TRUE(WIFEXITED(status));
    }
    auto lines = lines_of(file);
    ASSERT_EQ(lines.size(), static_cast<std::size_t>(rows) + 1);
    EXPECT_EQ(lines[0], "time,n,sqrt");
    for (int r = 0; r < rows; ++r) {
      auto cells = split(lines[static_cast<std::size_t>(r) + 1]);
      ASSERT_EQ(cells.size(), 3u);
      EXPECT_EQ(cells[0], format_time_ns(r * 10'000'000LL));
      EXPECT_EQ(std::strtod(cells[2].c_str(), nullptr), std::sqrt(r));
    }
  }
}
