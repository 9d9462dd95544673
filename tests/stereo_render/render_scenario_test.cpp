// stereo_render as users run it: an FMU in a scenario under `lifeline run`, writing frames
// and video into the run's folder, and failing with a clear message and a non-zero exit when
// no EGL display can be had.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#define STB_IMAGE_IMPLEMENTATION
#include <stb/stb_image.h>

#include "test_files.h"

namespace lifeline::testing {
namespace {

namespace fs = std::filesystem;

// A body tumbling slowly with the renderer watching: 0.2 s at 25 frames per second.
fs::path write_scenario(const fs::path& dir, const std::string& output) {
  fs::create_directories(dir);
  const fs::path file = dir / "view.yaml";
  std::ofstream(file) << R"(scenario: view
time: {start: 0, stop: 0.2, step: 0.01}
components:
  body:
    fmu: body_dynamics
    parameters: {r0.x: 1.0, omega0.z: 0.3}
  view:
    fmu: stereo_render
    parameters: {width: 64, height: 72, frame_rate: 25, shadow_size: 256, output: ")"
                      << output << R"("}
connections:
  - {from: body, to: view, variables: [r, q]}
)";
  return file;
}

fs::path scratch(const char* name) {
  const fs::path dir = fs::temp_directory_path() /
                       ("lifeline_render_" + std::string(name) + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

TEST(RenderScenario, WritesOnePngPerFrameIntoTheRunFolder) {
  const fs::path dir = scratch("png");
  const fs::path file = write_scenario(dir, "frames");
  const CommandResult r = run_lifeline("run " + file.string() + " -o " + (dir / "run").string());
  ASSERT_EQ(r.code, 0) << r.output;
  // Frames at 0, 0.04, ..., 0.16 s: five, each a side-by-side pair.
  for (int k = 0; k < 5; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06d.png", k);
    const fs::path png = dir / "run" / "frames" / name;
    int w = 0, h = 0, n = 0;
    ASSERT_TRUE(stbi_info(png.c_str(), &w, &h, &n)) << png;
    EXPECT_EQ(w, 128);
    EXPECT_EQ(h, 72);
  }
  EXPECT_FALSE(fs::exists(dir / "run" / "frames" / "frame_000005.png"));
  const auto rows = read_csv(dir / "run" / "results.csv");
  std::vector<std::string> header;
  read_csv(dir / "run" / "results.csv", &header);
  const auto column = std::find(header.begin(), header.end(), "view.frames") - header.begin();
  ASSERT_LT(column, static_cast<long>(header.size()));
  EXPECT_EQ(rows.back()[column], 5);
  fs::remove_all(dir);
}

TEST(RenderScenario, WritesAVideoWithOneFramePerFramePeriod) {
  const fs::path dir = scratch("mp4");
  const fs::path file = write_scenario(dir, "view.mp4");
  const CommandResult r = run_lifeline("run " + file.string() + " -o " + (dir / "run").string());
  ASSERT_EQ(r.code, 0) << r.output;
  const fs::path video = dir / "run" / "view.mp4";
  ASSERT_TRUE(fs::exists(video)) << r.output;
  const std::string probe =
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=nb_read_frames,width,height -of csv=p=0 " +
      video.string() + " > " + (dir / "probe.txt").string();
  ASSERT_EQ(std::system(probe.c_str()), 0);
  EXPECT_EQ(slurp(dir / "probe.txt"), "128,72,5\n");
  fs::remove_all(dir);
}

TEST(RenderScenario, NoEglDisplayIsAClearErrorAndANonZeroExit) {
  const fs::path dir = scratch("noegl");
  const fs::path file = write_scenario(dir, "");
  // glvnd finds no EGL vendor library at all: what a machine without Mesa's EGL looks like.
  const std::string cmd = "__EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent.json " +
                          std::string(LIFELINE_BIN_DIR) + "/lifeline run " + file.string() +
                          " -o " + (dir / "run").string() + " > " + (dir / "log.txt").string() +
                          " 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_NE(WEXITSTATUS(status), 0);
  const std::string log = slurp(dir / "log.txt");
  EXPECT_NE(log.find("view"), std::string::npos) << log;
  EXPECT_NE(log.find("no EGL display"), std::string::npos) << log;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace lifeline::testing
