// Small file helpers the tests share: a whole file as text, and a numeric CSV as rows.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace lifeline::testing {

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Every row after the header as numbers; the header's cells into *header if given.
inline std::vector<std::vector<double>> read_csv(const std::filesystem::path& file,
                                                 std::vector<std::string>* header = nullptr) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  if (header) {
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) header->push_back(cell);
  }
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

// The `lifeline` command of this build, run as a user runs it: exit code and everything it
// printed (stdout and stderr together).
struct CommandResult {
  int code = -1;
  std::string output;
};

// A shell command line, its output (stdout and stderr) and exit code.
inline CommandResult run_command(const std::string& command) {
  const std::string cmd = command + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  CommandResult r;
  if (!p) return r;
  char buf[4096];
  while (size_t n = std::fread(buf, 1, sizeof buf, p)) r.output.append(buf, n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

inline CommandResult run_lifeline(const std::string& args) {
  return run_command(std::string(LIFELINE_BIN_DIR) + "/lifeline " + args);
}

}  // namespace lifeline::testing
