// The renderer on a thread of its own, one frame behind the simulation: a step hands over
// the state of a frame and goes on, while the previous frame is drawn, read back and passed to
// the output. The seed ran visualisation as a process of its own for the same reason: a
// 1 ms macro-step cannot wait 10 ms for a frame. What each frame shows depends only on the
// state it was given, so the pictures are the same as drawing them in the step.
//
// The GL context is created on the render thread (a context is current on one thread), during
// construction, which waits for it: a missing EGL display is still an error of set-up.
#pragma once

#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "frame_output.h"
#include "renderer.h"

namespace lifeline::stereo_render {

class FramePipeline {
 public:
  // Builds the renderer (throws RenderError) and opens `output` when it is not empty
  // (throws std::runtime_error).
  FramePipeline(const RenderSettings& settings, const std::string& output, double frame_rate);
  ~FramePipeline();
  FramePipeline(const FramePipeline&) = delete;
  FramePipeline& operator=(const FramePipeline&) = delete;

  // Queues a frame of `state`; waits while the previous one is still queued. Throws the error
  // of an earlier frame that failed (RenderError or std::runtime_error from the output).
  void submit(const ViewState& state);
  // Waits until every submitted frame is drawn; throws as submit does.
  void finish();
  // Draws what was submitted, writes it out, closes the output (finishes a video) and stops
  // the thread; throws the first error any frame or the output had. The destructor does the
  // same, silently.
  void close();

  double last_frame_seconds() const;  // render and read-back of the last frame drawn
  int frame_width() const { return frame_width_; }
  int frame_height() const { return frame_height_; }

 private:
  void run(RenderSettings settings, std::string output, double frame_rate);

  mutable std::mutex mutex_;
  std::condition_variable changed_;
  ViewState pending_;
  bool has_pending_ = false, busy_ = false, stop_ = false, ready_ = false;
  std::string error_;
  double last_frame_seconds_ = 0.0;
  int frame_width_ = 0, frame_height_ = 0;
  std::thread thread_;
};

}  // namespace lifeline::stereo_render
