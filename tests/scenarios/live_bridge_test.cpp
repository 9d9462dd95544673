// A person in the loop, without the person: a session recorded from the scripted operator is
// streamed over UDP (`lifeline stream`) into a real-time run whose operator listens on the
// bridge, and the result is compared with the same trace read from file. The two runs see
// the same hand motion, shifted by when the stream started and by the network's latency.
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

#include "processes.h"
#include "test_files.h"
#include "xvfb.h"

namespace lifeline::testing {
namespace {

namespace fs = std::filesystem;

// Hands and panel, 4 s at 1 ms, the operator's source as given.
std::string hands_scenario(const std::string& name, const std::string& source,
                           const std::string& extra_operator_parameters = "") {
  return "scenario: " + name + R"(
time: {start: 0, stop: 4, step: 0.001}
components:
  operator:
    fmu: devices
    parameters: {source: ")" +
         source + "\"" + extra_operator_parameters + R"(}
  hands: {fmu: hand_dynamics}
  panel: {fmu: panel_logic}
connections:
  - {from: operator, to: hands, variables: [left.qd, right.qd, left.qd_dot, right.qd_dot]}
  - {from: hands, to: panel,
     variables: [pwr_switch, mode_switch, joy.x, joy.y, joy.z, joy.rot, aah_button, rtrn_button]}
record:
  variables: [hands.pwr_switch, hands.rtrn_button, 'hands.right.q[1]', panel.powered,
              operator.connected, operator.packets.received, operator.packets.rejected,
              operator.bridge.latency]
)";
}

// A UDP port nobody uses now.
int free_port() {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t n = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &n);
  ::close(fd);
  return ntohs(a.sin_port);
}

struct Column {
  std::vector<double> time, value;
};

Column column(const fs::path& csv, const std::string& name) {
  std::vector<std::string> header;
  const auto rows = read_csv(csv, &header);
  const auto c = std::find(header.begin(), header.end(), name) - header.begin();
  Column out;
  if (c >= static_cast<long>(header.size())) return out;
  for (const auto& row : rows) {
    out.time.push_back(row[0]);
    out.value.push_back(row[c]);
  }
  return out;
}

double first_above(const Column& c, double level) {
  for (std::size_t i = 0; i < c.time.size(); ++i)
    if (c.value[i] > level) return c.time[i];
  return NAN;
}

TEST(LiveBridge, AStreamedTraceFliesTheHandsAsTheSameTraceFromFile) {
  const fs::path dir = fs::temp_directory_path() / ("lifeline_live_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);

  // 1. The session: the scripted operator flips PWR; what it delivered is recorded.
  std::ofstream(dir / "record.yaml") << hands_scenario(
      "record", "script:" + (dir / "flip.script").string(), ", trace.output: session.csv");
  std::ofstream(dir / "flip.script") << "0.8 right flip pwr_switch on\n";
  CommandResult r = run_lifeline("run " + (dir / "record.yaml").string() + " -o " +
                                 (dir / "recorded").string() + " --no-progress");
  ASSERT_EQ(r.code, 0) << r.output;
  const fs::path session = dir / "recorded" / "session.csv";
  ASSERT_TRUE(fs::exists(session));

  // 2. The same trace read from file.
  std::ofstream(dir / "file.yaml") << hands_scenario("file", "trace:" + session.string());
  r = run_lifeline("run " + (dir / "file.yaml").string() + " -o " + (dir / "file").string() +
                   " --no-progress");
  ASSERT_EQ(r.code, 0) << r.output;

  // 3. The trace streamed over UDP into a real-time run.
  const int port = free_port();
  std::ofstream(dir / "live.yaml")
      << hands_scenario("live", "udp:127.0.0.1:" + std::to_string(port));
  const pid_t run = start({"run", (dir / "live.yaml").string(), "--realtime", "-o",
                           (dir / "live").string(), "--no-progress"},
                          dir / "live.log");
  r = run_lifeline("stream " + session.string() + " --to udp:127.0.0.1:" + std::to_string(port) +
                   " --rate 1000 --delay 1.0");  // after the run's set-up, even under ASan
  EXPECT_EQ(r.code, 0) << r.output;
  int status = 0;
  for (int i = 0; i < 200 && ::waitpid(run, &status, WNOHANG) == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_TRUE(WIFEXITED(status)) << slurp(dir / "live.log");
  ASSERT_EQ(WEXITSTATUS(status), 0) << slurp(dir / "live.log");

  const Column from_file = column(dir / "file" / "results.csv", "hands.pwr_switch");
  const Column live = column(dir / "live" / "results.csv", "hands.pwr_switch");
  ASSERT_FALSE(from_file.time.empty());
  ASSERT_FALSE(live.time.empty());
  // The same flip: PWR goes over in both, within the stream's start-up offset of each other,
  // and stays on.
  const double t_file = first_above(from_file, 0.5), t_live = first_above(live, 0.5);
  ASSERT_FALSE(std::isnan(t_file));
  ASSERT_FALSE(std::isnan(t_live)) << "the streamed hand never flipped PWR";
  EXPECT_GT(t_live, t_file - 0.05);
  EXPECT_LT(t_live, t_file + 1.5);
  EXPECT_GT(from_file.value.back(), 0.95);
  EXPECT_GT(live.value.back(), 0.95);
  // Nothing else was pressed in either run, and no packet was rejected.
  for (const fs::path& results : {dir / "file" / "results.csv", dir / "live" / "results.csv"}) {
    const Column rtrn = column(results, "hands.rtrn_button");
    EXPECT_LT(*std::max_element(rtrn.value.begin(), rtrn.value.end()), 0.05) << results;
  }
  const Column received = column(dir / "live" / "results.csv", "operator.packets.received");
  const Column rejected = column(dir / "live" / "results.csv", "operator.packets.rejected");
  EXPECT_GT(received.value.back(), 2000);
  EXPECT_EQ(rejected.value.back(), 0);
  fs::remove_all(dir);
}

// The live drill as shipped: every component initialises with the bridge bound and the
// window open on an X display (a private Xvfb), and a missing display is named.
TEST(LiveScenario, InitialisesWithTheBridgeAndTheWindow) {
  if (!xvfb_installed()) GTEST_SKIP() << "Xvfb is not installed";
  const Xvfb server;
  ASSERT_FALSE(server.display().empty()) << "Xvfb did not start";
  const std::string lifeline = std::string(LIFELINE_BIN_DIR) + "/lifeline";
  const std::string check =
      " check " + std::string(LIFELINE_SOURCE_DIR) + "/scenarios/tumble_arrest_live.yaml";
  CommandResult r = run_command("DISPLAY=" + server.display() + " " + lifeline + check);
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("valid: 6 components"), std::string::npos) << r.output;
  r = run_command("env -u DISPLAY " + lifeline + check);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("instance 'view'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("DISPLAY is not set"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace lifeline::testing
