// A whole file as text, for the script and trace parsers: 0, or the errno of what failed (so
// each parser words the error in its own format).
#pragma once

#include <array>
#include <cerrno>
#include <cstdio>
#include <memory>
#include <string>

namespace lifeline::tracker {

inline int read_text_file(const std::string& path, std::string& text) {
  errno = 0;
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"),
                                                          &std::fclose);
  if (!f) return errno != 0 ? errno : EIO;
  std::array<char, 4096> buf{};
  for (;;) {
    const std::size_t n = std::fread(buf.data(), 1, buf.size(), f.get());
    text.append(buf.data(), n);
    if (n < buf.size()) break;
  }
  // fopen succeeds on a directory on Linux; the read then fails with EISDIR.
  if (std::ferror(f.get())) return errno != 0 ? errno : EIO;
  return 0;
}

}  // namespace lifeline::tracker
