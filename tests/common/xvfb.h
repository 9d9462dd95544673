// A private X server for tests of the live window: Xvfb on a display it picks itself
// (-displayfd), stopped when the object goes. Tests skip where Xvfb is not installed.
#pragma once

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <string>

namespace lifeline::testing {

inline bool xvfb_installed() {
  return std::system("command -v Xvfb > /dev/null 2>&1") == 0;
}

class Xvfb {
 public:
  Xvfb() {
    int fds[2];
    if (pipe(fds) != 0) return;
    pid_ = fork();
    if (pid_ == 0) {
      close(fds[0]);
      const std::string fd = std::to_string(fds[1]);
      execlp("Xvfb", "Xvfb", "-displayfd", fd.c_str(), "-screen", "0", "640x480x24", "-nolisten",
             "tcp", "-noreset", static_cast<char*>(nullptr));
      _exit(127);
    }
    close(fds[1]);
    char text[16] = {};
    std::size_t got = 0;
    while (got < sizeof text - 1) {  // "N\n" once it listens
      const ssize_t n = read(fds[0], text + got, sizeof text - 1 - got);
      if (n <= 0) break;
      got += static_cast<std::size_t>(n);
      if (text[got - 1] == '\n') break;
    }
    close(fds[0]);
    if (got > 1) display_ = ":" + std::string(text, got - 1);
  }
  ~Xvfb() { stop(); }
  // Ends the server (as a crash or a logout would, for the clients).
  void stop() {
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      waitpid(pid_, nullptr, 0);
      pid_ = -1;
    }
  }
  Xvfb(const Xvfb&) = delete;
  Xvfb& operator=(const Xvfb&) = delete;

  // ":N", or empty if the server did not start.
  const std::string& display() const { return display_; }

 private:
  pid_t pid_ = -1;
  std::string display_;
};

}  // namespace lifeline::testing
