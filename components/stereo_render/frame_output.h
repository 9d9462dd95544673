// Where rendered frames go, off the render path: a writer thread takes frames from a small
// ring of buffers allocated at set-up, and writes numbered PNGs into a directory or pipes raw
// RGBA into ffmpeg for an H.264 mp4. The render path only copies a frame into a free buffer;
// when all are taken it waits (a recording never drops frames).
//
// `output` names the target: a path ending in .mp4, .mkv or .mov is a video, anything else
// is a directory for frame_000000.png, frame_000001.png, ...
#pragma once

#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace lifeline::stereo_render {

class FrameOutput {
 public:
  // Opens the target (creates the directory, or starts ffmpeg); throws std::runtime_error
  // saying which path or program failed.
  FrameOutput(const std::string& output, int width, int height, double frame_rate);
  // Writes what is queued, then closes the target (finishes the video).
  ~FrameOutput();
  FrameOutput(const FrameOutput&) = delete;
  FrameOutput& operator=(const FrameOutput&) = delete;

  // Queues a frame (RGBA8, rows bottom to top, width x height). Throws if writing an
  // earlier frame failed.
  void push(const std::uint8_t* rgba);
  // Waits until every queued frame is written; throws if writing one failed.
  void flush();

  bool video() const { return video_; }
  const std::string& path() const { return path_; }

 private:
  void write_loop();
  void write(const std::vector<std::uint8_t>& frame, long index);

  std::string path_;
  int width_, height_;
  bool video_ = false;
  std::FILE* pipe_ = nullptr;
  std::vector<std::vector<std::uint8_t>> ring_;
  std::vector<std::uint8_t> flipped_;  // the writer's row-order buffer
  std::size_t head_ = 0, queued_ = 0;  // next slot to write, frames waiting
  long written_ = 0, pushed_ = 0;
  bool stop_ = false;
  std::string error_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::thread writer_;
};

}  // namespace lifeline::stereo_render
